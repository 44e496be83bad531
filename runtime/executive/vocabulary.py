"""THE table of names that conditions, arguments and statements of skeleton plans may use.

Each :class:`Function` has a name, an arity, a one-line doc and a kind:

* ``world``: a question to the world model as seen at that point of the plan (section 5:
  ``LOCATION``, ``WEIGHT``, ``HEAVY``, ``SAFE_TRAJEC``, ...). A fact the model does not have
  (a location ``unknown``) raises :class:`MissingFact`, which the planner turns into
  plan-time execution of a surveillance plan (4.5.1);
* ``sensor``: a reading of the robot now (:class:`~runtime.executive.robot.Readings`:
  ``HAND``, ``HOLDING``, ``SEES``, ...) or of the running primitive (``ELAPSED``, ``STALLED``);
* ``vector``: arithmetic helpers (``ABOVE``, ``DIST``, ``X``, ...);
* ``change``: world-model changes, allowed only in ``changes:`` lists and in THEN / IF-FAIL
  statements (``SETLOC``, ``SETHELD``, ``CLEARHELD``, ``DROPPED``); they return the facts to
  set, which the caller writes into a hypothetical layer (planning) or the actual model.

A function of no argument may be written without parentheses (``HOLDING``, ``HAND``).

Examples
--------
>>> FUNCTIONS["HEAVY"].arity, FUNCTIONS["HEAVY"].kind
(1, 'world')
>>> sorted(n for n, f in FUNCTIONS.items() if f.kind == "change")
['CLEARHELD', 'DROPPED', 'FOUND', 'SETFACT', 'SETHELD', 'SETLOC']
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from runtime.executive.expressions import Value
from runtime.executive.robot import PROXIMITY_SENSORS, Readings, Vector
from runtime.executive.tokens import ExpressionError
from runtime.world import Footprint
from runtime.world.geometry import box_halves

__all__ = [
    "FUNCTIONS",
    "HAND",
    "HELD",
    "HOLDING_FORCE",
    "LIFT_LIMIT",
    "LOCATION",
    "STALL_DISTANCE",
    "STALL_WINDOW",
    "Fact",
    "Function",
    "MissingFact",
    "Situation",
    "WorldView",
    "holding",
]

#: Heavier objects (kg) are pushed, not lifted (HEAVY).
LIFT_LIMIT = 1.5
#: HOLDING needs at least this inward jaw force (N).
HOLDING_FORCE = 1.0
#: STALLED: the hand moved less than this (m) over the last STALL_WINDOW seconds.
STALL_DISTANCE = 0.001
STALL_WINDOW = 0.25

#: The Panda hand seen from above, metres: half its length along the jaws, half its width.
PALM_HALF_LENGTH, PALM_HALF_WIDTH = 0.1, 0.03
#: The widest box the jaws can take (they open 0.08 m), metres.
MAX_GRASP_SPAN = 0.065
#: A scan passes this far above the highest known object near it, metres.
SCAN_CLEARANCE = 0.02
#: What the ahead ray sees within this distance of another known object's box may be that one.
OTHER_MARGIN = 0.015

#: How facts are spelt for the world model: (subject, attribute).
LOCATION, ON, LAST_SEEN = "location", "on", "last_seen"
HAND, HELD = "hand", "holding"
Fact = tuple[str, str]


class MissingFact(Exception):
    """A world-model function needed a fact the model does not have.

    Parameters
    ----------
    function : str
        The vocabulary function that asked (``"LOCATION"``).
    arguments : tuple
        Its argument values (``("Rock #12",)``; ``args`` is the exception's own).
    fact : (subject, attribute)
        The fact that is unknown.
    """

    def __init__(self, function: str, args: tuple, fact: Fact):
        self.function, self.arguments, self.fact = function, args, fact
        super().__init__(f"the {fact[1]} of {fact[0]} is unknown")


class WorldView(Protocol):
    """The world-model queries the vocabulary asks (runtime.world.WorldModel's, or a view)."""

    def location(self, obj: str) -> Vector | None: ...
    def weight(self, obj: str) -> float: ...
    def length(self, obj: str) -> float: ...
    def width(self, obj: str) -> float: ...
    def depth(self, obj: str) -> float: ...
    def orientation(self, obj: str) -> tuple[float, str]: ...
    def held(self) -> str | None: ...
    def surface_top(self, surface: str) -> float: ...
    def free_spot(self, surface: str, obj: str) -> Vector | None: ...
    def safe_trajec(
        self, l1: Vector, l2: Vector, carrying: str | None = None, *, ignore: Sequence[str] = ()
    ) -> list[Vector] | None: ...
    def arm_reach(self, loc: Vector) -> bool: ...
    def is_obj_at(self, loc: Vector) -> bool: ...
    def which_obj(self, loc: Vector) -> str | None: ...
    def surfaces(self) -> list[str]: ...
    def surface_box(self, surface: str) -> object: ...
    def on(self, obj: str) -> str | None: ...
    def get(self, subject: str, attribute: str) -> object: ...
    def objects(self) -> list[str]: ...
    def footprint(self, obj: str) -> object: ...


@dataclass
class Situation:
    """What functions are evaluated against: a node's parameters, a world view, the robot.

    Implements the :class:`~runtime.executive.expressions.Scope` protocol.

    Attributes
    ----------
    params : Mapping
        The node's parameters (``OBJ``, ``TARGET``, ...).
    world : WorldView
        The world model as seen at this point of the plan.
    readings : Readings or None
        The robot's sensors now (None: a sensor function is an error).
    elapsed : float
        Seconds since the running primitive started (0 outside a TOTE loop).
    stalled : bool
        The position monitor's verdict for the running primitive.
    target : Vector or None
        Where the running MOVE_TO ends (the last waypoint of a path), for ARRIVED.
    heading : Vector or None
        Unit vector from the hand toward the running MOVE_TO's current waypoint (HEADING).
    """

    params: Mapping[str, Value]
    world: WorldView | None
    readings: Readings | None
    elapsed: float = 0.0
    stalled: bool = False
    target: Vector | None = None
    heading: Vector | None = None

    def name(self, name: str) -> Value:
        if name in self.params:
            return self.params[name]
        return self.call(name, ())

    def call(self, name: str, args: Sequence[Value]) -> Value:
        function = FUNCTIONS.get(name)
        if function is None or function.kind == "change":
            raise ExpressionError(f"unknown function '{name}'")
        if len(args) != function.arity:
            raise ExpressionError(f"{name} takes {function.arity} arguments, not {len(args)}")
        return function.impl(self, tuple(args))

    def changes(self, name: str, args: Sequence[Value]) -> list[tuple[Fact, Value]]:
        """The facts a change function sets, as ``((subject, attribute), value)`` pairs."""
        function = FUNCTIONS[name]
        return function.impl(self, tuple(args))

    # -- what the functions need ----------------------------------------------------------
    def model(self) -> WorldView:
        if self.world is None:
            raise ExpressionError("no world model here")
        return self.world

    def sensors(self) -> Readings:
        if self.readings is None:
            raise ExpressionError("no sensor readings here")
        return self.readings


@dataclass(frozen=True)
class Function:
    """One name of the vocabulary."""

    name: str
    arity: int
    kind: str
    doc: str
    impl: Callable[[Situation, tuple], object]


def _text(value: Value, what: str) -> str:
    if not isinstance(value, str):
        raise ExpressionError(f"{what} must be a name, not {value!r}")
    return value


def _vector(value: Value, what: str) -> Vector:
    if not (isinstance(value, tuple) and len(value) == 3 and all(_number(v) for v in value)):
        raise ExpressionError(f"{what} must be a vector [x, y, z], not {value!r}")
    return (float(value[0]), float(value[1]), float(value[2]))


def _number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _location(s: Situation, args: tuple) -> Vector:
    obj = _text(args[0], "LOCATION's object")
    where = s.model().location(obj)
    if where is None:
        raise MissingFact("LOCATION", args, (obj, LOCATION))
    return tuple(float(v) for v in where)


def _trajectory(s: Situation, args: tuple, approach: bool = False) -> tuple:
    a, b = _vector(args[0], "SAFE_TRAJEC's start"), _vector(args[1], "SAFE_TRAJEC's end")
    obj = None if args[2] in (None, "") else _text(args[2], "SAFE_TRAJEC's object")
    if approach:
        path = s.model().safe_trajec(a, b, None, ignore=() if obj is None else (obj,))
    else:
        path = s.model().safe_trajec(a, b, obj)
    if path is None:
        raise ExpressionError(f"no safe trajectory from {_show(a)} to {_show(b)}")
    return tuple(tuple(float(v) for v in point) for point in path)


def _show(v: Vector) -> str:
    return "[" + ", ".join(f"{x:.3f}" for x in v) + "]"


def holding(readings: Readings) -> bool:
    """HOLDING: the ``between`` sensor sees something within the jaw gap and the jaws press.

    >>> r = Readings(0.0, (0, 0, 0), 0.0, (), (), {"between": 0.03}, 0.05, 4.0,
    ...              (0.0, 0.0, 0.0), 0.5)
    >>> holding(r)
    True
    """
    return readings.sees("between", readings.jaw_gap + 1e-9) and readings.jaw_force > HOLDING_FORCE


def _grip(s: Situation, args: tuple) -> float:
    obj = _text(args[0], "GRIP's object")
    standing = s.model().orientation(obj)[1] == "standing"
    return s.model().length(obj) / 4.0 if standing else 0.0


def _height(world: WorldView, obj: str) -> float:
    """The vertical side of the object's box: its length standing, its depth lying."""
    standing = world.orientation(obj)[1] == "standing"
    return world.length(obj) if standing else world.depth(obj)


def _surface_under(world: WorldView, point: Vector) -> tuple[str | None, float]:
    """The surface with the highest top under ``point`` (not above it): its name and top."""
    best: tuple[str | None, float] = (None, -math.inf)
    for name in world.surfaces():
        top = world.surface_top(name)
        if _under(world, name, point) and top <= point[2] + 1e-3 and top > best[1]:
            best = (name, top)
    return best


def _setloc(s: Situation, args: tuple) -> list[tuple[Fact, Value]]:
    obj, where = _text(args[0], "SETLOC's object"), _vector(args[1], "SETLOC's point")
    bottom = (where[0], where[1], where[2] - _height(s.model(), obj) / 2.0)
    surface, _ = _surface_under(s.model(), bottom)
    return [((obj, LOCATION), where), ((obj, ON), surface)]


def _dropped(s: Situation, args: tuple) -> list[tuple[Fact, Value]]:
    """The object fell out of the hand: nothing is held, the object lies somewhere on the
    surface under the hand, its location unknown (LOCATE looks around LAST_SEEN)."""
    obj = _text(args[0], "DROPPED's object")
    hand = s.sensors().hand
    surface, top = _surface_under(s.model(), hand)
    seen = (hand[0], hand[1], top if surface is not None else hand[2])
    return [((HAND, HELD), None), ((obj, LOCATION), None), ((obj, ON), surface),
            ((obj, LAST_SEEN), seen)]  # fmt: skip


def _found(s: Situation, args: tuple) -> list[tuple[Fact, Value]]:
    """The object was sensed at ``p`` (x, y): it rests on the highest surface top below p."""
    obj, where = _text(args[0], "FOUND's object"), _vector(args[1], "FOUND's point")
    world = s.model()
    surface, top = _surface_under(world, where)
    if surface is None:
        raise ExpressionError(f"no surface under {_show(where)} for {obj}")
    centre = (where[0], where[1], top + _height(world, obj) / 2.0)
    return [((obj, LOCATION), centre), ((obj, ON), surface)]


def _last_seen(s: Situation, args: tuple) -> Value:
    obj = _text(args[0], "LAST_SEEN's object")
    seen = s.model().get(obj, LAST_SEEN)
    if seen is not None:
        return tuple(float(v) for v in seen)  # type: ignore[union-attr]
    surface = s.model().on(obj)
    if surface is None:
        raise ExpressionError(f"nothing tells where {obj} was last seen")
    return _top_centre(s.model(), surface)


def _other_near(s: Situation, args: tuple) -> bool:
    """Whether (x, y) of p lies within r of the box of a known object other than o: what a
    proximity ray sees there may be that object (a scan must not take it for o)."""
    obj, point = _text(args[0], "OTHER_NEAR's object"), _vector(args[1], "OTHER_NEAR's point")
    margin, world = _float(args[2]), s.model()
    for other in world.objects():
        box = world.footprint(other) if other != obj else None
        if box is None:
            continue
        dx, dy = point[0] - box.x, point[1] - box.y  # type: ignore[attr-defined]
        c, n = math.cos(box.yaw), math.sin(box.yaw)  # type: ignore[attr-defined]
        u, v = abs(dx * c + dy * n), abs(-dx * n + dy * c)
        if u <= box.half_u + margin and v <= box.half_v + margin:  # type: ignore[attr-defined]
            return True
    return False


def _grasp_choice(s: Situation, obj: str) -> tuple[float, float]:
    """The hand yaw to grasp ``obj`` with and the box's extent across the jaws then.

    Across the width (hand yaw = object yaw) unless the hand's shadow seen from above (the
    palm, :data:`PALM_HALF_LENGTH` along the jaws, :data:`PALM_HALF_WIDTH` across) would meet
    a neighbour standing higher than the grasp point and the length fits the jaws: then
    across the length (yaw + pi/2). Yaws are folded into (-pi/2, pi/2] (the jaws are
    symmetric).
    """
    world = s.model()
    where = world.location(obj)
    if where is None:
        raise MissingFact("LOCATION", (obj,), (obj, LOCATION))
    yaw, pose = world.orientation(obj)
    half_u, half_v, _ = box_halves((world.length(obj), world.width(obj), world.depth(obj)), pose)
    across = [(yaw, 2 * half_v)]  # at hand yaw = object yaw the jaws close along v
    if 2 * half_u <= MAX_GRASP_SPAN:
        across.append((yaw + math.pi / 2, 2 * half_u))
    grasp_z = where[2] + _grip(s, (obj,))

    def clearance(hand_yaw: float) -> float:
        shadow = Footprint(where[0], where[1], PALM_HALF_WIDTH, PALM_HALF_LENGTH, hand_yaw)
        worst = math.inf
        for other in world.objects():
            box = world.footprint(other) if other != obj else None
            top = None if box is None else world.location(other)[2] + _height(world, other) / 2
            if box is not None and top > grasp_z:  # type: ignore[operator]
                gaps = [g for g in (0.0, 0.01, 0.02, 0.04) if not shadow.overlaps(box, g)]
                worst = min(worst, max(gaps, default=-1.0))
        return worst

    best = max(across, key=lambda choice: (clearance(choice[0]), choice is across[0]))
    folded = math.remainder(best[0], math.pi)
    return (math.pi / 2 if folded <= -math.pi / 2 + 1e-12 else folded), best[1]


def _scan_height(s: Situation, args: tuple) -> float:
    """Above the surface: clear of o and of every known object near the scanned square."""
    obj, centre = _text(args[0], "SCAN_HEIGHT's object"), _vector(args[1], "SCAN_HEIGHT's centre")
    reach, world = _float(args[2]) + PALM_HALF_LENGTH, s.model()
    highest = _height(world, obj)
    surface, top = _surface_under(world, centre)
    for other in world.objects():
        where = world.location(other) if other != obj else None
        if where is not None and max(abs(where[0] - centre[0]), abs(where[1] - centre[1])) <= reach:
            highest = max(highest, where[2] + _height(world, other) / 2 - top)
    return highest + SCAN_CLEARANCE


def _sees_object(s: Situation, args: tuple) -> bool:
    """The ahead ray meets something higher than half of o's height above o's surface, and
    no other known object stands there (it may be o)."""
    obj, palm = _text(args[0], "SEES_OBJECT's object"), _float(args[1])
    readings, world = s.sensors(), s.model()
    surface = world.on(obj)
    if surface is None:
        raise ExpressionError(f"SEES_OBJECT: {obj} is on no surface")
    height_above = readings.hand[2] - world.surface_top(surface)
    if not readings.sees("ahead", palm + height_above - _height(world, obj) / 2):
        return False
    return not _other_near(s, (obj, readings.hand, OTHER_MARGIN))


def _under(world: WorldView, surface: str, point: Vector) -> bool:
    box = world.surface_box(surface)
    centre, size = box.center, box.size  # type: ignore[attr-defined]
    return all(abs(point[i] - centre[i]) <= size[i] / 2.0 for i in (0, 1))


def _sensor(f: Callable[[Readings], Value]) -> Callable[[Situation, tuple], Value]:
    return lambda s, args: f(s.sensors())


_TABLE: list[Function] = [
    # world model (section 5), as seen at this point of the plan
    Function("LOCATION", 1, "world", "centre of the object's box (unknown: a missing fact)",
             _location),
    Function("KNOWN", 1, "world", "whether the object's location is known",
             lambda s, a: s.model().location(_text(a[0], "KNOWN's object")) is not None),
    Function("WEIGHT", 1, "world", "the object's weight, kg",
             lambda s, a: float(s.model().weight(_text(a[0], "WEIGHT's object")))),
    Function("HEAVY", 1, "world", f"weight above the lift limit ({LIFT_LIMIT} kg): push it",
             lambda s, a: s.model().weight(_text(a[0], "HEAVY's object")) > LIFT_LIMIT),
    Function("LENGTH", 1, "world", "longest side of the object's box, m",
             lambda s, a: float(s.model().length(_text(a[0], "LENGTH's object")))),
    Function("WIDTH", 1, "world", "middle side of the object's box, m",
             lambda s, a: float(s.model().width(_text(a[0], "WIDTH's object")))),
    Function("DEPTH", 1, "world", "shortest side of the object's box, m",
             lambda s, a: float(s.model().depth(_text(a[0], "DEPTH's object")))),
    Function("YAW", 1, "world", "orientation of the object's length axis about z, rad",
             lambda s, a: float(s.model().orientation(_text(a[0], "YAW's object"))[0])),
    Function("STANDING", 1, "world", "whether the object stands (length vertical)",
             lambda s, a: s.model().orientation(_text(a[0], "STANDING's object"))[1]
             == "standing"),
    Function("GRIP", 1, "world", "height of the grasp point above the box centre: a quarter "
             "of the length for a standing object, 0 for a lying one", _grip),
    Function("ON", 1, "world", "the surface the object rests on, or NONE while held",
             lambda s, a: s.model().on(_text(a[0], "ON's object"))),
    Function("SURFACE_CENTER", 1, "world", "centre of a surface's top face",
             lambda s, a: _top_centre(s.model(), _text(a[0], "SURFACE_CENTER's surface"))),
    Function("HEIGHT", 1, "world", "the vertical side of the object's box (length if standing)",
             lambda s, a: _height(s.model(), _text(a[0], "HEIGHT's object"))),
    Function("LAST_SEEN", 1, "world", "where the object was last seen (its surface's centre "
             "if never)", _last_seen),
    Function("FACT", 2, "world", "a stored fact: attribute a of subject s, or NONE",
             lambda s, a: _fact(s.model().get(_text(a[0], "FACT's subject"),
                                              _text(a[1], "FACT's attribute")))),
    Function("GRASP_YAW", 1, "world", "hand yaw to grasp o: across its width, or its length "
             "when a neighbour is in the palm's way", lambda s, a: _grasp_choice(
                 s, _text(a[0], "GRASP_YAW's object"))[0]),
    Function("GRASP_SPAN", 1, "world", "o's extent across the jaws at GRASP_YAW",
             lambda s, a: _grasp_choice(s, _text(a[0], "GRASP_SPAN's object"))[1]),
    Function("SCAN_HEIGHT", 3, "world", "height above the surface to scan for o around c "
             "(half side h) clear of every known object", _scan_height),
    Function("SEES_OBJECT", 2, "sensor", "the ahead ray (palm p m above the grasp point) meets "
             "something higher than half o's height, where no other known object is",
             _sees_object),
    Function("OTHER_NEAR", 3, "world", "whether a known object other than o has its box "
             "within r of p (seen from above)", _other_near),
    Function("HELD", 0, "world", "the object the model believes is in the hand, or NONE",
             lambda s, a: s.model().held()),
    Function("SURFACE_TOP", 1, "world", "height of a surface's top, m",
             lambda s, a: float(s.model().surface_top(_text(a[0], "SURFACE_TOP's surface")))),
    Function("FREE_SPOT", 2, "world", "centre of a free place for the object on a surface, or NONE",
             lambda s, a: _maybe_vector(s.model().free_spot(_text(a[0], "surface"),
                                                            _text(a[1], "object")))),
    Function("ROOM", 2, "world", "whether the object fits somewhere on the surface",
             lambda s, a: s.model().free_spot(_text(a[0], "surface"), _text(a[1], "object"))
             is not None),
    Function("SAFE_TRAJEC", 3, "world", "waypoints from a to b above all objects (o carried)",
             _trajectory),
    Function("SAFE_APPROACH", 3, "world", "waypoints from a down to b at object o (o no obstacle)",
             lambda s, a: _trajectory(s, a, approach=True)),
    Function("ARM_REACH", 1, "world", "whether the arm can reach the point",
             lambda s, a: bool(s.model().arm_reach(_vector(a[0], "ARM_REACH's point")))),
    Function("IS_OBJ_AT", 1, "world", "whether some object occupies the point",
             lambda s, a: bool(s.model().is_obj_at(_vector(a[0], "IS_OBJ_AT's point")))),
    Function("WHICH_OBJ", 1, "world", "the object at the point, or NONE",
             lambda s, a: s.model().which_obj(_vector(a[0], "WHICH_OBJ's point"))),
    # sensors (section 1.1) and the running primitive
    Function("HAND", 0, "sensor", "global position of the grasp point, m",
             _sensor(lambda r: tuple(float(v) for v in r.hand))),
    Function("HEADING", 0, "sensor", "unit vector toward the running MOVE_TO's current waypoint",
             lambda s, a: s.heading),
    Function("HAND_YAW", 0, "sensor", "the hand's twist about z, rad", _sensor(lambda r: r.yaw)),
    Function("GAP", 0, "sensor", "distance between the fingers, m",
             _sensor(lambda r: r.jaw_gap)),
    Function("JAW_FORCE", 0, "sensor", "inward force of the jaws on something, N",
             _sensor(lambda r: r.jaw_force)),
    Function("WRIST_FORCE", 0, "sensor", "magnitude of the force at the wrist, N",
             _sensor(lambda r: math.hypot(*r.wrist_force))),
    Function("EXTENSION", 0, "sensor", "distance from the shoulder to the hand, m",
             _sensor(lambda r: r.extension)),
    Function("SEES", 2, "sensor", f"whether a proximity sensor {PROXIMITY_SENSORS} sees "
             "something closer than `within` m",
             lambda s, a: s.sensors().sees(_sensor_name(a[0]), float(a[1]))),
    Function("HOLDING", 0, "sensor", "something between the jaws and jaw force > "
             f"{HOLDING_FORCE} N", _sensor(holding)),
    Function("AT", 2, "sensor", "whether the hand is within tol m of the point",
             lambda s, a: _distance(s.sensors().hand, _vector(a[0], "AT's point")) <= float(a[1])),
    Function("ARRIVED", 1, "sensor", "whether the hand is within tol m of the end of this MOVE_TO",
             lambda s, a: s.target is not None
             and _distance(s.sensors().hand, s.target) <= float(a[0])),
    Function("ELAPSED", 0, "sensor", "seconds since this primitive started",
             lambda s, a: s.elapsed),
    Function("STALLED", 0, "sensor", f"commanded motion moved < {STALL_DISTANCE} m in "
             f"{STALL_WINDOW} s (the position monitor)", lambda s, a: s.stalled),
    # vectors
    Function("ABOVE", 2, "vector", "the point h m above p: p + [0, 0, h]",
             lambda s, a: _add(_vector(a[0], "ABOVE's point"), (0.0, 0.0, float(a[1])))),
    Function("DIST", 2, "vector", "distance between two points, m",
             lambda s, a: _distance(_vector(a[0], "DIST's a"), _vector(a[1], "DIST's b"))),
    Function("X", 1, "vector", "x of a point", lambda s, a: _vector(a[0], "X's point")[0]),
    Function("Y", 1, "vector", "y of a point", lambda s, a: _vector(a[0], "Y's point")[1]),
    Function("Z", 1, "vector", "z of a point", lambda s, a: _vector(a[0], "Z's point")[2]),
    Function("SCAN_PATH", 4, "vector", "a raster of lines `step` apart over the square of "
             "half side `half` around c, at height h above c", lambda s, a: _scan(*a)),
    Function("MIN", 2, "vector", "the smaller of two numbers",
             lambda s, a: min(_float(a[0]), _float(a[1]))),
    Function("MAX", 2, "vector", "the larger of two numbers",
             lambda s, a: max(_float(a[0]), _float(a[1]))),
    Function("ABS", 1, "vector", "absolute value of a number", lambda s, a: abs(_float(a[0]))),
    Function("UNIT", 1, "vector", "the vector scaled to length 1",
             lambda s, a: _unit(_vector(a[0], "UNIT's vector"))),
    Function("POINT", 3, "vector", "the vector [x, y, z] of three numbers",
             lambda s, a: tuple(float(v) for v in a)),
    # world-model changes (statements and changes: lists only)
    Function("SETLOC", 2, "change", "the object's location becomes p (on the surface below)",
             _setloc),
    Function("SETHELD", 1, "change", "the object is in the hand (on no surface)",
             lambda s, a: [((HAND, HELD), _text(a[0], "SETHELD's object")),
                           ((_text(a[0], "SETHELD's object"), ON), None)]),
    Function("CLEARHELD", 0, "change", "nothing is in the hand",
             lambda s, a: [((HAND, HELD), None)]),
    Function("DROPPED", 1, "change", "the object fell: not held, location unknown, last seen "
             "on the surface under the hand", _dropped),
    Function("FOUND", 2, "change", "the object was sensed at p (x, y): its location on the "
             "surface below", _found),
    Function("SETFACT", 3, "change", "store value v as attribute a of subject s", 
             lambda s, a: [((_text(a[0], "SETFACT's subject"), _text(a[1], "SETFACT's "
                                                                       "attribute")), a[2])]),
]  # fmt: skip

#: The vocabulary, by name.
FUNCTIONS: Mapping[str, Function] = {f.name: f for f in _TABLE}


def _top_centre(world: WorldView, surface: str) -> Vector:
    box = world.surface_box(surface)
    return (box.center[0], box.center[1], world.surface_top(surface))  # type: ignore[attr-defined]


def _scan(centre: Value, half: Value, height: Value, step: Value) -> tuple:
    """A boustrophedon over a square: lines along x, ``step`` apart in y.

    >>> _scan((0.0, 0.0, 1.0), 0.1, 0.1, 0.1)[:3]
    ((-0.1, -0.1, 1.1), (0.1, -0.1, 1.1), (0.1, 0.0, 1.1))
    """
    c = _vector(centre, "SCAN_PATH's centre")
    h, up, dy = float(half), float(height), float(step)  # type: ignore[arg-type]
    if dy <= 0 or h < 0:
        raise ExpressionError("SCAN_PATH needs a positive step and half side")
    lines = int(round(2 * h / dy)) + 1
    path = []
    for k in range(lines):
        y = c[1] - h + k * dy
        xs = (c[0] - h, c[0] + h) if k % 2 == 0 else (c[0] + h, c[0] - h)
        path.extend((round(x, 9), round(y, 9), round(c[2] + up, 9)) for x in xs)
    return tuple(path)


def _fact(value: object) -> Value:
    if isinstance(value, tuple | list):
        return tuple(float(v) if _number(v) else v for v in value)
    return value  # type: ignore[return-value]


def _float(value: Value) -> float:
    if not _number(value):
        raise ExpressionError(f"expected a number, not {value!r}")
    return float(value)  # type: ignore[arg-type]


def _unit(v: Vector) -> Vector:
    norm = math.hypot(*v)
    if norm < 1e-12:
        raise ExpressionError("UNIT of a zero vector")
    return (v[0] / norm, v[1] / norm, v[2] / norm)


def _maybe_vector(value: object) -> Value:
    return None if value is None else tuple(float(v) for v in value)  # type: ignore[union-attr]


def _sensor_name(value: Value) -> str:
    if value not in PROXIMITY_SENSORS:
        raise ExpressionError(f"unknown proximity sensor {value!r}; one of {PROXIMITY_SENSORS}")
    return str(value)


def _distance(a: Sequence[float], b: Sequence[float]) -> float:
    return math.dist(a, b)


def _add(a: Vector, b: Vector) -> Vector:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])
