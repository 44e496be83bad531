"""The membership functions: in [0, 1], monotone the way their words say, anchored."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runtime.language import fuzzy
from runtime.language.memberships import relation_degree
from runtime.language.scene import Box

GRID = np.linspace(0.01, 3.0, 300)


@pytest.mark.parametrize(
    ("function", "increasing"),
    [
        (lambda s: fuzzy.mu_big(s, 1.0), True),
        (lambda s: fuzzy.mu_small(s, 1.0), False),
        (lambda w: fuzzy.mu_heavy(w, 1.5), True),
        (lambda w: fuzzy.mu_light(w, 1.5), False),
        (fuzzy.mu_near, False),
        (fuzzy.mu_far, True),
        (lambda x: fuzzy.mu_position(x, 1.0), True),
    ],
)
def test_memberships_are_monotone_and_in_the_unit_interval(function, increasing: bool) -> None:  # noqa: ANN001
    values = np.array([function(float(x)) for x in GRID])
    assert ((values >= 0.0) & (values <= 1.0)).all()
    steps = np.diff(values)
    assert (steps >= -1e-12).all() if increasing else (steps <= 1e-12).all()
    assert values.max() - values.min() > 0.5  # it says something over this range


def test_anchor_points() -> None:
    assert fuzzy.mu_big(1.0, 1.0) == 0.5
    assert fuzzy.mu_big(1.25, 1.0) == pytest.approx(0.79, abs=0.01)
    assert fuzzy.mu_near(0.0) == 1.0
    assert fuzzy.mu_near(fuzzy.NEAR_HALF) == pytest.approx(0.5)
    assert fuzzy.mu_heavy(0.75, lift_limit=1.5) == pytest.approx(0.5)
    assert fuzzy.mu_heavy(1.5, lift_limit=1.5) > 0.9
    assert fuzzy.mu_on(0.0, 0.0) == 1.0


def test_direction_is_cos_squared_within_a_right_angle() -> None:
    angles = np.linspace(0.0, math.pi, 181)
    values = np.array([fuzzy.mu_direction(float(a)) for a in angles])
    assert values[0] == 1.0 and values[45] == pytest.approx(0.5) and values[90:].max() == 0.0
    assert (np.diff(values) <= 1e-12).all()
    assert fuzzy.mu_direction(-0.3) == fuzzy.mu_direction(0.3)


def test_left_of_is_seen_from_the_robot_looking_along_x() -> None:
    landmark = Box((0.5, 0.0, 0.0), (0.6, 0.1, 0.1))
    left = Box((0.5, 0.3, 0.0), (0.6, 0.4, 0.1))  # +y
    front = Box((0.2, 0.0, 0.0), (0.3, 0.1, 0.1))  # nearer the robot
    assert relation_degree("LEFT_OF", left, landmark) == 1.0
    assert relation_degree("RIGHT_OF", left, landmark) == 0.0
    assert relation_degree("FRONT_OF", front, landmark) == 1.0
    assert relation_degree("BEHIND", front, landmark) == 0.0
    assert relation_degree("BEHIND", landmark, front) == 1.0


def test_resting_on_needs_contact_and_overlap() -> None:
    top = Box((0.0, 0.0, 0.0), (0.3, 0.2, 0.02))
    resting = Box((0.1, 0.05, 0.02), (0.15, 0.1, 0.07))
    floating = Box((0.1, 0.05, 0.12), (0.15, 0.1, 0.17))
    beside = Box((0.4, 0.05, 0.02), (0.45, 0.1, 0.07))
    assert relation_degree("ON", resting, top) == 1.0
    assert relation_degree("ON", floating, top) < 0.02
    assert relation_degree("ON", beside, top) < 0.2


def test_unknown_locations_are_half_true() -> None:
    assert relation_degree("NEAR", None, Box((0, 0, 0), (1, 1, 1))) == fuzzy.UNKNOWN == 0.5
    assert fuzzy.mu_color("red", None) == 0.5


def test_conjunction_is_the_minimum() -> None:
    assert fuzzy.conjunction([0.9, 0.3, 0.7]) == 0.3
