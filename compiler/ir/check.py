"""The one checker of a :class:`~compiler.ir.model.Model`: rows, ranges, belief, reachability.

Every user checks through this module and its one table of tolerances, :data:`TOLERANCES`:
``pomdpc validate``, the scenario check after compiling, the exporters' preflight and the
``.pomdp`` / ``.pomdpx`` readers. :func:`check_model` returns :class:`Diagnostic` s (errors and
warnings), :func:`validate_model` raises :class:`~compiler.errors.ValidationError` on the
first error and :func:`format_diagnostics` renders them as the CLI prints them
(``FILE:LINE:COL: error: MESSAGE``).

Tolerances
----------
One table, :data:`TOLERANCES` (a frozen :class:`Tolerances`); nothing else in the project
defines a tolerance on "sums to 1":

========  =======  ===========================================================================
name      value    why
========  =======  ===========================================================================
exact     1e-9     What pomdpc builds or the user writes in pomdpc's own formats: compiled rows
                   of T and O (sums of a few float64 terms), a scenario's initial-belief
                   marginals, ``.npz`` models. Only float rounding is forgiven; a
                   ``.pomdp`` start belief further than this from 1 is renormalised.
typed     1e-5     Foreign hand-typed files whose numbers are printed with few digits: rows
                   such as ``0.066667 * 15`` and the benchmark start beliefs summing to
                   1.000005, 1.000008 and 0.99999946 (pomdp-solve's and SARSOP's tolerance).
                   The ``.pomdp`` / ``.pomdpx`` readers, ``pomdpc validate`` of such files, and
                   the exporters' preflight (a model read from such a file may be exported).
========  =======  ===========================================================================

Checks
------
Errors: a row ``T[a][s, :]`` or ``O[a][s', :]`` not summing to 1 (:func:`off_one`; an empty row
too), a negative or non-finite entry of T or O (:func:`bad_entries`), a non-finite reward,
reward parts (``Model.reward_parts``, R per category) whose sum is not ``R``
(:func:`check_reward_parts`, within ``exact`` times ``max(1, |R|)``), a
``b0`` that is not a distribution, a discount outside ``(0, 1]``. Warnings: states unreachable
from ``b0`` (:func:`reachable_states`), observations never emitted from a reachable state,
discount 1, a label holding in no state. :func:`unrevealed_observed` finds a variable marked
``observed`` that the observation model does not reveal.

The IR knows no ops, so a row diagnostic carries ``(table, action, state, column)`` and
nothing about who wrote it; the layer that has the ops adds the writers
(:func:`compiler.scenario.check.explain_rows`, which replays them with
:func:`compiler.lower.trace.row_writers`).

Why this module is long: it is the one checker by design (issue 10), so every check, its
messages and the tolerance table live together; about half of its lines are docstrings.

Examples
--------
>>> import numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["ok", "broken"]); A = FactoredSpace.flat(["wait"], "action")
>>> m = Model(S, A, S, [np.array([[0.9, 0.2], [0.0, 1.0]])], [np.eye(2)],
...           np.zeros((2, 1)), np.array([1.0, 0.0]), 0.95)
>>> print(format_diagnostics(check_model(m)))
error: the T row of action 'wait' from state 'ok' sums to 1.1, not 1
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import scipy.sparse as sp

from compiler.errors import Location, ModelFileError, ValidationError
from compiler.ir.model import Model, sum_reward_parts


@dataclass(frozen=True)
class Tolerances:
    """How far from 1 a row or belief may sum (the table of the module docstring).

    Attributes
    ----------
    exact : float
        pomdpc's own models: compiled rows, scenario belief marginals, ``.npz``.
    typed : float
        Hand-typed foreign files (``.pomdp``, ``.pomdpx``) and the exporters' preflight.

    Examples
    --------
    >>> TOLERANCES.exact < TOLERANCES.typed
    True
    """

    exact: float = 1e-9
    typed: float = 1e-5


#: The one table of tolerances on "sums to 1".
TOLERANCES = Tolerances()
#: At most this many rows (states, entries) are reported per check; the rest are counted.
MAX_REPORTS = 10
#: How the row of each table is named: T rows are from-states, O rows end states.
ROW_ROLE = {"T": "from state", "O": "at end state"}

Severity = Literal["error", "warning"]


def off_one(totals: np.ndarray | float, atol: float) -> np.ndarray | bool:
    """Where a sum is not 1: ``|total - 1| > atol``, or the total is not finite.

    The one test of "sums to 1" of the project (rows, beliefs, factor tables).

    Parameters
    ----------
    totals : ndarray or float
        Row sums, or one belief's total.
    atol : float
        A field of :data:`TOLERANCES`.

    Returns
    -------
    ndarray of bool or bool

    Examples
    --------
    >>> off_one(np.array([1.0, 1.000005, 0.9, np.nan]), TOLERANCES.typed).tolist()
    [False, False, True, True]
    >>> off_one(1.000005, TOLERANCES.exact)
    True
    """
    close = np.abs(np.asarray(totals, dtype=np.float64) - 1.0) <= atol
    return ~close if close.ndim else not bool(close)


def row_sums(matrix: sp.spmatrix | np.ndarray) -> np.ndarray:
    """The sum of each row of a (sparse) matrix, as a flat float64 array.

    Examples
    --------
    >>> row_sums(sp.csr_matrix([[0.5, 0.4], [0.0, 1.0]])).tolist()
    [0.9, 1.0]
    """
    return np.asarray(matrix.sum(axis=1), dtype=np.float64).ravel()


def bad_entries(matrix: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(rows, cols, values)`` of the negative or non-finite stored entries of ``matrix``.

    Examples
    --------
    >>> rows, cols, values = bad_entries(sp.csr_matrix([[1.2, -0.2], [0.0, 1.0]]))
    >>> rows.tolist(), cols.tolist(), values.tolist()
    ([0], [1], [-0.2])
    """
    data = matrix.data
    bad = ~np.isfinite(data) | (data < 0)
    rows = np.repeat(np.arange(matrix.shape[0]), np.diff(matrix.indptr))[bad]
    return rows, matrix.indices[bad], data[bad]


