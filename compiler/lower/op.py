"""The lower-tier op and the one check of its fields: what an op may say, before it runs.

:class:`Op` is one ``function(table, k, m, n)`` call of seed 002 IV.F, the unit a scenario's
``ops:`` entries and the upper tier's rules compile to. :func:`check_op` is the only place an
op's function, table, parameter names, numbers and effect are validated: the engine calls it
before applying an op, the scenario parser calls it to locate mistakes at the YAML node.

Examples
--------
>>> op = Op("add", "R", actions="listen", params={"value": -1})
>>> Op.from_json(op.to_json()) == op
True
>>> S = FactoredSpace.flat(["left", "right"])
>>> check_op(Op("add", "R", params={"valeu": -1}), S, S)
Traceback (most recent call last):
...
compiler.lower.op.OpError: unknown parameter 'valeu' for 'add' (did you mean 'value'?)
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from compiler.errors import Location, did_you_mean
from compiler.ir.space import WILDCARD, FactoredSpace, Pattern, PatternError

#: The tables an op may edit.
TABLES = ("T", "O", "R")
#: ``params`` key of an effect relative to the from-state (see :class:`Op`).
EFFECT_PARAM = "effect"
#: ``params`` key naming the reward category of a ``set`` or ``add`` on R (see :class:`Op`).
CATEGORY_PARAM = "category"
#: The functions whose R ops may name a category: they write rewards. The others on R
#: (``scale``, ``multiply``, ``interpolate``) transform every category's part alike.
CATEGORY_FUNCTIONS = ("set", "add")
#: Parameters that hold probabilities of T or O under ``set``; ``values`` may be a nested list
#: of them. Only ops typed in by hand must keep them in [0, 1] (see :func:`check_op`).
PROBABILITY_PARAMS = ("value", "values", "probability")


@dataclass(frozen=True)
class Signature:
    """What an op of one lower-tier function may say: the tables it edits, its parameters.

    Parameters
    ----------
    tables : str
        The tables it edits, e.g. ``"TO"``.
    params : frozenset of str
        Its parameter names.
    summary : str
        What it does, in a few words.

    Examples
    --------
    >>> SIGNATURES["normalize"].tables
    'TO'
    """

    tables: str
    params: frozenset[str]
    summary: str


_ENTRY_PARAMS = frozenset({"value", "values", EFFECT_PARAM})
_REWARD_PARAMS = _ENTRY_PARAMS | {CATEGORY_PARAM}

#: Every lower-tier function by name (their implementations: :mod:`compiler.lower.functions`).
SIGNATURES: dict[str, Signature] = {
    "set": Signature("TOR", _REWARD_PARAMS, "overwrite entries"),
    "add": Signature("TOR", _REWARD_PARAMS, "add to entries"),
    "scale": Signature(
        "TOR", frozenset({"factor", EFFECT_PARAM}), "multiply stored entries by a factor"
    ),
    "multiply": Signature("TOR", _ENTRY_PARAMS, "multiply entrywise"),
    "normalize": Signature("TO", frozenset(), "divide rows by their sums"),
    "frame": Signature("T", frozenset({EFFECT_PARAM}), "rows to the frame axiom"),
    "product": Signature("T", frozenset({"factors"}), "rows from per-variable transition tables"),
    "similarity": Signature(
        "O", frozenset({"metrics"}), "rows from per-modality similarity metrics"
    ),
    "effect": Signature(
        "TO", frozenset({EFFECT_PARAM, "probability"}), "move mass along an effect"
    ),
    "gaussian": Signature(
        "TO",
        frozenset({"variable", "sigma", "shift", "cutoff", "boundary"}),
        "spread mass over an ordered variable",
    ),
    "interpolate": Signature("TOR", frozenset({"toward", "weight"}), "blend with another action"),
}


@dataclass(frozen=True)
class Op:
    """One lower-tier call: ``function(table, k, m, n)`` of seed 002 IV.F.

    Parameters
    ----------
    function : str
        One of :data:`SIGNATURES`: ``set``, ``add``, ``scale``,
        ``multiply``, ``normalize``, ``frame``, ``product``, ``similarity``, ``effect``,
        ``gaussian``, ``interpolate``.
    table : {"T", "O", "R"}
        The model table edited.
    actions : Pattern
        Action pattern over the action space (``"*"`` = every action).
    rows : Pattern
        ``T``: from-state pattern; ``O``: end-state pattern; ``R``: state pattern.
    cols : Pattern
        ``T``: to-state pattern; ``O``: observation pattern; ``R``: must be ``"*"``.
        Effects relative to the from-state ("apply across the other modalities") are not
        written here but as ``params["effect"] = {variable: value}``: the end state of
        from-state ``s`` is ``s`` with those variables replaced, the other variables kept
        (frame axiom). ``cols`` then filters the resulting end states.
    params : mapping
        The function's parameters, e.g. ``{"value": 0.8}``, ``{"factor": 0.5}``,
        ``{"effect": {"dialog": "Greeted"}, "value": 0.8}``. A ``set`` or ``add`` on R may
        name the reward's category, ``{"value": 60, "category": "delivery"}``: the compiled
        model then keeps R per category (``Model.reward_parts``; an ``add`` adds to its
        category's part, a ``set`` makes the entries wholly its category's, ``scale``,
        ``multiply`` and ``interpolate`` transform every part alike).
    source : Location, optional
        The scenario ``FILE:LINE:COL`` that produced the op (errors point there).
    origin : mapping
        Upper-tier provenance (rule, instance, the ancestor that supplied each parameter);
        empty for ops written directly in YAML.

    Examples
    --------
    >>> op = Op("set", "T", actions="greet", rows={"dialog": "Facing"},
    ...         params={"effect": {"dialog": "Greeted"}, "value": 0.8})
    >>> op.table, op.cols
    ('T', '*')
    """

    function: str
    table: str
    actions: Pattern = "*"
    rows: Pattern = "*"
    cols: Pattern = "*"
    params: Mapping[str, Any] = field(default_factory=dict)
    source: Location | None = None
    origin: Mapping[str, Any] = field(default_factory=dict)

    @property
    def category(self) -> str | None:
        """The reward category the op names (``params["category"]``), or None.

        Examples
        --------
        >>> Op("add", "R", params={"value": 60, "category": "delivery"}).category
        'delivery'
        """
        found = self.params.get(CATEGORY_PARAM) if isinstance(self.params, Mapping) else None
        return None if found is None else str(found)

    def __hash__(self) -> int:
        # params and patterns may be dicts: hash the canonical JSON form instead
        return hash(json.dumps(self.to_json(), sort_keys=True, default=str))

    def to_json(self) -> dict[str, Any]:
        """The op as a JSON-ready dict (patterns and parameters as plain lists/dicts)."""
        return {
            "function": self.function,
            "table": self.table,
            "actions": _jsonable(self.actions),
            "rows": _jsonable(self.rows),
            "cols": _jsonable(self.cols),
            "params": _jsonable(self.params),
            "source": None
            if self.source is None
            else {
                "file": self.source.file,
                "line": self.source.line,
                "column": self.source.column,
            },
            "origin": _jsonable(self.origin),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Op:
        """Inverse of :meth:`to_json` (also reads a provenance record)."""
        source = data.get("source")
        return cls(
            function=data["function"],
            table=data["table"],
            actions=data.get("actions", "*"),
            rows=data.get("rows", "*"),
            cols=data.get("cols", "*"),
            params=data.get("params", {}),
            source=None
            if source is None
            else Location(source["file"], source.get("line", 0), source.get("column", 0)),
            origin=data.get("origin", {}),
        )


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return value


# -- the one check of an op ------------------------------------------------------------------
#: Where in an op a mistake is: field names, parameter keys and list positions, e.g.
#: ``("params", "values", 1, 0)``.
OpPath = tuple[str | int, ...]


class OpError(ValueError):
    """A mistake in one op, with where in the op it is.

    The engine reports it as a :class:`~compiler.errors.ScenarioError` naming the op and
    located at ``op.source``; the scenario parser locates it at the YAML node ``path`` leads
    to (at the key itself when ``at_key``).

    Parameters
    ----------
    message : str
    hint : str, optional
    path : tuple of str and int
        The field, then the keys and list positions inside it (``("params", "valeu")``).
    at_key : bool
        The mistake is the last key of ``path`` itself (an unknown name), not its value.

    Examples
    --------
    >>> error = OpError("unknown table 'Q'", "expected 'T', 'O' or 'R'", ("table",))
    >>> str(error), error.path
    ("unknown table 'Q' (expected 'T', 'O' or 'R')", ('table',))
    """

    def __init__(
        self, message: str, hint: str | None = None, path: OpPath = (), at_key: bool = False
    ):
        super().__init__(message)
        self.message, self.hint, self.path, self.at_key = message, hint or None, path, at_key

    def __str__(self) -> str:
        return self.message if self.hint is None else f"{self.message} ({self.hint})"


def check_op(
    op: Op, states: FactoredSpace, observations: FactoredSpace, *, typed: bool = False
) -> None:
    """Check what an op says without running it; raise :class:`OpError` for the first mistake.

    Checked: the function and table are known and go together; ``cols`` is ``"*"`` for R;
    ``params`` is a mapping of the function's parameter names; every number in it is finite;
    an ``effect`` is ``{variable: value | {shift: k}}`` over the column space (states for T,
    observations for O) and is used on T unless the function is ``effect``; a ``category``
    is a name and only on R. Patterns are
    checked by the spaces when the op selects (they know where in a pattern a name is wrong).
    What a parameter's value means (a shape, a range, an action name) is checked by the
    function that reads it.

    Parameters
    ----------
    op : Op
    states, observations : FactoredSpace
        The model's spaces.
    typed : bool
        The op was typed in by hand (scenario YAML): the ``value``, ``values`` and
        ``probability`` of a ``set`` on T or O must then be probabilities in [0, 1]. Ops built
        in code may write weights that a later ``normalize`` turns into probabilities.

    Raises
    ------
    OpError

    Examples
    --------
    >>> S = FactoredSpace.flat(["l", "r"])
    >>> check_op(Op("set", "T", params={"value": 0.5}), S, S)
    >>> check_op(Op("similarity", "T"), S, S)
    Traceback (most recent call last):
    ...
    compiler.lower.op.OpError: 'similarity' cannot edit table T (it works on O)
    >>> check_op(Op("set", "T", params={"values": [[0.5, 1.5]]}), S, S, typed=True)
    Traceback (most recent call last):
    ...
    compiler.lower.op.OpError: probability 'values' must lie in [0, 1], not 1.5
    """
    if op.function not in SIGNATURES:
        raise OpError(
            f"unknown function '{op.function}'",
            did_you_mean(str(op.function), SIGNATURES),
            ("function",),
        )
    signature = SIGNATURES[op.function]
    if op.table not in TABLES:
        raise OpError(f"unknown table '{op.table}'", "expected 'T', 'O' or 'R'", ("table",))
    if op.table not in signature.tables:
        raise OpError(
            f"'{op.function}' cannot edit table {op.table}",
            f"it works on {', '.join(signature.tables)}",
            ("table",),
        )
    if op.table == "R" and not (isinstance(op.cols, str) and op.cols == WILDCARD):
        raise OpError(
            "R ops select states with 'rows' and actions with 'actions'; 'cols' must be '*'",
            path=("cols",),
        )
    if not isinstance(op.params, Mapping):
        raise OpError("params must be a mapping", path=("params",))
    for name in op.params:
        if name not in signature.params:
            raise OpError(
                f"unknown parameter '{name}' for '{op.function}'",
                did_you_mean(str(name), sorted(signature.params) or ["(none)"]),
                ("params", name),
                at_key=True,
            )
    if CATEGORY_PARAM in op.params:
        _check_category(op)
    for name, space in (("metrics", observations), ("factors", states)):
        _check_variable_keys(op.params.get(name), space, ("params", name))
    _check_finite(op.params, ("params",))
    if typed and op.function == "set" and op.table in ("T", "O"):
        for name in PROBABILITY_PARAMS:
            if name in op.params:
                _check_probabilities(op.params[name], ("params", name))
    if EFFECT_PARAM in op.params:
        if op.table != "T" and op.function != "effect":
            raise OpError(
                "'effect' (an end state relative to the from-state) applies to T only",
                path=("params", EFFECT_PARAM),
                at_key=True,
            )
        parse_effect(observations if op.table == "O" else states, op.params[EFFECT_PARAM])


def _check_category(op: Op) -> None:
    """A reward category is a non-empty name, on R only (T and O hold no rewards)."""
    path: OpPath = ("params", CATEGORY_PARAM)
    if op.table != "R":
        raise OpError(
            f"'category' names what a reward is for; it applies to R only, not {op.table}",
            path=path,
            at_key=True,
        )
    category = op.params[CATEGORY_PARAM]
    if not isinstance(category, str) or not category.strip() or category != category.strip():
        raise OpError(
            f"a reward category must be a name, not {category!r}",
            "e.g. category: delivery",
            path,
        )


def _check_variable_keys(spec: Any, space: FactoredSpace, path: OpPath) -> None:
    """The keys of a per-variable parameter (``metrics``, ``factors``) must name variables.

    The mistake is located at the misspelt key, not at the op (``at_key``).
    """
    if not isinstance(spec, Mapping):
        return  # the function that reads the parameter says what it must be
    for variable in spec:
        try:
            space.position(str(variable))
        except PatternError as exc:
            raise OpError(
                f"{exc.message} in {_show_path(path)}", exc.hint, (*path, variable), at_key=True
            ) from None


def _check_finite(value: Any, path: OpPath) -> None:
    """Every number under ``value`` must be finite (NaN and infinities are refused)."""
    if isinstance(value, Mapping):
        for key, child in value.items():
            _check_finite(child, (*path, key))
    elif isinstance(value, np.ndarray):
        if value.dtype.kind == "f" and not np.isfinite(value).all():
            position = tuple(int(i) for i in np.argwhere(~np.isfinite(value))[0])
            _check_finite(float(value[position]), (*path, *position))
    elif isinstance(value, list | tuple):
        for i, child in enumerate(value):
            _check_finite(child, (*path, i))
    elif isinstance(value, float | np.floating) and not math.isfinite(value):
        raise OpError(
            f"{_show_path(path)} is {'NaN' if math.isnan(value) else 'infinite'}", path=path
        )


def _check_probabilities(value: Any, path: OpPath) -> None:
    """Every number of a (nested list) probability parameter must lie in [0, 1]."""
    if isinstance(value, list | tuple | np.ndarray):
        for i, child in enumerate(value):
            _check_probabilities(child, (*path, i))
    elif isinstance(value, int | float | np.number) and not isinstance(value, bool | np.bool_):
        if not 0.0 <= value <= 1.0:
            raise OpError(f"probability '{path[1]}' must lie in [0, 1], not {value}", path=path)


def _show_path(path: OpPath) -> str:
    """``("params", "values", 1, 0)`` as ``params.values[1][0]``."""
    text = str(path[0])
    for step in path[1:]:
        text += f"[{step}]" if isinstance(step, int) else f".{step}"
    return text


# -- effects relative to the from-state ("apply across the other modalities") ----------------
#: One parsed effect component: (variable position, kind, argument), kind "value" or "shift".
EffectPart = tuple[int, str, int]


def parse_effect(space: FactoredSpace, spec: Any) -> list[EffectPart]:
    """Parse ``{variable: value | {"shift": k}}`` into effect parts over ``space``.

    Variables not named keep their value (the frame axiom). ``{"shift": k}`` moves an
    ordered variable ``k`` values along, clipped at both ends; :func:`compiler.lower.effects.
    apply_effect` applies the parts.

    Parameters
    ----------
    space : FactoredSpace
        The column space: states for T, observations for O.
    spec : mapping
        ``Op.params["effect"]``.

    Returns
    -------
    list of (position, kind, argument)

    Raises
    ------
    OpError
        Located under ``("params", "effect")``.

    Examples
    --------
    >>> from compiler.ir.space import Variable
    >>> S = FactoredSpace([Variable("nav", ("A", "B")), Variable("dialog", ("Facing", "Greeted"))])
    >>> parse_effect(S, {"dialog": "Greeted", "nav": {"shift": 1}})
    [(1, 'value', 1), (0, 'shift', 1)]
    """
    path: OpPath = ("params", EFFECT_PARAM)
    if not isinstance(spec, Mapping):
        raise OpError(
            "parameter 'effect' must map variables to values, e.g. {dialog: Greeted}", path=path
        )
    parts: list[EffectPart] = []
    for name, target in spec.items():
        try:
            position = space.position(str(name))
        except PatternError as exc:
            raise OpError(
                f"{exc.message} in params.effect", exc.hint, (*path, name), at_key=True
            ) from None
        if isinstance(target, Mapping):
            if set(target) != {"shift"}:
                raise OpError(
                    f"effect on '{name}': expected a value or {{shift: k}}, got {target!r}",
                    path=(*path, name),
                )
            shift = target["shift"]
            if isinstance(shift, bool) or not isinstance(shift, int | np.integer):
                raise OpError(
                    f"effect on '{name}': shift must be an integer, not {shift!r}",
                    path=(*path, name, "shift"),
                )
            parts.append((position, "shift", int(shift)))
            continue
        try:
            parts.append((position, "value", space.variables[position].index(target)))
        except PatternError as exc:
            raise OpError(f"{exc.message} in params.effect", exc.hint, (*path, name)) from None
    return parts
