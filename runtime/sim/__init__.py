"""The pybullet manipulation world of seed 003 (issue 12, item 6): the ground truth.

:class:`Scene` builds a world description (:func:`runtime.world.load_world`) in its own
physics client: the table, shelf and vehicle, the objects as boxes of their size, weight and
colour, and the Franka Panda. :class:`SimRobot` drives that Panda as a
:class:`runtime.executive.robot.Robot`: one increment of a primitive per tick, and the
readings of seed 003 section 1.1 (hand, twist, joints, four proximity rays, jaw gap and force,
wrist force). :func:`quiet` keeps pybullet's C output off standard output.

Example
-------
>>> from runtime.world import load_world
>>> scene = Scene(load_world("scenarios/worlds/one_rock.yaml"))
>>> robot = SimRobot(scene, substeps=4)
>>> robot.period
0.016666666666666666
>>> scene.close()
"""

from runtime.sim.quiet import quiet
from runtime.sim.robot import SimRobot
from runtime.sim.scene import Scene, Snapshot

__all__ = ["Scene", "SimRobot", "Snapshot", "quiet"]
