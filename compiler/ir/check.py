"""Check that a :class:`~compiler.ir.model.Model` is a well-formed POMDP, naming what is wrong.

:func:`check_model` returns a list of :class:`Diagnostic` (errors and warnings);
:func:`validate_model` raises :class:`~compiler.errors.ValidationError` when there is an
error; :func:`format_diagnostics` renders them the way the CLI prints them
(``FILE:LINE:COL: error: MESSAGE``). ``pomdpc validate`` is built from these three.

Checks
------
Errors:

- every row ``T[a][s, :]`` and ``O[a][s', :]`` sums to 1 within ``atol`` (a row summing to
  0, a state with no outgoing transitions, is an error too);
- every entry of T and O is finite and non-negative;
- every reward is finite;
- ``b0`` is finite, non-negative and sums to 1 within ``atol``;
- the discount lies in ``(0, 1]``.

Warnings:

- states unreachable from the support of ``b0`` under any sequence of actions (a
  breadth-first search over the union of the transition graphs, ``scipy.sparse.csgraph``);
- observations no action ever emits from a reachable state;
- discount exactly 1 (undiscounted: point-based solvers need a finite horizon);
- a state label (atomic proposition) that holds in no state.

Tolerance
---------
:data:`DEFAULT_ATOL` = 1e-9 is for compiled models (sums of a few float64 terms);
:data:`CASSANDRA_ATOL` = 1e-5 matches what Cassandra-format readers (and SARSOP's parser)
accept for hand-written ``.pomdp`` files whose rows are printed with few digits.

Every message names the action, state and observation by name. For a model compiled by
the lower tier, a bad row's diagnostic also lists the ops that wrote that row (replayed from
``Model.provenance`` with :func:`compiler.lower.build.trace_entry`) and is located at the last of
them, so the CLI prints the scenario line to fix.

Examples
--------
>>> import numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["ok", "broken"]); A = FactoredSpace.flat(["wait"], "action")
>>> m = Model(S, A, S, [np.array([[0.9, 0.2], [0.0, 1.0]])], [np.eye(2)],
...           np.zeros((2, 1)), np.array([1.0, 0.0]), 0.95)
>>> print(format_diagnostics(check_model(m)))
error: T row of state 'ok' under action 'wait' sums to 1.1, not 1
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order

from compiler.errors import Location, ValidationError
from compiler.ir.model import Model

#: Row-sum tolerance for models compiled by pomdpc.
DEFAULT_ATOL = 1e-9
#: Row-sum tolerance for hand-written Cassandra ``.pomdp`` files.
CASSANDRA_ATOL = 1e-5
#: At most this many rows (states, entries) are reported per check; the rest are counted.
MAX_REPORTS = 10

Severity = Literal["error", "warning"]


@dataclass(frozen=True)
class Diagnostic:
    """One finding of :func:`check_model`.

    Attributes
    ----------
    severity : {"error", "warning"}
    code : str
        Machine-readable kind: ``row-sum``, ``negative``, ``non-finite``, ``belief``,
        ``discount``, ``unreachable``, ``never-emitted``, ``empty-label``, ``truncated``.
    message : str
        What is wrong, naming actions, states and observations by name.
    table : str or None
        ``"T"``, ``"O"``, ``"R"`` or ``"b0"`` when the finding belongs to one.
    action, state : str or None
        Names of the offending action and state.
    location : Location or None
        Scenario position of the op that last wrote the offending row.
    ops : tuple of str
        The ops that wrote the offending row (``FILE:LINE:COL op #i (function table)``).
    """

    severity: Severity
    code: str
    message: str
    table: str | None = None
    action: str | None = None
    state: str | None = None
    location: Location | None = None
    ops: tuple[str, ...] = field(default_factory=tuple)

    def format(self, default_location: str | None = None) -> str:
        """``LOCATION: severity: message`` (location: the op's, else ``default_location``)."""
        where = str(self.location) if self.location is not None else default_location
        prefix = f"{where}: " if where else ""
        text = f"{prefix}{self.severity}: {self.message}"
        if self.ops:
            text += " (written by " + "; ".join(self.ops) + ")"
        return text


def check_model(
    model: Model,
    atol: float = DEFAULT_ATOL,
    *,
    reachability: bool = True,
    explain: bool = True,
    max_reports: int = MAX_REPORTS,
) -> list[Diagnostic]:
    """Check ``model`` and return every finding, errors first.

    Parameters
    ----------
    model : Model
    atol : float
        Tolerance on row sums and on the sum of ``b0``.
    reachability : bool
        Also look for unreachable states and never-emitted observations (warnings).
    explain : bool
        For models carrying lower-tier provenance, name the ops that wrote each bad row
        (for the first ``max_reports`` bad rows of the model).
    max_reports : int
        Per check, report at most this many offending rows by name, then count the rest.

    Returns
    -------
    list of Diagnostic

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.model import Model
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, S, [np.eye(2)], [np.eye(2)], np.zeros((2, 1)), [1.0, 0.0], 0.9)
    >>> for d in check_model(m):
    ...     print(d.format())
    warning: state 'b' is unreachable from the initial belief (1 of 2 states)
    warning: observation 'b' never emitted from a reachable state under any action
    """
    found: list[Diagnostic] = []
    explainer = _Explainer(model, max_reports if explain else 0)
    for a in range(model.num_actions):
        for kind, matrix in (("T", model.T[a]), ("O", model.O[a])):
            found += _check_rows(model, kind, a, matrix, atol, explainer, max_reports)
    found += _check_rewards(model, max_reports)
    found += _check_belief(model, atol)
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


def _check_rows(
    model: Model,
    kind: str,
    a: int,
    matrix: sp.csr_matrix,
    atol: float,
    explainer: _Explainer,
    max_reports: int,
) -> list[Diagnostic]:
    action = model.actions.name(a)
    out: list[Diagnostic] = []
    data = matrix.data
    bad_entries = ~np.isfinite(data) | (data < 0)
    if bad_entries.any():
        rows = np.repeat(np.arange(matrix.shape[0]), np.diff(matrix.indptr))[bad_entries]
        cols = matrix.indices[bad_entries]
        col_space = model.states if kind == "T" else model.observations
        what = "end state" if kind == "T" else "observation"
        for r, c, v in list(zip(rows, cols, data[bad_entries], strict=True))[:max_reports]:
            code = "negative" if np.isfinite(v) else "non-finite"
            out.append(
                _row_diagnostic(
                    model,
                    kind,
                    a,
                    int(r),
                    int(c),
                    explainer,
                    code,
                    f"{kind} entry of state '{model.states.name(r)}', {what} "
                    f"'{col_space.name(c)}' under action '{action}' is {v:g}",
                )
            )
        out += _truncated(int(bad_entries.sum()), max_reports, f"bad {kind} entries of '{action}'")
    sums = np.asarray(matrix.sum(axis=1)).ravel()
    off = np.flatnonzero(~(np.abs(sums - 1.0) <= atol))
    for r in off[:max_reports]:
        out.append(
            _row_diagnostic(
                model,
                kind,
                a,
                int(r),
                None,
                explainer,
                "row-sum",
                f"{kind} row of state '{model.states.name(r)}' under action '{action}' sums to "
                f"{sums[r]:.10g}, not 1",
            )
        )
    out += _truncated(off.size, max_reports, f"{kind} rows of '{action}' not summing to 1")
    return out


def _row_diagnostic(
    model: Model,
    kind: str,
    a: int,
    row: int,
    col: int | None,
    explainer: _Explainer,
    code: str,
    message: str,
) -> Diagnostic:
    ops, location = explainer.explain(kind, a, row, col)
    return Diagnostic(
        "error", code, message, kind, model.actions.name(a), model.states.name(row), location, ops
    )


class _Explainer:
    """Names the ops that wrote a bad row, for the first ``budget`` bad rows of a model.

    Each explanation replays the ops on one row (cheap, but not free at 10^5 states), so a
    badly broken model is explained for its first rows only.
    """

    def __init__(self, model: Model, budget: int):
        self.model = model
        self.budget = budget if model.provenance else 0

    def explain(
        self, kind: str, a: int, row: int, col: int | None
    ) -> tuple[tuple[str, ...], Location | None]:
        if self.budget <= 0:
            return (), None
        self.budget -= 1
        from compiler.lower.build import (
            trace_entry,  # lazy: validate also serves models read from files
        )

        try:
            steps = trace_entry(self.model, kind, a, row, col)
        except Exception:  # noqa: BLE001 - provenance not from the lower tier: no explanation
            return (), None
        location = steps[-1].op.source if steps else None
        return tuple(_describe_op(step) for step in steps), location


def _describe_op(step) -> str:  # noqa: ANN001
    where = f"{step.op.source} " if step.op.source is not None else ""
    return f"{where}op #{step.index} ({step.op.function} {step.op.table})"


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


def _check_belief(model: Model, atol: float) -> list[Diagnostic]:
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
    if abs(total - 1.0) > atol:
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
    >>> from compiler.ir.model import Model
    >>> m = Model(S, A, Z, [np.eye(2)], [np.ones((2, 1))], np.zeros((2, 1)), [1.0, 0], 0.9)
    >>> unrevealed_observed(m)
    ('door', 0, 0, 0, 1)
    """
    for position, variable in enumerate(model.states.variables):
        if not variable.observed:
            continue
        stride, size = int(model.states.strides[position]), int(model.states.sizes[position])
        for action, matrix in enumerate(model.O):
            coo = matrix.tocoo()
            if coo.nnz == 0:
                continue
            digits = (coo.row // stride) % size
            low = np.full(matrix.shape[1], size, dtype=np.int64)
            high = np.full(matrix.shape[1], -1, dtype=np.int64)
            np.minimum.at(low, coo.col, digits)
            np.maximum.at(high, coo.col, digits)
            mixed = np.flatnonzero((high >= 0) & (low != high))
            if mixed.size:
                obs = int(mixed[0])
                emitting = coo.row[coo.col == obs]
                emitting_digits = (emitting // stride) % size
                first = int(emitting[emitting_digits == low[obs]][0])
                second = int(emitting[emitting_digits == high[obs]][0])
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


def validate_model(model: Model, atol: float = DEFAULT_ATOL, **options) -> list[Diagnostic]:  # noqa: ANN003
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
        Located at the op that wrote the first bad row (when known); the message counts
        the other errors.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.model import Model
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a"]); A = FactoredSpace.flat(["go"], "action")
    >>> validate_model(Model(S, A, S, [[[1.0]]], [[[1.0]]], [[0.0]], [1.0], 0.9))
    []
    """
    found = check_model(model, atol, **options)
    bad = errors(found)
    if bad:
        first = bad[0]
        more = f" (and {len(bad) - 1} more errors)" if len(bad) > 1 else ""
        hint = ("written by " + "; ".join(first.ops)) if first.ops else None
        raise ValidationError(first.message + more, first.location, hint)
    return found
