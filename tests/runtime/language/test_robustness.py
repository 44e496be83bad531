"""Syntactic robustness (seed 003, 6 b): filler ignored, a slip corrected, the rest located."""

from __future__ import annotations

import pytest

from compiler.errors import Location, PomdpcError
from runtime.language import CommandError, parse


@pytest.mark.parametrize(
    "text",
    [
        "please put Rock #12 on the shelf",
        "Could you please put Rock #12 on the shelf now?",
        "robot, put Rock #12 on the shelf, thanks!",
        "now just put rock #12 on the shelf please.",
    ],
)
def test_politeness_and_filler_are_ignored(text: str) -> None:
    assert str(parse(text)) == "PUT [rock #12] ON [the shelf]"


def test_one_misspelling_is_corrected_and_reported_as_a_note() -> None:
    command = parse("put Rock #12 on the shlef")
    assert str(command) == "PUT [rock #12] ON [the shelf]"
    assert command.notes == ("command:1:21: note: 'shlef' read as 'shelf'",)


@pytest.mark.parametrize(
    ("text", "canonical"),
    [
        ("pick up the smal rock", "PICKUP [the small rock]"),
        ("put teh cup on the shelf", "PUT [the cup] ON [the shelf]"),
        ("put the cup on the vehcile", "PUT [the cup] ON [the vehicle]"),
        ("plese pick up the cup", "PICKUP [the cup]"),
    ],
)
def test_close_misspellings_are_corrected(text: str, canonical: str) -> None:
    command = parse(text)
    assert str(command) == canonical
    assert len(command.notes) == 1


def test_an_unknown_word_is_an_error_at_its_column_with_similar_words() -> None:
    with pytest.raises(CommandError) as caught:
        parse("put the zorp on the shelf")
    error = caught.value
    assert isinstance(error, PomdpcError)
    assert error.location == Location("command", 1, 9)
    assert error.message == "unknown word 'zorp'"
    assert error.hint == "did you mean 'top' or 'drop'?"
    assert str(error) == "command:1:9: error: unknown word 'zorp' (did you mean 'top' or 'drop'?)"


def test_a_word_out_of_place_is_located() -> None:
    with pytest.raises(CommandError) as caught:
        parse("put the cup the shelf")
    assert caught.value.location == Location("command", 1, 13)
    assert caught.value.message == "unexpected word 'the'"
    assert "'on'" in caught.value.hint


def test_a_sentence_that_stops_early_is_located_at_its_end() -> None:
    with pytest.raises(CommandError) as caught:
        parse("put the cup on")
    assert caught.value.location == Location("command", 1, 15)
    assert caught.value.message == "the command ends too early"
    assert caught.value.hint.startswith("expected a noun")


@pytest.mark.parametrize(
    ("text", "column"),
    [("put up the cup", 5), ("", 1), ("the cup", 1), ("put the cup @ the shelf", 13)],
)
def test_other_unreadable_commands_are_located_errors(text: str, column: int) -> None:
    with pytest.raises(CommandError) as caught:
        parse(text)
    assert caught.value.location == Location("command", 1, column)
