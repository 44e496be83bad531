"""The tessellated space (seed 003, 5.2) and the object queries (5.3) of the world model."""

from __future__ import annotations

import math

import pytest

from runtime.world import EMPTY, OBSTACLE, Footprint, WorldError, WorldModel, load_world
from tests.conftest import PROJECT

WORLDS = PROJECT / "scenarios" / "worlds"


@pytest.fixture
def world() -> WorldModel:
    return WorldModel(load_world(WORLDS / "rocks.yaml"))


def test_object_queries(world):
    assert world.objects()[:3] == ["Rock #12", "Rock #3", "Rock #7"]
    assert world.shape("Rock #3") == (0.08, 0.065, 0.05)
    assert (world.length("big bar"), world.width("big bar"), world.depth("big bar")) == (
        0.24,
        0.05,
        0.04,
    )
    assert world.location("Rock #12") == (0.55, 0.12, 0.6475)
    assert world.orientation("Rock #12") == (0.4, "lying")
    assert world.orientation("cup") == (0.0, "standing")
    assert world.weight("heavy block") == 3.0
    assert (world.balance("Rock #3"), world.surface("Rock #3")) == ("uneven", "irregular")
    assert (world.pliable("cup"), world.breakable("cup"), world.elastic("cup")) == (
        "hard",
        True,
        "plastic",
    )
    assert (world.obj_class("cup"), world.color("cup"), world.on("cup")) == (
        "cup",
        "white",
        "table",
    )
    assert world.held() is None
    assert world.surfaces() == ["table", "shelf", "vehicle"]
    assert world.surface_top("shelf") == pytest.approx(0.73)
    assert world.objects_on("shelf") == []


def test_unknown_names_suggest_the_nearest(world):
    with pytest.raises(
        WorldError, match=r"unknown object 'Rock #21' \(did you mean 'Rock #12'\?\)"
    ):
        world.weight("Rock #21")
    with pytest.raises(WorldError, match=r"unknown surface 'shelv' \(did you mean 'shelf'\?\)"):
        world.surface_top("shelv")


def test_which_obj_and_is_obj_at(world):
    assert world.which_obj((0.55, 0.12, 0.6475)) == "Rock #12"
    assert world.is_obj_at((0.55, 0.12, 0.6475))
    assert world.which_obj((0.55, 0.12, 0.70)) is None  # above the rock
    assert not world.is_obj_at((0.55, 0.12, 0.70))
    assert world.which_obj((0.40, 0.15, 0.72)) == "cup"  # standing: 10 cm tall
    assert world.which_obj((0.2, 0.3, 0.615)) == "table"  # furniture fills its cells
    assert world.which_obj((0.35, -0.55, 0.72)) == "shelf"
    assert world.which_obj((0.35, -0.55, 0.69)) is None  # under the shelf board
    assert world.which_obj((5.0, 0.0, 0.7)) is None  # outside the workspace


def test_occupy_follows_the_yaw(world):
    straight = world.occupy("big bar")  # 0.24 x 0.05, along x: 12+ cells long
    xs = {i for i, _, _ in straight}
    ys = {j for _, j, _ in straight}
    assert len(xs) >= 12 and len(ys) <= 4
    assert all(world.occupancy()[cell] == world.objects().index("big bar") for cell in straight)
    layer = world.push_layer("turn")
    layer.set("big bar", "yaw", math.pi / 2)
    turned = world.occupy("big bar")
    assert len({i for i, _, _ in turned}) <= 4 and len({j for _, j, _ in turned}) >= 12


def test_arm_reach(world):
    assert world.arm_reach((0.35, -0.55, 0.80))
    assert world.arm_reach((0.65, 0.30, 0.65))
    assert not world.arm_reach((0.95, 0.75, 0.65))  # in the workspace, beyond the reach
    assert not world.arm_reach((0.0, 0.0, 2.0))  # outside the workspace


