"""Factored spaces: named variables, mixed-radix indexing and pattern selection.

A :class:`FactoredSpace` is the product of :class:`Variable` s. Its flat index is row-major
with the **last variable fastest** (``numpy.ravel_multi_index``), the order every exporter and
SARSOP's POMDPX policies use. A flat element is named by joining its values with ``|``, e.g.
``LabRegC|Greeted|Facing``.

Selection by pattern returns index arrays without enumerating the product: only the
selected elements are generated, so selecting one row of a 10^5-state space costs
microseconds.

Examples
--------
>>> space = FactoredSpace([Variable("nav", ("Hall", "Kitchen")),
...                        Variable("dialog", ("Idle", "Greeted", "Asked"))])
>>> space.size
6
>>> space.name(4)
'Kitchen|Greeted'
>>> space.select({"dialog": "Greeted"}).tolist()
[1, 4]
>>> space.select("Kitchen|*").tolist()
[3, 4, 5]
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from compiler.errors import did_you_mean
from compiler.ir.limits import ELEMENT_NAMES, check_space_size, space_size

#: A pattern element: one value, ``"*"`` for every value, or a list of values.
ValuePattern = str | int | Sequence[str | int]
#: A pattern: ``"A|*|C"``, a mapping ``{variable: ValuePattern}`` (absent variables mean
#: ``"*"``), or a flat index / list of flat indices.
Pattern = str | int | Mapping[str, ValuePattern] | Sequence[int] | np.ndarray

WILDCARD = "*"
SEPARATOR = "|"


class PatternError(KeyError):
    """A pattern names an unknown variable or value; ``hint`` suggests a fix."""

    def __init__(self, message: str, hint: str = ""):
        self.message = message
        self.hint = hint
        super().__init__(message)

    def __str__(self) -> str:
        return f"{self.message} ({self.hint})" if self.hint else self.message


@dataclass(frozen=True)
class Variable:
    """A discrete variable (a modality): a name and its ordered values.

    Parameters
    ----------
    name : str
        The variable's name, e.g. ``"navigation"``.
    values : sequence of str
        Its values in index order, e.g. ``("Hall", "Kitchen")``.
    observed : bool
        True if the agent sees this variable's value after every step: the observation
        model ``O`` reveals it (each observation comes from end states that agree on it;
        :func:`compiler.ir.check.unrevealed_observed` finds a violation). Every reader keeps
        this promise (docs/formats.md, "Fully observed variables"): the scenario check
        refuses an ``observed`` variable ``O`` does not reveal, the POMDPX reader folds a
        ``fullyObs`` variable ``O`` does not reveal into the observations, and the ``.pomdp``
        reader marks a variable only when ``O`` reveals it. So the flat model already holds
        the information, and the mark only lets solvers and policy files use SARSOP's mixed
        observability (MOMDP) split, :class:`solver.policy.momdp.MomdpLayout`.

    Examples
    --------
    >>> Variable("door", ("open", "closed")).index("closed")
    1
    """

    name: str
    values: tuple[str, ...]
    observed: bool = False
    _lookup: dict[str, int] = field(init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "values", tuple(str(v) for v in self.values))
        if not self.values:
            raise ValueError(f"variable '{self.name}' has no values")
        lookup: dict[str, int] = {}
        for i, value in enumerate(self.values):
            if value in lookup:
                raise ValueError(f"variable '{self.name}' lists value '{value}' twice")
            lookup[value] = i
        object.__setattr__(self, "_lookup", lookup)

    @property
    def size(self) -> int:
        """Number of values."""
        return len(self.values)

    def index(self, value: str | int) -> int:
        """Return the index of ``value`` (a name, or an integer index checked for range)."""
        if isinstance(value, int | np.integer) and not isinstance(value, bool):
            if 0 <= int(value) < self.size:
                return int(value)
            raise PatternError(
                f"index {value} out of range for variable '{self.name}' ({self.size} values)"
            )
        try:
            return self._lookup[str(value)]
        except KeyError:
            raise PatternError(
                f"unknown value '{value}' for variable '{self.name}'",
                did_you_mean(str(value), self.values),
            ) from None

    def select(self, pattern: ValuePattern) -> np.ndarray:
        """Return the sorted value indices a value pattern selects."""
        if isinstance(pattern, str) and pattern == WILDCARD:
            return np.arange(self.size)
        if isinstance(pattern, str | int | np.integer):
            return np.array([self.index(pattern)])
        return np.unique(np.array([self.index(v) for v in pattern], dtype=np.int64))


class FactoredSpace:
    """The product of variables, indexed row-major with the last variable fastest.

    Parameters
    ----------
    variables : iterable of Variable
        The factors, in index order. Names must be unique.
    kind : str
        ``"state"``, ``"action"`` or ``"observation"``: what the space counts, for the
        message when its size is over the limit (:func:`compiler.ir.limits.check_space_size`).

    Raises
    ------
    compiler.ir.limits.LimitError
        When the product of the sizes is over ``max_states``: checked with exact integers
        before anything of that size is allocated (or overflows int64).

    Examples
    --------
    >>> s = FactoredSpace([Variable("a", ("x", "y")), Variable("b", ("u", "v", "w"))])
    >>> s.index("y|v"), s.decode(4).tolist()
    (4, [1, 1])
    """

    def __init__(self, variables: Iterable[Variable], kind: str = "state"):
        self.variables: tuple[Variable, ...] = tuple(variables)
        if not self.variables:
            raise ValueError("a space needs at least one variable")
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate variable names in {names}")
        check_space_size(space_size(v.size for v in self.variables), len(self.variables), kind)
        self._by_name = {v.name: i for i, v in enumerate(self.variables)}
        self.sizes = np.array([v.size for v in self.variables], dtype=np.int64)
        # strides[i] = product of the sizes after variable i (last fastest)
        self.strides = np.ones(len(self.variables), dtype=np.int64)
        for i in range(len(self.variables) - 2, -1, -1):
            self.strides[i] = self.strides[i + 1] * self.sizes[i + 1]
        self.size = int(np.prod(self.sizes))
        self._flat_lookup: dict[str, int] | None = None

    @classmethod
    def flat(cls, names: Sequence[str], variable: str = "state") -> FactoredSpace:
        """A one-variable space whose element names are ``names`` (a flat model)."""
        return cls([Variable(variable, tuple(names))], _kind(variable))

    @classmethod
    def numbered(cls, count: int, prefix: str, variable: str = "state") -> FactoredSpace:
        """A one-variable space of ``count`` elements named ``prefix0``, ``prefix1``, ...

        ``count`` is checked against the limit before the names are made.
        """
        check_space_size(count, 1, _kind(variable))
        return cls.flat([f"{prefix}{i}" for i in range(count)], variable)

    # -- structure -------------------------------------------------------------------
    def __len__(self) -> int:
        return self.size

    def __eq__(self, other: object) -> bool:
        return isinstance(other, FactoredSpace) and self.variables == other.variables

    def __hash__(self) -> int:
        return hash(self.variables)

    def __repr__(self) -> str:
        inner = ", ".join(f"{v.name}[{v.size}]" for v in self.variables)
        return f"FactoredSpace({inner}; size={self.size})"

    @property
    def is_flat(self) -> bool:
        """True for a one-variable space."""
        return len(self.variables) == 1

    def variable(self, name: str) -> Variable:
        """Return the variable called ``name``."""
        return self.variables[self.position(name)]

    def position(self, name: str) -> int:
        """Return the position of variable ``name`` in the product."""
        try:
            return self._by_name[name]
        except KeyError:
            raise PatternError(
                f"unknown variable '{name}'", did_you_mean(name, self._by_name)
            ) from None

    # -- indexing --------------------------------------------------------------------
    def encode(self, value_indices: Sequence[int] | np.ndarray) -> np.ndarray | int:
        """Flat index (or indices) of per-variable value indices (last axis = variables)."""
        arr = np.asarray(value_indices, dtype=np.int64)
        flat = arr @ self.strides
        return int(flat) if arr.ndim == 1 else flat

    def decode(self, index: int | np.ndarray) -> np.ndarray:
        """Per-variable value indices of a flat index; shape ``(..., n_variables)``."""
        idx = np.asarray(index, dtype=np.int64)
        return (idx[..., None] // self.strides) % self.sizes

    def values_of(self, index: int) -> dict[str, str]:
        """``{variable: value}`` of one flat element."""
        digits = self.decode(int(index))
        return {v.name: v.values[d] for v, d in zip(self.variables, digits, strict=True)}

    def name(self, index: int) -> str:
        """The ``A|B|C`` name of one flat element."""
        digits = self.decode(int(index))
        return SEPARATOR.join(v.values[d] for v, d in zip(self.variables, digits, strict=True))

    def names(self) -> list[str]:
        """Every element's name, in flat order (enumerates the product: small spaces only)."""
        return [self.name(i) for i in range(self.size)]

    def index(self, name: str | int | Sequence[str]) -> int:
        """The flat index of an element given by its ``A|B|C`` name, values or index."""
        if isinstance(name, int | np.integer) and not isinstance(name, bool):
            if 0 <= int(name) < self.size:
                return int(name)
            raise PatternError(f"index {name} out of range (space has {self.size} elements)")
        parts = name.split(SEPARATOR) if isinstance(name, str) else list(name)
        if self.is_flat and isinstance(name, str):
            parts = [name]
        if len(parts) != len(self.variables):
            raise PatternError(
                f"'{name}' names {len(parts)} values but the space has "
                f"{len(self.variables)} variables ({self._variable_list()})"
            )
        digits = [v.index(p) for v, p in zip(self.variables, parts, strict=True)]
        return int(np.dot(digits, self.strides))

    def _variable_list(self) -> str:
        return SEPARATOR.join(v.name for v in self.variables)

    # -- selection -------------------------------------------------------------------
    def select(self, pattern: Pattern) -> np.ndarray:
        """Sorted flat indices selected by ``pattern``, generated without the full product.

        Parameters
        ----------
        pattern : str, int, mapping or sequence of int
            ``"*"`` (everything), ``"A|*|C"`` (one token per variable, ``*`` = any value,
            ``a,b`` = either value), ``{"nav": "Hall", "dialog": ["Idle", "Asked"]}``
            (absent variables = any value), a flat index, or a list of flat indices.

        Returns
        -------
        numpy.ndarray of int64
            The selected flat indices in increasing order.

        Examples
        --------
        >>> s = FactoredSpace([Variable("a", ("x", "y")), Variable("b", ("u", "v"))])
        >>> s.select("*|v").tolist(), s.select({"a": "y"}).tolist()
        ([1, 3], [2, 3])
        """
        per_variable = self._value_sets(pattern)
        if per_variable is None:  # explicit flat indices
            return np.unique(np.asarray(pattern, dtype=np.int64).ravel())
        flat = np.zeros(1, dtype=np.int64)
        for allowed, stride in zip(per_variable, self.strides, strict=True):
            flat = (flat[:, None] + allowed[None, :] * stride).ravel()
        return flat  # already sorted: digits are sorted and expanded most-significant first

    def mask(self, pattern: Pattern) -> np.ndarray:
        """Boolean mask of length ``size`` of the selected elements."""
        out = np.zeros(self.size, dtype=bool)
        out[self.select(pattern)] = True
        return out

    def _value_sets(self, pattern: Any) -> list[np.ndarray] | None:
        if isinstance(pattern, int | np.integer) and not isinstance(pattern, bool):
            self.index(int(pattern))
            return [np.array([d]) for d in self.decode(int(pattern))]
        if isinstance(pattern, str):
            if pattern == WILDCARD:
                return [np.arange(v.size) for v in self.variables]
            tokens = [pattern] if self.is_flat else pattern.split(SEPARATOR)
            if len(tokens) != len(self.variables):
                raise PatternError(
                    f"pattern '{pattern}' has {len(tokens)} parts but the space has "
                    f"{len(self.variables)} variables ({self._variable_list()})"
                )
            return [
                v.select(_split_alternatives(t))
                for v, t in zip(self.variables, tokens, strict=True)
            ]
        if isinstance(pattern, Mapping):
            sets = [np.arange(v.size) for v in self.variables]
            for name, value_pattern in pattern.items():
                pos = self.position(str(name))
                if isinstance(value_pattern, str):
                    value_pattern = _split_alternatives(value_pattern)
                sets[pos] = self.variables[pos].select(value_pattern)
            return sets
        arr = np.asarray(pattern)
        if arr.dtype.kind in "iu":
            if arr.size and (arr.min() < 0 or arr.max() >= self.size):
                raise PatternError(f"flat index out of range (space has {self.size} elements)")
            return None
        raise PatternError(f"cannot read {pattern!r} as a pattern")

    # -- serialisation ---------------------------------------------------------------
    def to_json(self) -> list[dict[str, Any]]:
        """A JSON-ready description (list of variables)."""
        return [
            {"name": v.name, "values": list(v.values), "observed": v.observed}
            for v in self.variables
        ]

    @classmethod
    def from_json(cls, data: list[dict[str, Any]], kind: str = "state") -> FactoredSpace:
        """Inverse of :meth:`to_json`; ``kind`` as in the constructor (for the size limit)."""
        return cls(
            (Variable(d["name"], tuple(d["values"]), bool(d.get("observed", False))) for d in data),
            kind,
        )


def _kind(variable: str) -> str:
    """What a flat space counts, from its variable's name (``"action"``, ...; else states)."""
    return variable if variable in ELEMENT_NAMES else "state"


def _split_alternatives(token: str) -> ValuePattern:
    """``"a,b"`` -> ``["a", "b"]``; ``"*"`` and single values pass through."""
    if token != WILDCARD and "," in token:
        return [t.strip() for t in token.split(",")]
    return token
