"""The world model of seed 003 section 5: what the robot believes about its world.

* :mod:`runtime.world.specs`, :mod:`runtime.world.description`: the frozen records of a world
  file (:class:`WorldDescription`, :class:`ObjectSpec`, ...), and random initial placements;
* :mod:`runtime.world.loader`: :func:`load_world` reads ``scenarios/worlds/*.yaml`` with
  located errors (the format is ``docs/world-format.md``);
* :mod:`runtime.world.geometry`: footprints of boxes resting on surfaces.

Examples
--------
>>> world = load_world("scenarios/worlds/rocks.yaml")
>>> [name for name, spec in world.objects.items() if spec.cls == "rock"]
['Rock #12', 'Rock #3', 'Rock #7']
"""

from runtime.world.description import WorldDescription
from runtime.world.geometry import Footprint, Vector
from runtime.world.loader import load_world, parse_world
from runtime.world.specs import ArmSpec, ObjectSpec, PlacementSpec, SurfaceSpec, WorkspaceSpec

__all__ = [
    "ArmSpec",
    "Footprint",
    "ObjectSpec",
    "PlacementSpec",
    "SurfaceSpec",
    "Vector",
    "WorkspaceSpec",
    "WorldDescription",
    "load_world",
    "parse_world",
]
