"""After compiling a scenario: rows of T and O must be distributions, ``observed`` revealed.

The checks themselves are :mod:`compiler.ir.check`'s (one tolerance table, one wording); this
module adds what only a layer holding the ops can: which ops wrote a bad row
(:func:`compiler.lower.trace.row_writers`, replayed exactly). :func:`check_rows` raises the
first bad row as a :class:`~compiler.errors.ScenarioError` at the line of the first op that
wrote it; :func:`explain_rows` adds the writers to ``pomdpc validate``'s diagnostics.
:func:`warn_without_idle` warns when a rule-based scenario has no action made by an Idle block
(seed 002 IV.A: idling is a distinct action in every scenario); :func:`check_rows` calls it
once the rows are sound, so every checked compile of a scenario warns.

Examples
--------
>>> import numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
>>> m = Model(S, A, S, [np.array([[0.5, 0.4], [0, 1]])], [np.eye(2)], np.zeros((2, 1)),
...           np.array([1.0, 0]), 0.9)
>>> check_rows(m, [], Location("s.yaml", 1, 1))
Traceback (most recent call last):
...
compiler.errors.ScenarioError: s.yaml:1:1: error: the T row of action 'go' from state 'a' sums to 0.9, not 1; no op writes it (add ops for it, or a 'normalize' op)
"""  # noqa: E501

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Sequence

import numpy as np

from compiler.errors import Location, PomdpcWarning, ScenarioError
from compiler.ir.check import (
    MAX_REPORTS,
    TOLERANCES,
    Diagnostic,
    bad_entries,
    entry_message,
    off_one,
    row_sum_message,
    row_sums,
    unrevealed_observed,
)
from compiler.ir.model import Model
from compiler.lower.op import Op
from compiler.lower.trace import TraceStep, row_writers

#: The diagnostics of :mod:`compiler.ir.check` that name one row of T or O.
ROW_CODES = ("row-sum", "negative", "non-finite")
#: The ontology class whose blocks create the explicit "do nothing now" action (its op
#: templates are declared there, so an op of a block of it or of a subclass names it).
IDLE_CLASS = "Idle"


def describe_writers(steps: Sequence[TraceStep]) -> tuple[str, ...]:
    """``'set' at FILE:LINE:COL`` for each op that wrote a row, in application order.

    Examples
    --------
    >>> op = Op("set", "T", source=Location("s.yaml", 3, 5))
    >>> describe_writers([TraceStep(0, op, "go", 0.0, 1.0)])
    ("'set' at s.yaml:3:5",)
    """
    return tuple(
        f"'{step.op.function}' at {step.op.source if step.op.source is not None else '(generated)'}"
        for step in steps
    )


def explain_rows(
    model: Model, diagnostics: Sequence[Diagnostic], budget: int = MAX_REPORTS
) -> list[Diagnostic]:
    """Add to the first ``budget`` row diagnostics the ops that wrote the row (or the entry).

    Each is located at the last writer with a scenario position, so ``pomdpc validate``
    prints the line to fix. Replaying costs microseconds per op and row, hence the budget.

    Parameters
    ----------
    model : Model
        The checked model; its ``provenance`` holds the ops (none: nothing is added).
    diagnostics : sequence of Diagnostic
        From :func:`compiler.ir.check.check_model`.
    budget : int
        Explain at most this many row diagnostics, in order.

    Returns
    -------
    list of Diagnostic

    Examples
    --------
    >>> from compiler.ir.check import check_model
    >>> from compiler.ir.space import FactoredSpace
    >>> from compiler.lower.build import compile_ops
    >>> S = FactoredSpace.flat(["a"]); A = FactoredSpace.flat(["go"], "action")
    >>> op = Op("add", "T", params={"value": 1.0}, source=Location("m.yaml", 3, 3))
    >>> m = compile_ops(S, A, S, [op, Op("set", "O", params={"value": 1.0})], b0="*",
    ...                 discount=0.9)
    >>> print(explain_rows(m, check_model(m))[0].format())
    m.yaml:3:3: error: the T row of action 'go' from state 'a' sums to 2, not 1 (written by 'add' at m.yaml:3:3)
    """  # noqa: E501
    out: list[Diagnostic] = []
    for diagnostic in diagnostics:
        if budget > 0 and diagnostic.code in ROW_CODES and model.provenance:
            budget -= 1
            steps = row_writers(
                model, diagnostic.table, diagnostic.action, diagnostic.state, diagnostic.column
            )
            located = [step.op.source for step in steps if step.op.source is not None]
            diagnostic = dataclasses.replace(
                diagnostic,
                ops=describe_writers(steps),
                location=located[-1] if located else None,
            )
        out.append(diagnostic)
    return out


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
    steps = row_writers(model, table, action, row, ops=ops) if ops else []
    if not steps:
        return ScenarioError(f"{subject}; no op writes it{suffix}", fallback, hint_unwritten)
    names = ", ".join(describe_writers(steps))
    location = next((s.op.source for s in steps if s.op.source is not None), fallback)
    return ScenarioError(f"{subject}; written by {names}{suffix}", location, hint)


