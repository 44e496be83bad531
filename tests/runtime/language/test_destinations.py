"""Destinations: a surface and a box-centre target the object fits at (seed 003, 4.7, 6)."""

from __future__ import annotations

import math

import pytest

from compiler.errors import Location
from runtime.language import CommandError, Understood, understand
from runtime.language.scene import Scene
from runtime.world import WorldModel


def _put(text: str, world: WorldModel) -> Understood:
    answer = understand(text, world)
    assert isinstance(answer, Understood), answer
    return answer


def test_on_the_shelf_is_a_free_spot_on_the_shelf_top(world: WorldModel) -> None:
    answer = _put("Put Rock #12 on the shelf", world)
    assert answer.action == "PUT"
    assert answer.args["DEST"] == "shelf"
    x, y, z = answer.args["TARGET"]
    shelf = world.surface_box("shelf")
    assert shelf.top_low[0] <= x <= shelf.top_high[0] and shelf.top_low[1] <= y <= shelf.top_high[1]
    assert z == pytest.approx(world.surface_top("shelf") + world.depth("Rock #12") / 2)
    assert answer.args["TARGET"] == pytest.approx(world.free_spot("shelf", "Rock #12"), abs=1e-4)
    assert answer.text == "PUT Rock #12 ON shelf"


def test_the_center_of_the_vehicle_is_the_centre_of_its_top(world: WorldModel) -> None:
    answer = _put("PUT THE BIG BAR AT THE CENTER OF THE VEHICLE", world)
    assert (answer.action, answer.args["OBJ"], answer.args["DEST"]) == ("PUT", "big bar", "vehicle")
    top = world.surface_top("vehicle")
    assert answer.args["TARGET"] == pytest.approx((0.35, 0.55, top + world.depth("big bar") / 2))
    assert answer.text == "PUT big bar AT CENTER OF vehicle"


def test_a_standing_object_is_centred_by_its_height(world: WorldModel) -> None:
    answer = _put("put the cup in the middle of the tray", world)
    assert answer.args["TARGET"][2] == pytest.approx(
        world.surface_top("vehicle") + world.length("cup") / 2
    )


def test_the_left_end_keeps_the_box_on_the_top(world: WorldModel) -> None:
    answer = _put("put the small rock on the left end of the shelf", world)
    x, y, _ = answer.args["TARGET"]
    shelf = world.surface_box("shelf")
    assert y > shelf.center[1] + 0.05  # toward +y, the robot's left
    assert Scene(world).fits("Rock #7", "shelf", answer.args["TARGET"])


def test_near_a_landmark_is_a_free_place_close_to_it(world: WorldModel) -> None:
    answer = _put("place the cup near the big bar", world)
    assert answer.args["DEST"] == "table"
    scene = Scene(world)
    assert scene.fits("cup", "table", answer.args["TARGET"])
    bar = scene.objects["big bar"].box
    from_bar = math.dist(answer.args["TARGET"][:2], bar.center[:2])
    assert from_bar < 0.2
    assert answer.text == "PUT cup NEAR big bar ON table"


@pytest.mark.parametrize(
    ("relation", "axis", "sign"),
    [("left of", 1, +1), ("right of", 1, -1), ("behind", 0, +1), ("in front of", 0, -1)],
)
def test_directional_destinations_are_seen_from_the_robot(
    relation: str, axis: int, sign: int, world: WorldModel
) -> None:
    answer = _put(f"put the small rock {relation} the cup", world)
    cup = world.location("cup")
    target = answer.args["TARGET"]
    assert sign * (target[axis] - cup[axis]) > 0.05
    assert abs(target[1 - axis] - cup[1 - axis]) < abs(target[axis] - cup[axis])
    assert Scene(world).fits("Rock #7", "table", target)


def test_push_to_the_left_moves_along_plus_y(world: WorldModel) -> None:
    answer = _put("push the heavy block to the left", world)
    assert answer.action == "PUSH"
    assert set(answer.args) == {"OBJ", "DEST", "TARGET"}  # the plans' PUSH(OBJ, DEST, TARGET)
    assert answer.args["DEST"] == "table"
    x, y, z = answer.args["TARGET"]
    x0, y0, z0 = world.location("heavy block")
    assert (x, z) == pytest.approx((x0, z0)) and y > y0
    assert answer.inferred == ()


def test_no_room_on_a_surface_is_a_located_error(world: WorldModel) -> None:
    # the heavy block (10 cm square) does not fit at the center of the shelf with a bar there
    world.set("big bar", "location", (0.35, -0.55, 0.75))
    with pytest.raises(CommandError) as caught:
        understand("put the heavy block at the center of the shelf", world)
    assert caught.value.location == Location("command", 1, 21)
    assert caught.value.message == "heavy block does not fit at the center of the shelf"


def test_things_go_on_surfaces_only(world: WorldModel) -> None:
    with pytest.raises(CommandError) as caught:
        understand("put the small rock on the cup", world)
    assert caught.value.location == Location("command", 1, 23)
    assert caught.value.hint == "surfaces: table, shelf, vehicle"


def test_a_missing_destination_is_a_question(world: WorldModel) -> None:
    answer = understand("put the cup", world)
    assert (
        answer.question
        == "Where should I put the cup? (e.g. on the table, on the shelf, on the vehicle)"
    )
    assert answer.candidates == ("table", "shelf", "vehicle")
