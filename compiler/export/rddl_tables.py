"""Non-fluent tables and ``Discrete`` CPFs, the building blocks of the RDDL export.

A :class:`Table` is a non-fluent such as ``TRANS_x(y_t, act_t, x_t)`` with its non-zero
entries; a :class:`Cpf` turns a table into ``Discrete(x_t, @v : TRANS_x(y, act, @v), ...)``.
Tables come from dense per-action arrays (:func:`conditional`, which drops the parents the
table does not depend on) or, for joint tables too big to densify, straight from the
sparse matrices (:func:`joint_conditional`).

Examples
--------
>>> x = Fluent("x", "x_t", ("a", "b"))
>>> table, kept = dense_table("P", np.array([[0.25, 0.75], [0.25, 0.75]]), [x], x)
>>> kept, table.declaration(), table.entries()
([], 'P(x_t) : { non-fluent, real, default = 0.0 };', ['    P(@a) = 0.25;', '    P(@b) = 0.75;'])
>>> Cpf(table, kept, ["x"], x).discrete()
'Discrete(x_t, @a : P(@a), @b : P(@b))'
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..space import FactoredSpace
from .factoring import drop_independent_axes
from .lexical import positional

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


class Table:
    """A non-fluent table: name, parameter fluents and non-zero entries."""

    def __init__(
        self, name: str, params: list[Fluent], index: list[np.ndarray], values: Sequence[float]
    ):
        self.name = name
        self.params = params
        self.index = index
        self.values = np.asarray(values, dtype=np.float64)

    def declaration(self) -> str:
        types = ", ".join(p.type_name for p in self.params)
        head = f"{self.name}({types})" if self.params else self.name
        return f"{head} : {{ non-fluent, real, default = 0.0 }};"

    def call(self, args: Sequence[str]) -> str:
        return f"{self.name}({', '.join(args)})" if args else self.name

    def entries(self) -> list[str]:
        columns = [
            [p.value(i) for i in range(len(p.values))] for p in self.params
        ]  # literal per value, looked up by index
        lines = []
        for k, value in enumerate(self.values.tolist()):
            args = [columns[j][int(self.index[j][k])] for j in range(len(self.params))]
            lines.append(f"    {self.call(args)} = {positional(value)};")
        return lines


def dense_table(
    name: str, table: np.ndarray, parents: list[Fluent], child: Fluent | None
) -> tuple[Table, list[int]]:
    """A table over ``parents`` (+ ``child``) with the independent parents dropped."""
    kept, reduced = drop_independent_axes(table, len(parents))
    params = [parents[i] for i in kept] + ([child] if child is not None else [])
    if reduced.ndim == 0:  # a constant: one parameterless entry (or none if zero)
        return Table(name, [], [], [float(reduced)] if reduced else []), kept
    index = list(np.nonzero(reduced))
    return Table(name, params, index, reduced[tuple(index)]), kept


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

    def __init__(self, table: Table, kept: list[int], parents_args: list[str], child: Fluent):
        self.table = table
        self.args = [parents_args[i] for i in kept]
        self.child = child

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
