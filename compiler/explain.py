"""``pomdpc explain``: which scenario ops wrote an entry (or a row) of T, O or R, and how.

The entry is named the way the CLI takes it: ``T ACTION FROM_STATE [TO_STATE]``,
``O ACTION END_STATE [OBSERVATION]`` or ``R STATE ACTION``. The report gives the final value
(for a whole row: its non-zero entries), the value the entry starts from (the lower tier's
superimposition rule: T starts as the frame axiom, O and R as zero), and every op that changed
it, in application order, with its scenario ``FILE:LINE:COL``, the value before and after, and
for ops from the upper tier their ``origin`` (rule, instance, ancestors).

The scenario goes through :mod:`compiler.pipeline` (rules expanded, ops lowered) without the
row-sum check, so a scenario whose rows do not sum to 1 can be explained too; the ops are traced
with :func:`compiler.lower.build.trace_entry`.

Examples
--------
>>> import pathlib
>>> tiger = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "tiger.yaml"
>>> print(explain_entry(tiger, "R", ["tiger-left", "open-left"]).splitlines()[0])
R[open-left] at tiger-left = -100
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from compiler.errors import PomdpcError
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, PatternError
from compiler.lower.build import TraceStep, trace_entry
from compiler.pipeline import expand_scenario, load_scenario, lower_scenario

#: Arguments each table takes after its name: (required, optional).
FORMS = {
    "T": (("ACTION", "FROM_STATE"), "TO_STATE"),
    "O": (("ACTION", "END_STATE"), "OBSERVATION"),
    "R": (("STATE", "ACTION"), None),
}
START = {
    "T": "the frame axiom (every variable keeps its value)",
    "O": "zero",
    "R": "zero",
}


def _usage(table: str) -> str:
    required, optional = FORMS[table]
    return " ".join([table, *required, *([f"[{optional}]"] if optional else [])])


def _index(space: FactoredSpace, name: str, what: str) -> int:
    try:
        return space.index(name)
    except PatternError as exc:
        raise PomdpcError(f"{what}: {exc.message}", None, exc.hint or None) from None


def _entry(model: Model, table: str, names: Sequence[str]) -> tuple[int, int, int | None]:
    """``(action, row, col)`` indices named on the command line (col None: the whole row)."""
    if table not in FORMS:
        raise PomdpcError(f"unknown table '{table}'", None, "expected T, O or R")
    required, optional = FORMS[table]
    if not len(required) <= len(names) <= len(required) + (optional is not None):
        raise PomdpcError(
            f"explain {table} takes {' '.join(required)}"
            + (f" [{optional}]" if optional else "")
            + f", got {len(names)} name(s)",
            None,
            f"usage: pomdpc explain SCENARIO.yaml {_usage(table)}",
        )
    if table == "R":
        state, action = names
        return _index(model.actions, action, "ACTION"), _index(model.states, state, "STATE"), 0
    action = _index(model.actions, names[0], "ACTION")
    row = _index(model.states, names[1], required[1])
    if len(names) < 3:
        return action, row, None
    col_space = model.states if table == "T" else model.observations
    return action, row, _index(col_space, names[2], optional or "")


def _is_flat(value: Any) -> bool:
    if isinstance(value, Mapping):
        return False
    if isinstance(value, list | tuple):
        return all(not isinstance(v, Mapping | list | tuple) for v in value)
    return True


def _flat(value: Any) -> str:
    if isinstance(value, list | tuple):
        return "[" + ", ".join(str(v) for v in value) + "]"
    return str(value)


def _origin_lines(origin: Mapping[str, Any], indent: int = 6) -> list[str]:
    """Upper-tier provenance, nested mappings indented, flat ones on one line each."""
    pad = " " * indent
    lines = []
    for key, value in origin.items():
        if isinstance(value, Mapping) and value and all(map(_is_flat, value.values())):
            lines.append(f"{pad}{key}: " + ", ".join(f"{k}={_flat(v)}" for k, v in value.items()))
        elif isinstance(value, Mapping) and value:
            lines += [f"{pad}{key}:", *_origin_lines(value, indent + 2)]
        elif isinstance(value, Mapping):
            lines.append(f"{pad}{key}: -")
        else:
            lines.append(f"{pad}{key}: {_flat(value)}")
    return lines


def _step_lines(step: TraceStep) -> list[str]:
    op = step.op
    where = str(op.source) if op.source is not None else "(generated in code)"
    head = (
        f"  {where}: op #{step.index} {op.function} {op.table}[{step.action}]: "
        f"{step.value_before:.6g} -> {step.value_after:.6g}"
    )
    return [head, *_origin_lines(op.origin)]


def _header(model: Model, table: str, action: int, row: int, col: int | None) -> list[str]:
    act = model.actions.name(action)
    state = model.states.name(row)
    if table == "R":
        return [f"R[{act}] at {state} = {model.R[row, action]:.6g}"]
    matrix = (model.T if table == "T" else model.O)[action]
    col_space = model.states if table == "T" else model.observations
    arrow = "->" if table == "T" else "observes"
    if col is not None:
        return [f"{table}[{act}] {state} {arrow} {col_space.name(col)} = {matrix[row, col]:.6g}"]
    start, end = matrix.indptr[row], matrix.indptr[row + 1]
    cols, values = matrix.indices[start:end], matrix.data[start:end]
    lines = [f"{table}[{act}] row of {state} (sum {values.sum():.6g}):"]
    order = np.argsort(-values, kind="stable")
    lines += [f"  {arrow} {col_space.name(int(cols[i]))}: {values[i]:.6g}" for i in order]
    return lines


def explain_entry(path: str | os.PathLike[str], table: str, names: Sequence[str]) -> str:
    """Explain one entry (or row) of a scenario's compiled model.

    Parameters
    ----------
    path : path-like
        The scenario file.
    table : {"T", "O", "R"}
    names : sequence of str
        ``[ACTION, FROM_STATE, TO_STATE?]`` for T, ``[ACTION, END_STATE, OBSERVATION?]`` for
        O, ``[STATE, ACTION]`` for R.

    Returns
    -------
    str
        The report (several lines).

    Raises
    ------
    PomdpcError
        For a scenario mistake, unknown names or a wrong number of names.

    Examples
    --------
    >>> import pathlib
    >>> tiger = pathlib.Path(__file__).resolve().parents[1] / "scenarios" / "tiger.yaml"
    >>> print(explain_entry(tiger, "T", ["listen", "tiger-left", "tiger-left"]))
    T[listen] tiger-left -> tiger-left = 1
    starts as the frame axiom (every variable keeps its value); no op changed it
    """
    scenario = expand_scenario(load_scenario(path))
    model = lower_scenario(scenario)
    action, row, col = _entry(model, table, names)
    steps = trace_entry(model, table, action, row, col, ops=list(scenario.ops))
    lines = _header(model, table, action, row, col)
    what = "it" if col is not None or table == "R" else "the row"
    if not steps:
        lines.append(f"starts as {START[table]}; no op changed {what}")
        return "\n".join(lines)
    count = f"{len(steps)} op{'s' if len(steps) != 1 else ''}"
    values = " (values are row sums)" if col is None and table != "R" else ""
    lines.append(f"starts as {START[table]}; changed by {count}{values}:")
    for step in steps:
        lines += _step_lines(step)
    return "\n".join(lines)
