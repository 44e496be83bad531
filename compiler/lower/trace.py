"""Tracing: which ops wrote an entry (or a row) of T, O or R, and the value each left.

Used by ``pomdpc explain``, :mod:`compiler.ir.validate` (bad rows name their ops) and
:func:`compiler.testing.assert_entry`. Import these from :mod:`compiler.lower.build`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace
from compiler.lower.engine import Engine
from compiler.lower.op import TABLES, Op
from compiler.lower.table import SparseTable


@dataclass(frozen=True)
class TraceStep:
    """One op that wrote a traced entry (or row), and the value before and after it.

    For a traced row (no column given) the values are row sums.
    """

    index: int
    op: Op
    action: str
    value_before: float
    value_after: float

    def describe(self) -> str:
        """``FILE:LINE:COL: op #3 (set T) on greet: 0 -> 0.8``."""
        where = f"{self.op.source}: " if self.op.source is not None else ""
        origin = ""
        if self.op.origin:
            origin = " [" + ", ".join(f"{k}={v}" for k, v in self.op.origin.items()) + "]"
        return (
            f"{where}op #{self.index} ({self.op.function} {self.op.table}) on "
            f"{self.action}: {self.value_before:.6g} -> {self.value_after:.6g}{origin}"
        )


def trace_entry(
    model_or_spaces: Model | tuple[FactoredSpace, FactoredSpace, FactoredSpace],
    table: str,
    action: str | int,
    row: str | int,
    col: str | int | None = None,
    ops: Sequence[Op] | None = None,
) -> list[TraceStep]:
    """Every op that wrote ``table[action][row, col]`` (or any entry of the row), in order.

    The ops are replayed on the single traced row (every lower-tier function is row-local),
    so tracing costs microseconds per op even for 10^5 states.

    Parameters
    ----------
    model_or_spaces : Model or (states, actions, observations)
        A compiled model (its ops are read back from ``Model.provenance``) or the spaces.
    table : {"T", "O", "R"}
    action : str or int
        Action name or index.
    row : str or int
        State (``T``: from-state, ``O``: end state, ``R``: state), by name or index.
    col : str or int, optional
        ``T``: to-state, ``O``: observation; omit for ``R`` or to trace the whole row
        (values are then row sums).
    ops : sequence of Op, optional
        The ops; default: read from the model's provenance.

    Returns
    -------
    list of TraceStep

    Examples
    --------
    >>> from compiler.lower.build import compile_ops
    >>> S = FactoredSpace.flat(["a", "b"])
    >>> A = FactoredSpace.flat(["go"], "action")
    >>> ops = [Op("set", "T", rows="a", cols="b", params={"value": 1.0}),
    ...        Op("set", "T", rows="a", cols="a", params={"value": 0.0})]
    >>> m = compile_ops(S, A, S, ops, b0="*", discount=0.9)
    >>> [(s.index, s.value_after) for s in trace_entry(m, "T", "go", "a", "b")]
    [(0, 1.0)]
    >>> [(s.index, s.value_after) for s in trace_entry(m, "T", "go", "a")]
    [(0, 2.0), (1, 1.0)]
    """
    if isinstance(model_or_spaces, Model):
        states, actions, observations = (
            model_or_spaces.states,
            model_or_spaces.actions,
            model_or_spaces.observations,
        )
        if ops is None:
            ops = [Op.from_json(record) for record in model_or_spaces.provenance]
    else:
        states, actions, observations = model_or_spaces
    if ops is None:
        raise ValueError("trace_entry needs the ops (or a model carrying them)")
    if table not in TABLES:
        raise ValueError(f"unknown table {table!r}; expected 'T', 'O' or 'R'")
    a = actions.index(action)
    r = states.index(row)
    c: int | None
    if table == "R":
        c = 0
    elif col is None:
        c = None
    else:
        c = (states if table == "T" else observations).index(col)
    steps: list[TraceStep] = []
    sign = -1.0 if isinstance(model_or_spaces, Model) and model_or_spaces.sense == "cost" else 1.0
    shown = sign if table == "R" else 1.0
    current = [_initial_value(table, r, c)]

    def watch(index: int, name: str, act: int, keys: np.ndarray, store: SparseTable) -> None:
        if name != table or act != a:
            return
        if c is None:
            touched = np.any(keys // store.n_cols == r)
            after = float(store.values[store.row_positions(np.array([r]))].sum())
        else:
            touched = np.any(keys == r * store.n_cols + c)
            after = store.get(r, c)
        if touched:
            step = TraceStep(index, ops[index], actions.name(a), shown * current[0], shown * after)
            steps.append(step)
        current[0] = after

    engine = Engine(states, actions, observations, row_filter=np.array([r]), watch=watch)
    for i, op in enumerate(ops):
        engine.apply(op, i)
    return steps


def row_writers(
    model: Model,
    table: str,
    action: str | int,
    row: str | int,
    col: str | int | None = None,
    ops: Sequence[Op] | None = None,
) -> list[TraceStep]:
    """The ops that wrote a row of ``T`` or ``O`` (or one entry of it): the one answer to "who
    wrote this bad row", for the scenario check and ``pomdpc validate``.

    The ops are replayed on that row (:func:`trace_entry`), which is exact: an op counts only
    if it changed the row, unlike matching its ``actions`` and ``rows`` patterns, which names
    ops whose function writes nothing there (a ``cols`` pattern, a condition on parameters).

    Parameters
    ----------
    model : Model
        The compiled model.
    table : {"T", "O"}
    action, row : str or int
        Action and state (T: from-state, O: end state), by name or index.
    col : str or int, optional
        One entry's column (end state or observation); omit for the whole row.
    ops : sequence of Op, optional
        The ops, in application order; default: read from ``model.provenance``.

    Returns
    -------
    list of TraceStep
        Empty when no op wrote the row, or the model carries no lower-tier provenance.

    Examples
    --------
    >>> from compiler.lower.build import compile_ops
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> ops = [Op("set", "T", rows="b", params={"value": 0.5})]
    >>> m = compile_ops(S, A, S, ops, b0="*", discount=0.9)
    >>> [len(row_writers(m, "T", "go", r)) for r in ("a", "b")]
    [0, 1]
    """
    if ops is None:
        try:
            ops = [Op.from_json(record) for record in model.provenance]
        except (KeyError, TypeError, ValueError):  # provenance not written by the lower tier
            return []
    if not ops:
        return []
    return trace_entry(model, table, action, row, col, ops)


def _initial_value(table: str, row: int, col: int | None) -> float:
    if table == "T":
        return 1.0 if col is None or col == row else 0.0
    return 0.0


def format_trace(steps: Sequence[TraceStep]) -> str:
    """One line per step (``TraceStep.describe``), or a note that no op wrote the entry.

    Examples
    --------
    >>> format_trace([])
    'no op wrote this entry (it keeps its initial value)'
    """
    if not steps:
        return "no op wrote this entry (it keeps its initial value)"
    return "\n".join(step.describe() for step in steps)
