"""The questions the planner asks the world model (seed 003 sections 5.2 and 5.3).

:class:`WorldQueries` answers them from the facts seen through some sequence of layers: the
model itself (all its layers) and every read-only view of it share this one implementation,
so a condition such as ``WEIGHT(OBJ)``, ``LOCATION(OBJ)`` or ``HELD()`` means the same on the
model and on "the world as it will be before node N".

Objects (5.3): ``length``, ``width``, ``depth``, ``shape`` (the enclosing box, decreasing),
``location`` (the box centre, None when unknown), ``occupy`` (its cells), ``orientation``
(yaw and pose), and the physical features ``weight``, ``balance``, ``surface`` (texture),
``pliable``, ``breakable``, ``elastic``, with ``obj_class``, ``color``, ``on`` and ``held``.
Space (5.2): ``is_obj_at``, ``which_obj``, ``arm_reach``, ``safe_trajec`` and ``free_spot``.
Furniture fills its cells too, so ``which_obj`` names a surface in the table's cells and a
safe trajectory passes over the shelf.

Examples
--------
>>> from runtime.world.model import WorldModel
>>> from runtime.world.loader import load_world
>>> world = WorldModel(load_world("scenarios/worlds/rocks.yaml"))
>>> world.weight("heavy block"), world.orientation("cup"), world.which_obj((0.55, 0.12, 0.65))
(3.0, (0.0, 'standing'), 'Rock #12')
>>> world.which_obj((0.35, -0.55, 0.72)), world.arm_reach((0.35, -0.55, 0.80))
('shelf', True)
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from compiler.errors import did_you_mean
from runtime.world.base import HAND, OBSTACLE, Base, lookup
from runtime.world.facts import FactValue, Layer
from runtime.world.geometry import (
    Footprint,
    Vector,
    box_halves,
    footprint,
    overlaps_many,
    vertical_overlap,
)
from runtime.world.space import EMPTY, Cell
from runtime.world.specs import SurfaceSpec, WorldError

#: Half the width of the hand seen from above, metres (the Panda's palm is about 0.2 m long
#: across the fingers and 0.06 m wide; the disc it sweeps is taken as this radius around the
#: hand's axis when nothing is carried).
HAND_RADIUS = 0.05
#: Height kept above the highest occupied cell under a safe trajectory, metres.
SAFE_MARGIN = 0.05
#: Gap ``free_spot`` keeps between the new box and every other box, metres.
FREE_SPOT_CLEARANCE = 0.02
#: Distance between points checked against the reach along a trajectory, metres.
REACH_STEP = 0.02


class WorldQueries:
    """The queries of seed 003 section 5 over the base seen through a sequence of layers.

    Subclasses set ``_base`` and implement :meth:`_visible_layers`.
    """

    _base: Base

    def __init__(self, base: Base):
        self._base = base
        self._grid_key: tuple[object, ...] | None = None
        self._grid_cache: np.ndarray | None = None

    def _visible_layers(self) -> list[Layer] | tuple[Layer, ...]:
        raise NotImplementedError

    # -- facts -------------------------------------------------------------------------------
    def get(self, subject: str, attribute: str, default: FactValue = None) -> FactValue:
        """The latest value of a fact (the topmost layer that changes it, else the base).

        Parameters
        ----------
        subject, attribute : str
            ``("Rock #12", "location")``, ``("hand", "holding")``.
        default
            Returned when no layer and not the base hold the fact.
        """
        return lookup(self._base, self._visible_layers(), (subject, attribute), default)

    def occupancy(self) -> np.ndarray:
        """The occupancy grid as seen here (read-only): occupant indices, -1 empty."""
        layers = self._visible_layers()
        key = (self._base.version, *((layer.serial, layer.version) for layer in layers))
        if key != self._grid_key or self._grid_cache is None:
            grid = self._base.paint(layers)
            grid.flags.writeable = False
            self._grid_cache, self._grid_key = grid, key
        return self._grid_cache

    def occupant_name(self, index: int) -> str | None:
        """The name of a grid value: an object, a surface, the obstacle marker, or None."""
        return None if index == EMPTY else self._base.names[index]

    # -- objects (5.3) -----------------------------------------------------------------------
    def objects(self) -> list[str]:
        """Every object's name, in the world file's order."""
        return list(self._base.object_names)

    def _object(self, obj: str) -> str:
        if obj not in self._base.description.objects:
            raise WorldError(
                f"unknown object '{obj}'", hint=did_you_mean(obj, self._base.object_names)
            )
        return obj

    def obj_class(self, obj: str) -> str:
        """The class nouns refer to ("rock", "bar", ...)."""
        return str(self.get(self._object(obj), "class"))

    def shape(self, obj: str) -> tuple[float, float, float]:
        """SHAPE: the enclosing box, (length, width, depth) decreasing (5.3.1)."""
        return self.get(self._object(obj), "size")  # type: ignore[return-value]

    def length(self, obj: str) -> float:
        """LENGTH: the longest side of the enclosing box."""
        return self.shape(obj)[0]

    def width(self, obj: str) -> float:
        """WIDTH: the middle side of the enclosing box."""
        return self.shape(obj)[1]

    def depth(self, obj: str) -> float:
        """DEPTH: the shortest side of the enclosing box."""
        return self.shape(obj)[2]

    def location(self, obj: str) -> Vector | None:
        """LOCATION: the centre of the box, or None when the robot does not know (5.3.2)."""
        return self.get(self._object(obj), "location")  # type: ignore[return-value]

    def orientation(self, obj: str) -> tuple[float, str]:
        """ORIENTATION: (yaw of the footprint's first axis, "lying" or "standing") (5.3.3)."""
        obj = self._object(obj)
        return float(self.get(obj, "yaw") or 0.0), str(self.get(obj, "pose"))

    def footprint(self, obj: str) -> Footprint | None:
        """The box's footprint (rotated rectangle seen from above), None when unknown."""
        where = self.location(obj)
        if where is None:
            return None
        yaw, pose = self.orientation(obj)
        return footprint(where, self.shape(obj), yaw, pose)

    def occupy(self, obj: str) -> set[Cell]:
        """OCCUPY: the cells the object's box fills (empty when its location is unknown)."""
        obj = self._object(obj)
        cells = self._base.object_cells(self._base.box_of(obj, self._visible_layers()))
        if cells is None:
            return set()
        return set(zip(*(c.tolist() for c in cells), strict=True))

    def weight(self, obj: str) -> float:
        """WEIGHT, kilograms: whether to lift or to push."""
        return float(self.get(self._object(obj), "weight"))  # type: ignore[arg-type]

    def lift_limit(self) -> float:
        """The heaviest object the arm lifts, kilograms (the world file's ``arm.lift_limit``)."""
        return self._base.description.arm.lift_limit

    def balance(self, obj: str) -> str:
        """BALANCE: "even" or "uneven" (problems of weight distribution)."""
        return str(self.get(self._object(obj), "balance"))

    def surface(self, obj: str) -> str:
        """SURFACE: the object's texture, "smooth", "rough" or "irregular" (5.3.4)."""
        return str(self.get(self._object(obj), "surface"))

    def pliable(self, obj: str) -> str:
        """PLIABLE: "hard", "firm" or "soft"."""
        return str(self.get(self._object(obj), "pliable"))

    def breakable(self, obj: str) -> bool:
        """BREAKABLE: whether to exercise special care."""
        return bool(self.get(self._object(obj), "breakable"))

    def elastic(self, obj: str) -> str:
        """ELASTIC: "elastic" or "plastic"."""
        return str(self.get(self._object(obj), "elastic"))

    def color(self, obj: str) -> str | None:
        """The colour the language may name, or None."""
        return self.get(self._object(obj), "color")  # type: ignore[return-value]

    def on(self, obj: str) -> str | None:
        """The surface the object rests on (None while it is held)."""
        return self.get(self._object(obj), "on")  # type: ignore[return-value]

    def held(self) -> str | None:
        """The object the model believes is between the jaws, or None."""
        return self.get(HAND, "holding")  # type: ignore[return-value]

    # -- furniture ---------------------------------------------------------------------------
    def surfaces(self) -> list[str]:
        """Every surface's name, in the world file's order."""
        return list(self._base.surface_names)

    def surface_box(self, surface: str) -> SurfaceSpec:
        """The surface's box (centre, size, kind, top)."""
        spec = self._base.description.surfaces.get(surface)
        if spec is None:
            raise WorldError(
                f"unknown surface '{surface}'", hint=did_you_mean(surface, self._base.surface_names)
            )
        return spec

    def surface_top(self, surface: str) -> float:
        """z of the surface's top face."""
        return self.surface_box(surface).top

    def objects_on(self, surface: str) -> list[str]:
        """The objects resting on a surface, in the world file's order."""
        self.surface_box(surface)
        return [name for name in self._base.object_names if self.get(name, "on") == surface]

    # -- space (5.2) -------------------------------------------------------------------------
    def cell_of(self, loc: Iterable[float]) -> Cell | None:
        """The tessellation cell holding ``loc``, or None outside the workspace."""
        return self._base.space.cell_of(_vector(loc))

    def is_obj_at(self, loc: Iterable[float]) -> bool:
        """IS-OBJ-AT: is the cell at ``loc`` filled (an object, furniture or an obstacle)?"""
        return self.which_obj(loc) is not None

    def which_obj(self, loc: Iterable[float]) -> str | None:
        """WHICH-OBJ: what fills the cell at ``loc``: an object or surface name, ``"<obstacle>"``
        for something sensed but not identified, or None (empty, or outside the workspace)."""
        cell = self.cell_of(loc)
        if cell is None:
            return None
        return self.occupant_name(int(self.occupancy()[cell]))

    def arm_reach(self, loc: Iterable[float]) -> bool:
        """ARM-REACH: is ``loc`` in the workspace and within the reach of the shoulder?"""
        point = _vector(loc)
        arm = self._base.description.arm
        return (
            self._base.space.workspace.contains(point)
            and math.dist(point, arm.shoulder) <= arm.reach + 1e-12
        )

    def safe_trajec(
        self,
        l1: Iterable[float],
        l2: Iterable[float],
        carrying: str | None = None,
        *,
        ignore: Iterable[str] = (),
        radius: float = HAND_RADIUS,
        margin: float = SAFE_MARGIN,
    ) -> list[Vector] | None:
        """SAFE-TRAJEC: hand waypoints from ``l1`` up, across above every object, down to ``l2``.

        The hand rises at ``l1`` to a safe height, crosses at that height and descends to
        ``l2``. The safe height is ``margin`` above the highest occupied cell under the swept
        disc (radius ``radius``, or the carried box's half diagonal if larger), plus the
        carried object's height, since it hangs below the hand. On the vertical legs, the
        carried box (or a square of side ``2 * radius`` for the hand), held at its centre,
        must meet no occupied cell above the first cube face over the leg's bottom (so the
        cube it rests in, which holds the surface under it, is not an obstacle). The carried
        object's own cells, and those of the objects in ``ignore`` (the one about to be
        grasped), are not obstacles. Every point of the path must satisfy :meth:`arm_reach`.

        Parameters
        ----------
        l1, l2 : (float, float, float)
            Start and end of the hand.
        carrying : str, optional
            The object in the hand.
        ignore : iterable of str
            Objects whose cells are not obstacles.
        radius, margin : float
            See above (metres).

        Returns
        -------
        list of Vector or None
            ``[l1, above l1, above l2, l2]`` (a leg of length 0 left out), or None when no
            trajectory of this shape is safe or reachable.

        Examples
        --------
        >>> from runtime.world.model import WorldModel
        >>> from runtime.world.loader import load_world
        >>> world = WorldModel(load_world("scenarios/worlds/one_rock.yaml"))
        >>> rock, spot = world.location("Rock #12"), world.free_spot("shelf", "Rock #12")
        >>> path = world.safe_trajec(rock, spot, carrying="Rock #12")
        >>> [round(z, 3) for _, _, z in path]
        [0.647, 0.84, 0.84, 0.752]
        """
        start, end = _vector(l1), _vector(l2)
        if not (self.arm_reach(start) and self.arm_reach(end)):
            return None
        base = self._base
        skip = {
            base.ids[self._object(name)] for name in (*([carrying] if carrying else []), *ignore)
        }
        grid = self.occupancy()
        sweep, drop, carried_box = radius, 0.0, None
        if carrying is not None:
            yaw, pose = self.orientation(carrying)
            half_u, half_v, half_z = box_halves(self.shape(carrying), pose)
            sweep, drop = max(radius, math.hypot(half_u, half_v)), 2 * half_z
            carried_box = (half_u, half_v, yaw)
        i, j = base.space.columns_near(start, end, sweep)
        top = _highest_top(base, grid[i, j, :], skip)
        safe_z = max(start[2], end[2], top + margin + drop)
        if safe_z > base.space.workspace.high[2]:
            return None
        for point in (start, end):
            # from the first cube face above the leg's bottom: the cube the box rests in
            # holds the surface under it
            bottom = base.space.face_above(point[2] - drop / 2)
            if carried_box is not None:
                box = Footprint(point[0], point[1], *carried_box)
            else:
                box = Footprint(point[0], point[1], radius, radius, 0.0)
            cells = base.space.box_cells(box, bottom, safe_z)
            if _blocked(grid[cells], skip):
                return None
        path = [start, (start[0], start[1], safe_z), (end[0], end[1], safe_z), end]
        waypoints = [p for n, p in enumerate(path) if n == 0 or math.dist(p, path[n - 1]) > 1e-9]
        if not all(self.arm_reach(p) for p in _samples(waypoints)):
            return None
        return waypoints

    def free_spot(
        self,
        surface: str,
        obj: str,
        *,
        clearance: float = FREE_SPOT_CLEARANCE,
        step: float | None = None,
    ) -> Vector | None:
        """Where ``obj``'s box fits on the top of ``surface``: the centre of the box, or None.

        Candidate centres lie on a grid of ``step`` metres (default half a cube) over the top
        area, tried nearest the surface's centre first; a candidate is free when the box, in
        the object's current orientation, lies on the top, keeps ``clearance`` from every
        other box and piece of furniture at its height, covers no cell marked as an obstacle,
        and is within the arm's reach.

        Examples
        --------
        >>> from runtime.world.model import WorldModel
        >>> from runtime.world.loader import load_world
        >>> world = WorldModel(load_world("scenarios/worlds/one_rock.yaml"))
        >>> world.free_spot("shelf", "Rock #12")
        (0.35, -0.55, 0.7525)
        """
        spec, obj = self.surface_box(surface), self._object(obj)
        size = self.shape(obj)
        yaw, pose = self.orientation(obj)
        half_u, half_v, half_z = box_halves(size, pose)
        half_x, half_y = Footprint(0.0, 0.0, half_u, half_v, yaw).half_extent()
        step = step or self._base.space.cell / 2
        xs, ys = _candidates(spec, half_x, half_y, step)
        if len(xs) == 0:
            return None
        z_range = (spec.top, spec.top + 2 * half_z)
        free = np.ones(len(xs), dtype=bool)
        for other in self.objects():
            box = self.footprint(other)
            if other == obj or box is None:
                continue
            z, half = box_z(self, other)
            if vertical_overlap(z_range, (z - half, z + half)):
                free &= ~overlaps_many(xs, ys, half_u + clearance, half_v + clearance, yaw, box)
        for name, furniture in self._base.description.surfaces.items():
            if name != surface and vertical_overlap(z_range, (furniture.bottom, furniture.top)):
                free &= ~overlaps_many(
                    xs, ys, half_u + clearance, half_v + clearance, yaw, furniture.footprint()
                )
        obstacle = self._base.ids[OBSTACLE]
        grid = self.occupancy()
        for index in np.flatnonzero(free):
            where = (float(xs[index]), float(ys[index]), spec.top + half_z)
            cells = self._base.space.box_cells(
                Footprint(where[0], where[1], half_u, half_v, yaw), *z_range
            )
            if self.arm_reach(where) and not (grid[cells] == obstacle).any():
                return tuple(round(v, 12) for v in where)  # type: ignore[return-value]
        return None


def box_z(world: WorldQueries, obj: str) -> tuple[float, float]:
    """The z of an object's centre and half its height (its location must be known)."""
    location = world.location(obj)
    _, pose = world.orientation(obj)
    return location[2], box_halves(world.shape(obj), pose)[2]  # type: ignore[index]


def _vector(loc: Iterable[float]) -> Vector:
    point = tuple(float(v) for v in loc)
    if len(point) != 3:
        raise WorldError(f"a location is three numbers (x, y, z), not {point!r}")
    return point  # type: ignore[return-value]


def _highest_top(base: Base, columns: np.ndarray, skip: set[int]) -> float:
    """z of the highest top face of an occupied cell in ``columns`` (shape n x nz), or -inf."""
    occupied = (columns != EMPTY) & ~np.isin(columns, list(skip))
    layers = np.flatnonzero(occupied.any(axis=0))
    if len(layers) == 0:
        return -math.inf
    return float(base.space.z_low(layers.max() + 1))


def _blocked(occupants: np.ndarray, skip: set[int]) -> bool:
    return bool(((occupants != EMPTY) & ~np.isin(occupants, list(skip))).any())


def _samples(waypoints: list[Vector]) -> list[Vector]:
    """Points every :data:`REACH_STEP` metres along the polyline (ends included)."""
    points = [waypoints[0]]
    for a, b in zip(waypoints, waypoints[1:], strict=False):
        count = max(1, math.ceil(math.dist(a, b) / REACH_STEP))
        points += [
            tuple(p + (q - p) * n / count for p, q in zip(a, b, strict=True))
            for n in range(1, count + 1)
        ]
    return points  # type: ignore[return-value]


def _candidates(
    spec: SurfaceSpec, half_x: float, half_y: float, step: float
) -> tuple[np.ndarray, np.ndarray]:
    """Box centres on the top area, on a grid through its centre, nearest the centre first."""
    (low_x, low_y), (high_x, high_y) = spec.top_low, spec.top_high
    cx, cy = spec.center[0], spec.center[1]
    axes = []
    for c, low, high in (
        (cx, low_x + half_x, high_x - half_x),
        (cy, low_y + half_y, high_y - half_y),
    ):
        if low > high + 1e-12:
            return np.zeros(0), np.zeros(0)
        below = np.arange(0, math.floor((c - low) / step + 1e-9) + 1)
        above = np.arange(1, math.floor((high - c) / step + 1e-9) + 1)
        axes.append(np.concatenate([c - below[::-1] * step, c + above * step]))
    xs, ys = np.meshgrid(*axes, indexing="ij")
    xs, ys = xs.ravel(), ys.ravel()
    order = np.argsort(np.hypot(xs - cx, ys - cy), kind="stable")
    return xs[order], ys[order]