def test_set_empty_and_set_occup(world):
    spot = (0.2, 0.5, 0.70)
    assert world.which_obj(spot) is None
    world.set_occup(spot, OBSTACLE)
    assert world.which_obj(spot) == OBSTACLE
    world.set_empty(spot)
    assert world.which_obj(spot) is None
    world.set_empty((0.55, 0.12, 0.6475))
    assert world.which_obj((0.55, 0.12, 0.6475)) is None
    with pytest.raises(WorldError, match="unknown object 'Rok'"):
        world.set_occup(spot, "Rok")
    with pytest.raises(WorldError, match="outside the workspace"):
        world.set_empty((9.0, 0.0, 0.0))


def test_safe_trajec_passes_over_an_obstacle(world):
    start, end = (0.60, -0.05, 0.6425), (0.35, -0.55, 0.7475)  # Rock #7 to the shelf
    path = world.safe_trajec(start, end, carrying="Rock #7")
    assert path[0] == start and path[-1] == end and len(path) == 4
    clear_z = path[1][2]
    # a tower on the way: the path climbs over it
    layer = world.push_layer("tower")
    for k in range(10):
        world.set_occup((0.48, -0.30, 0.63 + 0.02 * k), OBSTACLE, layer)
    higher = world.safe_trajec(start, end, carrying="Rock #7")
    assert higher[1][2] > clear_z
    assert higher[1][2] >= 0.805 + 0.05 + 0.035  # the tower's top cell + margin + the rock's depth
    for x, y, z in higher[1:3]:
        assert world.which_obj((x, y, z)) is None
    # too high to pass under the workspace's ceiling: no safe trajectory
    for k in range(10, 38):
        world.set_occup((0.48, -0.30, 0.63 + 0.02 * k), OBSTACLE, layer)
    assert world.safe_trajec(start, end, carrying="Rock #7") is None
    world.rollback(layer)
    assert world.safe_trajec(start, end, carrying="Rock #7") == path


def test_safe_trajec_refuses_a_blocked_descent_and_an_unreachable_end(world):
    rock = world.location("Rock #12")
    # descending onto Rock #3 with Rock #12 in the hand
    onto = world.location("Rock #3")
    assert world.safe_trajec(rock, onto, carrying="Rock #12") is None
    # the hand alone may descend to an object it ignores (the one it is about to grasp)
    above = (onto[0], onto[1], onto[2])
    assert world.safe_trajec((0.3, 0.0, 0.9), above) is None
    assert world.safe_trajec((0.3, 0.0, 0.9), above, ignore=["Rock #3"]) is not None
    assert world.safe_trajec(rock, (0.95, 0.75, 0.7)) is None


def test_free_spot(world):
    spot = world.free_spot("shelf", "Rock #12")
    assert spot == pytest.approx((0.35, -0.55, 0.73 + 0.0225))
    layer = world.push_layer("Rock #3 on the shelf")
    layer.set("Rock #3", "location", spot[:2] + (0.73 + 0.025,))
    layer.set("Rock #3", "on", "shelf")
    second = world.free_spot("shelf", "Rock #12")
    assert second is not None and second != pytest.approx(spot)
    assert math.dist(second[:2], spot[:2]) < 0.15  # still near the centre
    placed = Footprint(second[0], second[1], 0.03, 0.025, 0.4)  # Rock #12's box there
    assert not world.footprint("Rock #3").overlaps(placed, 0.02 - 1e-9)
    # a box larger than the shelf's free part fits nowhere
    crowded = world.push_layer("obstacles everywhere")
    for i in range(15):
        for j in range(10):
            world.set_occup((0.21 + 0.02 * i, -0.64 + 0.02 * j, 0.75), OBSTACLE, crowded)
    assert world.free_spot("shelf", "Rock #12") is None
    assert world.free_spot("shelf", "heavy block") is None
    assert EMPTY == -1
