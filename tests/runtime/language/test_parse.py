"""The grammar: the seed's commands and the brief's examples parse to the expected structure."""

from __future__ import annotations

import pytest

from runtime.language import Command, Destination, NounGroup, Part, Relation, parse, parse_all


def test_the_seeds_first_command_is_verb_noun_group_location() -> None:
    command = parse("PUT THE BIG BAR AT THE CENTER OF THE VEHICLE")
    assert command == Command(
        "PUT",
        NounGroup(noun="bar", adjectives=("BIG",), column=5),
        Destination("AT", Part("CENTER", NounGroup(noun="vehicle", column=34)), column=17),
    )
    assert str(command) == "PUT [the big bar] AT [the center of [the vehicle]]"


def test_the_seeds_sample_scenario_names_rock_12() -> None:
    command = parse("Put Rock #12 on the shelf.")
    assert command.verb == "PUT"
    assert command.obj == NounGroup(noun="rock", number="12", column=5)
    assert command.destination == Destination("ON", NounGroup(noun="shelf", column=17), column=14)


@pytest.mark.parametrize(
    ("text", "canonical"),
    [
        ("pick up the small rock", "PICKUP [the small rock]"),
        ("pick the small rock up", "PICKUP [the small rock]"),
        ("place the cup near the big bar", "PUT [the cup] NEAR [the big bar]"),
        (
            "move the rock left of the cup onto the shelf",
            "PUT [the rock left of [the cup]] ON [the shelf]",
        ),
        ("push the heavy block to the left", "PUSH [the heavy block] TO THE LEFT"),
        ("put it down", "PUTDOWN [it]"),
        ("put down the cup", "PUTDOWN [the cup]"),
        ("drop it next to the cup", "PUTDOWN [it] NEAR [the cup]"),
        ("put the cup in front of the vehicle", "PUT [the cup] FRONT_OF [the vehicle]"),
        ("put the cup behind the big bar", "PUT [the cup] BEHIND [the big bar]"),
        ("put the cup beside the bar", "PUT [the cup] NEAR [the bar]"),
        ("put the cup right of the bar", "PUT [the cup] RIGHT_OF [the bar]"),
        ("put the cup to the left of the bar", "PUT [the cup] LEFT_OF [the bar]"),
        ("put the cup into the tray", "PUT [the cup] IN [the vehicle]"),
        (
            "put the cup on the left end of the shelf",
            "PUT [the cup] AT [the left end of [the shelf]]",
        ),
        ("lift the bar on the table", "PICKUP [the bar on [the table]]"),
        ("grab the stone near the mug", "PICKUP [the rock near [the cup]]"),
        ("take the rod to the cart", "PUT [the bar] TO [the vehicle]"),
        ("pick up the rock that is near the cup", "PICKUP [the rock near [the cup]]"),
        (
            "put the large heavy black box on the table",
            "PUT [the big heavy black block] ON [the table]",
        ),
    ],
)
def test_examples_parse_to_their_canonical_form(text: str, canonical: str) -> None:
    assert str(parse(text)) == canonical


@pytest.mark.parametrize(
    "text",
    [
        "put Rock #12 on the shelf",
        "put rock 12 on the shelf",
        "put rock number 12 on the shelf",
        "put rock number twelve on the shelf",
        "put stone #12 on the shelf",
        "put ROCK NO. 12 ON THE SHELF",
    ],
)
def test_proper_names_are_spelt_many_ways(text: str) -> None:
    command = parse(text)
    assert (command.obj.noun, command.obj.number, command.obj.is_proper) == ("rock", "12", True)


def test_case_does_not_matter() -> None:
    assert parse("PICK UP THE SMALL ROCK") == parse("pick up the small rock")


def test_an_ambiguous_attachment_keeps_both_readings_object_clause_first() -> None:
    readings = [str(c) for c in parse_all("put the rock near the cup on the shelf")]
    assert readings[:2] == [
        "PUT [the rock near [the cup]] ON [the shelf]",
        "PUT [the rock] NEAR [the cup on [the shelf]]",
    ]


def test_pick_up_never_takes_a_destination() -> None:
    # "on the shelf" can only say which cup: PICKUP has no destination
    readings = parse_all("pick up the cup on the shelf")
    assert [str(c) for c in readings] == ["PICKUP [the cup on [the shelf]]"]


def test_relative_clauses_nest_and_groups_start_at_their_first_word() -> None:
    readings = parse_all("pick up the rock near the cup on the table")
    table = NounGroup(noun="table", column=34)
    cup = NounGroup(noun="cup", column=23)
    nested = NounGroup(
        "rock",
        relations=(
            Relation("NEAR", NounGroup("cup", relations=(Relation("ON", table),), column=23)),
        ),
        column=9,
    )
    flat = NounGroup("rock", relations=(Relation("NEAR", cup), Relation("ON", table)), column=9)
    assert {r.obj for r in readings} == {nested, flat}
    assert {r.verb for r in readings} == {"PICKUP"}
