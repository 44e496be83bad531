"""Random initial placements (``--seed K``): inside the region, apart, deterministic."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from compiler.errors import PomdpcError
from runtime.world import Footprint, WorldModel, load_world
from tests.conftest import PROJECT

WORLD = load_world(PROJECT / "scenarios" / "worlds" / "rocks.yaml")


def gap(a: Footprint, b: Footprint) -> float:
    """The distance between two rectangles that do not overlap (vertex to edge, both ways)."""
    best = math.inf
    for p, q in ((a.corners(), b.corners()), (b.corners(), a.corners())):
        for point in p:
            for k in range(4):
                start, end = q[k], q[(k + 1) % 4]
                t = np.clip(
                    np.dot(point - start, end - start) / np.dot(end - start, end - start), 0, 1
                )
                best = min(best, float(np.linalg.norm(point - (start + t * (end - start)))))
    return best


def test_gap():
    assert gap(Footprint(0, 0, 1, 1, 0), Footprint(3, 0, 1, 1, 0)) == pytest.approx(1.0)
    assert gap(Footprint(0, 0, 1, 1, 0), Footprint(3, 3, 1, 1, 0)) == pytest.approx(2**0.5)


@pytest.mark.parametrize("seed", range(10))
def test_placements_are_in_the_region_and_apart(seed):
    placed = WORLD.randomized(np.random.default_rng(seed))
    spec = WORLD.placement
    table_top = WORLD.surfaces["table"].top
    boxes = []
    for name in spec.objects:
        obj = placed.objects[name]
        x, y, z = obj.location
        assert spec.low[0] <= x <= spec.high[0] and spec.low[1] <= y <= spec.high[1]
        assert z == pytest.approx(table_top + obj.height / 2)
        assert obj.location == obj.true_location
        boxes.append(obj.footprint())
    for n, a in enumerate(boxes):
        for b in boxes[n + 1 :]:
            assert not a.overlaps(b)
            assert gap(a, b) >= spec.clearance - 1e-9
    WorldModel(placed)  # and the model builds from it


def test_placements_are_deterministic_and_differ_between_seeds():
    first = WORLD.randomized(np.random.default_rng(4)).objects
    again = WORLD.randomized(np.random.default_rng(4)).objects
    other = WORLD.randomized(np.random.default_rng(5)).objects
    assert first == again
    assert first["Rock #12"].location != other["Rock #12"].location
    assert first["Rock #12"].yaw != WORLD.objects["Rock #12"].yaw


def test_a_crowded_region_is_refused():
    tiny = dataclasses.replace(WORLD.placement, low=(0.5, 0.0), high=(0.52, 0.02))
    crowded = dataclasses.replace(WORLD, placement=tiny)
    with pytest.raises(PomdpcError, match="cannot place 7 objects at random"):
        crowded.randomized(np.random.default_rng(0))
