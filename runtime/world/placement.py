"""Random initial placements: the objects of a placement at random positions and yaws.

Each object of the placement in turn draws a box centre uniformly in the region and a yaw
uniformly in [-pi/2, pi/2); a draw is kept when the footprint lies on the surface's top and
keeps ``clearance`` from every box placed so far and every object that stays where it is.
After :data:`TRIES_PER_OBJECT` failed draws the whole placement starts again, at most
:data:`ROUNDS` times; then the region is too crowded and a :class:`PomdpcError` says so. Only
the generator passed in is used, so a seed gives one placement.

Examples
--------
>>> import numpy as np
>>> table = SurfaceSpec("table", "table", (0.5, 0.0, 0.3), (1.0, 1.0, 0.6))
>>> rock = ObjectSpec("r", "rock", (0.06, 0.05, 0.04), "table", (0.5, 0.0, 0.62))
>>> spec = PlacementSpec("table", (0.3, -0.2), (0.7, 0.2), ("r",))
>>> placed = randomized_objects({"r": rock}, {"table": table}, spec, np.random.default_rng(1))
>>> 0.3 <= placed["r"].location[0] <= 0.7, placed["r"].location[2] == rock.location[2]
(True, True)
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from compiler.errors import PomdpcError
from runtime.world.geometry import Footprint
from runtime.world.specs import ObjectSpec, PlacementSpec, SurfaceSpec

#: Draws per object before the whole placement is started again.
TRIES_PER_OBJECT = 200
#: Fresh starts before the placement is refused.
ROUNDS = 20


def randomized_objects(
    objects: dict[str, ObjectSpec],
    surfaces: dict[str, SurfaceSpec],
    placement: PlacementSpec,
    rng: np.random.Generator,
) -> dict[str, ObjectSpec]:
    """The objects with those of ``placement`` moved to random free spots.

    Parameters
    ----------
    objects : dict of str to ObjectSpec
        Every object of the world (the others stay and are kept clear of).
    surfaces : dict of str to SurfaceSpec
    placement : PlacementSpec
    rng : numpy.random.Generator
        The only source of randomness.

    Returns
    -------
    dict of str to ObjectSpec
        A new mapping in the same order; a placed object at ``at: unknown`` keeps no believed
        location and gets a new ``true_location``.

    Raises
    ------
    PomdpcError
        When the objects cannot be placed (the region is too small for them).
    """
    surface = surfaces[placement.on]
    fixed = [
        spec.footprint()
        for name, spec in objects.items()
        if name not in placement.objects
        and spec.on == placement.on
        and spec.true_location is not None
    ]
    for _ in range(ROUNDS):
        placed = _one_round(objects, surface, placement, fixed, rng)
        if placed is not None:
            return {name: placed.get(name, spec) for name, spec in objects.items()}
    raise PomdpcError(
        f"cannot place {len(placement.objects)} objects at random in the region "
        f"{list(placement.low)}-{list(placement.high)} on '{placement.on}' "
        f"keeping {placement.clearance} m between them",
        hint="widen the region, lower the clearance or place fewer objects",
    )


def _one_round(
    objects: dict[str, ObjectSpec],
    surface: SurfaceSpec,
    placement: PlacementSpec,
    fixed: list[Footprint],
    rng: np.random.Generator,
) -> dict[str, ObjectSpec] | None:
    """One attempt at placing every object, or None when one of them finds no spot."""
    taken = list(fixed)
    placed: dict[str, ObjectSpec] = {}
    for name in placement.objects:
        spec = objects[name]
        for _ in range(TRIES_PER_OBJECT):
            x = float(rng.uniform(placement.low[0], placement.high[0]))
            y = float(rng.uniform(placement.low[1], placement.high[1]))
            yaw = float(rng.uniform(-math.pi / 2, math.pi / 2))
            where = (x, y, surface.top + spec.height / 2)
            believed = where if spec.location is not None else None
            moved = dataclasses.replace(
                spec, yaw=yaw, on=surface.name, location=believed, true_location=where
            )
            box = moved.footprint(where)
            if not box.inside(surface.top_low, surface.top_high):
                continue
            if any(box.overlaps(other, placement.clearance) for other in taken):
                continue
            taken.append(box)
            placed[name] = moved
            break
        else:
            return None
    return placed
