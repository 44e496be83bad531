"""The context one lower-tier function sees while it is applied to one action's table.

:class:`OpCall` bundles the op, the action, the selected rows and the table being edited, reads
the op's scalar parameters and value blocks, and turns every mistake in them into a
:class:`~compiler.errors.ScenarioError` located at the scenario line that produced the op.

Examples
--------
>>> from compiler.errors import Location
>>> print(op_error(Op("set", "T", source=Location("tiger.yaml", 7, 5)), 0, "no value"))
tiger.yaml:7:5: error: op #0 (set T): no value
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, NoReturn

import numpy as np

from compiler.errors import ScenarioError, did_you_mean
from compiler.ir import limits
from compiler.ir.space import WILDCARD, FactoredSpace, PatternError
from compiler.lower.op import Op
from compiler.lower.table import SparseTable
from compiler.yaml_lines import number_text_hint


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
        if space is None or _is_wildcard(self.op.cols):  # R has no columns (check_op)
            return None
        return self.select(space, self.op.cols, "cols")

    def col_indices(self) -> np.ndarray:
        """Sorted selected column indices (``[0]`` for ``R``)."""
        space = self.col_space
        if space is None:
            return np.zeros(1, dtype=np.int64)
        mask = self.col_mask()
        return np.arange(space.size, dtype=np.int64) if mask is None else np.flatnonzero(mask)

    def selected_positions(self) -> np.ndarray:
        """Positions in ``store`` of the stored entries in the selected rows and columns."""
        return self.store.positions(self.rows, self.col_mask())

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
        if isinstance(raw, str | bool):  # the one number rule: "0.5" and "nan" are text
            hint = number_text_hint(raw) if isinstance(raw, str) else None
            self.fail(f"parameter '{name}' must be a number, not {raw!r}", hint)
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
        text = _first_text(self.params["values"])
        if text is not None:
            self.fail(
                f"parameter 'values' must hold numbers, not the text {text!r}",
                number_text_hint(text),
            )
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
        """Refuse to enumerate more target entries than ``max_nonzeros`` (before any is made).

        A typo like ``cols: "*"`` on a 10^5-state ``set`` would otherwise try to write 10^10.
        """
        limit = limits.current().max_nonzeros
        if count > limit:
            self.fail(
                f"this op would write {count:,} entries; the limit is {limit:,}",
                (hint or "restrict 'rows'/'cols' with a pattern or use an 'effect'")
                + "; or raise the limit with --max-nonzeros N or POMDPC_MAX_NONZEROS",
            )


def op_label(op: Op, index: int) -> str:
    """Short human name of an op, as error messages and traces print it.

    Examples
    --------
    >>> op_label(Op("set", "T"), 3)
    'op #3 (set T)'
    """
    return f"op #{index} ({op.function} {op.table})"


def op_error(op: Op, index: int, message: str, hint: str | None = None) -> ScenarioError:
    """A ScenarioError for ``op`` located at its source."""
    return ScenarioError(f"{op_label(op, index)}: {message}", op.source, hint)


def _first_text(values: Any) -> str | None:
    """The first string in a (nested) list of numbers, which numpy would quietly convert."""
    if isinstance(values, str):
        return values
    if isinstance(values, list | tuple):
        for item in values:
            text = _first_text(item)
            if text is not None:
                return text
    return None


def _is_wildcard(pattern: Any) -> bool:
    return isinstance(pattern, str) and pattern == WILDCARD
