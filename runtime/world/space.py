"""The tessellated work space of seed 003 section 5.2 (Figure 19): cubes over the workspace.

A :class:`Tessellation` cuts the workspace box into cubes of ``cell`` metres and maps between
points and cells. An occupancy grid is a numpy ``int16`` array of that shape holding, per cell,
the index of what fills it (an object, a piece of furniture, or an unidentified obstacle) or
:data:`EMPTY`. A box fills every cell it shares volume with (touching is not sharing, so an
object resting on a table fills no cell of the table's top layer when the cube faces fall on
the table top).

Examples
--------
>>> from runtime.world.specs import WorkspaceSpec
>>> space = Tessellation(WorkspaceSpec((0.0, 0.0, 0.0), (1.0, 1.0, 0.5), 0.1))
>>> space.cell_of((0.25, 0.05, 0.49)), space.center_of((2, 0, 4))
((2, 0, 4), (0.25, 0.05, 0.45))
>>> len(space.box_cells(Footprint(0.5, 0.5, 0.1, 0.1, 0.0), 0.0, 0.1)[0])
4
"""

from __future__ import annotations

import math

import numpy as np

from runtime.world.geometry import Footprint, Vector, overlaps_many
from runtime.world.specs import WorkspaceSpec

#: The value of an empty cell.
EMPTY = -1
#: Slack in cell units when a face falls on a cube face (float noise such as 0.625 - 0.605).
FACE_SLACK = 1e-6
#: A cell index (i, j, k) along x, y, z.
Cell = tuple[int, int, int]
#: Index arrays (i, j, k) for numpy's fancy indexing.
CellIndex = tuple[np.ndarray, np.ndarray, np.ndarray]


class Tessellation:
    """Cubes of ``workspace.cell`` metres over the workspace box, and points to cells.

    Parameters
    ----------
    workspace : WorkspaceSpec
    """

    def __init__(self, workspace: WorkspaceSpec):
        self.workspace = workspace
        self.cell = workspace.cell
        self.origin = workspace.low
        self.shape = workspace.shape

    def empty_grid(self) -> np.ndarray:
        """A grid of this shape with every cell :data:`EMPTY`."""
        return np.full(self.shape, EMPTY, dtype=np.int16)

    def cell_of(self, point: Vector) -> Cell | None:
        """The cell holding ``point``, or None outside the workspace."""
        if not self.workspace.contains(point):
            return None
        index = tuple(
            min(int((p - o) / self.cell), n - 1)
            for p, o, n in zip(point, self.origin, self.shape, strict=True)
        )
        return index  # type: ignore[return-value]

    def center_of(self, cell: Cell) -> Vector:
        """The centre point of a cell, rounded to 1e-12."""
        return tuple(  # type: ignore[return-value]
            round(o + (i + 0.5) * self.cell, 12) for i, o in zip(cell, self.origin, strict=True)
        )

    def z_low(self, k: np.ndarray) -> np.ndarray:
        """z of the bottom faces of the cells in layers ``k``."""
        return self.origin[2] + k * self.cell

    def face_above(self, z: float) -> float:
        """z of the lowest horizontal cube face at or above ``z``.

        Examples
        --------
        >>> space = Tessellation(WorkspaceSpec((0.0, 0.0, 0.0), (1.0, 1.0, 0.5), 0.1))
        >>> space.face_above(0.25), space.face_above(0.3)
        (0.3, 0.3)
        """
        k = math.ceil((z - self.origin[2]) / self.cell - FACE_SLACK)
        return round(self.origin[2] + k * self.cell, 12)

    def _span(self, low: float, high: float, axis: int) -> range:
        """Indices along ``axis`` of the cells sharing volume with ``[low, high]``."""
        first = math.floor((low - self.origin[axis]) / self.cell + FACE_SLACK)
        last = math.ceil((high - self.origin[axis]) / self.cell - FACE_SLACK)
        return range(max(first, 0), min(last, self.shape[axis]))

    def box_cells(self, box: Footprint, z_low: float, z_high: float) -> CellIndex:
        """The cells an upright box (footprint ``box``, from ``z_low`` to ``z_high``) fills.

        Parameters
        ----------
        box : Footprint
            Its footprint, rotated by its yaw.
        z_low, z_high : float
            Its bottom and top.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            The (i, j, k) indices, for ``grid[cells]``; empty outside the workspace.
        """
        half_x, half_y = box.half_extent()
        span_i = self._span(box.x - half_x, box.x + half_x, 0)
        span_j = self._span(box.y - half_y, box.y + half_y, 1)
        span_k = self._span(z_low, z_high, 2)
        if not (span_i and span_j and span_k):
            empty = np.zeros(0, dtype=np.intp)
            return empty, empty, empty
        i, j, xs, ys = self._columns(span_i, span_j)
        hit = overlaps_many(xs, ys, self.cell / 2, self.cell / 2, 0.0, box)
        columns_i, columns_j = i[hit], j[hit]
        layers = np.arange(span_k.start, span_k.stop)
        return (
            np.repeat(columns_i, len(layers)),
            np.repeat(columns_j, len(layers)),
            np.tile(layers, len(columns_i)),
        )

    def _columns(self, span_i: range, span_j: range) -> tuple[np.ndarray, ...]:
        """Every column (i, j) of the two index spans, and the x, y of its centre."""
        i, j = np.meshgrid(np.asarray(span_i), np.asarray(span_j), indexing="ij")
        return i, j, self.origin[0] + (i + 0.5) * self.cell, self.origin[1] + (j + 0.5) * self.cell

    def columns_near(
        self, start: Vector, end: Vector, radius: float
    ) -> tuple[np.ndarray, np.ndarray]:
        """The columns (i, j) within ``radius`` of the segment ``start``-``end`` seen from above.

        A column counts when its centre lies within ``radius`` plus half a cube's diagonal of
        the segment, so every column the swept disc touches is included (a few more at most).

        Examples
        --------
        >>> space = Tessellation(WorkspaceSpec((0.0, 0.0, 0.0), (1.0, 1.0, 0.5), 0.1))
        >>> i, j = space.columns_near((0.1, 0.1, 0), (0.1, 0.1, 0), 0.0)
        >>> sorted(zip(i.tolist(), j.tolist()))
        [(0, 0), (0, 1), (1, 0), (1, 1)]
        """
        reach = radius + self.cell * math.sqrt(2) / 2
        span_i = self._span(min(start[0], end[0]) - reach, max(start[0], end[0]) + reach, 0)
        span_j = self._span(min(start[1], end[1]) - reach, max(start[1], end[1]) + reach, 1)
        i, j, xs, ys = self._columns(span_i, span_j)
        ax, ay = start[0], start[1]
        dx, dy = end[0] - ax, end[1] - ay
        length2 = dx * dx + dy * dy
        t = (
            np.zeros_like(xs)
            if length2 == 0
            else np.clip(((xs - ax) * dx + (ys - ay) * dy) / length2, 0, 1)
        )
        near = np.hypot(xs - (ax + t * dx), ys - (ay + t * dy)) <= reach + 1e-12
        return i[near], j[near]
