"""The pybullet manipulation world: the ground truth the robot senses (issue 12, item 6).

A :class:`Scene` builds one world description (:func:`runtime.world.load_world`) in its own
physics client: a floor, the surfaces as static boxes (the table, the shelf as a board on four
legs standing on what is beneath it, the vehicle as a plain box), every object as a box body of
its enclosing box, mass and colour, and the Franka Panda fixed at the arm's base. It owns the
arm's motors (the targets :mod:`runtime.sim.robot` sets are kept here, so that
:meth:`Scene.save` / :meth:`Scene.restore` can send them again: pybullet does not save them)
and the fault injection of ``--drop-at-step``, :meth:`Scene.knock_held_object`.

Conventions: z up, gravity -9.81, 240 physics steps per second, deterministic contact pairs
(a run after :meth:`Scene.restore` repeats bit for bit). An object's body frame is its box:
for a ``lying`` object x is the length axis, y the width, z the depth; for a ``standing`` one z
is the length axis, x the width. :meth:`Scene.truth` reports the box centre and the heading of
the body's x axis.

Example
-------
>>> from runtime.world import load_world
>>> scene = Scene(load_world("scenarios/worlds/rocks.yaml"))
>>> position, yaw = scene.truth("Rock #12")
>>> bool(position[2] > 0.625)
True
>>> scene.close()
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from compiler.errors import PomdpcError
from runtime.executive.robot import Vector
from runtime.sim.quiet import pybullet as p
from runtime.sim.quiet import pybullet_data, quiet
from runtime.world import ObjectSpec, SurfaceSpec, WorldDescription
from runtime.world.geometry import box_halves

__all__ = [
    "ARM_JOINTS",
    "FINGER_JOINTS",
    "GRASP_LINK",
    "HAND_LINK",
    "HOME_JOINTS",
    "MAX_GAP",
    "ROBOT_GROUP",
    "STEP_HZ",
    "Scene",
    "Snapshot",
]

#: Physics steps per simulated second.
STEP_HZ = 240
#: The Panda's seven arm joints, its two finger joints (each opens 0 to 0.04 m), the hand link
#: (the wrist's force sensor sits on the joint into it) and the grasp point between the
#: fingertips (link 11, ``panda_grasptarget``).
ARM_JOINTS = (0, 1, 2, 3, 4, 5, 6)
FINGER_JOINTS = (9, 10)
WRIST_JOINT = 7
HAND_LINK = 8
GRASP_LINK = 11
MAX_GAP = 0.08
#: Motor force limits of the arm joints, N m (the URDF's), and of each finger when opening, N.
ARM_FORCES = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)
FINGER_FORCE = 20.0
#: Joints of the start pose: the hand points down at yaw 0, 0.49 m above the table top.
HOME_JOINTS = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
#: Collision group of the robot's links; the proximity rays mask it out so they never
#: report the robot itself. Collisions are unchanged: every mask keeps this bit.
ROBOT_GROUP = 0x40
#: Friction of objects and fingers: 1.0 holds a 0.25 kg rock at 5 N of grip (0.3 let it slip).
FRICTION = 1.0
SPINNING_FRICTION = 0.002
LEG_SIDE = 0.02
#: Where knock_held_object drops the object: this far sideways from the hand (metres), from
#: this high above the surface there, trying this many random directions for a free spot.
DROP_REACH = (0.03, 0.08)
DROP_HEIGHT = 0.02
DROP_TRIES = 24

_COLORS = {
    "grey": (0.5, 0.5, 0.5, 1.0),
    "gray": (0.5, 0.5, 0.5, 1.0),
    "dark grey": (0.3, 0.3, 0.3, 1.0),
    "black": (0.1, 0.1, 0.1, 1.0),
    "white": (0.95, 0.95, 0.95, 1.0),
    "red": (0.8, 0.1, 0.1, 1.0),
    "green": (0.1, 0.6, 0.2, 1.0),
    "blue": (0.15, 0.3, 0.8, 1.0),
    "yellow": (0.9, 0.8, 0.1, 1.0),
    "orange": (0.95, 0.5, 0.1, 1.0),
    "brown": (0.5, 0.3, 0.15, 1.0),
    "silver": (0.75, 0.75, 0.78, 1.0),
}
_DEFAULT_COLOR = (0.6, 0.55, 0.5, 1.0)
_SURFACE_COLORS = {
    "table": (0.55, 0.4, 0.25, 1.0),
    "shelf": (0.8, 0.65, 0.45, 1.0),
    "vehicle": (0.3, 0.4, 0.6, 1.0),
}


@dataclass(frozen=True)
class Snapshot:
    """A saved moment of a scene: the pybullet state and the motor targets it does not keep."""

    state: int
    arm_targets: tuple[float, ...]
    gap_target: float
    jaw_force_limit: float
    steps: int


def _check_display() -> None:
    """Refuse ``gui`` without a display: pybullet's GUI would end the process (exit 1)."""
    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        raise PomdpcError(
            "--gui needs a display, and DISPLAY is not set",
            hint="run without --gui, or under xvfb-run",
        )


