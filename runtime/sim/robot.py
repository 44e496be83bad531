"""The Panda of a :class:`~runtime.sim.scene.Scene` as a :class:`runtime.executive.robot.Robot`.

:meth:`SimRobot.act` issues one increment of a primitive of
:data:`~runtime.executive.robot.PRIMITIVES` and steps the physics ``substeps`` times (1/240 s
each); :meth:`SimRobot.readings` reports what seed 003 section 1.1 says the hand senses.

Conventions the executive relies on:

* The hand always points down; only ``ORIENT`` changes its yaw (the twist about the vertical).
  At yaw 0 the fingers close along the global y axis, so an object whose length axis has yaw
  ``theta`` is grasped across its width with hand yaw ``theta`` (mod pi). Yaws are reported in
  (-pi, pi]; ``ORIENT`` turns joint 7 (index 6, the wrist) the way that stays within its limits.
* ``MOVE_TO`` and ``MOVE_HAND`` move the grasp point (between the fingertips) along a straight
  line by inverse kinematics solved from the current joints every tick. The commanded point
  runs ahead of the hand; when it is more than :data:`RESYNC` metres away (the hand is blocked,
  or ``MOVE_LINK`` moved the arm) it starts again from where the hand is.
* ``OPEN_JAWS`` / ``CLOSE_JAWS`` move the jaws' target gap by ``rate * period``; ``CLOSE_JAWS``
  squeezes with at most ``force`` N in all, so the jaws stop on an object.
* Proximity readings are distances, ``math.inf`` when clear: ``between`` from the left pad
  (finger joint 9) across the gap to the other pad; ``ahead`` from the palm, which is
  :data:`PALM_OFFSET` metres above the grasp point, down along the approach, range
  :data:`AHEAD_RANGE`; ``left`` / ``right`` outward from the fingers' outer faces (at yaw 0,
  ``left`` looks toward +y), range :data:`SIDE_RANGE`. The rays mask out the robot's links.
* ``jaw_force`` sums, over the contacts of the fingers with other bodies, the normal force
  along the closing axis (a finger resting on the table top adds nothing); ``wrist_force`` is
  the force the hand (and what it holds) exerts on the arm at the wrist, in the global frame:
  its z is about -9.9 N with empty jaws and drops by 9.81 N per kilogram held.

Example
-------
>>> from runtime.executive.robot import Primitive
>>> from runtime.world import load_world
>>> scene = Scene(load_world("scenarios/worlds/rocks.yaml"))
>>> robot = SimRobot(scene)
>>> robot.act(Primitive("MOVE_HAND", {"direction": (0.0, 0.0, -1.0), "speed": 0.1}))
>>> robot.readings().time == robot.period
True
>>> scene.close()
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from runtime.executive.robot import PRIMITIVES, Primitive, Readings, Vector
from runtime.sim.quiet import pybullet as p
from runtime.sim.scene import (
    ARM_JOINTS,
    FINGER_FORCE,
    FINGER_JOINTS,
    GRASP_LINK,
    MAX_GAP,
    ROBOT_GROUP,
    STEP_HZ,
    WRIST_JOINT,
    Scene,
)

__all__ = ["AHEAD_RANGE", "PALM_OFFSET", "RESYNC", "SIDE_RANGE", "SimRobot"]

#: Distance from the grasp point up to the palm (the hand's face between the fingers), metres.
PALM_OFFSET = 0.038
#: Ranges of the proximity sensors, metres.
AHEAD_RANGE = 0.25
SIDE_RANGE = 0.10
#: How far behind its face each ray starts, inside the (masked) robot: a ray that starts
#: inside an object does not see it, and a gripped object touches the pads.
RAY_BACKSET = 0.004
#: The pads' inner faces sit this far inside the finger joints' positions (measured by rays).
PAD_INSET = 0.001
#: Finger thickness from the pad to the outer face at the grasp point's height (measured).
FINGER_THICKNESS = 0.0187
#: The commanded hand point restarts from the hand when it is farther away than this, metres.
RESYNC = 0.02
#: Joint 7 (index 6) turns the hand about the vertical: +1 rad of joint is -1 rad of yaw.
WRIST_INDEX = 6
_WRIST_SIGN = -1.0
_RAY_MASK = 0xFFFF & ~ROBOT_GROUP
_IK_ITERATIONS = 10


def _wrap(angle: float) -> float:
    """An angle in (-pi, pi].

    >>> round(_wrap(3 * math.pi / 2), 6), _wrap(math.pi)
    (-1.570796, 3.141592653589793)
    """
    wrapped = math.remainder(angle, 2 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


def _along(point: Sequence[float], direction: Sequence[float], distance: float) -> Vector:
    """``point + distance * direction``.

    >>> _along((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), 0.5)
    (1.0, 0.0, 0.5)
    """
    return (
        point[0] + direction[0] * distance,
        point[1] + direction[1] * distance,
        point[2] + direction[2] * distance,
    )


def _down(yaw: float) -> tuple[float, float, float, float]:
    """The hand's orientation pointing down with twist ``yaw`` (fingers close along y at 0)."""
    return p.getQuaternionFromEuler([math.pi, 0.0, yaw])


