"""The context one lower-tier function sees while it is applied to one action's table.

:class:`OpCall` bundles the op, the action, the selected rows and the table being edited, and
turns every mistake in an op's parameters into a :class:`~compiler.errors.ScenarioError`
located at the scenario line that produced the op. Parameter parsing shared by several
functions (scalars, value blocks, effects, per-variable matrices) lives here too.

Examples
--------
>>> from compiler.ir.space import FactoredSpace, Variable
>>> S = FactoredSpace([Variable("nav", ("A", "B")), Variable("dialog", ("Facing", "Greeted"))])
>>> effect = parse_effect(S, {"dialog": "Greeted"}, lambda msg, hint=None: None)
>>> apply_effect(S, np.array([0, 2]), effect).tolist()    # A|Facing -> A|Greeted, B|...
[1, 3]
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NoReturn

import numpy as np
import scipy.sparse as sp

from compiler.errors import ScenarioError, did_you_mean
from compiler.ir.space import WILDCARD, FactoredSpace, PatternError, Variable
from compiler.lower.table import SparseTable, ragged_arange

if TYPE_CHECKING:  # pragma: no cover
    from compiler.lower.build import Op

#: Refuse ops that would enumerate more target entries than this (a typo like ``cols: "*"``
#: on a 10^5-state ``set`` would otherwise try to write 10^10 entries).
MAX_ENUMERATED_ENTRIES = 20_000_000

Fail = Callable[..., NoReturn]


@dataclass
class OpCall:
    """One op applied to one action's table.

    Attributes
    ----------
    op : Op
        The op being applied.
    index : int
        Its position in the op list (0-based).
    table : str
        ``"T"``, ``"O"`` or ``"R"``.
    action : int
        The action index whose matrix is edited.
    rows : numpy.ndarray
        Sorted selected row indices (states; end states for ``O``).
    store : SparseTable
        The matrix being edited in place.
    states, observations : FactoredSpace
        The model's spaces.
    action_space : FactoredSpace
        The model's action space.
    other_table : callable
        ``other_table(action_index)`` returns the same table of another action.
    row_subset : numpy.ndarray or None
        When only some selected rows are computed (tracing replays one row), the
        positions of ``rows`` within the op's full row selection; ``values`` blocks given
        for the full selection are cut down to them.
    """

    op: Op
    index: int
    table: str
    action: int
    rows: np.ndarray
    store: SparseTable
    states: FactoredSpace
    observations: FactoredSpace
    action_space: FactoredSpace
    other_table: Callable[[int], SparseTable]
    row_subset: np.ndarray | None = None
    op_rows: int = 0
    shared: dict[str, Any] = field(default_factory=dict)

    def once(self, key: str, compute: Callable[[], Any]) -> Any:
        """``compute()``, evaluated once per op and shared by every action it applies to.

        For results that depend only on the op and the selected rows (the rows a
        ``product`` or ``similarity`` writes), not on the action's current matrix.
        """
        if key not in self.shared:
            self.shared[key] = compute()
        return self.shared[key]

    # -- errors ----------------------------------------------------------------------
    def fail(self, message: str, hint: str | None = None) -> NoReturn:
        """Raise a ScenarioError located at the op's source, naming the op."""
        raise op_error(self.op, self.index, message, hint)

    # -- spaces ----------------------------------------------------------------------
    @property
    def col_space(self) -> FactoredSpace | None:
        """Column space: states for ``T``, observations for ``O``, none for ``R``."""
        return {"T": self.states, "O": self.observations}.get(self.table)

    @property
    def params(self) -> Mapping[str, Any]:
        """The op's parameters."""
        return self.op.params

    def col_mask(self) -> np.ndarray | None:
        """Boolean mask of the selected columns, ``None`` when every column is selected."""
        space = self.col_space
        if space is None:
            if not _is_wildcard(self.op.cols):
                self.fail(
                    "R ops select states with 'rows' and actions with 'actions'; 'cols' must be '*'"
                )
            return None
        if _is_wildcard(self.op.cols):
            return None
        return self.select(space, self.op.cols, "cols")

    def col_indices(self) -> np.ndarray:
        """Sorted selected column indices (``[0]`` for ``R``)."""
        space = self.col_space
        if space is None:
            self.col_mask()
            return np.zeros(1, dtype=np.int64)
        mask = self.col_mask()
        return np.arange(space.size, dtype=np.int64) if mask is None else np.flatnonzero(mask)

    def select(self, space: FactoredSpace, pattern: Any, what: str) -> np.ndarray:
        """Boolean mask of ``pattern`` over ``space``, errors located at the op."""
        try:
            return space.mask(pattern)
        except PatternError as exc:
            self.fail(f"{what}: {exc.message}", exc.hint or None)

    # -- parameters ------------------------------------------------------------------
    def number(
        self,
        name: str,
        default: float | None = None,
        *,
        low: float | None = None,
        high: float | None = None,
        positive: bool = False,
    ) -> float:
        """A finite scalar parameter, range-checked."""
        if name not in self.params:
            if default is None:
                self.fail(f"missing parameter '{name}'")
            return default
        raw = self.params[name]
        try:
            value = float(raw)
        except (TypeError, ValueError):
            self.fail(f"parameter '{name}' must be a number, not {raw!r}")
        if not np.isfinite(value):
            self.fail(f"parameter '{name}' must be finite, not {raw!r}")
        if (low is not None and value < low) or (high is not None and value > high):
            self.fail(f"parameter '{name}' = {value:g} is outside [{low:g}, {high:g}]")
        if positive and value <= 0:
            self.fail(f"parameter '{name}' must be positive, not {value:g}")
        return value

    def block(self, shape: tuple[int, ...]) -> np.ndarray:
        """The op's ``value`` (scalar) or ``values`` (array broadcast to ``shape``)."""
        has_value, has_values = "value" in self.params, "values" in self.params
        if has_value == has_values:
            self.fail("give exactly one of 'value' (a number) or 'values' (an array)")
        if has_value:
            return np.full(shape, self.number("value"))
        try:
            array = np.asarray(self.params["values"], dtype=np.float64)
        except (TypeError, ValueError):
            self.fail("parameter 'values' must be a (nested) list of numbers")
        if not np.all(np.isfinite(array)):
            self.fail("parameter 'values' contains a non-finite number")
        full = shape if self.row_subset is None else (self.op_rows,) + shape[1:]
        try:
            block = np.broadcast_to(array, full)
        except ValueError:
            self.fail(
                f"parameter 'values' has shape {array.shape} but the selection has "
                f"shape {full} (rows x cols)"
            )
        return block if self.row_subset is None else block[self.row_subset]

    def other_action(self, name: str) -> int:
        """Index of the action named by parameter ``name``."""
        raw = self.params.get(name)
        if raw is None:
            self.fail(f"missing parameter '{name}' (an action name)")
        try:
            return self.action_space.index(raw)
        except PatternError as exc:
            self.fail(
                f"parameter '{name}': {exc.message}",
                exc.hint or did_you_mean(str(raw), self.action_space.names()),
            )

    def guard_size(self, count: int, hint: str | None = None) -> None:
        """Refuse to enumerate an absurd number of target entries."""
        if count > MAX_ENUMERATED_ENTRIES:
            self.fail(
                f"this op would write {count} entries (more than {MAX_ENUMERATED_ENTRIES})",
                hint or "restrict 'rows'/'cols' with a pattern or use an 'effect'",
            )


