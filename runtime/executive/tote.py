"""One sensor-controlled primitive action: a TOTE loop (seed 003 sections 2.2, 4.2, 4.3).

Each tick the loop *Tests* its pending conditions and, if none exits, *Operates* one
increment (one :class:`~runtime.executive.robot.Primitive` for ``Robot.act``). The exits, in
the order they are tested each tick:

1. ``UNTIL c THEN e``: the intended exit;
2. ``WHILE c IF-FAIL e``: c must hold throughout: the tip's own, then the monitors of its
   ancestors in scope (4.4), innermost first, global (top node) monitors last;
3. ``IF-FAIL e``: the position monitor: a commanded motion made no progress
   (:func:`stalled`: the hand moved < 1 mm in the last 0.25 s; for ORIENT the yaw < 0.01 rad,
   for the jaws the gap < 0.5 mm);
4. ``DEFAULT-END c THEN e``: the safety default; and last an implicit one,
   ``ELAPSED > 60 THEN fail``, so no loop runs forever.

The primitive's arguments are evaluated once, when the loop starts. A MOVE_TO whose target is
a path (a list of points, from SAFE_TRAJEC) follows it waypoint by waypoint: the next one is
aimed at once the hand is within :data:`WAYPOINT_TOLERANCE` of the current one.

Examples
--------
>>> from runtime.executive.plans import parse_plans
>>> from runtime.executive.net import ProceduralNet
>>> plan = parse_plans('''
... plans:
...   UP: {primitive: "MOVE_TO([0, 0, 1], 0.5)", until: "ARRIVED(0.01) then done"}
... ''')["UP"]
>>> r = Readings(0.0, (0.0, 0.0, 0.995), 0.0, (), (), {}, 0.05, 0.0, (0.0, 0.0, 0.0), 0.5)
>>> loop = ToteLoop(ProceduralNet("UP").root, plan, None, r, [])
>>> loop.test(r).kind
'until'
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

from runtime.executive.expressions import Value
from runtime.executive.net import Node
from runtime.executive.plans import Plan
from runtime.executive.robot import PRIMITIVES, Primitive, Readings, Vector
from runtime.executive.statements import Clause, Statement
from runtime.executive.tokens import ExpressionError
from runtime.executive.vocabulary import STALL_DISTANCE, STALL_WINDOW, Situation, WorldView

__all__ = ["DEFAULT_TIMEOUT", "WAYPOINT_TOLERANCE", "Exit", "Monitor", "ToteLoop", "stalled"]

#: The implicit DEFAULT-END of every primitive, seconds.
DEFAULT_TIMEOUT = 60.0
#: A path's next waypoint is aimed at once the hand is this close to the current one, m.
WAYPOINT_TOLERANCE = 0.005
#: Smallest progress over STALL_WINDOW of the quantity each primitive moves.
STALL_PROGRESS = {"MOVE_TO": STALL_DISTANCE, "MOVE_HAND": STALL_DISTANCE, "ORIENT": 0.01,
                  "OPEN_JAWS": 0.0005, "CLOSE_JAWS": 0.0005, "MOVE_LINK": 0.01}  # fmt: skip


@dataclass(frozen=True)
class Monitor:
    """A WHILE clause of a node, alive over the node's scope (4.4)."""

    owner: Node
    clause: Clause


@dataclass(frozen=True)
class Exit:
    """Why a TOTE loop ended: the exit ``kind`` taken, its statements and whose clause.

    ``kind`` is ``"until"``, ``"while"`` (the tip's own), ``"monitor"`` (an ancestor's
    WHILE), ``"if-fail"`` (stalled), ``"default-end"`` or ``"timeout"``.
    """

    kind: str
    statements: tuple[Statement, ...]
    text: str
    owner: Node


def stalled(name: str, history: Sequence[tuple[float, tuple[float, ...]]], now: float) -> bool:
    """Whether primitive ``name`` made less progress than it should over the last window.

    Parameters
    ----------
    name : str
        The primitive (WAIT never stalls).
    history : sequence of (time, quantity)
        The monitored quantity (hand position, yaw, gap, joints) since the loop started.
    now : float
        The current time.

    Examples
    --------
    >>> h = [(0.0, (0.0, 0.0, 0.0)), (0.3, (0.0, 0.0, 0.0005))]
    >>> stalled("MOVE_TO", h, 0.3), stalled("MOVE_TO", h[:1] + [(0.3, (0.0, 0.0, 0.01))], 0.3)
    (True, False)
    """
    if name not in STALL_PROGRESS or not history or now - history[0][0] < STALL_WINDOW - 1e-9:
        return False
    past = [q for t, q in history if t <= now - STALL_WINDOW + 1e-9]
    if not past:
        return False
    return math.dist(past[-1], history[-1][1]) < STALL_PROGRESS[name]


