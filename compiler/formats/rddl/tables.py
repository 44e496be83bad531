"""Non-fluent tables and ``Discrete`` CPFs, the building blocks of the RDDL export.

A :class:`Table` is a non-fluent such as ``TRANS_x(y_t, act_t, x_t)`` with its entries that
differ from its default; a :class:`Cpf` turns a table into
``Discrete(x_t, @v : TRANS_x(y, act, @v), ...)``. Tables come from dense per-action arrays
(:func:`conditional`, which drops the parents the table does not depend on) or, for joint
tables too big to densify, straight from the sparse matrices (:func:`joint_conditional`).

pyRDDLGym parses every written entry (about 0.1 ms each), so a table built from a dense
array takes the value it holds most often as its default and writes only the other entries
(RockSample's rewards are mostly 0, TagAvoid's mostly -1).

Examples
--------
>>> x = Fluent("x", "x_t", ("a", "b"))
>>> table, kept = dense_table("P", np.array([[0.0, 1.0], [0.0, 1.0]]), [x], x)
>>> kept, table.declaration(), table.entries()
([], 'P(x_t) : { non-fluent, real, default = 0.0 };', ['    P(@b) = 1.0;'])
>>> Cpf(table, kept, ["x"], x).discrete()
'Discrete(x_t, @a : P(@a), @b : P(@b))'
>>> dense_table("R", np.array([[-1.0, -1.0], [-1.0, 5.0]]), [x, x], None)[0].entries()
['    R(@b, @b) = 5.0;']
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from compiler.formats.factoring import drop_independent_axes
from compiler.formats.lexical import RDDL_NAMES, positional
from compiler.ir.space import FactoredSpace

#: Largest dense table (entries) built to look for independent parents; bigger joint tables
#: are written from the sparse matrices with every parent kept.
DENSE_LIMIT = 4_000_000


@dataclass(frozen=True)
class Fluent:
    """An enum-valued RDDL fluent: its identifier, its type and its values (without ``@``)."""

    name: str
    type_name: str
    values: tuple[str, ...]

    def value(self, index: int) -> str:
        """The ``@value`` literal of value ``index``."""
        return "@" + self.values[index]


class Names:
    """The one namespace of an export: pyRDDLGym cannot tell an object (enum value) from a
    pvariable of the same name, so identifiers and values must all differ.

    Examples
    --------
    >>> names = Names()
    >>> names.identifier("state"), names.fluent(names.identifier("obs"), ["state", "x-1"])
    ('state', Fluent(name='obs', type_name='obs_t', values=('obs_state', 'x_1')))
    """

    def __init__(self) -> None:
        self.taken: set[str] = set()

    def identifier(self, name: str) -> str:
        """Reserve a legal identifier for ``name`` (suffixed if taken)."""
        return RDDL_NAMES.unique([name], self.taken)[0]

    def fluent(self, ident: str, values: Sequence[str]) -> Fluent:
        """The fluent ``ident`` (already reserved) with its type and values."""
        type_name = self.identifier(ident + "_t")
        legal = [RDDL_NAMES.legal(v) for v in values]
        # a value that is already a name gets its fluent's name in front
        prefixed = [f"{ident}_{v}" if v in self.taken else v for v in legal]
        return Fluent(ident, type_name, tuple(RDDL_NAMES.unique(prefixed, self.taken)))


class Table:
    """A non-fluent table: name, parameter fluents and the entries that differ from the default.

    ``values_of`` makes the table enum-valued: its values (and ``default``) are then indices
    of that fluent's values, written as ``@value``; otherwise they are reals.
    """

    def __init__(
        self,
        name: str,
        params: list[Fluent],
        index: list[np.ndarray],
        values: Sequence[float] | np.ndarray,
        *,
        default: float = 0.0,
        values_of: Fluent | None = None,
    ):
        self.name = name
        self.params = params
        self.index = index
        self.values = np.asarray(values, dtype=np.float64)
        self.default = default
        self.values_of = values_of

    @property
    def groundings(self) -> int:
        """How many ground entries pyRDDLGym builds for this table (the product of its
        parameters' sizes), whatever the number of written entries."""
        return int(np.prod([len(p.values) for p in self.params], dtype=np.int64))

    def literal(self, value: float) -> str:
        if self.values_of is not None:
            return self.values_of.value(int(value))
        return positional(value)

    def declaration(self) -> str:
        types = ", ".join(p.type_name for p in self.params)
        head = f"{self.name}({types})" if self.params else self.name
        kind = self.values_of.type_name if self.values_of is not None else "real"
        return f"{head} : {{ non-fluent, {kind}, default = {self.literal(self.default)} }};"

    def call(self, args: Sequence[str]) -> str:
        return f"{self.name}({', '.join(args)})" if args else self.name

    def entries(self) -> list[str]:
        columns = [
            [p.value(i) for i in range(len(p.values))] for p in self.params
        ]  # literal per value, looked up by index
        lines = []
        for k, value in enumerate(self.values.tolist()):
            args = [columns[j][int(self.index[j][k])] for j in range(len(self.params))]
            lines.append(f"    {self.call(args)} = {self.literal(value)};")
        return lines


def most_frequent(array: np.ndarray) -> float:
    """The value ``array`` holds most often (0.0 unless another value is strictly more
    frequent), the default that leaves the fewest entries to write.

    Examples
    --------
    >>> most_frequent(np.array([1.0, 1.0, 0.0])), most_frequent(np.array([2.0, 0.0]))
    (1.0, 0.0)
    """
    nonzero = array[array != 0]
    if not nonzero.size:
        return 0.0
    values, counts = np.unique(nonzero, return_counts=True)
    best = int(np.argmax(counts))
    return float(values[best]) if counts[best] > array.size - nonzero.size else 0.0


def dense_table(
    name: str,
    table: np.ndarray,
    parents: list[Fluent],
    child: Fluent | None,
    *,
    values_of: Fluent | None = None,
) -> tuple[Table, list[int]]:
    """A table over ``parents`` (+ ``child``) with the independent parents dropped.

    Its default is the most frequent value; only the other entries are written.
    ``values_of`` as in :class:`Table`.
    """
    kept, reduced = drop_independent_axes(table, len(parents))
    params = [parents[i] for i in kept] + ([child] if child is not None else [])
    if reduced.ndim == 0:  # a constant: one parameterless entry (or none if zero)
        values = [float(reduced)] if reduced else []
        return Table(name, [], [], values, values_of=values_of), kept
    return array_table(name, reduced, params, values_of=values_of), kept


def array_table(
    name: str, array: np.ndarray, params: list[Fluent], *, values_of: Fluent | None = None
) -> Table:
    """The table ``name(params)`` holding ``array`` (one axis per parameter), whose default
    is its most frequent value.

    Examples
    --------
    >>> x = Fluent("x", "x_t", ("a", "b"))
    >>> array_table("NEXT", np.array([1, 1]), [x], values_of=x).declaration()
    'NEXT(x_t) : { non-fluent, x_t, default = @b };'
    """
    default = most_frequent(array)
    index = list(np.nonzero(array != default))
    return Table(name, params, index, array[tuple(index)], default=default, values_of=values_of)


def sparse_table(
    name: str,
    mats: Sequence[sp.csr_matrix],
    row_space: FactoredSpace,
    parents: list[Fluent],
    child: Fluent,
) -> Table:
    """``name(parents.., act, child)`` from per-action sparse matrices, every parent kept.

    Rows are flat states of ``row_space`` (decoded into one digit per state fluent), columns
    are the child's values; ``parents`` are the state fluents followed by the action.
    """
    coos = [m.tocoo() for m in mats]
    rows = np.concatenate([c.row for c in coos])
    digits = row_space.decode(rows).reshape(len(rows), -1)
    actions = np.concatenate([np.full(c.nnz, a) for a, c in enumerate(coos)])
    index = [*digits.T, actions, np.concatenate([c.col for c in coos])]
    return Table(name, [*parents, child], index, np.concatenate([c.data for c in coos]))


class Cpf:
    """One conditional table turned into a ``Discrete`` CPF over a child fluent."""

    #: how the CPF is encoded (reported by the exporter)
    encoding = "dense"

    def __init__(self, table: Table, kept: list[int], parents_args: list[str], child: Fluent):
        self.table = table
        self.args = [parents_args[i] for i in kept]
        self.child = child

    @property
    def tables(self) -> list[Table]:
        """The non-fluent tables the CPF reads."""
        return [self.table]

    @property
    def types(self) -> list[Fluent]:
        """Enum types the CPF needs beyond its fluents' own (none)."""
        return []

    def expression(self) -> str:
        """The CPF's right-hand side."""
        return self.discrete()

    def discrete(self) -> str:
        cases = ", ".join(
            f"{self.child.value(i)} : {self.table.call([*self.args, self.child.value(i)])}"
            for i in range(len(self.child.values))
        )
        return f"Discrete({self.child.type_name}, {cases})"


def conditional(
    name: str,
    per_action: Sequence[np.ndarray],
    row_space: FactoredSpace,
    parents: list[Fluent],
    args: list[str],
    child: Fluent,
) -> Cpf:
    """CPF of ``child`` from per-action ``(|rows|, k)`` tables; parents = row fluents + act."""
    stacked = np.stack(per_action, axis=1)  # (rows, A, k)
    shaped = stacked.reshape(*row_space.sizes, len(per_action), stacked.shape[-1])
    table, kept = dense_table(name, shaped, parents, child)
    return Cpf(table, kept, args, child)


def joint_conditional(
    name: str,
    mats: Sequence[sp.csr_matrix],
    row_space: FactoredSpace,
    parents: list[Fluent],
    args: list[str],
    child: Fluent,
) -> Cpf:
    """CPF of a joint ``child`` from sparse per-action matrices (dense first if small)."""
    if row_space.size * len(mats) * len(child.values) <= DENSE_LIMIT:
        return conditional(name, [m.toarray() for m in mats], row_space, parents, args, child)
    table = sparse_table(name, mats, row_space, parents, child)
    return Cpf(table, list(range(len(parents))), args, child)
