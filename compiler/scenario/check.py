"""After compiling a scenario: every row of T and O must be a distribution.

A row that does not sum to 1 is the scenario author's mistake, so it is reported as a
:class:`~compiler.errors.ScenarioError` at the line of the first op that wrote the row, naming
the action, the state (by name) and every op that wrote it. The ops that "wrote" a row are those
whose footprint covers it: their table, ``actions`` and ``rows`` patterns select it.

Examples
--------
>>> import numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
>>> m = Model(S, A, S, [np.array([[0.5, 0.4], [0, 1]])], [np.eye(2)], np.zeros((2, 1)),
...           np.array([1.0, 0]), 0.9)
>>> check_rows(m, [], Location("s.yaml", 1, 1), atol=1e-9)
Traceback (most recent call last):
...
compiler.errors.ScenarioError: s.yaml:1:1: error: the T row of action 'go' from state 'a' sums to 0.9, not 1; no op writes it (add ops for it, or a 'normalize' op)
"""  # noqa: E501

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from compiler.errors import Location, ScenarioError
from compiler.ir.check import unrevealed_observed
from compiler.ir.model import Model
from compiler.lower.build import Op

ROLE = {"T": "from state", "O": "at end state"}


def bad_rows(model: Model, table: str, atol: float) -> tuple[tuple[int, int, float] | None, int]:
    """The first ``(action, row, row_sum)`` of ``T`` or ``O`` not summing to 1, and how many.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.eye(2)], [np.zeros((2, 2))], np.zeros((2, 1)), [1.0, 0], 0.9)
    >>> bad_rows(m, "O", 1e-9)
    ((0, 0, 0.0), 2)
    """
    first, count = None, 0
    for action, matrix in enumerate(model.T if table == "T" else model.O):
        sums = np.asarray(matrix.sum(axis=1)).ravel()
        off = np.flatnonzero(np.abs(sums - 1.0) > atol)
        if off.size and first is None:
            first = (action, int(off[0]), float(sums[off[0]]))
        count += int(off.size)
    return first, count


def row_writers(model: Model, ops: Sequence[Op], table: str, action: int, row: int) -> list[Op]:
    """The ops whose table, action pattern and row pattern select ``(action, row)``.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.eye(2)], [np.eye(2)], np.zeros((2, 1)), [1.0, 0], 0.9)
    >>> op = Op("set", "T", "go", "b", "*", {"value": 0.5})
    >>> [len(row_writers(m, [op], "T", 0, r)) for r in (0, 1)]
    [0, 1]
    """
    return [
        op
        for op in ops
        if op.table == table
        and _selects(model.actions.select(op.actions), action)
        and _selects(model.states.select(op.rows), row)
    ]


def _selects(sorted_indices: np.ndarray, index: int) -> bool:
    position = int(np.searchsorted(sorted_indices, index))
    return position < sorted_indices.size and int(sorted_indices[position]) == index


def first_negative(model: Model, table: str) -> tuple[int, int, int, float] | None:
    """``(action, row, col, value)`` of the first negative entry of ``T`` or ``O``, or None.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.array([[1.2, -0.2], [0, 1]])], [np.eye(2)], np.zeros((2, 1)),
    ...           [1.0, 0], 0.9)
    >>> first_negative(m, "T")
    (0, 0, 1, -0.2)
    """
    for action, matrix in enumerate(model.T if table == "T" else model.O):
        negative = np.flatnonzero(matrix.data < 0)
        if negative.size:
            position = int(negative[0])
            row = int(np.searchsorted(matrix.indptr, position, side="right") - 1)
            return action, row, int(matrix.indices[position]), float(matrix.data[position])
    return None


def _row_error(
    model: Model,
    ops: Sequence[Op],
    where: tuple[str, int, int],
    subject: str,
    *,
    fallback: Location,
    suffix: str = "",
    hint: str,
    hint_unwritten: str = "",
) -> ScenarioError:
    """The error for row ``where = (table, action, row)``, at the first op that wrote it."""
    table, action, row = where
    writers = row_writers(model, ops, table, action, row)
    if not writers:
        return ScenarioError(f"{subject}; no op writes it{suffix}", fallback, hint_unwritten)
    names = ", ".join(
        f"'{op.function}' at {op.source if op.source is not None else '(generated)'}"
        for op in writers
    )
    location = next((op.source for op in writers if op.source is not None), fallback)
    return ScenarioError(f"{subject}; written by {names}{suffix}", location, hint)


def _row_subject(model: Model, table: str, action: int, row: int) -> str:
    return (
        f"the {table} row of action '{model.actions.name(action)}' "
        f"{ROLE[table]} '{model.states.name(row)}'"
    )


def check_rows(model: Model, ops: Sequence[Op], fallback: Location, *, atol: float) -> None:
    """Raise a located :class:`ScenarioError` for the first T or O row that is no distribution.

    A row is refused if it holds a negative entry or its sum is off 1 by more than ``atol``.

    Parameters
    ----------
    model : Model
        The compiled model.
    ops : sequence of Op
        The ops it was compiled from, in application order.
    fallback : Location
        Where to report a row no op wrote (the scenario's start).
    atol : float
        Allowed ``|row sum - 1|``.
    """
    for table in ("T", "O"):
        negative = first_negative(model, table)
        if negative is not None:
            action, row, col, value = negative
            col_name = (model.states if table == "T" else model.observations).name(col)
            subject = (
                f"{_row_subject(model, table, action, row)} gives '{col_name}' the negative "
                f"probability {value:.12g}"
            )
            raise _row_error(
                model,
                ops,
                (table, action, row),
                subject,
                fallback=fallback,
                hint="probabilities must not be negative: check 'add' ops and 'values' blocks",
            )
        first, count = bad_rows(model, table, atol)
        if first is None:
            continue
        action, row, total = first
        others = f"; {count - 1} more {table} rows are off" if count > 1 else ""
        subject = f"{_row_subject(model, table, action, row)} sums to {total:.12g}, not 1"
        raise _row_error(
            model,
            ops,
            (table, action, row),
            subject,
            fallback=fallback,
            suffix=others,
            hint="fix the values or add a 'normalize' op after them",
            hint_unwritten="add ops for it, or a 'normalize' op",
        )


def check_observed(model: Model, locations: dict[str, Location], fallback: Location) -> None:
    """Refuse a variable marked ``observed: true`` that the observation model does not reveal.

    Parameters
    ----------
    model : Model
    locations : dict of str to Location
        Where each state variable was defined (the error points there).
    fallback : Location
        Used for variables without a known location.
    """
    found = unrevealed_observed(model)
    if found is None:
        return
    name, action, obs, first, second = found
    position = model.states.position(name)
    value_of = model.states.variables[position].values
    digits = model.states.decode(np.array([first, second]))[:, position]
    raise ScenarioError(
        f"variable '{name}' is marked observed, but under action "
        f"'{model.actions.name(action)}' observation '{model.observations.name(obs)}' comes "
        f"from states with {name} '{value_of[digits[0]]}' ('{model.states.name(first)}') and "
        f"'{value_of[digits[1]]}' ('{model.states.name(second)}')",
        locations.get(name, fallback),
        f"observe '{name}' exactly (e.g. an identity metric) or drop 'observed: true'",
    )
