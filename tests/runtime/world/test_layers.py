"""Masked changes (seed 003, 5.4): layers mask facts without copying, views, rollback, commit."""

from __future__ import annotations

import pytest

from runtime.world import OBSTACLE, Layer, Mismatch, WorldError, WorldModel, load_world
from tests.conftest import PROJECT

WORLDS = PROJECT / "scenarios" / "worlds"
ROCK = "Rock #12"
TABLE_SPOT = (0.55, 0.12, 0.6475)


@pytest.fixture
def world() -> WorldModel:
    return WorldModel(load_world(WORLDS / "rocks.yaml"))


def plan_put_on_shelf(world: WorldModel) -> tuple[Layer, Layer, tuple[float, float, float]]:
    pickup = world.push_layer("PICKUP Rock #12")
    pickup.set("hand", "holding", ROCK)
    pickup.set(ROCK, "on", None)
    put = world.push_layer("PUTDOWN Rock #12")
    spot = world.free_spot("shelf", ROCK)
    put.set(ROCK, "location", spot)
    put.set(ROCK, "on", "shelf")
    put.set("hand", "holding", None)
    return pickup, put, spot


def test_a_layer_masks_without_changing_the_base(world):
    pickup, put, spot = plan_put_on_shelf(world)
    assert world.location(ROCK) == spot and world.on(ROCK) == "shelf"
    assert world.which_obj(spot) == ROCK and world.which_obj(TABLE_SPOT) is None
    assert world.actual().location(ROCK) == TABLE_SPOT  # the base is untouched
    assert world.actual().which_obj(TABLE_SPOT) == ROCK
    assert world.get(ROCK, "weight") == 0.25  # unchanged facts read through every layer


def test_views_see_the_world_before_a_node(world):
    pickup, put, spot = plan_put_on_shelf(world)
    before_put = world.view([pickup])
    assert before_put.held() == ROCK and before_put.on(ROCK) is None
    assert before_put.location(ROCK) == TABLE_SPOT
    assert before_put.which_obj(TABLE_SPOT) == ROCK and before_put.which_obj(spot) is None
    assert world.view([]).held() is None
    assert world.view().held() is None and world.view().location(ROCK) == spot
    # the planner may reorder nodes: a view through the layers in another order
    assert world.view([put, pickup]).held() == ROCK
    # a view cannot change anything
    assert not hasattr(before_put, "set") and not hasattr(before_put, "push_layer")


def test_rollback_restores_facts_and_cells(world):
    before = world.occupancy().copy()
    pickup, put, spot = plan_put_on_shelf(world)
    world.set_occup((0.2, 0.5, 0.7), OBSTACLE, put)
    assert (world.occupancy() != before).any()
    world.rollback(put)
    assert world.held() == ROCK and world.location(ROCK) == TABLE_SPOT
    world.rollback(pickup)
    assert world.held() is None and world.on(ROCK) == "table"
    assert (world.occupancy() == before).all()
    assert world.layers == ()
    with pytest.raises(WorldError, match="is not on the stack"):
        world.rollback(put)
    with pytest.raises(WorldError, match="takes no changes"):
        put.set(ROCK, "weight", 1.0)


def test_rollback_of_a_middle_layer(world):
    first = world.push_layer("move")
    first.set(ROCK, "location", (0.3, 0.3, 0.6475))
    second = world.push_layer("weigh")
    second.set(ROCK, "weight", 0.5)
    world.rollback(first)
    assert world.location(ROCK) == TABLE_SPOT and world.weight(ROCK) == 0.5
    assert world.which_obj(TABLE_SPOT) == ROCK and world.which_obj((0.3, 0.3, 0.6475)) is None


def test_commit_makes_changes_actual(world):
    pickup, put, spot = plan_put_on_shelf(world)
    world.commit(put)  # above a hypothetical layer: actual, but not folded yet
    assert not put.hypothetical and world.layers == (pickup, put)
    assert world.actual().location(ROCK) == spot and world.actual().held() is None
    world.commit(pickup)  # now both fold into the base
    assert world.layers == ()
    assert world.location(ROCK) == spot and world.held() is None
    assert world.which_obj(spot) == ROCK and world.which_obj(TABLE_SPOT) is None


def test_actual_changes_go_under_the_layers(world):
    pickup, put, spot = plan_put_on_shelf(world)
    world.set(ROCK, "location", (0.3, 0.0, 0.6475))  # sensed: the rock is elsewhere
    assert world.location(ROCK) == spot  # still masked by the plan
    world.rollback(put)
    assert world.location(ROCK) == (0.3, 0.0, 0.6475)
    assert world.which_obj((0.3, 0.0, 0.6475)) == ROCK and world.which_obj(TABLE_SPOT) is None


def test_compare_with_sensed(world):
    pickup, put, spot = plan_put_on_shelf(world)
    near = (spot[0] + 0.02, spot[1], spot[2])
    sensed = {(ROCK, "location"): near, ("hand", "holding"): None}
    assert world.compare(put, sensed) == []
    far = (spot[0] + 0.05, spot[1], spot[2])
    dropped = {(ROCK, "location"): far, ("hand", "holding"): None}
    assert world.compare(put, dropped) == [Mismatch(ROCK, "location", spot, far)]
    assert world.compare(put, dropped, position_tolerance=0.06) == []
    assert world.compare(pickup, {("hand", "holding"): None}) == [
        Mismatch("hand", "holding", ROCK, None)
    ]
    turned = world.push_layer("turn")
    turned.set(ROCK, "yaw", 0.1)
    assert world.compare(turned, {(ROCK, "yaw"): 0.1 + 3.14159}) == []  # a box turned by pi
    assert len(world.compare(turned, {(ROCK, "yaw"): 0.5})) == 1


def test_many_layers(world):
    for n in range(100):
        layer = world.push_layer(f"node {n}")
        layer.set(ROCK, "location", (0.3 + 0.003 * n, 0.0, 0.6475))
    assert world.location(ROCK) == pytest.approx((0.597, 0.0, 0.6475))
    assert world.which_obj((0.597, 0.0, 0.6475)) == ROCK
    assert world.which_obj(TABLE_SPOT) is None
    assert world.view(world.layers[:1]).location(ROCK) == (0.3, 0.0, 0.6475)
