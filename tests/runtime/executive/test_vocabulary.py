"""The vocabulary's world-model functions that choose how to grasp and where to look."""

from __future__ import annotations

import math

import pytest

from runtime.executive.expressions import parse
from runtime.executive.vocabulary import FUNCTIONS, MissingFact, Situation
from runtime.world import WorldModel
from tests.runtime.executive.fake_robot import small_world


def value(text: str, rock_at: str = "[0.55, 0.12]"):
    world = WorldModel(small_world(rock_at))
    return parse(text).evaluate(Situation({"OBJ": "Rock #12"}, world.view([]), None))


def test_grasp_across_the_width_when_nothing_is_in_the_way():
    assert value("GRASP_YAW(OBJ)") == pytest.approx(0.4)
    assert value("GRASP_SPAN(OBJ)") == pytest.approx(0.05)


def test_grasp_across_the_length_when_a_neighbour_is_in_the_palms_way():
    # the heavy block (at 0.35, 0.30) lies 12 cm from the rock along the rock's width axis
    rock_at = "[0.397, 0.19]"
    assert value("GRASP_YAW(OBJ)", rock_at) == pytest.approx(0.4 + math.pi / 2 - math.pi)
    assert value("GRASP_SPAN(OBJ)", rock_at) == pytest.approx(0.06)


def test_other_near_and_scan_height():
    assert value("OTHER_NEAR(OBJ, [0.35, 0.30, 0.7], 0.0)") is True  # over the block
    assert value("OTHER_NEAR(OBJ, [0.55, 0.12, 0.7], 0.015)") is False  # over the rock itself
    # near the block (6 cm tall) the scan passes 2 cm above it; far from it, above the rock
    assert value("SCAN_HEIGHT(OBJ, [0.40, 0.25, 0.625], 0.1)") == pytest.approx(0.08)
    assert value("SCAN_HEIGHT(OBJ, [0.60, -0.20, 0.625], 0.1)") == pytest.approx(0.065)


def test_world_functions_of_an_unknown_location_are_missing_facts():
    with pytest.raises(MissingFact) as caught:
        value("GRASP_YAW(OBJ)", "unknown, true_at: [0.5, 0.1]")
    assert caught.value.fact == ("Rock #12", "location")


def test_every_function_has_a_doc_and_an_arity():
    assert all(f.doc and f.arity >= 0 and f.kind in ("world", "sensor", "vector", "change")
               for f in FUNCTIONS.values())  # fmt: skip