def row_subject(table: str, action: str, state: str) -> str:
    """How every message names a row: ``the T row of action 'go' from state 'a'``.

    Examples
    --------
    >>> row_subject("O", "listen", "left")
    "the O row of action 'listen' at end state 'left'"
    """
    return f"the {table} row of action '{action}' {ROW_ROLE[table]} '{state}'"


def row_sum_message(table: str, action: str, state: str, total: float) -> str:
    """The message of a row not summing to 1.

    Examples
    --------
    >>> row_sum_message("T", "go", "a", 0.9)
    "the T row of action 'go' from state 'a' sums to 0.9, not 1"
    """
    return f"{row_subject(table, action, state)} sums to {total:.12g}, not 1"


def entry_message(table: str, action: str, state: str, column: str, value: float) -> str:
    """The message of a negative or non-finite entry of T or O.

    Examples
    --------
    >>> entry_message("T", "go", "a", "b", -0.2)
    "the T row of action 'go' from state 'a' gives 'b' the negative probability -0.2"
    """
    kind = "negative" if np.isfinite(value) else "non-finite"
    return (
        f"{row_subject(table, action, state)} gives '{column}' the {kind} probability {value:.12g}"
    )


@dataclass(frozen=True)
class Diagnostic:
    """One finding of :func:`check_model`.

    Attributes
    ----------
    severity : {"error", "warning"}
    code : str
        Machine-readable kind: ``row-sum``, ``negative``, ``non-finite``, ``belief``,
        ``discount``, ``reward-parts``, ``unreachable``, ``never-emitted``, ``empty-label``,
        ``truncated``.
    message : str
        What is wrong, naming actions, states and observations by name.
    table : str or None
        ``"T"``, ``"O"``, ``"R"`` or ``"b0"`` when the finding belongs to one.
    action, state : str or None
        Names of the offending action and state (the row).
    location : Location or None
        Scenario position of an op that wrote the offending row (added by the layer that
        has the ops).
    ops : tuple of str
        The ops that wrote the offending row (``'set' at FILE:LINE:COL``), added likewise.
    column : str or None
        The offending entry's end state (``T``) or observation (``O``).
    """

    severity: Severity
    code: str
    message: str
    table: str | None = None
    action: str | None = None
    state: str | None = None
    location: Location | None = None
    ops: tuple[str, ...] = field(default_factory=tuple)
    column: str | None = None

    def format(self, default_location: str | None = None) -> str:
        """``LOCATION: severity: message`` (location: the op's, else ``default_location``)."""
        where = str(self.location) if self.location is not None else default_location
        prefix = f"{where}: " if where else ""
        text = f"{prefix}{self.severity}: {self.message}"
        if self.ops:
            text += " (written by " + ", ".join(self.ops) + ")"
        return text


