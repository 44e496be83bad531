"""Missing steps (seed 003, 6 c) and the actions handed to the executive."""

from __future__ import annotations

import pytest

from compiler.errors import Location
from runtime.language import Clarify, CommandError, Understood, understand
from runtime.world import WorldModel


def test_put_infers_the_pickup_the_user_did_not_say(world: WorldModel) -> None:
    answer = understand("Put Rock #12 on the shelf", world)
    assert isinstance(answer, Understood)
    assert answer.action == "PUT"
    assert set(answer.args) == {"OBJ", "DEST", "TARGET"}
    assert answer.inferred == ("PICKUP Rock #12",)


def test_no_pickup_is_inferred_when_the_object_is_already_held(world: WorldModel) -> None:
    world.set("hand", "holding", "Rock #12")
    answer = understand("Put Rock #12 on the shelf", world)
    assert answer.inferred == ()


def test_a_held_object_is_put_down_before_another_is_picked_up(world: WorldModel) -> None:
    world.set("hand", "holding", "cup")
    assert understand("put Rock #12 on the shelf", world).inferred == (
        "PUTDOWN cup",
        "PICKUP Rock #12",
    )
    assert understand("pick up the big bar", world).inferred == ("PUTDOWN cup",)


def test_a_heavy_object_stays_a_put(world: WorldModel) -> None:
    answer = understand("put the heavy block on the vehicle", world)
    assert isinstance(answer, Understood)
    assert (answer.action, answer.args["OBJ"], answer.args["DEST"]) == (
        "PUT",
        "heavy block",
        "vehicle",
    )


def test_pickup_takes_only_the_object(world: WorldModel) -> None:
    answer = understand("could you pick up the small rock please", world)
    assert (answer.action, answer.args, answer.inferred) == ("PICKUP", {"OBJ": "Rock #7"}, ())
    assert answer.text == "PICKUP Rock #7"


def test_put_it_down_puts_the_held_object_on_the_surface_below(world: WorldModel) -> None:
    world.set("hand", "holding", "cup")
    world.set("cup", "location", (0.30, 0.35, 0.90))
    answer = understand("put it down", world)
    assert isinstance(answer, Understood)
    assert (answer.action, answer.args["OBJ"], answer.args["DEST"]) == ("PUTDOWN", "cup", "table")
    assert answer.args["TARGET"] == pytest.approx((0.30, 0.35, 0.625 + 0.05))
    assert answer.inferred == ()


def test_putting_down_what_is_not_held_is_an_error(world: WorldModel) -> None:
    with pytest.raises(CommandError) as caught:
        understand("put down the cup", world)
    assert caught.value.location == Location("command", 1, 10)


def test_notes_travel_with_the_answer(world: WorldModel) -> None:
    answer = understand("Please put Rock #12 on the shlef", world)
    assert answer.notes == ("command:1:28: note: 'shlef' read as 'shelf'",)
    question = understand("pick up the rokc", world)
    assert isinstance(question, Clarify) and question.notes == (
        "command:1:13: note: 'rokc' read as 'rock'",
    )


def test_the_first_reading_the_world_resolves_is_kept(world: WorldModel) -> None:
    # reading 1: the rock near the cup (Rock #12) onto the shelf
    answer = understand("put the rock near the cup on the shelf", world)
    assert (answer.args["OBJ"], answer.args["DEST"]) == ("Rock #12", "shelf")