def op_label(op: Op, index: int) -> str:
    """Short human name of an op, as error messages and traces print it.

    Examples
    --------
    >>> from compiler.lower.build import Op
    >>> op_label(Op("set", "T"), 3)
    'op #3 (set T)'
    """
    return f"op #{index} ({op.function} {op.table})"


def op_error(op: Op, index: int, message: str, hint: str | None = None) -> ScenarioError:
    """A ScenarioError for ``op`` located at its source."""
    return ScenarioError(f"{op_label(op, index)}: {message}", op.source, hint)


def _is_wildcard(pattern: Any) -> bool:
    return isinstance(pattern, str) and pattern == WILDCARD


# -- effects relative to the from-state ("apply across the other modalities") ----------------
#: One parsed effect component: (variable position, kind, argument), kind "value" or "shift".
EffectPart = tuple[int, str, int]


def parse_effect(space: FactoredSpace, spec: Any, fail: Fail) -> list[EffectPart]:
    """Parse ``{variable: value | {"shift": k}}`` into effect parts over ``space``.

    Variables not named keep their value (the frame axiom). ``{"shift": k}`` moves an
    ordered variable ``k`` values along, clipped at both ends.
    """
    if not isinstance(spec, Mapping):
        fail("parameter 'effect' must map variables to values, e.g. {dialog: Greeted}")
    parts: list[EffectPart] = []
    for name, target in spec.items():
        try:
            position = space.position(str(name))
            variable = space.variables[position]
            if isinstance(target, Mapping):
                if set(target) != {"shift"}:
                    fail(f"effect on '{name}': expected a value or {{shift: k}}, got {target!r}")
                shift = target["shift"]
                if isinstance(shift, bool) or not isinstance(shift, int | np.integer):
                    fail(f"effect on '{name}': shift must be an integer, not {shift!r}")
                parts.append((position, "shift", int(shift)))
            else:
                parts.append((position, "value", variable.index(target)))
        except PatternError as exc:
            fail(f"effect: {exc.message}", exc.hint or None)
    return parts