def check_model(
    model: Model,
    atol: float = TOLERANCES.exact,
    *,
    reachability: bool = True,
    max_reports: int = MAX_REPORTS,
    empty_rows: Severity = "error",
) -> list[Diagnostic]:
    """Check ``model`` and return every finding, errors first.

    Parameters
    ----------
    model : Model
    atol : float
        Tolerance on row sums and on the sum of ``b0`` (a field of :data:`TOLERANCES`).
    reachability : bool
        Also look for unreachable states and never-emitted observations (warnings).
    max_reports : int
        Per check, report at most this many offending rows by name, then count the rest.
    empty_rows : {"error", "warning"}
        How a row summing to exactly 0 counts: an error (a row must be a distribution), or,
        for hand-typed files (mini-hall2's state without outgoing transitions), a warning
        with code ``empty-row``, as their readers accept it.

    Returns
    -------
    list of Diagnostic

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.eye(2)], [np.eye(2)], np.zeros((2, 1)), [1.0, 0.0], 0.9)
    >>> for d in check_model(m):
    ...     print(d.format())
    warning: state 'b' is unreachable from the initial belief (1 of 2 states)
    warning: observation 'b' never emitted from a reachable state under any action
    """
    found: list[Diagnostic] = []
    for a in range(model.num_actions):
        for kind, matrix in (("T", model.T[a]), ("O", model.O[a])):
            found += check_rows(model, kind, a, matrix, atol, max_reports, empty_rows)
    found += _check_rewards(model, max_reports)
    found += check_reward_parts(model)
    found += check_belief(model, atol)
    if not 0.0 < model.discount <= 1.0:
        found.append(
            Diagnostic("error", "discount", f"discount {model.discount:g} is outside (0, 1]")
        )
    elif model.discount == 1.0:
        found.append(
            Diagnostic(
                "warning",
                "discount",
                "discount is 1 (undiscounted); point-based solvers need a discount below 1",
            )
        )
    for label, mask in sorted(model.labels.items()):
        if not mask.any():
            found.append(Diagnostic("warning", "empty-label", f"label '{label}' holds in no state"))
    if reachability:
        found += _check_reachability(model, max_reports)
    return sorted(found, key=lambda d: d.severity != "error")


