"""What the waiter's Fetch, Deliver, Drive and Reassurance blocks compute, entry by entry.

The waiter (scenarios/waiter.yaml) is scored like seed 002 V: reward per category
(reassurance, fetching, delivery; the remaining action costs are ``other``). Each test pins
entries of the compiled T, O and R by state and action names, with the numbers of the
instances in building_blocks/*.yaml written out, so that changing a block's effect (deleting
the wrong-target penalty, setting the repeat probability to 0, ...) fails here.

Human behaviour composes after every action, in rule order: Arrival0 (0.2, nobody there ->
passing), Attention0 (0.3, passing -> facing), Leaving0 (0.02, anyone -> gone), Leaving1 (0.1
more during fetch_cup), Pointing0 (0.5, a pointing arm is lowered).
"""

from pathlib import Path

import numpy as np
import pytest

from compiler.ir.check import check_model
from compiler.ir.model import sum_reward_parts
from compiler.pipeline import compile_file

WAITER = Path(__file__).resolve().parents[2] / "scenarios" / "waiter.yaml"
LEAVE, LEAVE_FETCHING, LOWER_ARM = 0.02, 0.1, 0.5
GRASP, GLITCH_FETCH, GLITCH_DRIVE = 0.95, 0.1, 0.05


@pytest.fixture(scope="module")
def waiter():
    return compile_file(WAITER)


def t(model, action, start, end):
    """``T[action][start, end]`` by names."""
    a, s = model.actions.index(action), model.states.index(start)
    return float(model.T[a][s, model.states.index(end)])


def t_into(model, action, start, pattern):
    """Probability that ``action`` from ``start`` ends in a state of ``pattern``."""
    a, s = model.actions.index(action), model.states.index(start)
    row = model.T[a][s].toarray().ravel()
    return float(row[model.states.mask(pattern)].sum())


def heard(model, action, end, pattern):
    """Probability of an observation of ``pattern`` under ``action`` at end state ``end``."""
    a, s = model.actions.index(action), model.states.index(end)
    row = model.O[a][s].toarray().ravel()
    return float(row[model.observations.mask(pattern)].sum())


def r(model, state, action, category=None):
    """``R(state, action)``, or its part of one reward category."""
    table = model.R if category is None else model.reward_parts[category]
    return float(table[model.states.index(state), model.actions.index(action)])


# -- the model keeps R per category --------------------------------------------------------


def test_the_waiter_keeps_its_spaces_and_action_names(waiter):
    assert (waiter.num_states, waiter.num_actions, waiter.num_observations) == (200, 11, 200)
    assert waiter.actions.names() == [
        "idle",
        "call_out",
        "greet",
        "ask_wish",
        "fetch_cup",
        "ask_destination",
        "ask_again",
        "deliver_left",
        "deliver_right",
        "return",
        "farewell",
    ]


def test_the_reward_categories_sum_to_R(waiter):
    assert waiter.reward_categories == ["delivery", "fetching", "other", "reassurance"]
    assert np.array_equal(sum_reward_parts(waiter.reward_parts), waiter.R)
    assert [d for d in check_model(waiter) if d.severity == "error"] == []


def test_each_category_is_written_by_its_actions_only(waiter):
    def actions_of(category):
        used = np.flatnonzero(np.abs(waiter.reward_parts[category]).sum(axis=0))
        return [waiter.actions.name(int(a)) for a in used]

    assert actions_of("reassurance") == ["ask_again"]
    assert actions_of("fetching") == ["fetch_cup"]
    assert actions_of("delivery") == ["deliver_left", "deliver_right"]
    assert "ask_again" not in actions_of("other") and "idle" not in actions_of("other")


# -- Fetch ---------------------------------------------------------------------------------


def test_fetch_brings_the_cup_to_the_hand_over_spot_when_asked(waiter):
    start = "LabRegC|WishCup|Facing"
    kept = (1 - LEAVE) * (1 - LEAVE_FETCHING)
    assert t(waiter, "fetch_cup", start, "LabRegB|WishCup|Facing") == pytest.approx(
        GRASP * (1 - GLITCH_FETCH) * kept
    )
    assert t(waiter, "fetch_cup", start, "Kitchen|WishCup|Facing") == pytest.approx(
        (1 - GRASP) * kept
    )  # a failed grasp leaves the robot at the store
    assert t(waiter, "fetch_cup", start, "Corridor|WishCup|Facing") == pytest.approx(
        GRASP * GLITCH_FETCH * kept
    )
    # without a wish nothing moves
    assert t_into(waiter, "fetch_cup", "LabRegC|Greeted|Facing", {"navigation": "LabRegC"}) == 1


def test_fetching_for_the_wish_earns_and_fetching_without_one_loses(waiter):
    earned = 10 * GRASP * (1 - GLITCH_FETCH)  # +10 once the cup is at the hand-over spot
    for start in ("LabRegC|WishCup|Facing", "Kitchen|WishCup|Passing", "Corridor|WishCup|Absent"):
        assert r(waiter, start, "fetch_cup", "fetching") == pytest.approx(earned)
    for start in ("LabRegC|Greeted|Facing", "Base|NoDialog|Absent", "LabRegB|WishCup|Facing"):
        assert r(waiter, start, "fetch_cup", "fetching") == -10.0  # nobody asked (any more)
    assert r(waiter, "LabRegC|WishCup|Facing", "fetch_cup", "other") == -3.0  # the time
    assert r(waiter, "LabRegC|WishCup|Facing", "fetch_cup") == pytest.approx(earned - 3)
    assert r(waiter, "LabRegC|NoDialog|Facing", "fetch_cup") == -13.0


