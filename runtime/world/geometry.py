"""Boxes on a table: the footprints and extents the world model reasons with (seed 003, 5.3).

An object is represented by its minimal enclosing box (Figure 20). Resting on a surface, the
box has a *footprint*, a rectangle in the x-y plane rotated by the object's yaw, and a height.
Lying, the length axis is horizontal (footprint length x width, height depth); standing, the
length axis is vertical (footprint width x depth, height length), and the yaw turns the width
axis. These few functions are shared by the loader (objects on their surface, no overlap), the
random placements and the model's ``free_spot``.

Examples
--------
>>> a = Footprint(0.0, 0.0, 0.05, 0.02, 0.0)
>>> a.overlaps(Footprint(0.08, 0.0, 0.05, 0.02, 0.0)), a.overlaps(Footprint(0.2, 0.0, 0.05, 0.02, 0.0))
(True, False)
>>> a.inside((-0.1, -0.1), (0.1, 0.1))
True
"""  # noqa: E501

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

Vector = tuple[float, float, float]

#: Poses of an object's box (5.3.3): its depth vertical (lying) or its length vertical.
POSES = ("lying", "standing")

#: Slack for touching faces: boxes that only touch do not overlap (an object resting on a
#: table touches it), and a box flush with an edge is inside.
TOUCH = 1e-9


@dataclass(frozen=True)
class Footprint:
    """A rectangle in the x-y plane: centre, half sides along its own axes, rotation.

    Parameters
    ----------
    x, y : float
        The centre.
    half_u, half_v : float
        Half the side along the rectangle's first axis (at angle ``yaw``) and second axis.
    yaw : float
        Angle of the first axis from the global x axis, radians.

    Examples
    --------
    >>> Footprint(0.0, 0.0, 0.1, 0.05, math.pi / 2).half_extent()
    (0.05, 0.1)
    """

    x: float
    y: float
    half_u: float
    half_v: float
    yaw: float

    def half_extent(self) -> tuple[float, float]:
        """Half sides of the axis-aligned rectangle around this one (x, y), rounded to 1e-12."""
        c, s = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
        hx = self.half_u * c + self.half_v * s
        hy = self.half_u * s + self.half_v * c
        return round(hx, 12), round(hy, 12)

    def corners(self) -> np.ndarray:
        """The four corners, shape (4, 2), counter-clockwise.

        Examples
        --------
        >>> Footprint(1.0, 0.0, 0.5, 0.25, 0.0).corners().tolist()
        [[1.5, 0.25], [0.5, 0.25], [0.5, -0.25], [1.5, -0.25]]
        """
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        u = np.array([c, s]) * self.half_u
        v = np.array([-s, c]) * self.half_v
        centre = np.array([self.x, self.y])
        return np.array([centre + u + v, centre - u + v, centre - u - v, centre + u - v])

    def grown(self, gap: float) -> Footprint:
        """This rectangle with ``gap`` added on every side."""
        return Footprint(self.x, self.y, self.half_u + gap, self.half_v + gap, self.yaw)

    def inside(self, low: tuple[float, float], high: tuple[float, float]) -> bool:
        """True when every corner lies in the axis-aligned rectangle ``low``-``high``."""
        corners = self.corners()
        return bool(
            (corners[:, 0] >= low[0] - TOUCH).all()
            and (corners[:, 0] <= high[0] + TOUCH).all()
            and (corners[:, 1] >= low[1] - TOUCH).all()
            and (corners[:, 1] <= high[1] + TOUCH).all()
        )

    def overlaps(self, other: Footprint, gap: float = 0.0) -> bool:
        """True when the two rectangles, this one grown by ``gap``, share area.

        The separating-axis test: two convex polygons are apart exactly when, on one of
        their edge normals, their projections do not meet.
        """
        mine = self.grown(gap)
        a, b = mine.corners(), other.corners()
        for yaw in (mine.yaw, other.yaw):
            for axis in ((math.cos(yaw), math.sin(yaw)), (-math.sin(yaw), math.cos(yaw))):
                pa, pb = a @ axis, b @ axis
                if pa.max() <= pb.min() + TOUCH or pb.max() <= pa.min() + TOUCH:
                    return False
        return True


def overlaps_many(
    xs: np.ndarray, ys: np.ndarray, half_u: float, half_v: float, yaw: float, other: Footprint
) -> np.ndarray:
    """For rectangles of one shape and yaw centred at many points: which overlap ``other``.

    The vectorised separating-axis test of :meth:`Footprint.overlaps`.

    Parameters
    ----------
    xs, ys : numpy.ndarray
        The centres.
    half_u, half_v, yaw : float
        The rectangles' half sides and rotation.
    other : Footprint

    Returns
    -------
    numpy.ndarray of bool

    Examples
    --------
    >>> b = Footprint(0.0, 0.0, 0.05, 0.05, 0.0)
    >>> overlaps_many(np.array([0.05, 0.2]), np.array([0.0, 0.0]), 0.05, 0.05, 0.3, b).tolist()
    [True, False]
    """
    dx, dy = xs - other.x, ys - other.y
    axes_a = _axes(yaw)
    axes_b = _axes(other.yaw)
    result = np.ones(np.shape(xs), dtype=bool)
    for n in (*axes_a, *axes_b):
        radius_a = half_u * abs(axes_a[0] @ n) + half_v * abs(axes_a[1] @ n)
        radius_b = other.half_u * abs(axes_b[0] @ n) + other.half_v * abs(axes_b[1] @ n)
        result &= np.abs(dx * n[0] + dy * n[1]) < radius_a + radius_b - TOUCH
    return result


def _axes(yaw: float) -> tuple[np.ndarray, np.ndarray]:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c, s]), np.array([-s, c])


def box_halves(size: tuple[float, float, float], pose: str) -> tuple[float, float, float]:
    """Half sides of an object's box: along its footprint's two axes and vertically.

    Parameters
    ----------
    size : (float, float, float)
        Length, width, depth, decreasing (5.3.1).
    pose : {"lying", "standing"}
        Lying: depth vertical. Standing: length vertical.

    Returns
    -------
    (float, float, float)

    Examples
    --------
    >>> box_halves((0.2, 0.06, 0.04), "lying"), box_halves((0.2, 0.06, 0.04), "standing")
    ((0.1, 0.03, 0.02), (0.03, 0.02, 0.1))
    """
    length, width, depth = size
    if pose == "standing":
        return width / 2, depth / 2, length / 2
    return length / 2, width / 2, depth / 2


def footprint(
    location: Vector, size: tuple[float, float, float], yaw: float, pose: str
) -> Footprint:
    """The footprint of an object's box centred at ``location``.

    Examples
    --------
    >>> footprint((0.5, 0.0, 0.7), (0.2, 0.06, 0.04), 0.0, "lying").half_extent()
    (0.1, 0.03)
    """
    half_u, half_v, _ = box_halves(size, pose)
    return Footprint(location[0], location[1], half_u, half_v, yaw)


def height(size: tuple[float, float, float], pose: str) -> float:
    """The vertical side of an object's box.

    Examples
    --------
    >>> height((0.12, 0.07, 0.07), "standing")
    0.12
    """
    return 2 * box_halves(size, pose)[2]


def vertical_overlap(a: tuple[float, float], b: tuple[float, float]) -> bool:
    """True when the z ranges ``(low, high)`` share more than a touch.

    Examples
    --------
    >>> vertical_overlap((0.0, 1.0), (1.0, 2.0)), vertical_overlap((0.0, 1.0), (0.5, 2.0))
    (False, True)
    """
    return a[0] < b[1] - TOUCH and b[0] < a[1] - TOUCH
