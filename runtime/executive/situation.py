"""What the vocabulary's functions are evaluated against, and its constants (seed 003 5, 1.1).

:class:`Situation` holds a node's parameters, a view of the world model as seen at that point
of the plan, the robot's readings and the running primitive's state; it is the
:class:`~runtime.executive.expressions.Scope` of every expression. A world-model function
whose fact is unknown raises :class:`MissingFact`.

Example
-------
>>> Situation({"OBJ": "Rock #12"}, None, None).name("OBJ")
'Rock #12'
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from runtime.executive.expressions import Value
from runtime.executive.robot import Readings, Vector
from runtime.executive.tokens import ExpressionError

__all__ = [
    "HAND", "HELD", "HOLDING_FORCE", "LAST_SEEN", "LOCATION", "MAX_GRASP_SPAN",
    "ON", "OTHER_MARGIN", "PALM_HALF_LENGTH", "PALM_HALF_WIDTH", "SCAN_CLEARANCE",
    "STALL_DISTANCE", "STALL_WINDOW", "TABLE", "Fact", "MissingFact", "Situation", "WorldView",
]  # fmt: skip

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
    def lift_limit(self) -> float: ...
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
        function = TABLE.get(name)
        if function is None or function.kind == "change":
            raise ExpressionError(f"unknown function '{name}'")
        if len(args) != function.arity:
            raise ExpressionError(f"{name} takes {function.arity} arguments, not {len(args)}")
        return function.impl(self, tuple(args))

    def changes(self, name: str, args: Sequence[Value]) -> list[tuple[Fact, Value]]:
        """The facts a change function sets, as ``((subject, attribute), value)`` pairs."""
        function = TABLE[name]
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


class _Entry(Protocol):
    """A row of the vocabulary (:class:`runtime.executive.vocabulary.Function`)."""

    name: str
    arity: int
    kind: str

    @property
    def impl(self) -> object: ...


#: The vocabulary by name, filled by :mod:`runtime.executive.vocabulary` when it is imported
#: (this module cannot import it: the functions there take a Situation).
TABLE: dict[str, _Entry] = {}