def check_rows(
    model: Model,
    table: str,
    action: int,
    matrix: sp.csr_matrix,
    atol: float = TOLERANCES.exact,
    max_reports: int = MAX_REPORTS,
    empty_rows: Severity = "error",
) -> list[Diagnostic]:
    """The rows of ``matrix`` (``T[action]`` or ``O[action]``) that are not distributions.

    Bad entries (negative, non-finite) come first, then rows whose sum is :func:`off_one`.

    Parameters
    ----------
    model : Model
        Names the action, states and observations.
    table : {"T", "O"}
    action : int
    matrix : csr_matrix
        The table's matrix for ``action``.
    atol : float
        A field of :data:`TOLERANCES`.
    max_reports : int
        Report at most this many entries and this many rows by name, then count the rest.
    empty_rows : {"error", "warning"}
        See :func:`check_model`.

    Returns
    -------
    list of Diagnostic
        Errors (and ``empty-row`` warnings).

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [[[1.2, -0.2], [0, 1]]], [np.eye(2)], np.zeros((2, 1)), [1, 0], 0.9)
    >>> [d.message for d in check_rows(m, "T", 0, m.T[0])]
    ["the T row of action 'go' from state 'a' gives 'b' the negative probability -0.2"]
    """
    name = model.actions.name(action)
    col_space = model.states if table == "T" else model.observations
    out: list[Diagnostic] = []
    rows, cols, values = bad_entries(matrix)
    for r, c, v in list(zip(rows, cols, values, strict=True))[:max_reports]:
        state, column = model.states.name(int(r)), col_space.name(int(c))
        out.append(
            Diagnostic(
                "error",
                "negative" if np.isfinite(v) else "non-finite",
                entry_message(table, name, state, column, float(v)),
                table,
                name,
                state,
                column=column,
            )
        )
    out += _truncated(rows.size, max_reports, f"bad {table} entries of '{name}'")
    sums = row_sums(matrix)
    off_mask = off_one(sums, atol)
    if empty_rows == "warning":
        empty = np.flatnonzero(sums == 0.0)
        off_mask &= sums != 0.0
        if empty.size:
            names = _names(model.states.name, empty, max_reports)
            out.append(
                Diagnostic(
                    "warning",
                    "empty-row",
                    f"{table} of action '{name}' has empty rows ({ROW_ROLE[table]} {names})",
                    table,
                    name,
                )
            )
    off = np.flatnonzero(off_mask)
    for r in off[:max_reports]:
        state = model.states.name(int(r))
        out.append(
            Diagnostic(
                "error",
                "row-sum",
                row_sum_message(table, name, state, float(sums[r])),
                table,
                name,
                state,
            )
        )
    out += _truncated(off.size, max_reports, f"{table} rows of '{name}' not summing to 1")
    return out


def _truncated(count: int, shown: int, what: str) -> list[Diagnostic]:
    if count <= shown:
        return []
    return [Diagnostic("error", "truncated", f"... and {count - shown} more {what}")]


def _check_rewards(model: Model, max_reports: int) -> list[Diagnostic]:
    bad = np.argwhere(~np.isfinite(model.R))
    out = [
        Diagnostic(
            "error",
            "non-finite",
            f"reward of state '{model.states.name(s)}' under action "
            f"'{model.actions.name(a)}' is {model.R[s, a]:g}",
            "R",
            model.actions.name(a),
            model.states.name(s),
        )
        for s, a in bad[:max_reports]
    ]
    return out + _truncated(len(bad), max_reports, "non-finite rewards")


def check_reward_parts(model: Model) -> list[Diagnostic]:
    """The error of reward parts (R per category) whose sum is not ``R``.

    The parts are summed as the compiler sums them (:func:`~compiler.ir.model.sum_reward_parts`,
    in their order), so a compiled model's parts add up to ``R`` bit for bit; other models may
    differ by float rounding, ``TOLERANCES.exact`` relative to ``max(1, |R|)``.

    Parameters
    ----------
    model : Model

    Returns
    -------
    list of Diagnostic
        Empty, or one error (code ``reward-parts``) naming the first entry that is off.

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> m = tiger()
    >>> m.reward_parts = {"doors": m.R.copy(), "listening": 0 * m.R}
    >>> check_reward_parts(m)
    []
    >>> m.reward_parts["listening"][0, 0] = 5.0
    >>> print(check_reward_parts(m)[0].message)
    the reward parts (doors, listening) of state 'tiger-left' under action 'listen' sum to 4, not R = -1; 1 entry is off
    """  # noqa: E501
    if not model.reward_parts:
        return []
    total = sum_reward_parts(model.reward_parts)
    scale = np.maximum(1.0, np.abs(model.R))
    off = ~(np.abs(total - model.R) <= TOLERANCES.exact * scale)  # NaN counts as off
    if not off.any():
        return []
    s, a = (int(i) for i in np.argwhere(off)[0])
    state, action = model.states.name(s), model.actions.name(a)
    count = int(off.sum())
    return [
        Diagnostic(
            "error",
            "reward-parts",
            f"the reward parts ({', '.join(model.reward_categories)}) of state '{state}' under "
            f"action '{action}' sum to {total[s, a]:.12g}, not R = {model.R[s, a]:.12g}; "
            f"{count} {'entry is' if count == 1 else 'entries are'} off",
            "R",
            action,
            state,
        )
    ]


