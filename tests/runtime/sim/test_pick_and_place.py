"""runtime.sim: a scripted pick and place with the SimRobot alone (loops over readings, no
executive) puts Rock #12 on the shelf from three random placements of the default world. The
parameter values here (speeds, rates, force, heights) are the ones the skeleton plans use."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pybullet")

from runtime.executive.robot import Primitive  # noqa: E402
from runtime.sim.robot import PALM_OFFSET, SimRobot  # noqa: E402
from runtime.sim.scene import Scene  # noqa: E402
from runtime.world import load_world  # noqa: E402

WORLD = Path(__file__).resolve().parents[3] / "scenarios" / "worlds" / "rocks.yaml"
#: Placements (seeds of randomized) and the grasp's turn from across the width. Seed 1 puts
#: the 8 cm tall heavy block 13 cm from Rock #12 along its width: the Panda's hand, 21 cm long
#: along the jaws, lands on the block before the fingers reach the rock when it grasps across
#: the width; turned a quarter, across the length (6 cm: the jaws open 8), it succeeds.
CASES = ((0, 0.0), (2, 0.0), (5, 0.0), (1, math.pi / 2))
CARRY_CLEARANCE = 0.15  # carry height above the destination's top
ABOVE_SPEED, APPROACH_SPEED, LIFT_SPEED, PLACE_SPEED = 0.3, 0.15, 0.15, 0.1
ORIENT_RATE = 1.5
JAW_RATE, CLOSE_RATE, GRIP_FORCE, GRIPPED = 0.1, 0.05, 20.0, 5.0
FINGER_CLEARANCE = 0.015  # lowest grasp point above the surface (fingertips 7 mm below it)
PALM_CLEARANCE = 0.005  # the palm stays this far above the object's top
RELEASE_HEIGHT = 0.01  # the object's bottom above the destination when the jaws open


def run(robot, name, until, limit=2400, **params):
    for _ in range(limit):
        readings = robot.readings()
        if until(readings):
            return readings
        robot.act(Primitive(name, params))
    raise AssertionError(f"{name} {params} did not finish: {robot.readings()}")


def near(target, tolerance=0.003):
    return lambda r: math.dist(r.hand, target) < tolerance


def move_to(robot, target, speed):
    return run(robot, "MOVE_TO", near(target), target=target, speed=speed)


def pick_and_place(scene, robot, obj, dest, turn=0.0):
    """Put ``obj`` on ``dest`` by loops over readings; ``turn``: the grasp's yaw from across
    the width (pi / 2: across the length)."""
    spec = scene.description.objects[obj]
    surface = scene.description.surfaces[spec.on]
    shelf = scene.description.surfaces[dest]
    (x, y, z), yaw = scene.truth(obj)
    carry = shelf.top + CARRY_CLEARANCE
    move_to(robot, (x, y, carry), ABOVE_SPEED)
    grip_yaw = math.remainder(yaw + turn, math.pi)  # the hand is symmetric
    run(
        robot,
        "ORIENT",
        lambda r: abs(math.remainder(r.yaw - grip_yaw, 2 * math.pi)) < 0.01,
        yaw=grip_yaw,
        rate=ORIENT_RATE,
    )
    run(robot, "OPEN_JAWS", lambda r: r.jaw_gap > 0.075, rate=JAW_RATE)
    # Grip at the box's centre, but high enough that the palm clears a tall object's top.
    top = z + spec.height / 2
    grip = max(z, top - PALM_OFFSET + PALM_CLEARANCE, surface.top + FINGER_CLEARANCE)
    move_to(robot, (x, y, grip), APPROACH_SPEED)
    assert robot.readings().sees("between")
    run(robot, "CLOSE_JAWS", lambda r: r.jaw_force > GRIPPED, rate=CLOSE_RATE, force=GRIP_FORCE)
    move_to(robot, (x, y, carry), LIFT_SPEED)
    over = (shelf.center[0], shelf.center[1], carry)
    r = move_to(robot, over, ABOVE_SPEED)
    assert r.sees("between", within=0.002) and r.jaw_force > GRIPPED
    grip_depth = r.hand[2] - scene.truth(obj)[0][2]  # grasp point above the object's centre
    down = (over[0], over[1], shelf.top + spec.height / 2 + grip_depth + RELEASE_HEIGHT)
    move_to(robot, down, PLACE_SPEED)
    run(robot, "OPEN_JAWS", lambda r: r.jaw_gap > 0.075, rate=JAW_RATE)
    r = move_to(robot, over, LIFT_SPEED)
    assert not r.sees("between") and r.jaw_force == 0.0
    for _ in range(120):
        robot.act(Primitive("WAIT"))


@pytest.mark.parametrize(("seed", "turn"), CASES)
def test_rock_12_ends_on_the_shelf(seed, turn):
    world = load_world(WORLD).randomized(np.random.default_rng(seed))
    scene = Scene(world)
    try:
        start = scene.truth("Rock #12")[0]
        assert start[:2] == pytest.approx(world.objects["Rock #12"].true_location[:2])
        pick_and_place(scene, SimRobot(scene), "Rock #12", "shelf", turn)
        (x, y, z), _ = scene.truth("Rock #12")
        shelf = world.surfaces["shelf"]
        (low_x, low_y), (high_x, high_y) = shelf.top_low, shelf.top_high
        assert low_x < x < high_x and low_y < y < high_y
        assert z == pytest.approx(shelf.top + 0.045 / 2, abs=0.002)  # resting flat on the board
        others = [name for name in world.objects if name != "Rock #12"]
        for name in others:  # nothing else was disturbed
            assert scene.truth(name)[0] == pytest.approx(
                world.objects[name].true_location, abs=0.01
            )
    finally:
        scene.close()


@pytest.mark.parametrize(("obj", "dest"), [("big bar", "vehicle"), ("cup", "shelf")])
def test_the_big_bar_and_the_standing_cup_are_placed_too(obj, dest):
    world = load_world(WORLD)
    scene = Scene(world)
    try:
        pick_and_place(scene, SimRobot(scene), obj, dest)
        (x, y, z), _ = scene.truth(obj)
        top = world.surfaces[dest]
        assert abs(x - top.center[0]) < 0.01 and abs(y - top.center[1]) < 0.01
        assert z == pytest.approx(top.top + world.objects[obj].height / 2, abs=0.002)
    finally:
        scene.close()
