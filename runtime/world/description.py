"""A whole world file as one frozen record: :class:`WorldDescription`.

Examples
--------
>>> import numpy as np
>>> from runtime.world.loader import load_world
>>> world = load_world("scenarios/worlds/one_rock.yaml")
>>> world.name, sorted(world.surfaces), list(world.objects)
('one_rock', ['shelf', 'table'], ['Rock #12'])
>>> moved = world.randomized(np.random.default_rng(3))
>>> moved.objects["Rock #12"].location != world.objects["Rock #12"].location
True
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from runtime.world.placement import randomized_objects
from runtime.world.specs import ArmSpec, ObjectSpec, PlacementSpec, SurfaceSpec, WorkspaceSpec


@dataclass(frozen=True, eq=False)
class WorldDescription:
    """What a world file says: the arm, the workspace, furniture, objects, random placement.

    Parameters
    ----------
    name : str
    arm : ArmSpec
    workspace : WorkspaceSpec
    surfaces : dict of str to SurfaceSpec
        In file order; treat as read-only.
    objects : dict of str to ObjectSpec
        In file order; treat as read-only.
    placement : PlacementSpec or None
        What :meth:`randomized` moves.
    path : str
        The file it was read from ("" when built in code).
    """

    name: str
    arm: ArmSpec
    workspace: WorkspaceSpec
    surfaces: dict[str, SurfaceSpec]
    objects: dict[str, ObjectSpec]
    placement: PlacementSpec | None = None
    path: str = ""

    def randomized(self, rng: np.random.Generator) -> WorldDescription:
        """A new description with the placement's objects at random free positions and yaws.

        Parameters
        ----------
        rng : numpy.random.Generator
            The only source of randomness: the same generator state gives the same placement.

        Returns
        -------
        WorldDescription
            This description itself when it has no ``placement``.

        Raises
        ------
        PomdpcError
            When the objects do not fit in the region (see :mod:`runtime.world.placement`).
        """
        if self.placement is None:
            return self
        objects = randomized_objects(self.objects, self.surfaces, self.placement, rng)
        return dataclasses.replace(self, objects=objects)