def check_belief(model: Model, atol: float = TOLERANCES.exact) -> list[Diagnostic]:
    """The error of a ``b0`` that is not a distribution (non-finite, negative, sum off 1).

    Parameters
    ----------
    model : Model
    atol : float
        A field of :data:`TOLERANCES`.

    Returns
    -------
    list of Diagnostic
        At most one error.

    Examples
    --------
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.eye(2)], [np.eye(2)], np.zeros((2, 1)), [0.5, 0.4], 0.9)
    >>> [d.message for d in check_belief(m)]
    ['the initial belief sums to 0.9, not 1']
    """
    b0 = model.b0
    if not np.all(np.isfinite(b0)):
        return [Diagnostic("error", "belief", "the initial belief has a non-finite entry", "b0")]
    negative = np.flatnonzero(b0 < 0)
    if negative.size:
        s = int(negative[0])
        return [
            Diagnostic(
                "error",
                "belief",
                f"the initial belief of state '{model.states.name(s)}' is {b0[s]:g}",
                "b0",
                state=model.states.name(s),
            )
        ]
    total = float(b0.sum())
    if off_one(total, atol):
        return [
            Diagnostic("error", "belief", f"the initial belief sums to {total:.10g}, not 1", "b0")
        ]
    return []


def reachable_states(model: Model) -> np.ndarray:
    """Boolean mask of the states reachable from the support of ``b0`` under any actions.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.model import Model
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b", "c"]); A = FactoredSpace.flat(["go"], "action")
    >>> T = [np.array([[0, 1, 0], [0, 1, 0], [0, 0, 1]])]
    >>> m = Model(S, A, S, T, [np.eye(3)], np.zeros((3, 1)), [1, 0, 0], 0.9)
    >>> reachable_states(m).tolist()
    [True, True, False]
    """
    n = model.num_states
    sources, targets = [], []
    for t in model.T:
        coo = t.tocoo()
        moving = coo.data != 0
        sources.append(coo.row[moving])
        targets.append(coo.col[moving])
    start = np.flatnonzero(model.b0 > 0)  # edges from one virtual source, index n
    sources.append(np.full(start.size, n))
    targets.append(start)
    rows, cols = np.concatenate(sources), np.concatenate(targets)
    graph = sp.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n + 1, n + 1))
    # Imported here: scipy.sparse.csgraph loads scipy.linalg (~0.2 s), which every reader
    # would otherwise pay through this module, although only validation walks the graph.
    from scipy.sparse.csgraph import breadth_first_order

    order = breadth_first_order(graph, n, directed=True, return_predecessors=False)
    mask = np.zeros(n + 1, dtype=bool)
    mask[order] = True
    return mask[:n]


def _check_reachability(model: Model, max_reports: int) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    reachable = reachable_states(model)
    unreachable = np.flatnonzero(~reachable)
    if unreachable.size:
        names = _names(model.states.name, unreachable, max_reports)
        noun = "state" if unreachable.size == 1 else "states"
        verb = "is" if unreachable.size == 1 else "are"
        out.append(
            Diagnostic(
                "warning",
                "unreachable",
                f"{noun} {names} {verb} unreachable from the initial belief "
                f"({unreachable.size} of {model.num_states} states)",
            )
        )
    emitted = np.zeros(model.num_observations, dtype=bool)
    selector = sp.diags(reachable.astype(float))
    for o in model.O:
        emitted |= np.asarray((selector @ o).sum(axis=0)).ravel() > 0
    never = np.flatnonzero(~emitted)
    if never.size:
        names = _names(model.observations.name, never, max_reports)
        noun = "observation" if never.size == 1 else "observations"
        out.append(
            Diagnostic(
                "warning",
                "never-emitted",
                f"{noun} {names} never emitted from a reachable state under any action",
            )
        )
    return out


def _names(name_of, indices: np.ndarray, limit: int) -> str:  # noqa: ANN001
    shown = ", ".join(f"'{name_of(int(i))}'" for i in indices[:limit])
    return shown + (f" and {indices.size - limit} more" if indices.size > limit else "")


