"""Example tests of a compiled scenario: copy this file into your project's tests/.

It uses the pomdpc testing API (:mod:`compiler.testing`) and the ``pomdpc_compile``
fixture, which pytest picks up automatically once pomdpc is installed: the scenario is
compiled once per test session, however many tests ask for it. Paths are relative to the
directory you run pytest from (or to pytest's root directory).

Run it with ``python -m pytest docs/example_test.py`` from the pomdpc checkout.
"""

import pytest

from compiler.testing import assert_entry, assert_stochastic, assert_valid

SCENARIO = "scenarios/tiger.yaml"


@pytest.fixture
def tiger(pomdpc_compile):
    return pomdpc_compile(SCENARIO)


def test_the_compiled_model_is_valid(tiger):
    assert_valid(tiger)  # stochastic rows, finite rewards, b0 a distribution, ...
    assert_stochastic(tiger, atol=1e-12)


def test_listening_hears_the_correct_side_85_percent_of_the_time(tiger):
    assert_entry(tiger, "O", "listen", "tiger-left", "obs-left", 0.85)
    assert_entry(tiger, "O", "listen", "tiger-right", "obs-left", 0.15)


def test_listening_leaves_the_tiger_where_it_is(tiger):
    # T's default is the frame axiom: nothing moves unless an op says so
    assert_entry(tiger, "T", "listen", "tiger-left", "tiger-left", 1.0)
    assert_entry(tiger, "T", "listen", "tiger-left", "tiger-right", 0.0)


def test_opening_a_door_resets_the_problem(tiger):
    for door in ("open-left", "open-right"):
        assert_entry(tiger, "T", door, "tiger-left", "tiger-right", 0.5)


@pytest.mark.parametrize(
    ("state", "action", "reward"),
    [
        ("tiger-left", "listen", -1),
        ("tiger-left", "open-left", -100),
        ("tiger-left", "open-right", 10),
        ("tiger-right", "open-right", -100),
    ],
)
def test_rewards(tiger, state, action, reward):
    assert_entry(tiger, "R", state, action, reward)
