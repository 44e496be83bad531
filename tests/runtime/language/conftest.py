"""Worlds for the language tests: the default world and small ones written on the spot."""

from __future__ import annotations

from pathlib import Path

import pytest

from runtime.world import WorldModel, load_world
from tests.conftest import PROJECT

ROCKS = PROJECT / "scenarios" / "worlds" / "rocks.yaml"

#: A world with two rocks of nearly the same size and a cup (for "the big rock" ambiguity).
TWO_ROCKS = """
world: two_rocks
arm: {base: [0.0, 0.0, 0.625], reach: 0.85, shoulder: [0.0, 0.0, 0.958]}
workspace: {min: [-0.2, -0.8, 0.605], max: [1.0, 0.8, 1.405], cell: 0.02}
surfaces:
  table: {kind: table, center: [0.4, 0.0, 0.3125], size: [1.2, 1.6, 0.625]}
  shelf: {kind: shelf, center: [0.35, -0.55, 0.72], size: [0.30, 0.20, 0.02]}
objects:
  "Rock #1": {class: rock, size: [0.060, 0.050, 0.045], on: table, at: [0.50, 0.10]}
  "Rock #2": {class: rock, size: [0.062, 0.051, 0.046], on: table, at: [0.50, -0.10]}
  cup: {class: cup, size: [0.10, 0.065, 0.065], pose: standing, on: table, at: [0.40, 0.25]}
"""


@pytest.fixture
def world() -> WorldModel:
    """A fresh model of the default world (three rocks, two bars, a cup, a heavy block)."""
    return WorldModel(load_world(ROCKS))


@pytest.fixture
def two_rocks(tmp_path: Path) -> WorldModel:
    """Two rocks whose sizes differ by about 3 %."""
    path = tmp_path / "two_rocks.yaml"
    path.write_text(TWO_ROCKS)
    return WorldModel(load_world(path))