# -- Deliver -------------------------------------------------------------------------------


def test_deliver_hands_the_cup_over_at_the_table(waiter):
    for start in ("LabRegB|DestLeft|PointLeft", "LabRegB|DestRight|Facing"):
        assert t_into(waiter, "deliver_left", start, {"navigation": "TableLeft"}) == 1
        assert t_into(waiter, "deliver_left", start, {"dialog": "NoDialog"}) == 1
    # the guest follows the cup (Absent), then someone may arrive (0.2) and face the robot
    assert t(
        waiter, "deliver_right", "LabRegB|DestRight|PointRight", "TableRight|NoDialog|Absent"
    ) == pytest.approx(0.8 + 0.2 * LEAVE)
    # without a destination nothing moves
    assert t_into(waiter, "deliver_left", "LabRegB|WishCup|Facing", {"navigation": "LabRegB"}) == 1


def test_delivery_to_the_right_target_earns_and_to_the_wrong_one_is_penalised(waiter):
    cases = {
        ("LabRegB|DestLeft|PointLeft", "deliver_left"): 60.0,
        ("LabRegB|DestLeft|Facing", "deliver_right"): -40.0,
        ("LabRegB|DestRight|PointRight", "deliver_right"): 60.0,
        ("LabRegB|DestRight|PointLeft", "deliver_left"): -40.0,
        ("LabRegB|WishCup|Facing", "deliver_left"): 0.0,
    }
    for (state, action), value in cases.items():
        assert r(waiter, state, action, "delivery") == value, (state, action)
        assert r(waiter, state, action) == value - 1.0  # plus the time cost 1 (other)


# -- Drive ---------------------------------------------------------------------------------


def test_drive_returns_to_the_waiting_position_or_stops_short(waiter):
    for start in ("LabRegB|NoDialog|Absent", "TableLeft|NoDialog|Passing", "Base|Greeted|Facing"):
        assert t_into(waiter, "return", start, {"navigation": "LabRegC"}) == pytest.approx(
            1 - GLITCH_DRIVE
        )
        assert t_into(waiter, "return", start, {"navigation": "LabRegA"}) == pytest.approx(
            GLITCH_DRIVE
        )
    assert r(waiter, "LabRegB|NoDialog|Absent", "return") == -1.0
    assert r(waiter, "LabRegB|NoDialog|Absent", "return", "other") == -1.0


# -- Reassurance and the pointing it repeats -----------------------------------------------


def test_a_pointing_arm_is_lowered_again(waiter):
    start = "LabRegB|DestLeft|PointLeft"
    assert t(waiter, "idle", start, "LabRegB|DestLeft|Facing") == pytest.approx(
        (1 - LEAVE) * LOWER_ARM
    )
    assert t(waiter, "idle", start, start) == pytest.approx((1 - LEAVE) * (1 - LOWER_ARM))


def test_asking_again_makes_the_person_point_again(waiter):
    start = "LabRegB|DestLeft|Facing"
    repeated = 0.9 * (1 - LEAVE) * (1 - LOWER_ARM)  # repeats 90%, then the arm may drop
    assert t(waiter, "ask_again", start, "LabRegB|DestLeft|PointLeft") == pytest.approx(repeated)
    assert t(waiter, "ask_again", "LabRegB|DestRight|Facing", "LabRegB|DestRight|PointRight") == (
        pytest.approx(repeated)
    )
    assert t(waiter, "ask_destination", start, "LabRegB|DestLeft|PointLeft") == 0.0


def test_the_repeated_destination_is_heard_more_clearly_than_the_first_answer(waiter):
    end = "LabRegB|DestLeft|PointLeft"
    assert heard(waiter, "ask_destination", end, {"dialog": "DestLeft"}) == pytest.approx(0.65)
    assert heard(waiter, "ask_destination", end, {"dialog": "DestRight"}) == pytest.approx(0.25)
    assert heard(waiter, "ask_again", end, {"dialog": "DestLeft"}) == pytest.approx(0.85)
    assert heard(waiter, "ask_again", end, {"dialog": "DestRight"}) == pytest.approx(0.08)
    # the gesture is seen alike under both (the same camera)
    for action in ("ask_destination", "ask_again"):
        assert heard(waiter, action, end, {"activity": "PointLeft"}) == pytest.approx(
            heard(waiter, "ask_destination", end, {"activity": "PointLeft"})
        )


def test_asking_again_costs_reassurance_and_nothing_else(waiter):
    for state in ("LabRegB|DestLeft|Facing", "Base|NoDialog|Absent"):
        assert r(waiter, state, "ask_again", "reassurance") == -2.0
        assert r(waiter, state, "ask_again") == -2.0
    assert r(waiter, "LabRegB|DestLeft|Facing", "ask_destination", "other") == -1.0
    assert r(waiter, "LabRegB|DestLeft|Facing", "ask_destination", "reassurance") == 0.0