def unrevealed_observed(model: Model) -> tuple[str, int, int, int, int] | None:
    """A variable marked ``observed`` that some observation does not reveal, or None.

    A fully observed variable must be known after every step: each observation an action
    emits must come from end states that agree on the variable's value. Returns
    ``(variable, action, observation, state_a, state_b)`` for the first violation, the two
    end states emitting that observation with different values.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("door", ("open", "shut"), observed=True)])
    >>> A = FactoredSpace.flat(["go"], "action"); Z = FactoredSpace.flat(["beep"], "obs")
    >>> m = Model(S, A, Z, [np.eye(2)], [np.ones((2, 1))], np.zeros((2, 1)), [1.0, 0], 0.9)
    >>> unrevealed_observed(m)
    ('door', 0, 0, 0, 1)
    """
    for position, variable in enumerate(model.states.variables):
        if not variable.observed:
            continue
        stride, size = int(model.states.strides[position]), int(model.states.sizes[position])
        for action, matrix in enumerate(model.O):
            # column by column (CSC): each observation's emitting end states are contiguous,
            # so their lowest and highest digit come from one reduceat (ufunc.at took 1.1 s
            # on RockSample_11_11's 16 x 249,856 x 244 observations)
            csc = sp.csc_matrix(matrix, copy=True)  # eliminate_zeros must not touch the model
            csc.eliminate_zeros()
            if csc.nnz == 0:
                continue
            digits = (csc.indices.astype(np.int64) // stride) % size
            emitted = np.flatnonzero(np.diff(csc.indptr) > 0)
            starts = csc.indptr[emitted]
            low = np.minimum.reduceat(digits, starts)
            high = np.maximum.reduceat(digits, starts)
            mixed = np.flatnonzero(low != high)
            if mixed.size:
                k = int(mixed[0])
                obs = int(emitted[k])
                emitting = csc.indices[csc.indptr[obs] : csc.indptr[obs + 1]].astype(np.int64)
                emitting_digits = (emitting // stride) % size
                first = int(emitting[emitting_digits == low[k]][0])
                second = int(emitting[emitting_digits == high[k]][0])
                return variable.name, action, obs, first, second
    return None


def format_diagnostics(
    diagnostics: Iterable[Diagnostic], default_location: str | None = None
) -> str:
    """Render diagnostics one per line, as the CLI prints them.

    Parameters
    ----------
    diagnostics : iterable of Diagnostic
    default_location : str, optional
        Printed for findings that have no scenario location (e.g. the model file path).

    Returns
    -------
    str

    Examples
    --------
    >>> print(format_diagnostics([Diagnostic("warning", "discount", "discount is 1")], "m.pomdp"))
    m.pomdp: warning: discount is 1
    """
    return "\n".join(d.format(default_location) for d in diagnostics)


def errors(diagnostics: Sequence[Diagnostic]) -> list[Diagnostic]:
    """The diagnostics of severity ``error``.

    Examples
    --------
    >>> found = [Diagnostic("warning", "discount", "discount is 1"),
    ...          Diagnostic("error", "belief", "the initial belief sums to 0.9, not 1")]
    >>> [d.code for d in errors(found)]
    ['belief']
    """
    return [d for d in diagnostics if d.severity == "error"]


def raise_on_errors(diagnostics: Sequence[Diagnostic]) -> list[Diagnostic]:
    """Raise on the first error of ``diagnostics``; return them when there is none.

    For callers that add writers to the diagnostics (``explain_rows``) before raising.

    Parameters
    ----------
    diagnostics : sequence of Diagnostic
        Errors first, as :func:`check_model` returns them.

    Returns
    -------
    list of Diagnostic
        The warnings.

    Raises
    ------
    ValidationError
        Located at the first error's location (when known); the message counts the others.

    Examples
    --------
    >>> raise_on_errors([Diagnostic("error", "belief", "the initial belief sums to 0.9, not 1")])
    Traceback (most recent call last):
    ...
    compiler.errors.ValidationError: error: the initial belief sums to 0.9, not 1
    """
    bad = errors(diagnostics)
    if bad:
        first = bad[0]
        more = f" (and {len(bad) - 1} more errors)" if len(bad) > 1 else ""
        hint = ("written by " + ", ".join(first.ops)) if first.ops else None
        raise ValidationError(first.message + more, first.location, hint)
    return list(diagnostics)


def refuse_invalid(
    model: Model, atol: float, where: Location, *, empty_rows: Severity = "error"
) -> list[Diagnostic]:
    """What a reader does last: raise on the first error of :func:`check_model`.

    The one check every model reader applies (``.pomdp``, ``.pomdpx``, ``.npz``), so that no
    reader returns a model whose rows or initial belief are not distributions. Reachability
    is not looked at (it is ``pomdpc validate``'s business, and never an error).

    Parameters
    ----------
    model : Model
        As read.
    atol : float
        ``TOLERANCES.typed`` for hand-typed files, ``TOLERANCES.exact`` for pomdpc's own.
    where : Location
        Where the error points: the file, or the element of the file the tables come from.
    empty_rows : {"error", "warning"}
        See :func:`check_model` (typed files accept empty rows, with the reader's warning).

    Returns
    -------
    list of Diagnostic
        The warnings found.

    Raises
    ------
    ModelFileError
        At ``where``, with the first error's message (and how many more there are).

    Examples
    --------
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.eye(2)], [np.eye(2)], np.zeros((2, 1)), [0.7, 0.7], 0.9)
    >>> refuse_invalid(m, TOLERANCES.typed, Location("m.pomdpx", 3, 1))
    Traceback (most recent call last):
    ...
    compiler.errors.ModelFileError: m.pomdpx:3:1: error: the initial belief sums to 1.4, not 1
    """
    found = check_model(model, atol, reachability=False, empty_rows=empty_rows)
    bad = errors(found)
    if bad:
        more = f" (and {len(bad) - 1} more errors)" if len(bad) > 1 else ""
        raise ModelFileError(bad[0].message + more, where)
    return found


#: The ``metadata["format"]`` of models read from hand-typed files (checked as typed).
TYPED_FORMATS = ("pomdp", "pomdpx")


def load_npz(path: str | Path) -> Model:
    """Read a ``.npz`` model (:meth:`Model.load`) and refuse it unless it passes the checker.

    pomdpc's own files are checked exactly (``TOLERANCES.exact``); a model that was read from
    a hand-typed ``.pomdp`` / ``.pomdpx`` and saved (``metadata["format"]`` says so) keeps the
    tolerance and the empty rows its first reader accepted, so a conversion loads back.

    Parameters
    ----------
    path : path-like

    Returns
    -------
    Model

    Raises
    ------
    ModelFileError
        ``FILE: error: ...``: not a pomdpc model file, a damaged one, or one whose rows or
        initial belief are not distributions.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.npz"
    >>> T = [[[0.5, 0.6], [0, 1]]]
    >>> Model(S, A, S, T, [np.eye(2)], np.zeros((2, 1)), [1, 0], 0.9).save(path)
    >>> load_npz(path)
    Traceback (most recent call last):
    ...
    compiler.errors.ModelFileError: ...m.npz: error: the T row of action 'go' from state 'a' \
sums to 1.1, not 1
    """
    model = Model.load(path)
    typed = (
        model.metadata.get("format") in TYPED_FORMATS if isinstance(model.metadata, dict) else False
    )
    atol = TOLERANCES.typed if typed else TOLERANCES.exact
    refuse_invalid(model, atol, Location(str(path)), empty_rows="warning" if typed else "error")
    return model


def validate_model(model: Model, atol: float = TOLERANCES.exact, **options) -> list[Diagnostic]:  # noqa: ANN003
    """Raise on the first error of :func:`check_model`; return the warnings otherwise.

    Parameters
    ----------
    model : Model
    atol : float
    **options
        Passed to :func:`check_model`.

    Returns
    -------
    list of Diagnostic
        The warnings.

    Raises
    ------
    ValidationError
        The first error; the message counts the others.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a"]); A = FactoredSpace.flat(["go"], "action")
    >>> validate_model(Model(S, A, S, [[[1.0]]], [[[1.0]]], [[0.0]], [1.0], 0.9))
    []
    """
    return raise_on_errors(check_model(model, atol, **options))
