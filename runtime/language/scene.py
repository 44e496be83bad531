"""The scene as the language sees it: the world model's objects and surfaces as boxes.

Reference resolution needs, for every object and surface, its class and its enclosing box
(axis-aligned bounds and footprint); destinations need to know where an object's box fits on
a surface's top. :class:`Scene` reads them once from the world model (any object with the
methods of :class:`World`, which :class:`runtime.world.WorldModel` has) when a command is
understood.

Examples
--------
>>> a = Box((0.0, 0.0, 0.0), (0.1, 0.1, 0.1))
>>> round(a.gap(Box((0.2, 0.0, 0.0), (0.3, 0.1, 0.1))), 3), a.gap(a)
(0.1, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from runtime.language.lexicon import NOUNS
from runtime.world.geometry import Footprint, Vector, footprint, height
from runtime.world.specs import SurfaceSpec

#: Free gap (m) kept between a placed object's box and the others.
CLEARANCE = 0.01


class World(Protocol):
    """What the language reads of the world model (seed 003, 5.2-5.3; the contract's API)."""

    def objects(self) -> list[str]: ...
    def obj_class(self, obj: str) -> str: ...
    def length(self, obj: str) -> float: ...
    def width(self, obj: str) -> float: ...
    def depth(self, obj: str) -> float: ...
    def location(self, obj: str) -> Vector | None: ...
    def orientation(self, obj: str) -> tuple[float, str]: ...
    def weight(self, obj: str) -> float: ...
    def lift_limit(self) -> float: ...
    def color(self, obj: str) -> str | None: ...
    def surfaces(self) -> list[str]: ...
    def surface_box(self, surface: str) -> SurfaceSpec: ...
    def surface_top(self, surface: str) -> float: ...
    def free_spot(self, surface: str, obj: str) -> Vector | None: ...
    def arm_reach(self, loc: Vector) -> bool: ...
    def held(self) -> str | None: ...


@dataclass(frozen=True)
class Box:
    """An axis-aligned box: its low and high corners."""

    low: Vector
    high: Vector

    @property
    def center(self) -> Vector:
        """The centre point."""
        return tuple((a + b) / 2 for a, b in zip(self.low, self.high, strict=True))  # type: ignore[return-value]

    def gap(self, other: Box) -> float:
        """Euclidean distance between the two boxes (0 when they touch or overlap)."""
        return math.sqrt(
            sum(
                max(0.0, lo2 - hi1, lo1 - hi2) ** 2
                for lo1, hi1, lo2, hi2 in zip(
                    self.low, self.high, other.low, other.high, strict=True
                )
            )
        )

    def outside_top(self, point: Vector) -> float:
        """How far ``point`` lies outside this box's x-y extent (0 inside).

        Examples
        --------
        >>> Box((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)).outside_top((1.5, 0.5, 2.0))
        0.5
        """
        dx = max(0.0, self.low[0] - point[0], point[0] - self.high[0])
        dy = max(0.0, self.low[1] - point[1], point[1] - self.high[1])
        return math.hypot(dx, dy)


@dataclass(frozen=True)
class Thing:
    """An object or a surface of the scene, as references see it.

    ``cls`` is the object's class, or for a surface the class its name is a noun of
    (``cart`` -> ``vehicle``), else its name. ``box`` is None for an object whose location
    the robot does not know.
    """

    name: str
    cls: str
    box: Box | None
    is_surface: bool
    footprint: Footprint | None


def object_box(
    world: World, obj: str, location: Vector | None = None
) -> tuple[Box, Footprint] | None:
    """The box and footprint of ``obj`` at ``location`` (default: where it is), or None.

    The yaw and pose stay the object's own: an object is placed as it lies now.
    """
    where = location if location is not None else world.location(obj)
    if where is None:
        return None
    yaw, pose = world.orientation(obj)
    size = (world.length(obj), world.width(obj), world.depth(obj))
    print_ = footprint(where, size, yaw, pose)
    hx, hy = print_.half_extent()
    hz = height(size, pose) / 2
    box = Box(
        (where[0] - hx, where[1] - hy, where[2] - hz), (where[0] + hx, where[1] + hy, where[2] + hz)
    )
    return box, print_


def object_height(world: World, obj: str) -> float:
    """The vertical side of ``obj``'s box in its pose (depth lying, length standing)."""
    _, pose = world.orientation(obj)
    return height((world.length(obj), world.width(obj), world.depth(obj)), pose)


def surface_geometry(world: World, surface: str) -> tuple[Box, Footprint]:
    """The box and footprint of a surface (surfaces are axis-aligned)."""
    spec = world.surface_box(surface)
    (cx, cy, cz), (sx, sy, sz) = spec.center, spec.size
    box = Box((cx - sx / 2, cy - sy / 2, cz - sz / 2), (cx + sx / 2, cy + sy / 2, cz + sz / 2))
    return box, Footprint(cx, cy, sx / 2, sy / 2, 0.0)


class Scene:
    """The objects and surfaces of a world model, read once.

    Parameters
    ----------
    world : World
        The world model.
    """

    def __init__(self, world: World) -> None:
        self.world = world
        self.objects: dict[str, Thing] = {}
        for name in world.objects():
            found = object_box(world, name)
            box, print_ = found if found is not None else (None, None)
            self.objects[name] = Thing(name, world.obj_class(name), box, False, print_)
        self.surfaces: dict[str, Thing] = {}
        for name in world.surfaces():
            box, print_ = surface_geometry(world, name)
            self.surfaces[name] = Thing(
                name, NOUNS.get(name.lower(), name.lower()), box, True, print_
            )

    def things(self) -> list[Thing]:
        """Objects, then surfaces."""
        return [*self.objects.values(), *self.surfaces.values()]

    def thing(self, name: str) -> Thing:
        """The object or surface called ``name``."""
        return self.objects[name] if name in self.objects else self.surfaces[name]

    def surface_under(self, thing: Thing) -> str | None:
        """The surface ``thing``'s box rests on: the highest top at or below its bottom under
        its centre (None when there is none)."""
        if thing.box is None:
            return None
        cx, cy, _ = thing.box.center
        best: tuple[float, str] | None = None
        for name, surface in self.surfaces.items():
            if name == thing.name or surface.box is None:
                continue
            top = surface.box.high[2]
            if top > thing.box.low[2] + 1e-6 or surface.box.outside_top((cx, cy, top)) > 0:
                continue
            if best is None or top > best[0]:
                best = (top, name)
        return best[1] if best is not None else None

    def fits(self, obj: str, surface: str, location: Vector, ignore: Sequence[str] = ()) -> bool:
        """Whether ``obj``'s box, centred at ``location`` on ``surface``'s top, is inside the
        top, clear of every other object's box by :data:`CLEARANCE`, not under another surface
        and within the arm's reach."""
        found = object_box(self.world, obj, location)
        top = self.surfaces[surface]
        if found is None or top.box is None or top.footprint is None:
            return False
        box, print_ = found
        low = (top.box.low[0], top.box.low[1])
        high = (top.box.high[0], top.box.high[1])
        if not print_.inside(low, high):
            return False
        for other in self.things():
            if (
                other.name in (obj, surface, *ignore)
                or other.box is None
                or other.footprint is None
            ):
                continue
            if other.box.high[2] <= box.low[2] + 1e-6:
                continue  # wholly below (the table under the vehicle); anything above blocks
            if print_.overlaps(other.footprint, gap=CLEARANCE):
                return False
        return self.world.arm_reach(location)

    def clear_places(self, obj: str, surface: str, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """For centres ``(xs[i], ys[i])`` on ``surface``'s top: where ``obj``'s box is inside
        the top and clear of the others' boxes (compared as axis-aligned rectangles, which
        is stricter than :meth:`fits`; the arm's reach is not checked).

        Returns
        -------
        numpy.ndarray of bool
        """
        found = object_box(self.world, obj, (0.0, 0.0, 0.0))
        top = self.surfaces[surface].box
        assert found is not None and top is not None
        hx, hy = found[1].half_extent()
        bottom = top.high[2]
        clear = (
            (xs - hx >= top.low[0] - 1e-9)
            & (xs + hx <= top.high[0] + 1e-9)
            & (ys - hy >= top.low[1] - 1e-9)
            & (ys + hy <= top.high[1] + 1e-9)
        )
        for other in self.things():
            if other.name in (obj, surface) or other.box is None:
                continue
            if other.box.high[2] <= bottom + 1e-6:
                continue
            apart_x = (xs + hx + CLEARANCE <= other.box.low[0]) | (
                xs - hx - CLEARANCE >= other.box.high[0]
            )
            apart_y = (ys + hy + CLEARANCE <= other.box.low[1]) | (
                ys - hy - CLEARANCE >= other.box.high[1]
            )
            clear &= apart_x | apart_y
        return clear
