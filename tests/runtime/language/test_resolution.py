"""Fuzzy reference resolution in the default world (seed 003, 6 a)."""

from __future__ import annotations

import pytest

from compiler.errors import Location
from runtime.language import Clarify, CommandError, Understood, understand
from runtime.language.reference import FLOOR, MARGIN, Resolver
from runtime.language.scene import Scene
from runtime.language.structure import NounGroup
from runtime.world import WorldModel


def _picked(text: str, world: WorldModel) -> str:
    answer = understand(text, world)
    assert isinstance(answer, Understood), answer
    assert answer.action == "PICKUP"
    return answer.args["OBJ"]


@pytest.mark.parametrize(
    ("text", "obj"),
    [
        ("pick up the big bar", "big bar"),
        ("pick up the long rod", "big bar"),
        ("pick up the small bar", "small bar"),
        ("pick up the big rock", "Rock #3"),
        ("pick up the small rock", "Rock #7"),
        ("pick up the little stone", "Rock #7"),
        ("pick up the cup", "cup"),
        ("pick up the white mug", "cup"),
        ("pick up the heavy thing", "heavy block"),
        ("pick up the box", "heavy block"),
        ("pick up Rock #12", "Rock #12"),
        ("pick up rock number 7", "Rock #7"),
        ("pick up the rock near the cup", "Rock #12"),
        ("pick up the left rock", "Rock #12"),
        ("pick up the blue bar", "small bar"),
        ("pick up the brown rock", "Rock #3"),
    ],
)
def test_a_vague_reference_resolves_to_the_one_object(
    text: str, obj: str, world: WorldModel
) -> None:
    assert _picked(text, world) == obj


def test_the_rock_among_three_rocks_is_a_question_naming_all_three(world: WorldModel) -> None:
    answer = understand("pick up the rock", world)
    assert isinstance(answer, Clarify)
    assert answer.candidates == ("Rock #3", "Rock #7", "Rock #12")
    assert answer.question.startswith("Which rock do you mean: Rock #3 (")
    assert " or Rock #12 (" in answer.question and answer.question.endswith(")?")
    # the features tell them apart: sizes differ, so each is named by its size
    assert "Rock #3 (the big one" in answer.question
    assert "Rock #7 (the small one" in answer.question
    assert "Rock #12 (the middle-sized one" in answer.question


def test_the_question_is_the_answer_for_put_too(world: WorldModel) -> None:
    answer = understand("put the rock on the shelf", world)
    assert isinstance(answer, Clarify)
    assert answer.candidates == ("Rock #3", "Rock #7", "Rock #12")


def test_the_grey_rock_leaves_two(world: WorldModel) -> None:
    answer = understand("pick up the grey rock", world)
    assert isinstance(answer, Clarify)
    assert answer.candidates == ("Rock #7", "Rock #12")


def test_the_big_rock_is_a_question_when_sizes_hardly_differ(two_rocks: WorldModel) -> None:
    answer = understand("pick up the big rock", two_rocks)
    assert isinstance(answer, Clarify)
    assert answer.candidates == ("Rock #1", "Rock #2")
    # with no size to tell them apart, the question names their places: Rock #1 is 10 cm
    # from the cup, Rock #2 is far from everything and the one on the right (-y)
    assert answer.question == (
        "Which rock do you mean: Rock #1 (the one near the cup) or Rock #2 (the one on the right)?"
    )


def test_the_referent_beats_the_next_by_the_margin(world: WorldModel) -> None:
    resolver = Resolver(Scene(world))
    scene = resolver.scene
    ranked = resolver.ranked(
        NounGroup(noun="rock", adjectives=("BIG",)), list(scene.objects.values())
    )
    (first, d1), (_, d2) = ranked[:2]
    assert first.name == "Rock #3" and d1 >= FLOOR and d1 - d2 >= MARGIN
    degrees = dict((t.name, d) for t, d in ranked)
    assert degrees["cup"] == 0.0  # not a rock at all
    assert degrees["Rock #3"] > degrees["Rock #12"] > degrees["Rock #7"]


def test_an_object_that_is_not_there_is_a_located_error_listing_the_objects(
    world: WorldModel,
) -> None:
    with pytest.raises(CommandError) as caught:
        understand("pick up the lamp", world)
    error = caught.value
    assert error.location == Location("command", 1, 9)
    assert error.message == "no lamp here"
    assert error.hint == (
        "objects: big bar, cup, heavy block, Rock #3, Rock #7, Rock #12, small bar"
    )


def test_an_unknown_proper_name_lists_the_rocks(world: WorldModel) -> None:
    with pytest.raises(CommandError) as caught:
        understand("put Rock #99 on the shelf", world)
    assert str(caught.value) == (
        "command:1:5: error: no Rock #99 here (rocks: Rock #3, Rock #7, Rock #12)"
    )


def test_a_description_nothing_fits_is_an_error_at_its_noun_group(world: WorldModel) -> None:
    # no rock lies to the left of the cup (+y): they are all to its right
    with pytest.raises(CommandError) as caught:
        understand("move the rock left of the cup onto the shelf", world)
    assert caught.value.location == Location("command", 1, 6)
    assert caught.value.message == "no rock left of the cup here"


def test_moving_the_cup_makes_a_rock_left_of_it(world: WorldModel) -> None:
    world.set("cup", "location", (0.50, 0.02, 0.675))
    answer = understand("move the rock left of the cup onto the shelf", world)
    assert isinstance(answer, Understood)
    assert answer.args["OBJ"] == "Rock #12" and answer.args["DEST"] == "shelf"


def test_it_is_the_object_in_the_hand(world: WorldModel) -> None:
    with pytest.raises(CommandError) as caught:
        understand("put it on the shelf", world)
    assert caught.value.location == Location("command", 1, 5)
    world.set("hand", "holding", "cup")
    answer = understand("put it on the shelf", world)
    assert isinstance(answer, Understood) and answer.args["OBJ"] == "cup"
    assert answer.inferred == ()


def test_a_landmark_can_be_ambiguous_without_making_the_object_so(world: WorldModel) -> None:
    # "near the bar": some bar; the rock nearest a bar is Rock #12 (by the big bar) or
    # Rock #3 (by the small bar): both are near a bar, so this one needs a question
    answer = understand("pick up the rock near the bar", world)
    assert isinstance(answer, Clarify)
    assert set(answer.candidates) <= {"Rock #3", "Rock #12", "Rock #7"}
    assert _picked("pick up the rock near the big bar", world) == "Rock #12"