def check_rows(
    model: Model, ops: Sequence[Op], fallback: Location, *, atol: float = TOLERANCES.exact
) -> None:
    """Raise a located :class:`ScenarioError` for the first T or O row that is no distribution.

    Per table (T, then O), a negative or non-finite entry is reported before a row whose
    sum is off 1 (:func:`compiler.ir.check.off_one`); the message counts the other bad rows.

    When every row is sound, a scenario written with rules gets the warning of
    :func:`warn_without_idle` if none of its blocks is an Idle block.

    Parameters
    ----------
    model : Model
        The compiled model.
    ops : sequence of Op
        The ops it was compiled from, in application order.
    fallback : Location
        Where to report a row no op wrote (the scenario's start).
    atol : float
        Allowed ``|row sum - 1|``: compiled rows are exact (``TOLERANCES.exact``).
    """
    for table in ("T", "O"):
        matrices = model.T if table == "T" else model.O
        columns = model.states if table == "T" else model.observations
        for action, matrix in enumerate(matrices):
            rows, cols, values = bad_entries(matrix)
            if rows.size:
                row = int(rows[0])
                subject = entry_message(
                    table,
                    model.actions.name(action),
                    model.states.name(row),
                    columns.name(int(cols[0])),
                    float(values[0]),
                )
                raise _row_error(
                    model,
                    ops,
                    (table, action, row),
                    subject,
                    fallback=fallback,
                    hint="probabilities must not be negative: check 'add' ops and 'values' blocks",
                )
        first, count = None, 0
        for action, matrix in enumerate(matrices):
            sums = row_sums(matrix)
            off = np.flatnonzero(off_one(sums, atol))
            if off.size and first is None:
                first = (action, int(off[0]), float(sums[off[0]]))
            count += int(off.size)
        if first is None:
            continue
        action, row, total = first
        others = f"; {count - 1} more {table} rows are off" if count > 1 else ""
        subject = row_sum_message(table, model.actions.name(action), model.states.name(row), total)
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
    warn_without_idle(ops)


def warn_without_idle(ops: Sequence[Op]) -> PomdpcWarning | None:
    """Warn when ops expanded from rules include none of an Idle block.

    Seed 002 IV.A: "Idleing has to be a distinct action, present in every scenario model, as
    POMDP decision making always needs an option to choose". A block's ops name the class
    that declares their template (``origin["template"]["class"]``), so an Idle block, or one
    of a subclass of Idle, leaves ops naming :data:`IDLE_CLASS`. Scenarios without rules are
    not checked (their actions come from no block).

    Parameters
    ----------
    ops : sequence of Op
        The expanded scenario's ops.

    Returns
    -------
    PomdpcWarning or None
        The warning issued (through :func:`warnings.warn`), located at the first rule.

    Examples
    --------
    >>> rule = {"tier": "upper", "template": {"class": "Dialog"}}
    >>> op = Op("effect", "T", source=Location("s.yaml", 9, 5), origin=rule)
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     _ = warn_without_idle([op])
    >>> print(caught[0].message)
    s.yaml:9:5: warning: no rule makes an idle action (no Idle block): seed 002 IV.A requires one in every scenario, as decision making always needs the option to do nothing (add the rule [Idle0])
    """  # noqa: E501
    from_rules = [op for op in ops if op.origin.get("tier") == "upper"]
    if not from_rules:
        return None
    if any(_template_class(op) == IDLE_CLASS for op in from_rules):
        return None
    warning = PomdpcWarning(
        "no rule makes an idle action (no Idle block): seed 002 IV.A requires one in every "
        "scenario, as decision making always needs the option to do nothing",
        next((op.source for op in from_rules if op.source is not None), None),
        "add the rule [Idle0]",
    )
    warnings.warn(warning, stacklevel=2)
    return warning


def _template_class(op: Op) -> str | None:
    template = op.origin.get("template")
    return template.get("class") if isinstance(template, dict) else None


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
