"""The engine behind :func:`compiler.lower.build.apply_ops`: ops applied in order to sparse tables.

One :class:`~compiler.lower.table.SparseTable` per (table, action) holds the matrix being
built; :class:`Engine` checks each op (:func:`compiler.lower.op.check_op`), selects its actions
and rows and calls its function (:data:`compiler.lower.functions.FUNCTIONS`) once per selected
action. With ``row_filter``
only those rows are computed (every function is row-local), which is how
:func:`compiler.lower.build.trace_entry` replays one row cheaply; ``watch`` sees every write.
The engine counts the non-zeros it stores and refuses, at the op that passes it, more than
``max_nonzeros`` (:mod:`compiler.ir.limits`); before any op it refuses spaces whose frame
axiom alone (``|S|`` entries per action) or dense ``R`` (``|S| x |A|``) would pass it.

Reward categories: with ``categories=True`` the engine also keeps R per category, one table
per (category, action) beside the summed R: a ``set`` or ``add`` on R writes its category's
part (:attr:`Op.category <compiler.lower.op.Op.category>`, else
:data:`~compiler.ir.model.DEFAULT_REWARD_CATEGORY`), a ``set`` also clears the footprint in
the other parts (the entries are now wholly its category's), and ``scale``, ``multiply`` and
``interpolate`` transform every part alike, so the parts always add up to R.

Examples
--------
>>> from compiler.lower.op import Op
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"])
>>> engine = Engine(S, FactoredSpace.flat(["go"], "action"), S)
>>> engine.apply(Op("set", "T", rows="a", cols="b", params={"value": 1.0}), 0)["entries"]
1
>>> engine.result().T[0].toarray().tolist()
[[1.0, 1.0], [0.0, 1.0]]
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from compiler.ir.limits import LimitError, check_nonzeros
from compiler.ir.model import DEFAULT_REWARD_CATEGORY, sum_reward_parts
from compiler.ir.space import FactoredSpace, PatternError
from compiler.lower.call import OpCall, op_error
from compiler.lower.functions import FUNCTIONS
from compiler.lower.op import CATEGORY_FUNCTIONS, Op, OpError, check_op
from compiler.lower.table import SparseTable


@dataclass
class LowerResult:
    """The matrices the ops produced, before they are wrapped into a :class:`Model`.

    Attributes
    ----------
    T, O : list of scipy.sparse.csr_matrix
        Per action, ``(|S|, |S|)`` and ``(|S|, |O|)``.
    R : numpy.ndarray
        ``(|S|, |A|)`` as the ops wrote it (costs when the model's sense is "cost"); with
        categories, the sum of ``R_parts`` (:func:`~compiler.ir.model.sum_reward_parts`).
    provenance : list of dict
        One record per op (see :func:`compile_ops`).
    R_parts : dict of str to numpy.ndarray, optional
        R per reward category, in sorted order (only when the engine kept categories).
    """

    T: list[Any]
    O: list[Any]
    R: np.ndarray
    provenance: list[dict[str, Any]]
    R_parts: dict[str, np.ndarray] | None = None


#: ``watch(op_index, table, action, written_keys, store)`` called after each op/action.
Watcher = Callable[[int, str, int, np.ndarray, SparseTable], None]


class Engine:
    """Applies ops in order to per-(table, action) sparse tables."""

    def __init__(
        self,
        states: FactoredSpace,
        actions: FactoredSpace,
        observations: FactoredSpace,
        row_filter: np.ndarray | None = None,
        watch: Watcher | None = None,
        categories: bool = False,
    ):
        self.states, self.actions, self.observations = states, actions, observations
        self.row_filter = row_filter
        self.watch = watch
        self.tables: dict[tuple[str, int], SparseTable] = {}
        #: R per category and action (only with ``categories``); they mirror R, so their
        #: entries are not counted against ``max_nonzeros``.
        self.parts: dict[str, dict[int, SparseTable]] | None = (
            {DEFAULT_REWARD_CATEGORY: {}} if categories else None
        )
        #: Non-zeros stored in all tables (kept up to date by :meth:`table` and :meth:`_apply`).
        self.stored = 0
        # T starts as the identity (one entry per state and action) and R is dense: refuse a
        # model whose start alone is over the limit before any table is made.
        check_nonzeros(
            states.size * actions.size,
            f"{states.size:,} states x {actions.size:,} actions: the transitions alone would store",
        )

    def table(self, name: str, action: int) -> SparseTable:
        key = (name, action)
        if key not in self.tables:
            n = self.states.size
            if name == "T":
                self.tables[key] = SparseTable.identity(n)
            else:
                self.tables[key] = SparseTable(n, self.observations.size if name == "O" else 1)
            self.stored += self.tables[key].nnz
        return self.tables[key]

    def part(self, category: str, action: int) -> SparseTable:
        """The R table of one reward category and action (made empty on first use)."""
        assert self.parts is not None
        tables = self.parts.setdefault(category, {})
        if action not in tables:
            tables[action] = SparseTable(self.states.size, 1)
        return tables[action]

    def apply(self, op: Op, index: int) -> dict[str, Any]:
        """Check op number ``index`` and apply it to every action it selects; its record.

        Raises
        ------
        ScenarioError
            For a mistake in the op, naming it and located at ``op.source``.
        """
        try:
            check_op(op, self.states, self.observations)
            return self._apply(op, index)
        except OpError as exc:  # from check_op, or from an effect the function reads
            raise op_error(op, index, exc.message, exc.hint) from None
        except LimitError as exc:  # the op made the model larger than max_nonzeros
            raise op_error(op, index, exc.message, exc.hint) from None

    def _apply(self, op: Op, index: int) -> dict[str, Any]:
        action_ids = self._select(self.actions, op.actions, op, index, "actions")
        rows = self._select(self.states, op.rows, op, index, "rows")
        selected, subset = rows.size, None
        if self.row_filter is not None:
            rows, subset, _ = np.intersect1d(
                rows, self.row_filter, assume_unique=True, return_indices=True
            )
        written = 0
        shared: dict[str, Any] = {}
        for a in action_ids.tolist():
            store = self.table(op.table, a)
            before = store.nnz
            call = OpCall(
                op=op,
                index=index,
                table=op.table,
                action=a,
                rows=rows,
                store=store,
                states=self.states,
                observations=self.observations,
                action_space=self.actions,
                other_table=functools.partial(self.table, op.table),
                row_subset=subset,
                op_rows=selected,
                shared=shared,
            )
            keys = FUNCTIONS[op.function].apply(call)
            if op.table == "R" and self.parts is not None:
                self._apply_to_parts(call)
            written += int(np.asarray(keys).size)
            # checked after every action, so growth (an effect doubles a row's entries, a
            # frame over every action) stops within one table's worth past the limit
            self.stored += store.nnz - before
            check_nonzeros(self.stored, "the model would store")
            if self.watch is not None:
                self.watch(index, op.table, a, np.asarray(keys), call.store)
        record = op.to_json()
        record.update(
            index=index,
            where=None if op.source is None else str(op.source),
            applied_to=_action_names(self.actions, action_ids),
            entries=written,
        )
        return record

    def _apply_to_parts(self, call: OpCall) -> None:
        """Apply an R op to the reward categories' parts (see the module docstring)."""
        assert self.parts is not None
        op, function = call.op, FUNCTIONS[call.op.function].apply
        if op.function in CATEGORY_FUNCTIONS:
            mine = op.category or DEFAULT_REWARD_CATEGORY
            function(dataclasses.replace(call, store=self.part(mine, call.action)))
            if op.function == "set":  # the entries are now wholly this category's
                clear = dataclasses.replace(op, params={"value": 0.0})
                for category in sorted(self.parts):
                    if category != mine:
                        store = self.part(category, call.action)
                        function(dataclasses.replace(call, op=clear, store=store))
            return
        for category in sorted(self.parts):  # scale, multiply, interpolate: linear in R
            other = functools.partial(self.part, category)
            function(
                dataclasses.replace(call, store=self.part(category, call.action), other_table=other)
            )

    def _select(
        self, space: FactoredSpace, pattern: Any, op: Op, index: int, what: str
    ) -> np.ndarray:
        try:
            return space.select(pattern)
        except PatternError as exc:
            raise op_error(op, index, f"{what}: {exc.message}", exc.hint or None) from None

    def result(self) -> LowerResult:
        """The matrices built so far, as CSR; the engine's tables are released."""
        n_a = self.actions.size
        R = self._dense(lambda a: self.table("R", a))
        parts = None
        if self.parts is not None:
            parts = {c: self._dense(functools.partial(self.part, c)) for c in sorted(self.parts)}
            R = sum_reward_parts(parts)  # equal to the summed R but for float rounding
        return LowerResult(
            T=[self._csr("T", a) for a in range(n_a)],
            O=[self._csr("O", a) for a in range(n_a)],
            R=R,
            provenance=[],
            R_parts=parts,
        )

    def _dense(self, column_of: Callable[[int], SparseTable]) -> np.ndarray:
        """A dense ``(|S|, |A|)`` reward array from one sparse column per action."""
        R = np.zeros((self.states.size, self.actions.size))
        for a in range(self.actions.size):
            column = column_of(a)
            R[column.keys, a] = column.values
        return R

    def _csr(self, name: str, action: int):  # noqa: ANN202 - scipy type
        store = self.table(name, action)
        del self.tables[(name, action)]  # free each table once converted: lower peak memory
        store.drop_zeros()
        return store.to_csr()


def _action_names(actions: FactoredSpace, ids: np.ndarray) -> list[str] | dict[str, int]:
    if ids.size <= 32:
        return [actions.name(int(a)) for a in ids]
    return {"count": int(ids.size)}
