"""After compiling a scenario: every row of T and O must be a distribution.

A row that does not sum to 1 is the scenario author's mistake, so it is reported as a
:class:`~compiler.errors.ScenarioError` at the line of the first op that wrote the row, naming
the action, the state (by name) and every op that wrote it. The ops that "wrote" a row are those
whose footprint covers it: their table, ``actions`` and ``rows`` patterns select it.

Examples
--------
>>> import numpy as np
>>> from compiler.model import Model
>>> from compiler.space import FactoredSpace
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

from .errors import Location, ScenarioError
from .lower import Op
from .model import Model

ROLE = {"T": "from state", "O": "at end state"}


def bad_rows(model: Model, table: str, atol: float) -> list[tuple[int, int, float]]:
    """``(action, row, row_sum)`` of every row of ``T`` or ``O`` not summing to 1.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.eye(1)], [np.zeros((1, 1))], np.zeros((1, 1)), [1.0], 0.9)
    >>> bad_rows(m, "O", 1e-9)
    [(0, 0, 0.0)]
    """
    found = []
    for action, matrix in enumerate(model.T if table == "T" else model.O):
        sums = np.asarray(matrix.sum(axis=1)).ravel()
        for row in np.flatnonzero(np.abs(sums - 1.0) > atol):
            found.append((action, int(row), float(sums[row])))
    return found


def row_writers(model: Model, ops: Sequence[Op], table: str, action: int, row: int) -> list[Op]:
    """The ops whose table, action pattern and row pattern select ``(action, row)``.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.space import FactoredSpace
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


def check_rows(model: Model, ops: Sequence[Op], fallback: Location, *, atol: float) -> None:
    """Raise a located :class:`ScenarioError` for the first row of T or O off by more than ``atol``.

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
        found = bad_rows(model, table, atol)
        if not found:
            continue
        action, row, total = found[0]
        writers = row_writers(model, ops, table, action, row)
        subject = (
            f"the {table} row of action '{model.actions.name(action)}' "
            f"{ROLE[table]} '{model.states.name(row)}' sums to {total:.12g}, not 1"
        )
        others = f"; {len(found) - 1} more {table} rows are off" if len(found) > 1 else ""
        if not writers:
            raise ScenarioError(
                f"{subject}; no op writes it{others}",
                fallback,
                "add ops for it, or a 'normalize' op",
            )
        where = ", ".join(
            f"'{op.function}' at {op.source if op.source is not None else '(generated)'}"
            for op in writers
        )
        location = next((op.source for op in writers if op.source is not None), fallback)
        raise ScenarioError(
            f"{subject}; written by {where}{others}",
            location,
            "fix the values or add a 'normalize' op after them",
        )
