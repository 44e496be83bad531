"""A kinematic robot for the executive's tests (no physics, no pybullet).

A point hand moves at the commanded speed; jaws stop on an object whose box lies between
them (its extent across the jaws at the hand's yaw) and then press with the commanded force;
a held object follows the hand; a scripted drop (at act number N) lets the object fall onto
whatever is below it; a scripted stall freezes every motion from act number M. Proximity:
``between`` sees an object whose box contains the grasp point, ``ahead`` looks down from the
palm (:data:`PALM_HEIGHT` above the grasp point) to the highest box top under it.

Example
-------
>>> robot = FakeRobot.from_world(small_world())
>>> robot.act(Primitive("MOVE_TO", {"target": (0.3, 0.0, 1.0), "speed": 0.2}))
>>> round(robot.readings().hand[2], 3)
0.91
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from compiler.yaml_lines import parse_yaml
from runtime.executive.robot import Primitive, Readings, Vector
from runtime.world import WorldDescription, parse_world

GRIP_FORCE = 10.0
MAX_GAP = 0.08
AHEAD_RANGE = 0.3
#: How far a released box may reach into the top it rests on (m).
SINK = 0.005
#: The ``ahead`` sensor looks down from the palm, this far above the grasp point (m).
PALM_HEIGHT = 0.038  # the sim's PALM_OFFSET

WORLD = """
world: test
arm: {base: [0.0, 0.0, 0.625], reach: 0.85, shoulder: [0.0, 0.0, 0.958]}
workspace: {min: [-0.2, -0.8, 0.605], max: [1.0, 0.8, 1.405], cell: 0.02}
surfaces:
  table: {kind: table, center: [0.4, 0.0, 0.3125], size: [1.2, 1.6, 0.625]}
  shelf: {kind: shelf, center: [0.35, -0.55, 0.72], size: [0.30, 0.20, 0.02]}
objects:
  "Rock #12": {class: rock, size: [0.06, 0.05, 0.045], on: table, at: AT12, yaw: 0.4,
               weight: 0.25TRUE}
  "heavy block": {class: block, size: [0.10, 0.08, 0.06], on: table, at: [0.35, 0.30],
                  weight: 3.0}
