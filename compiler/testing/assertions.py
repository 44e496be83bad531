"""Assertions for users' own tests of compiled models (re-exported by :mod:`compiler.testing`).

Every function takes states, actions and observations by **name** and fails with an
``AssertionError`` whose message names the entry and lists the ops that wrote it (scenario
``FILE:LINE:COL``, function, value before and after), read from the model's lower-tier
provenance. A session-scoped pytest fixture, ``pomdpc_compile``, compiles a scenario once per
test session (:mod:`compiler.testing.plugin`, registered as a pytest plugin when pomdpc is
installed); docs/example_test.py is a copyable example.

Entries are named as in ``pomdpc explain``:

- ``assert_entry(model, "T", action, from_state, to_state, value)``
- ``assert_entry(model, "O", action, end_state, observation, value)``
- ``assert_entry(model, "R", state, action, value)``

Examples
--------
>>> from compiler.lower.build import Op, compile_ops
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["left", "right"]); A = FactoredSpace.flat(["listen"], "action")
>>> m = compile_ops(S, A, S, [Op("set", "O", params={"values": [[.85, .15], [.15, .85]]})],
...                 b0="*", discount=0.95)
>>> assert_entry(m, "O", "listen", "left", "left", 0.85)
>>> assert_valid(m)
>>> assert_entry(m, "T", "listen", "left", "right", 0.5)
Traceback (most recent call last):
...
AssertionError: T[listen] from 'left' to 'right' is 0, expected 0.5 (atol 1e-09)
  no op wrote this entry (it keeps its initial value)
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from compiler.ir.check import TOLERANCES, Diagnostic, check_model, errors, format_diagnostics
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, PatternError
from compiler.lower.build import format_trace, trace_entry
from compiler.pipeline import compile_file
from compiler.scenario.check import explain_rows

__all__ = ["assert_entry", "assert_stochastic", "assert_valid", "entry_value"]

#: For each table: the names ``assert_entry`` takes before the value, and how they read.
ENTRY_FORMS = {
    "T": ("action", "from_state", "to_state"),
    "O": ("action", "end_state", "observation"),
    "R": ("state", "action"),
}


def assert_valid(model: Model, atol: float = TOLERANCES.exact) -> None:
    """Fail unless :func:`compiler.ir.check.check_model` finds no error.

    Parameters
    ----------
    model : Model
    atol : float
        Row-sum tolerance (see :mod:`compiler.ir.check`).

    Raises
    ------
    AssertionError
        Listing every error (warnings such as unreachable states do not fail).

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["s"]); A = FactoredSpace.flat(["a"], "action")
    >>> assert_valid(Model(S, A, S, [[[1.0]]], [[[1.0]]], [[0.0]], [1.0], 0.9))
    """
    __tracebackhide__ = True  # pytest: show the user's test line, not ours
    _fail_on(errors(explain_rows(model, check_model(model, atol))), model)


def assert_stochastic(model: Model, atol: float = TOLERANCES.exact) -> None:
    """Fail unless every row of every ``T[a]`` and ``O[a]`` is a probability distribution.

    Parameters
    ----------
    model : Model
    atol : float
        Tolerance on each row sum.

    Raises
    ------
    AssertionError
        Naming each offending action and state, and the ops that wrote the row.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["s"]); A = FactoredSpace.flat(["a"], "action")
    >>> assert_stochastic(Model(S, A, S, [[[0.5]]], [[[1.0]]], [[0.0]], [1.0], 0.9))
    Traceback (most recent call last):
    ...
    AssertionError: 1 problem in model 'model':
      error: the T row of action 'a' from state 's' sums to 0.5, not 1
    """
    __tracebackhide__ = True  # pytest: show the user's test line, not ours
    found = [
        d
        for d in explain_rows(model, check_model(model, atol, reachability=False))
        if d.severity == "error" and d.table in ("T", "O")
    ]
    _fail_on(found, model)


def _fail_on(found: list[Diagnostic], model: Model) -> None:
    __tracebackhide__ = True
    if found:
        noun = "problem" if len(found) == 1 else "problems"
        lines = format_diagnostics(found).splitlines()
        where = _scenario_note(model)
        raise AssertionError(
            f"{len(found)} {noun} in model '{model.name}'{where}:\n"
            + "\n".join("  " + line for line in lines)
        )


def entry_value(model: Model, table: str, *names: str | int) -> float:
    """The value of one named entry (same naming as :func:`assert_entry`, without the value).

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["s"]); A = FactoredSpace.flat(["a"], "action")
    >>> entry_value(Model(S, A, S, [[[1.0]]], [[[1.0]]], [[4.0]], [1.0], 0.9), "R", "s", "a")
    4.0
    """
    table, action, row, col = _resolve(model, table, names)
    if table == "R":
        return float(model.R[row, action])
    matrix = model.T[action] if table == "T" else model.O[action]
    return float(matrix[row, col])


def assert_entry(
    model: Model, table: str, *entry: Any, atol: float = TOLERANCES.exact, rtol: float = 0.0
) -> None:
    """Fail unless one named entry of T, O or R has the expected value.

    Parameters
    ----------
    model : Model
    table : {"T", "O", "R"}
    *entry
        The entry's names followed by the expected value:
        ``"T", action, from_state, to_state, value``;
        ``"O", action, end_state, observation, value``;
        ``"R", state, action, value``. Names are ``A|B|C`` strings (or indices).
    atol, rtol : float
        Passes when ``|actual - value| <= atol + rtol * |value|``.

    Raises
    ------
    AssertionError
        Naming the entry by state / action / observation names, its value and every op
        that wrote it (from the model's provenance).
    ValueError
        For a wrong number of arguments or an unknown name (with a did-you-mean hint).

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["s"]); A = FactoredSpace.flat(["a"], "action")
    >>> assert_entry(Model(S, A, S, [[[1.0]]], [[[1.0]]], [[4.0]], [1.0], 0.9), "R", "s", "a", 4)
    """
    __tracebackhide__ = True  # pytest: show the user's test line, not ours
    if table not in ENTRY_FORMS:
        raise ValueError(f"unknown table {table!r}; expected 'T', 'O' or 'R'")
    names, expected = entry[:-1], entry[-1] if entry else None
    form = ENTRY_FORMS[table]
    if len(names) != len(form) or expected is None or isinstance(expected, str):
        usage = ", ".join(form)
        raise ValueError(
            f"assert_entry(model, {table!r}, {usage}, value) takes "
            f"{len(form)} names and a value, got {len(entry)} arguments"
        )
    actual = entry_value(model, table, *names)
    expected = float(expected)
    if abs(actual - expected) <= atol + rtol * abs(expected):
        return
    raise AssertionError(
        f"{describe_entry(model, table, names)} is {actual:.10g}, expected {expected:.10g} "
        f"(atol {atol:g}{f', rtol {rtol:g}' if rtol else ''}){_scenario_note(model)}\n"
        + "\n".join("  " + line for line in _history(model, table, names).splitlines())
    )


def describe_entry(model: Model, table: str, names: tuple) -> str:  # noqa: ANN001
    """How failure messages name an entry given as in :func:`assert_entry` (without value).

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["s"]); A = FactoredSpace.flat(["a"], "action")
    >>> describe_entry(Model(S, A, S, [[[1.0]]], [[[1.0]]], [[4.0]], [1.0], 0.9), "T",
    ...                ("a", "s", "s"))
    "T[a] from 's' to 's'"
    """
    table, action, row, col = _resolve(model, table, names)
    act = model.actions.name(action)
    if col is None:
        return f"R[{act}] at state '{model.states.name(row)}'"
    if table == "T":
        return f"T[{act}] from '{model.states.name(row)}' to '{model.states.name(col)}'"
    if table == "O":
        return (
            f"O[{act}] at end state '{model.states.name(row)}', observation "
            f"'{model.observations.name(col)}'"
        )
    raise ValueError(f"unknown table {table!r}")


def _resolve(model: Model, table: str, names: tuple) -> tuple[str, int, int, int | None]:  # noqa: ANN001
    if table == "R":
        state, action = names
        return (
            table,
            _index(model.actions, action, "action"),
            _index(model.states, state, "state"),
            None,
        )
    action, row, col = names
    col_space = model.states if table == "T" else model.observations
    what = "to_state" if table == "T" else "observation"
    return (
        table,
        _index(model.actions, action, "action"),
        _index(model.states, row, "state"),
        _index(col_space, col, what),
    )


def _index(space: FactoredSpace, name: str | int, what: str) -> int:
    try:
        return space.index(name)
    except PatternError as exc:
        raise ValueError(f"{what}: {exc}") from None


def _history(model: Model, table: str, names: tuple) -> str:  # noqa: ANN001
    traced = _with_provenance(model)
    if not traced.provenance:
        return "(the model carries no lower-tier provenance: it was not compiled by pomdpc)"
    table, action, row, col = _resolve(model, table, names)
    try:
        steps = trace_entry(traced, table, action, row, None if table == "R" else col)
    except Exception as exc:  # noqa: BLE001 - provenance from elsewhere: say so, don't crash
        return f"(could not replay the provenance: {exc})"
    return format_trace(steps)


def _with_provenance(model: Model) -> Model:
    """The model itself, or (when it lost its provenance) a recompile of its scenario."""
    if model.provenance:
        return model
    scenario = model.metadata.get("scenario")
    if scenario and Path(scenario).is_file():
        return compile_file(scenario)
    return model


def _scenario_note(model: Model) -> str:
    scenario = model.metadata.get("scenario")
    return f" [scenario {scenario}]" if scenario else ""