def apply_effect(space: FactoredSpace, indices: np.ndarray, parts: list[EffectPart]) -> np.ndarray:
    """Flat indices of ``indices`` with the effect applied to their variables."""
    if not parts:
        return np.asarray(indices, dtype=np.int64)
    digits = space.decode(np.asarray(indices, dtype=np.int64))
    for position, kind, argument in parts:
        if kind == "value":
            digits[:, position] = argument
        else:
            top = space.sizes[position] - 1
            digits[:, position] = np.clip(digits[:, position] + argument, 0, top)
    return np.asarray(space.encode(digits), dtype=np.int64).reshape(-1)


# -- per-variable matrices (product factors, similarity metrics) -----------------------------
def variable_matrix(
    spec: Any, rows: Variable, cols: Variable, fail: Fail, what: str, *, normalize_kernels: bool
) -> sp.csr_matrix:
    """Read a ``|rows| x |cols|`` non-negative matrix given per variable value.

    Accepted forms: ``"identity"``, ``"uniform"``, ``{"gaussian": sigma, "cutoff": c}``
    (over value indices, ``exp(-(i-j)^2 / 2 sigma^2)``, zero beyond ``c`` sigmas, default 3;
    a row whose window holds no value index is all zero), a nested list, or
    ``{row_value: {col_value: x}}`` / ``{row_value: [x, ...]}`` (missing entries are 0).
    ``"uniform"`` and ``gaussian`` rows are normalised when ``normalize_kernels``.

    Examples
    --------
    >>> door = Variable("door", ("open", "closed"))
    >>> spec = {"open": {"open": 0.9, "closed": 0.1}, "closed": [0.0, 1.0]}
    >>> variable_matrix(spec, door, door, None, "factor", normalize_kernels=True).toarray()
    array([[0.9, 0.1],
           [0. , 1. ]])
    """
    shape = (rows.size, cols.size)
    if isinstance(spec, str):
        if spec == "identity":
            if rows.size != cols.size:
                fail(f"{what}: 'identity' needs equal sizes, got {rows.size} and {cols.size}")
            return sp.identity(rows.size, format="csr")
        if spec == "uniform":
            return sp.csr_matrix(np.full(shape, 1.0 / cols.size if normalize_kernels else 1.0))
        fail(f"{what}: unknown matrix '{spec}'", did_you_mean(spec, ["identity", "uniform"]))
    if isinstance(spec, Mapping) and "gaussian" in spec:
        unknown = set(spec) - {"gaussian", "cutoff"}
        if unknown:
            fail(
                f"{what}: unknown key '{sorted(unknown)[0]}' in a gaussian matrix",
                "expected {gaussian: SIGMA, cutoff: SIGMAS}",
            )
        sigma = _finite(spec["gaussian"], fail, what)
        cutoff = _finite(spec.get("cutoff", 3.0), fail, what)
        if sigma <= 0 or cutoff <= 0:
            fail(f"{what}: gaussian sigma and cutoff must be positive")
        i, j = np.meshgrid(np.arange(rows.size), np.arange(cols.size), indexing="ij")
        dense = np.exp(-((i - j) ** 2) / (2.0 * sigma**2))
        dense[np.abs(i - j) > cutoff * sigma] = 0.0
        if normalize_kernels:
            dense /= dense.sum(axis=1, keepdims=True)
        return sp.csr_matrix(dense)
    if isinstance(spec, Mapping):
        dense = np.zeros(shape)
        for row_value, row_spec in spec.items():
            try:
                r = rows.index(row_value)
                if isinstance(row_spec, Mapping):
                    for col_value, x in row_spec.items():
                        dense[r, cols.index(col_value)] = _finite(x, fail, what)
                else:
                    dense[r] = _array(row_spec, (cols.size,), fail, what)
            except PatternError as exc:
                fail(f"{what}: {exc.message}", exc.hint or None)
    else:
        dense = _array(spec, shape, fail, what)
    if (dense < 0).any():
        fail(f"{what}: entries must be non-negative")
    return sp.csr_matrix(dense)


