"""runtime.sim: the Panda's readings and primitives in the default world (one scene, restored
between tests): MOVE_TO converges to 5 mm with the hand down, ORIENT twists about the vertical
with the fingers closing across the yaw, the four proximity rays see what they should and never
the robot, jaw and wrist forces of a held rock, the --drop-at-step knock, determinism after a
restore, and located errors for bad primitives."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

pybullet = pytest.importorskip("pybullet")

from compiler.errors import PomdpcError  # noqa: E402
from runtime.executive.robot import Primitive  # noqa: E402
from runtime.sim.robot import FINGER_THICKNESS, PAD_INSET, PALM_OFFSET, SimRobot  # noqa: E402
from runtime.sim.scene import FINGER_JOINTS, GRASP_LINK, Scene  # noqa: E402
from runtime.world import load_world  # noqa: E402

WORLD = Path(__file__).resolve().parents[3] / "scenarios" / "worlds" / "rocks.yaml"
TABLE_TOP = 0.625


@pytest.fixture(scope="module")
def built():
    scene = Scene(load_world(WORLD))
    robot = SimRobot(scene)
    start = scene.save()
    yield scene, robot, start
    scene.close()


@pytest.fixture()
def sim(built):
    scene, robot, start = built
    scene.restore(start)
    return scene, SimRobot(scene)


def run(robot, name, until, limit=2400, **params):
    """Act ``name`` until ``until(readings)`` holds; the readings then. Fails past ``limit``."""
    for _ in range(limit):
        readings = robot.readings()
        if until(readings):
            return readings
        robot.act(Primitive(name, params))
    raise AssertionError(f"{name} {params} did not finish: {robot.readings()}")


def near(target, tolerance=0.003):
    return lambda r: math.dist(r.hand, target) < tolerance


def turned(yaw, tolerance=0.005):
    return lambda r: abs(math.remainder(r.yaw - yaw, 2 * math.pi)) < tolerance


def grasp(scene, robot, obj):
    """Hold ``obj`` 0.86 m up (above it, twist to its yaw, descend, close to 5 N, lift)."""
    (x, y, z), yaw = scene.truth(obj)
    run(robot, "MOVE_TO", near((x, y, 0.86)), target=(x, y, 0.86), speed=0.3)
    grip_yaw = math.remainder(yaw, math.pi)
    run(robot, "ORIENT", turned(grip_yaw), yaw=grip_yaw, rate=1.5)
    run(robot, "MOVE_TO", near((x, y, z)), target=(x, y, z), speed=0.15)
    run(robot, "CLOSE_JAWS", lambda r: r.jaw_force > 5.0, rate=0.05, force=20.0)
    run(robot, "MOVE_TO", near((x, y, 0.86)), target=(x, y, 0.86), speed=0.15)
    for _ in range(240):
        robot.act(Primitive("WAIT"))


def hand_axes(scene):
    orientation = pybullet.getLinkState(scene.arm, GRASP_LINK, physicsClientId=scene.client)[5]
    return np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)


def test_start_readings(sim):
    scene, robot = sim
    r = robot.readings()
    assert r.time == 0.0 and len(r.joints) == len(r.joint_speeds) == 7
    assert r.jaw_gap == pytest.approx(0.08, abs=1e-4) and r.jaw_force == 0.0
    assert r.proximity["between"] == math.inf
    assert r.extension == pytest.approx(math.dist(r.hand, (0.0, 0.0, 0.958)))
    assert hand_axes(scene)[:, 2] == pytest.approx([0, 0, -1], abs=1e-3)  # pointing down


def test_move_to_converges_within_5_mm_with_the_hand_down(sim):
    scene, robot = sim
    target = (0.5, 0.1, 0.8)
    speed = 0.2
    ticks = int(math.dist(robot.readings().hand, target) / speed / robot.period) + 240
    for _ in range(ticks):
        robot.act(Primitive("MOVE_TO", {"target": target, "speed": speed}))
    r = robot.readings()
    assert math.dist(r.hand, target) < 0.005
    assert abs(r.yaw) < 0.01
    assert hand_axes(scene)[:, 2] == pytest.approx([0, 0, -1], abs=0.01)
    assert r.time == pytest.approx(ticks / 240)


def test_move_to_keeps_to_its_speed(sim):
    _, robot = sim
    start = robot.readings().hand
    target = (start[0], start[1], start[2] - 0.2)
    for _ in range(120):  # 0.5 s at 0.1 m/s: 5 cm at most
        robot.act(Primitive("MOVE_TO", {"target": target, "speed": 0.1}))
    moved = math.dist(robot.readings().hand, start)
    assert 0.035 < moved <= 0.051


def test_move_hand_moves_along_the_direction(sim):
    _, robot = sim
    start = robot.readings().hand
    for _ in range(240):
        robot.act(Primitive("MOVE_HAND", {"direction": (0.0, 2.0, 0.0), "speed": 0.05}))
    for _ in range(60):
        robot.act(Primitive("WAIT"))
    end = robot.readings().hand
    assert end[1] - start[1] == pytest.approx(0.05, abs=0.005)
    assert abs(end[0] - start[0]) < 0.003 and abs(end[2] - start[2]) < 0.003


def test_orient_twists_about_the_vertical_and_fingers_close_across_the_yaw(sim):
    scene, robot = sim
    start = robot.readings().hand
    r = run(robot, "ORIENT", turned(1.0), yaw=1.0, rate=1.5)
    for _ in range(60):
        robot.act(Primitive("WAIT"))
    r = robot.readings()
    assert r.yaw == pytest.approx(1.0, abs=0.01)
    assert math.dist(r.hand, start) < 0.005
    assert hand_axes(scene)[:, 2] == pytest.approx([0, 0, -1], abs=0.01)
    fingers = [
        np.array(pybullet.getLinkState(scene.arm, j, physicsClientId=scene.client)[4])
        for j in FINGER_JOINTS
    ]
    across = (fingers[0] - fingers[1]) / np.linalg.norm(fingers[0] - fingers[1])
    # at yaw 0 the jaws close along y; at yaw theta along (-sin theta, cos theta)
    assert abs(float(np.dot(across, [-math.sin(1.0), math.cos(1.0), 0.0]))) > 0.999


def test_orient_turns_at_its_rate(sim):
    _, robot = sim
    for _ in range(48):  # 0.2 s at 1 rad/s
        robot.act(Primitive("ORIENT", {"yaw": -1.5, "rate": 1.0}))
    for _ in range(60):
        robot.act(Primitive("WAIT"))
    assert robot.readings().yaw == pytest.approx(-0.2, abs=0.01)


def test_ahead_sees_the_table_top_and_between_is_clear(sim):
    _, robot = sim
    target = (0.25, 0.4, 0.8)  # nothing stands there
    r = run(robot, "MOVE_TO", near(target, 0.001), target=target, speed=0.3)
    assert r.proximity["ahead"] == pytest.approx(r.hand[2] + PALM_OFFSET - TABLE_TOP, abs=0.002)
    assert r.proximity["between"] == r.proximity["left"] == r.proximity["right"] == math.inf
    high = (0.25, 0.4, 1.0)  # palm 0.41 m above the table: beyond the 0.25 m range
    r = run(robot, "MOVE_TO", near(high), target=high, speed=0.3)
    assert r.proximity["ahead"] == math.inf


def test_between_left_right_see_an_object_placed_there(sim):
    scene, robot = sim
    grasp_point = robot.readings().hand
    rock = scene.body("Rock #7")  # 0.045 x 0.04 x 0.035, placed across the jaws (yaw 0)
    place = pybullet.resetBasePositionAndOrientation
    place(rock, grasp_point, (0, 0, 0, 1), physicsClientId=scene.client)
    r = robot.readings()
    pad_gap = r.jaw_gap - 2 * PAD_INSET
    assert r.proximity["between"] == pytest.approx((pad_gap - 0.04) / 2, abs=0.002)
    # beside the hand: at yaw 0 `left` looks toward +y, `right` toward -y
    outer = r.jaw_gap / 2 - PAD_INSET + FINGER_THICKNESS
    beside = (grasp_point[0], grasp_point[1] + outer + 0.05 + 0.02, grasp_point[2])
    place(rock, beside, (0, 0, 0, 1), physicsClientId=scene.client)
    r = robot.readings()
    assert r.proximity["left"] == pytest.approx(0.05, abs=0.003)
    assert r.proximity["right"] == r.proximity["between"] == math.inf
    mirrored = (beside[0], 2 * grasp_point[1] - beside[1], beside[2])
    place(rock, mirrored, (0, 0, 0, 1), physicsClientId=scene.client)
    r = robot.readings()
    assert r.proximity["right"] == pytest.approx(0.05, abs=0.003)
    assert r.proximity["left"] == math.inf


def test_held_rock_shows_in_jaw_force_between_and_wrist_force(sim):
    scene, robot = sim
    for _ in range(120):
        robot.act(Primitive("WAIT"))
    empty = robot.readings().wrist_force
    assert empty[2] < -5.0  # the hand's own weight presses down on the wrist
    grasp(scene, robot, "Rock #12")
    r = robot.readings()
    assert scene.truth("Rock #12")[0][2] > 0.8  # it was lifted
    assert r.proximity["between"] < 0.002 and r.jaw_gap == pytest.approx(0.052, abs=0.003)
    assert r.jaw_force == pytest.approx(20.0, rel=0.1)  # the CLOSE_JAWS force limit
    assert r.wrist_force[2] - empty[2] == pytest.approx(-0.25 * 9.81, abs=0.3)


def test_knock_drops_the_held_rock_beside_the_hand(sim):
    scene, robot = sim
    grasp(scene, robot, "Rock #12")
    hand = robot.readings().hand
    assert scene.knock_held_object(np.random.default_rng(7)) == "Rock #12"
    robot.act(Primitive("WAIT"))
    r = robot.readings()
    assert r.proximity["between"] == math.inf and r.jaw_force < 0.1
    for _ in range(120):
        robot.act(Primitive("WAIT"))
    (x, y, z), _ = scene.truth("Rock #12")
    assert z == pytest.approx(TABLE_TOP + 0.045 / 2, abs=0.002)  # landed flat on the table
    assert 0.03 - 0.005 <= math.dist((x, y), hand[:2]) <= 0.08 + 0.005
    assert scene.held_object() is None
    assert scene.knock_held_object(np.random.default_rng(7)) is None


def test_restore_repeats_a_run_bit_for_bit(sim):
    scene, robot = sim
    here = scene.save()
    target = (0.45, -0.1, 0.75)

    def go():
        for _ in range(200):
            robot.act(Primitive("MOVE_TO", {"target": target, "speed": 0.3}))
            robot.act(Primitive("CLOSE_JAWS", {"rate": 0.1, "force": 10.0}))
        return robot.readings(), scene.truth("Rock #3")

    first = go()
    scene.restore(here)
    assert go() == first


@pytest.mark.parametrize(
    ("primitive", "words"),
    [
        (Primitive("GRAB", {}), ["GRAB", "MOVE_TO"]),
        (Primitive("MOVE_TO", {"target": (0.5, 0.0, 0.8)}), ["MOVE_TO", "speed"]),
        (Primitive("CLOSE_JAWS", {"rate": 0.1}), ["CLOSE_JAWS", "force"]),
        (Primitive("MOVE_HAND", {"direction": (0, 0), "speed": 0.1}), ["direction"]),
        (Primitive("ORIENT", {"yaw": "left", "rate": 1.0}), ["yaw"]),
        (Primitive("MOVE_LINK", {"joint": 9, "rate": 1.0}), ["joint", "9"]),
    ],
)
def test_bad_primitives_raise_value_errors_naming_them(sim, primitive, words):
    _, robot = sim
    with pytest.raises(ValueError) as caught:
        robot.act(primitive)
    assert all(word in str(caught.value) for word in words)
    assert robot.readings().time == 0.0  # nothing happened


def test_move_link_turns_one_joint(sim):
    _, robot = sim
    before = robot.readings().joints
    for _ in range(120):
        robot.act(Primitive("MOVE_LINK", {"joint": 0, "rate": 0.5}))
    for _ in range(60):
        robot.act(Primitive("WAIT"))
    after = robot.readings().joints
    assert after[0] - before[0] == pytest.approx(0.25, abs=0.01)
    assert after[1:] == pytest.approx(before[1:], abs=0.01)


def test_knock_over_the_shelf_lands_on_the_board(sim):
    scene, robot = sim
    grasp(scene, robot, "Rock #7")
    over = (0.35, -0.55, 0.88)
    run(robot, "MOVE_TO", near(over), target=over, speed=0.3)
    assert scene.knock_held_object(np.random.default_rng(3)) == "Rock #7"
    for _ in range(120):
        robot.act(Primitive("WAIT"))
    (x, y, z), _ = scene.truth("Rock #7")
    shelf = scene.description.surfaces["shelf"]
    assert z == pytest.approx(shelf.top + 0.035 / 2, abs=0.002)
    assert 0.03 - 0.005 <= math.dist((x, y), over[:2]) <= 0.08 + 0.005


def test_gui_without_a_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if not sys.platform.startswith("linux"):
        pytest.skip("the display check is for Linux")
    with pytest.raises(PomdpcError, match="--gui needs a display"):
        Scene(load_world(WORLD), gui=True)