def _quantity(name: str, readings: Readings) -> tuple[float, ...]:
    if name in ("MOVE_TO", "MOVE_HAND"):
        return tuple(readings.hand)
    if name == "ORIENT":
        return (readings.yaw,)
    if name in ("OPEN_JAWS", "CLOSE_JAWS"):
        return (readings.jaw_gap,)
    return tuple(readings.joints)


class ToteLoop:
    """The TOTE loop of one tip node.

    Parameters
    ----------
    node : Node
        The tip.
    plan : Plan
        Its skeleton plan (the execution expression).
    world : WorldView or None
        The world model as seen before the tip.
    readings : Readings
        The sensors when the loop starts.
    monitors : list of Monitor
        The ancestors' WHILE monitors in scope, innermost first (read each tick: the list
        may change while the loop runs).
    """

    def __init__(
        self,
        node: Node,
        plan: Plan,
        world: WorldView | None,
        readings: Readings,
        monitors: list[Monitor],
    ):
        assert plan.primitive is not None
        self.node, self.plan, self.world, self.monitors = node, plan, world, monitors
        self.started = readings.time
        self.name = plan.primitive.function
        situation = Situation(node.params, world, readings)
        values = [arg.evaluate(situation) for arg in plan.primitive.args]
        self.params: dict[str, Value] = dict(zip(PRIMITIVES[self.name], values, strict=True))
        self.waypoints: list[Vector] = []
        if self.name == "MOVE_TO":
            self.waypoints = _waypoints(self.params["target"])
        self.waypoint = 0
        self.history: deque[tuple[float, tuple[float, ...]]] = deque()
        self.ticks = 0

    @property
    def target(self) -> Vector | None:
        """Where a MOVE_TO ends."""
        return self.waypoints[-1] if self.waypoints else None

    def situation(self, readings: Readings, params: dict | None = None) -> Situation:
        """The scope conditions are evaluated in now."""
        elapsed = readings.time - self.started
        stuck = stalled(self.name, self.history, readings.time)
        heading = None
        if self.waypoints:
            aim = self.waypoints[self.waypoint]
            gap = math.dist(readings.hand, aim)
            if gap > 1e-9:
                heading = tuple((a - h) / gap for a, h in zip(aim, readings.hand, strict=True))
        return Situation(params if params is not None else self.node.params, self.world,
                         readings, elapsed, stuck, self.target, heading)  # fmt: skip

    def test(self, readings: Readings) -> Exit | None:
        """The Test of TOTE: the first pending condition that exits, or None to go on."""
        self.history.append((readings.time, _quantity(self.name, readings)))
        while self.history and readings.time - self.history[0][0] > 2 * STALL_WINDOW:
            self.history.popleft()
        here = self.situation(readings)
        for clause in self.plan.until:
            if _holds(clause, here):
                return Exit("until", clause.statements, clause.text, self.node)
        for clause in self.plan.monitors:
            if not _holds(clause, here):
                return Exit("while", clause.statements, clause.text, self.node)
        for monitor in list(self.monitors):
            clause, owner = monitor.clause, monitor.owner
            if not _holds(clause, self.situation(readings, owner.params)):
                return Exit("monitor", clause.statements, clause.text, owner)
        if self.plan.if_fail and here.stalled:
            return Exit("if-fail", self.plan.if_fail, "IF-FAIL", self.node)
        for clause in self.plan.default_end:
            if _holds(clause, here):
                return Exit("default-end", clause.statements, clause.text, self.node)
        if here.elapsed > DEFAULT_TIMEOUT:
            return Exit("timeout", (), f"ELAPSED > {DEFAULT_TIMEOUT:g}", self.node)
        return None

    def operate(self, readings: Readings) -> Primitive:
        """The Operate of TOTE: the next increment."""
        self.ticks += 1
        params = dict(self.params)
        if self.waypoints:
            last = len(self.waypoints) - 1
            while self.waypoint < last and _near(readings.hand, self.waypoints[self.waypoint]):
                self.waypoint += 1
            params["target"] = self.waypoints[self.waypoint]
        return Primitive(self.name, params)


def _near(hand: Sequence[float], point: Vector) -> bool:
    return math.dist(hand, point) <= WAYPOINT_TOLERANCE


def _holds(clause: Clause, situation: Situation) -> bool:
    assert clause.condition is not None
    value = clause.condition.evaluate(situation)
    if not isinstance(value, bool):
        raise ExpressionError(f"'{clause.text}': the condition is {value!r}, not true or false")
    return value


def _waypoints(target: Value) -> list[Vector]:
    """A MOVE_TO target as waypoints: one point, or a path of points."""
    if not isinstance(target, tuple) or not target:
        raise ExpressionError(f"MOVE_TO's target must be a point or a path, not {target!r}")
    if len(target) == 3 and all(isinstance(v, float) for v in target):
        return [(target[0], target[1], target[2])]
    if all(isinstance(p, tuple) and len(p) == 3 for p in target):
        return [(float(p[0]), float(p[1]), float(p[2])) for p in target]
    raise ExpressionError(f"MOVE_TO's target must be a point or a path, not {target!r}")