def _covers(spec: SurfaceSpec, x: float, y: float) -> bool:
    """Whether point (x, y) lies over a surface's top face."""
    return (
        abs(x - spec.center[0]) <= spec.size[0] / 2 and abs(y - spec.center[1]) <= spec.size[1] / 2
    )


class Scene:
    """One world description built in its own pybullet client (the ground truth).

    Parameters
    ----------
    description : WorldDescription
        The world to build (surfaces, objects, the arm's base).
    gui : bool
        Open pybullet's window (``p.GUI``) instead of running headless (``p.DIRECT``).

    Raises
    ------
    PomdpcError
        When ``gui`` is asked for on Linux without a display.

    Attributes
    ----------
    client : int
        The physics client id every call passes.
    arm : int
        The Panda's body id.
    steps : int
        Physics steps taken since the scene was built (restored by :meth:`restore`).
    """

    def __init__(self, description: WorldDescription, gui: bool = False):
        if gui:
            _check_display()
        self.description = description
        with quiet():
            self.client = p.connect(p.GUI if gui else p.DIRECT)
            p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
            p.setGravity(0, 0, -9.81, physicsClientId=self.client)
            p.setTimeStep(1.0 / STEP_HZ, physicsClientId=self.client)
            p.setPhysicsEngineParameter(
                deterministicOverlappingPairs=1, physicsClientId=self.client
            )
            self.floor = p.loadURDF("plane.urdf", physicsClientId=self.client)
            self._surfaces = {
                name: self._build_surface(spec) for name, spec in description.surfaces.items()
            }
            self._objects = {
                name: self._build_object(spec) for name, spec in description.objects.items()
            }
            self.arm = p.loadURDF(
                "franka_panda/panda.urdf",
                list(description.arm.base),
                useFixedBase=True,
                physicsClientId=self.client,
            )
        self._names = {body: name for name, body in self._objects.items()}
        self.steps = 0
        self._prepare_arm()
        self.arm_targets: tuple[float, ...] = HOME_JOINTS
        self.gap_target = MAX_GAP
        self.jaw_force_limit = 2 * FINGER_FORCE
        self._send_targets()

    # ----- building -------------------------------------------------------------------------

    def _box(self, center: Sequence[float], half: Sequence[float], mass: float, color, yaw=0.0):
        shape = p.createCollisionShape(
            p.GEOM_BOX, halfExtents=list(half), physicsClientId=self.client
        )
        visual = p.createVisualShape(
            p.GEOM_BOX, halfExtents=list(half), rgbaColor=list(color), physicsClientId=self.client
        )
        return p.createMultiBody(
            baseMass=mass,
            baseCollisionShapeIndex=shape,
            baseVisualShapeIndex=visual,
            basePosition=list(center),
            baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]),
            physicsClientId=self.client,
        )

    def _build_surface(self, spec: SurfaceSpec) -> int:
        color = _SURFACE_COLORS.get(spec.kind, _DEFAULT_COLOR)
        half = [s / 2 for s in spec.size]
        board = self._box(spec.center, half, 0.0, color)
        if spec.kind == "shelf":
            # The board stands on four legs reaching down to what is beneath it.
            bottom = spec.center[2] - half[2]
            floor = self.surface_below(spec.center[0], spec.center[1], bottom, exclude=spec.name)
            height = bottom - floor
            if height > 0:
                for sx in (-1, 1):
                    for sy in (-1, 1):
                        leg = (
                            spec.center[0] + sx * (half[0] - LEG_SIDE / 2),
                            spec.center[1] + sy * (half[1] - LEG_SIDE / 2),
                            floor + height / 2,
                        )
                        self._box(leg, (LEG_SIDE / 2, LEG_SIDE / 2, height / 2), 0.0, color)
        p.changeDynamics(board, -1, lateralFriction=FRICTION, physicsClientId=self.client)
        return board

    def _build_object(self, spec: ObjectSpec) -> int:
        color = _COLORS.get((spec.color or "").lower(), _DEFAULT_COLOR)
        body = self._box(
            spec.true_location, box_halves(spec.size, spec.pose), spec.weight, color, spec.yaw
        )
        p.changeDynamics(
            body,
            -1,
            lateralFriction=FRICTION,
            spinningFriction=SPINNING_FRICTION,
            physicsClientId=self.client,
        )
        return body

    def _prepare_arm(self) -> None:
        for joint, q in zip(ARM_JOINTS, HOME_JOINTS, strict=True):
            p.resetJointState(self.arm, joint, q, physicsClientId=self.client)
        for joint in FINGER_JOINTS:
            p.resetJointState(self.arm, joint, MAX_GAP / 2, physicsClientId=self.client)
            p.changeDynamics(self.arm, joint, lateralFriction=FRICTION, physicsClientId=self.client)
        p.enableJointForceTorqueSensor(self.arm, WRIST_JOINT, True, physicsClientId=self.client)
        for link in range(-1, p.getNumJoints(self.arm, physicsClientId=self.client)):
            p.setCollisionFilterGroupMask(
                self.arm, link, ROBOT_GROUP, -1, physicsClientId=self.client
            )

    # ----- motors and time ------------------------------------------------------------------

    def _send_targets(self) -> None:
        self._send_arm()
        self._send_jaws()

    def _send_arm(self) -> None:
        p.setJointMotorControlArray(
            self.arm,
            ARM_JOINTS,
            p.POSITION_CONTROL,
            targetPositions=list(self.arm_targets),
            forces=list(ARM_FORCES),
            physicsClientId=self.client,
        )

    def _send_jaws(self) -> None:
        p.setJointMotorControlArray(
            self.arm,
            FINGER_JOINTS,
            p.POSITION_CONTROL,
            targetPositions=[self.gap_target / 2] * 2,
            forces=[self.jaw_force_limit / 2] * 2,
            physicsClientId=self.client,
        )

    def command_arm(self, targets: Sequence[float]) -> None:
        """Set the position targets of the seven arm joints (radians)."""
        self.arm_targets = tuple(float(q) for q in targets)
        self._send_arm()

    def command_jaws(self, gap: float, force: float) -> None:
        """Drive the jaws toward ``gap`` metres apart, squeezing with at most ``force`` N.

        Each finger's motor gets half of ``force``: the two contact forces on a gripped
        object then sum to about ``force`` (what :attr:`Readings.jaw_force` reports).
        """
        self.gap_target = min(max(float(gap), 0.0), MAX_GAP)
        self.jaw_force_limit = float(force)
        self._send_jaws()

    def step(self, count: int = 1) -> None:
        """Advance the physics ``count`` steps of 1/240 s."""
        for _ in range(count):
            p.stepSimulation(physicsClientId=self.client)
        self.steps += count

    @property
    def time(self) -> float:
        """Simulated seconds since the scene was built."""
        return self.steps / STEP_HZ

    def save(self) -> Snapshot:
        """Remember this moment (bodies, joints, contacts, motor targets, time)."""
        state = p.saveState(physicsClientId=self.client)
        return Snapshot(state, self.arm_targets, self.gap_target, self.jaw_force_limit, self.steps)

    def restore(self, snapshot: Snapshot) -> None:
        """Go back to a :meth:`save`-d moment and send its motor targets again."""
        p.restoreState(stateId=snapshot.state, physicsClientId=self.client)
        self.arm_targets = snapshot.arm_targets
        self.gap_target = snapshot.gap_target
        self.jaw_force_limit = snapshot.jaw_force_limit
        self.steps = snapshot.steps
        self._send_targets()

    def forget(self, snapshot: Snapshot) -> None:
        """Free a :meth:`save`-d moment no longer needed (restoring it afterwards fails)."""
        p.removeState(snapshot.state, physicsClientId=self.client)

    def close(self) -> None:
        """Disconnect the physics client."""
        if p.isConnected(physicsClientId=self.client):
            p.disconnect(physicsClientId=self.client)

    # ----- ground truth ---------------------------------------------------------------------

    def objects(self) -> list[str]:
        """Names of the objects, in the description's order."""
        return list(self._objects)

    def body(self, obj: str) -> int:
        """The pybullet body id of object (or surface) ``obj``."""
        if obj in self._objects:
            return self._objects[obj]
        if obj in self._surfaces:
            return self._surfaces[obj]
        raise KeyError(f"no object or surface {obj!r} in world {self.description.name!r}")

    def name_of(self, body: int) -> str | None:
        """The object a body id belongs to, None for surfaces, the floor and the arm."""
        return self._names.get(body)

    def truth(self, obj: str) -> tuple[Vector, float]:
        """Where object ``obj`` really is: its box centre and the heading of its x axis."""
        position, orientation = p.getBasePositionAndOrientation(
            self.body(obj), physicsClientId=self.client
        )
        matrix = p.getMatrixFromQuaternion(orientation)
        yaw = math.atan2(matrix[3], matrix[0])
        return (float(position[0]), float(position[1]), float(position[2])), yaw

    def rests_on(self, obj: str, surface: str, tolerance: float = 0.01) -> bool:
        """Whether ``obj`` truly lies on ``surface``'s top: its centre over the top, its
        bottom on it within ``tolerance`` metres (the judge of a task, not the belief)."""
        spec = self.description.surfaces[surface]
        depth = self.description.objects[obj].depth
        (x, y, z), _ = self.truth(obj)
        (x0, y0), (x1, y1) = spec.top_low, spec.top_high
        return x0 <= x <= x1 and y0 <= y <= y1 and abs(z - (spec.top + depth / 2)) < tolerance

    def surface_below(self, x: float, y: float, z: float, exclude: str | None = None) -> float:
        """Height of the highest surface top under (x, y) below height ``z`` (0 for the floor)."""
        tops = [
            spec.top
            for name, spec in self.description.surfaces.items()
            if name != exclude and _covers(spec, x, y) and spec.top <= z + 1e-9
        ]
        return max(tops, default=0.0)

    def grasp_point(self) -> Vector:
        """Global position of the grasp point between the fingertips (link 11)."""
        state = p.getLinkState(self.arm, GRASP_LINK, physicsClientId=self.client)
        return tuple(float(v) for v in state[4])

    def touching(self, obj: str) -> tuple[bool, bool]:
        """Whether each finger (left, right) touches object ``obj``."""
        return tuple(
            bool(
                p.getContactPoints(
                    self.arm, self.body(obj), linkIndexA=finger, physicsClientId=self.client
                )
            )
            for finger in FINGER_JOINTS
        )

    def held_object(self) -> str | None:
        """The object between the jaws touching both fingers, None if there is none."""
        for name in self._objects:
            if all(self.touching(name)):
                return name
        return None

    # ----- fault injection ------------------------------------------------------------------

    def knock_held_object(self, rng: np.random.Generator) -> str | None:
        """Knock the held object out of the jaws; it falls beside the hand (``--drop-at-step``).

        The object leaves the jaws at once and is dropped, at rest and upright with its yaw,
        from 2 cm above the surface beneath the hand, 3 to 8 cm sideways from the hand in a
        direction drawn from ``rng`` (a direction whose spot overlaps nothing is preferred).

        Parameters
        ----------
        rng : numpy.random.Generator
            Chooses the direction and the distance.

        Returns
        -------
        str or None
            The object knocked out, None when the jaws held nothing.
        """
        obj = self.held_object()
        if obj is None:
            return None
        body = self.body(obj)
        spec = self.description.objects[obj]
        half_height = box_halves(spec.size, spec.pose)[2]
        _, yaw = self.truth(obj)
        hand = self.grasp_point()
        beneath = self.surface_below(hand[0], hand[1], hand[2])
        # The first free spot over the surface beneath the hand; failing that, the first free
        # spot anywhere; failing that, the last one tried.
        fallback = None
        for _ in range(DROP_TRIES):
            angle = rng.uniform(0.0, 2 * math.pi)
            reach = rng.uniform(*DROP_REACH)
            x, y = hand[0] + reach * math.cos(angle), hand[1] + reach * math.sin(angle)
            below = self.surface_below(x, y, hand[2])
            spot = (x, y, below + half_height + DROP_HEIGHT)
            self._place(body, spot, yaw)
            if self._overlaps(body):
                continue
            if below == beneath:
                fallback = None
                break
            fallback = fallback or spot
        if fallback is not None:
            self._place(body, fallback, yaw)
        return obj

    def _place(self, body: int, position: Vector, yaw: float) -> None:
        p.resetBasePositionAndOrientation(
            body,
            list(position),
            p.getQuaternionFromEuler([0, 0, yaw]),
            physicsClientId=self.client,
        )
        p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def _overlaps(self, body: int) -> bool:
        """Whether ``body`` interpenetrates or touches any other body where it is now."""
        p.performCollisionDetection(physicsClientId=self.client)
        for other in range(p.getNumBodies(physicsClientId=self.client)):
            other_id = p.getBodyUniqueId(other, physicsClientId=self.client)
            if other_id == body:
                continue
            if p.getClosestPoints(body, other_id, 0.002, physicsClientId=self.client):
                return True
        return False