class SimRobot:
    """The simulated Panda: one primitive increment per :meth:`act`, sensors by :meth:`readings`.

    Parameters
    ----------
    scene : Scene
        The world the arm lives in (its motors, physics and ground truth).
    substeps : int
        Physics steps (1/240 s) per :meth:`act`: ``period = substeps / 240``.

    Attributes
    ----------
    period : float
        Seconds of robot time one :meth:`act` lasts.
    """

    def __init__(self, scene: Scene, substeps: int = 1):
        if substeps < 1:
            raise ValueError(f"substeps must be at least 1, got {substeps}")
        self.scene = scene
        self.substeps = substeps
        self.period = substeps / STEP_HZ
        self._client = scene.client
        self._arm = scene.arm
        self._shoulder = tuple(scene.description.arm.shoulder)
        limits = [
            p.getJointInfo(self._arm, j, physicsClientId=self._client)[8:10]
            for j in (*ARM_JOINTS, *FINGER_JOINTS)
        ]
        # calculateInverseKinematics wants one entry per movable joint (9 for the Panda);
        # with 7 it silently ignores the null-space lists.
        self._lower = [lo for lo, _ in limits]
        self._upper = [hi for _, hi in limits]
        self._ranges = [hi - lo for lo, hi in limits]
        self._setpoint: np.ndarray | None = None
        self._yaw_setpoint: float | None = None

    # ----- sensing --------------------------------------------------------------------------

    def _grasp_frame(self) -> tuple[Vector, tuple[float, ...]]:
        """The grasp point and the hand's rotation matrix (row-major 9-tuple)."""
        state = p.getLinkState(self._arm, GRASP_LINK, physicsClientId=self._client)
        return state[4], p.getMatrixFromQuaternion(state[5])

    def yaw(self) -> float:
        """The hand's twist about the vertical now, radians in (-pi, pi]."""
        _, m = self._grasp_frame()
        return _wrap(math.atan2(m[3], m[0]))

    def readings(self) -> Readings:
        """What the sensors report now (see the module's conventions)."""
        # Plain tuples rather than numpy: a reading per 240 Hz tick must stay cheap.
        grasp, m = self._grasp_frame()
        states = p.getJointStates(
            self._arm, [*ARM_JOINTS, *FINGER_JOINTS], physicsClientId=self._client
        )
        left_q, right_q = states[7][0], states[8][0]
        jaw = (m[1], m[4], m[7])
        return Readings(
            time=self.scene.time,
            hand=tuple(grasp),
            yaw=_wrap(math.atan2(m[3], m[0])),
            joints=tuple(s[0] for s in states[:7]),
            joint_speeds=tuple(s[1] for s in states[:7]),
            proximity=self._proximity(grasp, jaw, (m[2], m[5], m[8]), left_q, right_q),
            jaw_gap=left_q + right_q,
            jaw_force=self._jaw_force(jaw),
            wrist_force=self._wrist_force(),
            extension=math.dist(grasp, self._shoulder),
        )

    def _proximity(
        self, grasp: Vector, jaw: Vector, approach: Vector, left_q: float, right_q: float
    ) -> Mapping[str, float]:
        """The four ray sensors; finger joint 9 opens along +jaw, the hand looks along approach."""
        pad9 = _along(grasp, jaw, left_q - PAD_INSET)
        pad10 = _along(grasp, jaw, PAD_INSET - right_q)
        down = approach
        back = (-jaw[0], -jaw[1], -jaw[2])
        # (start, unit direction, range), the start on the sensor's face.
        rays = (
            ("between", pad9, back, max(left_q + right_q - 2 * PAD_INSET, 0.0)),
            ("ahead", _along(grasp, down, -PALM_OFFSET), down, AHEAD_RANGE),
            ("left", _along(pad10, back, FINGER_THICKNESS), back, SIDE_RANGE),
            ("right", _along(pad9, jaw, FINGER_THICKNESS), jaw, SIDE_RANGE),
        )
        # Each ray starts RAY_BACKSET behind its face, inside the (masked) robot.
        starts = [_along(start, way, -RAY_BACKSET) for _, start, way, _ in rays]
        ends = [_along(start, way, reach) for _, start, way, reach in rays]
        hits = p.rayTestBatch(
            starts, ends, collisionFilterMask=_RAY_MASK, physicsClientId=self._client
        )
        readings = {}
        for (name, _, _, reach), hit in zip(rays, hits, strict=True):
            distance = hit[2] * (reach + RAY_BACKSET) - RAY_BACKSET
            readings[name] = max(0.0, distance) if hit[0] >= 0 and distance < reach else math.inf
        return readings

    def _jaw_force(self, jaw: Vector) -> float:
        """Normal contact forces on the fingers along the closing axis, N."""
        total = 0.0
        for finger in FINGER_JOINTS:
            for contact in p.getContactPoints(
                bodyA=self._arm, linkIndexA=finger, physicsClientId=self._client
            ):
                if contact[2] != self._arm:
                    normal = contact[7]
                    along = normal[0] * jaw[0] + normal[1] * jaw[1] + normal[2] * jaw[2]
                    total += contact[9] * abs(along)
        return total

    def _wrist_force(self) -> Vector:
        """The force the hand exerts on the arm at the wrist, global frame, N."""
        # The sensor gives the arm's force on the hand in the child link's frame; rotate it
        # to the global frame and reverse it.
        fx, fy, fz = p.getJointState(self._arm, WRIST_JOINT, physicsClientId=self._client)[2][:3]
        m = p.getMatrixFromQuaternion(
            p.getLinkState(self._arm, WRIST_JOINT, physicsClientId=self._client)[5]
        )
        return (
            -(m[0] * fx + m[1] * fy + m[2] * fz),
            -(m[3] * fx + m[4] * fy + m[5] * fz),
            -(m[6] * fx + m[7] * fy + m[8] * fz),
        )

    # ----- acting ---------------------------------------------------------------------------

    def act(self, primitive: Primitive) -> None:
        """Issue one increment of ``primitive``, then step the physics ``substeps`` times.

        Raises
        ------
        ValueError
            For an unknown primitive name or a missing parameter (both named).
        """
        params = _checked(primitive)
        name = primitive.name
        if name == "MOVE_TO":
            self._move_toward(_vector(params["target"], "target"), _number(params, "speed"))
        elif name == "MOVE_HAND":
            direction = np.asarray(_vector(params["direction"], "direction"))
            norm = float(np.linalg.norm(direction))
            if norm == 0.0:
                raise ValueError("MOVE_HAND direction must not be the zero vector")
            base = self._base_point()
            step = _number(params, "speed") * self.period
            self._reach(base + direction / norm * step)
        elif name == "ORIENT":
            self._orient(float(_number(params, "yaw")), _number(params, "rate"))
        elif name == "OPEN_JAWS":
            gap = self.scene.gap_target + abs(_number(params, "rate")) * self.period
            self.scene.command_jaws(min(gap, MAX_GAP), 2 * FINGER_FORCE)
        elif name == "CLOSE_JAWS":
            gap = self.scene.gap_target - abs(_number(params, "rate")) * self.period
            self.scene.command_jaws(max(gap, 0.0), abs(_number(params, "force")))
        elif name == "MOVE_LINK":
            self._move_link(params["joint"], _number(params, "rate"))
        self.scene.step(self.substeps)

    def _base_point(self) -> np.ndarray:
        hand, _ = self._grasp_frame()
        if self._setpoint is None or math.dist(self._setpoint, hand) > RESYNC:
            self._setpoint = np.asarray(hand, dtype=float)
        return self._setpoint

    def _base_yaw(self) -> float:
        actual = self.yaw()
        if self._yaw_setpoint is None or abs(_wrap(self._yaw_setpoint - actual)) > 0.1:
            self._yaw_setpoint = actual
        return self._yaw_setpoint

    def _move_toward(self, target: Vector, speed: float) -> None:
        base = self._base_point()
        delta = np.asarray(target, dtype=float) - base
        distance = float(np.linalg.norm(delta))
        step = abs(speed) * self.period
        goal = (
            np.asarray(target, dtype=float) if distance <= step else base + delta / distance * step
        )
        self._reach(goal)

    def _reach(self, point: np.ndarray) -> None:
        """Solve the IK for the grasp point at ``point`` (hand down, yaw kept) and command it."""
        yaw = self._base_yaw()
        current = [
            s[0]
            for s in p.getJointStates(
                self._arm, [*ARM_JOINTS, *FINGER_JOINTS], physicsClientId=self._client
            )
        ]
        solution = p.calculateInverseKinematics(
            self._arm,
            GRASP_LINK,
            list(point),
            _down(yaw),
            lowerLimits=self._lower,
            upperLimits=self._upper,
            jointRanges=self._ranges,
            restPoses=current,
            maxNumIterations=_IK_ITERATIONS,
            physicsClientId=self._client,
        )
        self.scene.command_arm(solution[:7])
        self._setpoint = np.asarray(point, dtype=float)

    def _orient(self, yaw: float, rate: float) -> None:
        base = self._base_yaw()
        step = abs(rate) * self.period
        wrist = self.scene.arm_targets[WRIST_INDEX]
        low, high = self._lower[WRIST_INDEX], self._upper[WRIST_INDEX]
        # Of the turns that reach yaw (mod 2 pi), take the shortest the wrist's limits allow.
        turns = [_wrap(yaw - base) + k * 2 * math.pi for k in (-1, 0, 1)]
        allowed = [t for t in turns if low <= wrist + _WRIST_SIGN * t <= high]
        turn = min(allowed or turns, key=abs)
        turn = max(-step, min(step, turn))
        targets = list(self.scene.arm_targets)
        targets[WRIST_INDEX] = min(max(wrist + _WRIST_SIGN * turn, low), high)
        self.scene.command_arm(targets)
        self._yaw_setpoint = _wrap(base + turn)

    def _move_link(self, joint: object, rate: float) -> None:
        if not isinstance(joint, int) or isinstance(joint, bool) or not 0 <= joint < 7:
            raise ValueError(f"MOVE_LINK joint must be an arm joint 0..6, got {joint!r}")
        targets = list(self.scene.arm_targets)
        targets[joint] = min(
            max(targets[joint] + rate * self.period, self._lower[joint]), self._upper[joint]
        )
        self.scene.command_arm(targets)
        self._setpoint = None
        self._yaw_setpoint = None


def _checked(primitive: Primitive) -> Mapping[str, object]:
    """The primitive's parameters, after checking its name and that none is missing."""
    if primitive.name not in PRIMITIVES:
        raise ValueError(
            f"unknown primitive {primitive.name!r} (known: {', '.join(sorted(PRIMITIVES))})"
        )
    missing = [name for name in PRIMITIVES[primitive.name] if name not in primitive.params]
    if missing:
        raise ValueError(f"primitive {primitive.name} is missing {', '.join(missing)}")
    return primitive.params


def _number(params: Mapping[str, object], name: str) -> float:
    value = params[name]
    if not isinstance(value, int | float) or isinstance(value, bool) or not math.isfinite(value):
        raise ValueError(f"parameter {name} must be a finite number, got {value!r}")
    return float(value)


def _vector(value: object, name: str) -> Vector:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        array = None
    if array is None or array.shape != (3,) or not np.all(np.isfinite(array)):
        raise ValueError(f"parameter {name} must be three finite numbers, got {value!r}")
    return (float(array[0]), float(array[1]), float(array[2]))
