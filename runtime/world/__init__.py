"""The world model of seed 003 section 5: what the robot believes about its world.

* :mod:`runtime.world.specs`, :mod:`runtime.world.description`: the frozen records of a world
  file (:class:`WorldDescription`, :class:`ObjectSpec`, ...), and random initial placements;
* :mod:`runtime.world.loader`: :func:`load_world` reads ``scenarios/worlds/*.yaml`` with
  located errors (the format is ``docs/world-format.md``);
* :mod:`runtime.world.geometry`: footprints of boxes resting on surfaces;
* :mod:`runtime.world.space`: the tessellated space (cubes, cells of a box);
* :mod:`runtime.world.facts`: facts, the :class:`Layer` s of changes that mask them, and
  :func:`compare` (hypothetical against sensed);
* :mod:`runtime.world.base`: the actual facts and the occupancy painted from them;
* :mod:`runtime.world.queries`: the queries of sections 5.2-5.3, shared by model and views;
* :mod:`runtime.world.model`: :class:`WorldModel` (the stack of layers) and :class:`WorldView`.

Examples
--------
>>> world = load_world("scenarios/worlds/rocks.yaml")
>>> [name for name, spec in world.objects.items() if spec.cls == "rock"]
['Rock #12', 'Rock #3', 'Rock #7']
"""

from runtime.world.base import HAND, OBSTACLE
from runtime.world.description import WorldDescription
from runtime.world.facts import Layer, Mismatch, compare
from runtime.world.geometry import Footprint, Vector
from runtime.world.loader import load_world, parse_world
from runtime.world.model import WorldModel, WorldView
from runtime.world.queries import WorldQueries
from runtime.world.space import EMPTY, Cell, Tessellation
from runtime.world.specs import (
    ArmSpec,
    ObjectSpec,
    PlacementSpec,
    SurfaceSpec,
    WorkspaceSpec,
    WorldError,
)

__all__ = [
    "EMPTY",
    "HAND",
    "OBSTACLE",
    "ArmSpec",
    "Cell",
    "Footprint",
    "Layer",
    "Mismatch",
    "ObjectSpec",
    "PlacementSpec",
    "SurfaceSpec",
    "Tessellation",
    "Vector",
    "WorkspaceSpec",
    "WorldDescription",
    "WorldError",
    "WorldModel",
    "WorldQueries",
    "WorldView",
    "compare",
    "load_world",
    "parse_world",
]