"""


def small_world(rock_at: str = "[0.55, 0.12]", true_at: str = "") -> WorldDescription:
    """The tests' world: a table, a shelf, Rock #12 (at ``rock_at``, maybe ``unknown`` with
    its ``true_at``), a heavy block."""
    text = WORLD.replace("AT12", rock_at).replace(
        "TRUE", f", true_at: {true_at}" if true_at else ""
    )
    return parse_world(parse_yaml(text, "test-world.yaml"))


@dataclass
class Box:
    """An object of the fake world: its box centre, sides (length, width, depth), yaw."""

    name: str
    center: Vector
    size: Vector
    yaw: float
    weight: float


class FakeRobot:
    """Implements :class:`runtime.executive.robot.Robot` kinematically.

    Parameters
    ----------
    boxes : list of Box
        The objects (ground truth).
    tops : list of (center, size)
        Surfaces: boxes objects can rest on.
    hand : Vector
        Where the hand starts.
    drop_at : int, optional
        At this act (1-based) a held object falls ...
    drop_shift : (float, float)
        ... this far sideways (x, y) from where it was held.
    stall_at : int, optional
        From this act on nothing moves.
    """

    period = 0.05

    def __init__(self, boxes: list[Box], tops: list[tuple[Vector, Vector]],
                 hand: Vector = (0.3, 0.0, 0.9), drop_at: int | None = None,
                 stall_at: int | None = None,
                 drop_shift: tuple[float, float] = (0.0, 0.0)):  # fmt: skip
        self.boxes = {b.name: b for b in boxes}
        self.tops = tops
        self.hand, self.yaw, self.gap = hand, 0.0, 0.04
        self.time, self.acts = 0.0, 0
        self.held: str | None = None
        self.grip_force = GRIP_FORCE
        self.offset: Vector = (0.0, 0.0, 0.0)
        self.drop_at, self.stall_at, self.drop_shift = drop_at, stall_at, drop_shift
        self.dropped_at: int | None = None
        self.log: list[Primitive] = []

    @classmethod
    def from_world(cls, world: WorldDescription, **kwargs: object) -> FakeRobot:
        """Boxes and surfaces from a world description (true places of unknown locations)."""
        boxes = []
        for name, spec in world.objects.items():
            center = spec.location or spec.true_location
            assert center is not None, f"give the true place of {name}"
            boxes.append(Box(name, tuple(center), tuple(spec.size), spec.yaw, spec.weight))
        tops = [(s.center, s.size) for s in world.surfaces.values()]
        return cls(boxes, tops, **kwargs)  # type: ignore[arg-type]

    # -- sensing ------------------------------------------------------------------------------
    def _between(self) -> Box | None:
        for box in self.boxes.values():
            if _contains(box, self.hand):
                return box
        return None

    def _extent(self, box: Box) -> float:
        """The box's extent along the jaws' closing direction (global y at yaw 0)."""
        d = (-math.sin(self.yaw), math.cos(self.yaw))
        u_l, u_w = (math.cos(box.yaw), math.sin(box.yaw)), (-math.sin(box.yaw), math.cos(box.yaw))
        return box.size[0] * abs(d[0] * u_l[0] + d[1] * u_l[1]) + box.size[1] * abs(
            d[0] * u_w[0] + d[1] * u_w[1]
        )

    def _fits(self, box: Box | None) -> bool:
        return box is not None and self._extent(box) <= self.gap + 1e-6

    def _gripping(self) -> Box | None:
        box = self._between()
        if box is not None and self.gap <= self._extent(box) + 1e-6:
            return box
        return None

    def _below(self, x: float, y: float, z: float, skip: str | None = None) -> float:
        """The highest box top under (x, y) and not above z + 5 mm (objects and surfaces).

        The 5 mm let a box released a little low rest on the top it touches, as a physics
        engine would push it up, instead of falling through to the next top below.
        """
        z = z + SINK
        best = -math.inf
        for box in self.boxes.values():
            top = box.center[2] + box.size[2] / 2
            if box.name != skip and _in_footprint(box, x, y) and top <= z + 1e-9:
                best = max(best, top)
        for center, size in self.tops:
            top = center[2] + size[2] / 2
            if (
                abs(x - center[0]) <= size[0] / 2
                and abs(y - center[1]) <= size[1] / 2
                and top <= z + 1e-9
            ):
                best = max(best, top)
        return best

    def readings(self) -> Readings:
        between = self._between()
        gripping = self._gripping()
        palm = self.hand[2] + PALM_HEIGHT
        ahead = palm - self._below(self.hand[0], self.hand[1], palm, skip=self.held)
        weight = self.boxes[self.held].weight if self.held else 0.0
        proximity = {
            "between": self.gap / 2 if self._fits(between) else math.inf,
            "ahead": ahead if ahead <= AHEAD_RANGE else math.inf,
            "left": math.inf,
            "right": math.inf,
        }  # fmt: skip
        return Readings(self.time, self.hand, self.yaw, (), (), proximity, self.gap,
                        self.grip_force if gripping is not None else 0.0,
                        (0.0, 0.0, -9.81 * weight),
                        math.dist(self.hand, (0.0, 0.0, 0.958)))  # fmt: skip

    # -- acting -------------------------------------------------------------------------------
    def act(self, primitive: Primitive) -> None:
        self.acts += 1
        self.log.append(primitive)
        self.time = round(self.time + self.period, 9)
        if self.drop_at is not None and self.acts == self.drop_at and self.held is not None:
            self.drop()
        if self.stall_at is not None and self.acts >= self.stall_at:
            return
        p, name = primitive.params, primitive.name
        if name == "MOVE_TO":
            self._move_toward(tuple(p["target"]), float(p["speed"]))  # type: ignore[arg-type]
        elif name == "MOVE_HAND":
            d = tuple(p["direction"])  # type: ignore[arg-type]
            n = math.hypot(*d) or 1.0
            step = float(p["speed"]) * self.period  # type: ignore[arg-type]
            self._move_to(tuple(h + step * v / n for h, v in zip(self.hand, d, strict=True)))
        elif name == "ORIENT":
            target, rate = float(p["yaw"]), float(p["rate"]) * self.period  # type: ignore[arg-type]
            self.yaw += max(-rate, min(rate, target - self.yaw))
        elif name == "OPEN_JAWS":
            self.gap = min(MAX_GAP, self.gap + float(p["rate"]) * self.period)  # type: ignore[arg-type]
            if self.held is not None and self.gap > self._extent(self.boxes[self.held]) + 0.002:
                self._release()
        elif name == "CLOSE_JAWS":
            self.grip_force = float(p["force"])  # type: ignore[arg-type]  # pressing at the cap
            box = self._between()
            floor = self._extent(box) if box is not None else 0.0
            self.gap = max(floor, self.gap - float(p["rate"]) * self.period)  # type: ignore[arg-type]
            if box is not None and self.gap <= floor + 1e-9 and self.held is None:
                self.held = box.name
                self.offset = tuple(c - h for c, h in zip(box.center, self.hand, strict=True))

    def _move_toward(self, target: Vector, speed: float) -> None:
        distance = math.dist(self.hand, target)
        step = speed * self.period
        if distance <= step:
            self._move_to(target)
        else:
            self._move_to(
                tuple(h + (t - h) * step / distance for h, t in zip(self.hand, target, strict=True))
            )

    def _move_to(self, point: Vector) -> None:
        self.hand = tuple(round(v, 12) for v in point)
        if self.held is not None:
            box = self.boxes[self.held]
            box.center = tuple(h + o for h, o in zip(self.hand, self.offset, strict=True))

    def _release(self) -> None:
        box = self.boxes[self.held]  # type: ignore[index]
        self.held = None
        self._settle(box)

    def drop(self) -> None:
        """Knock the held object out of the jaws now (what the sim's knock does)."""
        box = self.boxes[self.held]  # type: ignore[index]
        self.held = None
        self.dropped_at = self.acts
        self.gap = max(self.gap, self._extent(box) + 0.005)  # the jaws now hold nothing
        dx, dy = self.drop_shift  # knocked sideways, like the sim's knock_held_object
        box.center = (box.center[0] + dx, box.center[1] + dy, box.center[2])
        self._settle(box)

    def _settle(self, box: Box) -> None:
        bottom = box.center[2] - box.size[2] / 2
        top = self._below(box.center[0], box.center[1], bottom, skip=box.name)
        box.center = (box.center[0], box.center[1], top + box.size[2] / 2)


def _in_footprint(box: Box, x: float, y: float) -> bool:
    dx, dy = x - box.center[0], y - box.center[1]
    c, s = math.cos(box.yaw), math.sin(box.yaw)
    u, v = dx * c + dy * s, -dx * s + dy * c
    return abs(u) <= box.size[0] / 2 + 1e-9 and abs(v) <= box.size[1] / 2 + 1e-9


def _contains(box: Box, point: Vector) -> bool:
    return (
        _in_footprint(box, point[0], point[1])
        and abs(point[2] - box.center[2]) <= box.size[2] / 2 + 1e-9
    )