def _finite(x: Any, fail: Fail, what: str) -> float:
    try:
        value = float(x)
    except (TypeError, ValueError):
        fail(f"{what}: {x!r} is not a number")
    if not np.isfinite(value):
        fail(f"{what}: {x!r} is not finite")
    return value


def _array(spec: Any, shape: tuple[int, ...], fail: Fail, what: str) -> np.ndarray:
    try:
        array = np.asarray(spec, dtype=np.float64)
    except (TypeError, ValueError):
        fail(f"{what}: expected a matrix of numbers of shape {shape}")
    if array.shape != shape:
        fail(f"{what}: expected shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        fail(f"{what}: contains a non-finite number")
    return array


def rowwise_product(
    rows: np.ndarray,
    factors: list[tuple[np.ndarray, sp.csr_matrix]],
    limit: Callable[[int], None] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Row-wise Kronecker product of per-variable factors, for the given rows only.

    Each factor is ``(digits, F)``: ``digits[i]`` picks the row of ``F`` used for
    ``rows[i]`` (the value of the factor's parent variable in that state). Row ``rows[i]``
    of the result is ``kron(F1[digits1[i]], F2[digits2[i]], ...)``: the column index is
    mixed-radix over the factors in order (last fastest), matching
    :class:`~compiler.ir.space.FactoredSpace`. ``limit(n)`` is called with the number of
    entries before any is generated (it may raise).

    Returns
    -------
    (rows, cols, values) : numpy.ndarray
        COO entries sorted by row then column; only non-zeros are generated.

    Examples
    --------
    >>> F = sp.csr_matrix(np.array([[0.5, 0.5], [0.0, 1.0]]))
    >>> r, c, v = rowwise_product(np.array([7]), [(np.array([0]), F), (np.array([1]), F)])
    >>> r.tolist(), c.tolist(), v.tolist()
    ([7, 7], [1, 3], [0.5, 0.5])
    """
    rows = np.asarray(rows, dtype=np.int64)
    if limit is not None:
        per_row = np.ones(rows.size)
        for digits, factor in factors:
            per_row *= np.diff(sp.csr_matrix(factor).indptr)[np.asarray(digits, dtype=np.int64)]
        limit(int(per_row.sum()))
    origin = np.arange(rows.size, dtype=np.int64)
    out_cols = np.zeros(rows.size, dtype=np.int64)
    out_vals = np.ones(rows.size)
    for digits, factor in factors:
        factor = sp.csr_matrix(factor)
        factor.sum_duplicates()
        factor.sort_indices()
        chosen = np.asarray(digits, dtype=np.int64)[origin]
        starts = factor.indptr[chosen]
        counts = factor.indptr[chosen + 1] - starts
        if counts.size and counts.min() == 1 == counts.max():  # e.g. identity: no fan-out
            out_cols = out_cols * factor.shape[1] + factor.indices[starts]
            out_vals = out_vals * factor.data[starts]
            continue
        picked = ragged_arange(starts, counts)
        origin = np.repeat(origin, counts)
        out_cols = np.repeat(out_cols, counts) * factor.shape[1] + factor.indices[picked]
        out_vals = np.repeat(out_vals, counts) * factor.data[picked]
    return rows[origin], out_cols, out_vals
