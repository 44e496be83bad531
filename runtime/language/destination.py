"""Where an object goes: a destination phrase -> a surface and a target point.

* ``on/onto/in/to X`` for a surface X: DEST = X, TARGET = ``world.free_spot(X, obj)`` (the
  world model's choice of a free place on its top); an error when there is no room.
* ``at the center of X`` (and ``the left/right/front/back end of X``): the point on X's top,
  the box centre at ``top + height / 2``; the end points keep the object's box inside the top.
  An error when that place is taken.
* ``near/next to/left of/right of/in front of/behind/far from X``: the best free place on the
  surface X rests on (X itself when X is the table-like bottom surface): candidate centres on
  a :data:`GRID` metre grid over the top, kept where the object's box fits (inside the top,
  :data:`~runtime.language.scene.CLEARANCE` from the other boxes, not under another surface,
  in the arm's reach), scored by the relation's degree AND (min) nearness to X
  (``mu_near``; for ``far from`` the degree alone); the highest score wins, the nearer to
  the object's current place among equals. An error when nothing fits or the best place is
  less than :data:`~runtime.language.reference.FLOOR` true.
* a direction alone (``to the left``): the object's own place moved by :data:`STEP` (halved
  until it fits, down to :data:`GRID`) that way, on the surface it rests on.

Examples
--------
>>> STEP, GRID
(0.1, 0.02)
"""

from __future__ import annotations

import math

import numpy as np

from runtime.language.fuzzy import mu_near
from runtime.language.memberships import DIRECTION_ANGLES, relation_degree
from runtime.language.reference import FLOOR, Resolver
from runtime.language.scene import Scene, object_box, object_height
from runtime.language.structure import RELATION_WORDS, Clarify, Destination, NounGroup, Part
from runtime.language.words import CommandError, at
from runtime.world.geometry import Vector

#: Spacing (m) of the candidate places a relation is scored at (the world's cube size).
GRID = 0.02
#: How far (m) "to the left" moves an object.
STEP = 0.1
#: Relations that name a surface's top when the landmark is a surface.
ONTO = ("ON", "IN", "TO", "AT")


def _rounded(point: Vector) -> Vector:
    return (round(point[0], 4), round(point[1], 4), round(point[2], 4))


class Destinations:
    """Targets for destination phrases, in one scene.

    Parameters
    ----------
    resolver : Resolver
    """

    def __init__(self, resolver: Resolver) -> None:
        self.resolver = resolver
        self.scene: Scene = resolver.scene

    def target(self, obj: str, destination: Destination) -> tuple[str, Vector] | Clarify:
        """The surface and the box-centre point ``obj`` goes to, or a question.

        Raises
        ------
        CommandError
            When the destination is not a place ``obj`` fits, at the destination's column.
        """
        landmark = destination.landmark
        if landmark is None:
            return self._direction(obj, destination)
        if isinstance(landmark, Part):
            return self._part(obj, landmark, destination)
        found = self.resolver.resolve(landmark, surfaces=True)
        if isinstance(found, Clarify):
            return found
        if found == obj:
            raise CommandError(
                f"{obj} cannot go {RELATION_WORDS[destination.relation]} itself",
                at(landmark.column),
            )
        if destination.relation in ONTO and found in self.scene.surfaces:
            spot = self.scene.world.free_spot(found, obj)
            if spot is None:
                raise CommandError(
                    f"no room for {obj} on the {found}",
                    at(destination.column),
                    hint="clear some space or choose another place",
                )
            return found, _rounded(spot)
        if destination.relation in ("ON", "IN"):
            raise CommandError(
                f"{obj} can only be put on a surface, not on {found}",
                at(landmark.column),
                hint="surfaces: " + ", ".join(self.scene.surfaces),
            )
        relation = "NEAR" if destination.relation in ("AT", "TO") else destination.relation
        return self._relation(obj, relation, found, destination)

    def _surface_of(self, obj: str, group: NounGroup) -> str:
        found = self.resolver.resolve(group, surfaces=True)
        if isinstance(found, Clarify) or found not in self.scene.surfaces:
            raise CommandError(
                f"the {group.head()} is not a surface {obj} can be put on",
                at(group.column),
                hint="surfaces: " + ", ".join(self.scene.surfaces),
            )
        return found

    def _part(self, obj: str, part: Part, destination: Destination) -> tuple[str, Vector]:
        surface = self._surface_of(obj, part.of)
        top = self.scene.surfaces[surface].box
        found = object_box(self.scene.world, obj, (0.0, 0.0, 0.0))
        assert top is not None and found is not None
        hx, hy = found[1].half_extent()
        z = top.high[2] + object_height(self.scene.world, obj) / 2
        cx, cy, _ = top.center
        x, y = {
            "CENTER": (cx, cy),
            "LEFT_END": (cx, top.high[1] - hy - GRID / 2),
            "RIGHT_END": (cx, top.low[1] + hy + GRID / 2),
            "FRONT_END": (top.low[0] + hx + GRID / 2, cy),
            "BACK_END": (top.high[0] - hx - GRID / 2, cy),
        }[part.part]
        spot = (x, y, z)
        if not self.scene.fits(obj, surface, spot):
            raise CommandError(
                f"{obj} does not fit at the {part.part.lower().replace('_', ' ')} of the {surface}",
                at(destination.column),
                hint=f"something is in the way, or it is out of reach; try 'on the {surface}'",
            )
        return surface, _rounded(spot)

    def _candidates(self, obj: str, surface: str) -> list[Vector]:
        top = self.scene.surfaces[surface].box
        assert top is not None
        z = top.high[2] + object_height(self.scene.world, obj) / 2
        xs, ys = np.meshgrid(
            np.arange(top.low[0] + GRID / 2, top.high[0], GRID),
            np.arange(top.low[1] + GRID / 2, top.high[1], GRID),
            indexing="ij",
        )
        xs, ys = xs.ravel(), ys.ravel()
        clear = self.scene.clear_places(obj, surface, xs, ys)
        return [(float(x), float(y), z) for x, y in zip(xs[clear], ys[clear], strict=True)]

    def _relation(
        self, obj: str, relation: str, landmark: str, destination: Destination
    ) -> tuple[str, Vector]:
        thing = self.scene.thing(landmark)
        surface = self.scene.surface_under(thing) if thing.box is not None else None
        if surface is None:
            if not thing.is_surface:
                raise CommandError(f"where {landmark} is, is not known", at(destination.column))
            surface = landmark
        here = self.scene.world.location(obj)
        scored: list[tuple[float, float, Vector]] = []
        for point in self._candidates(obj, surface):
            found = object_box(self.scene.world, obj, point)
            assert found is not None and thing.box is not None
            box = found[0]
            degree = relation_degree(relation, box, thing.box)
            if relation != "FAR_FROM":
                degree = min(degree, mu_near(box.gap(thing.box)))
            moved = math.dist(point[:2], here[:2]) if here is not None else 0.0
            scored.append((round(degree, 2), moved, point))  # equal to 0.01: the nearer wins
        scored.sort(key=lambda s: (-s[0], s[1]))
        reachable = next((s for s in scored if self.scene.world.arm_reach(s[2])), None)
        words = f"{RELATION_WORDS[relation]} {landmark}"
        if reachable is None or reachable[0] < FLOOR:
            hint = (
                f"the best place on the {surface} is only {reachable[0]:.2f} {words}"
                if reachable is not None
                else f"the {surface} has no room for it within reach"
            )
            raise CommandError(
                f"no free place for {obj} {words}", at(destination.column), hint=hint
            )
        return surface, _rounded(reachable[2])

    def _direction(self, obj: str, destination: Destination) -> tuple[str, Vector]:
        thing = self.scene.objects[obj]
        surface = self.scene.surface_under(thing)
        if thing.box is None or surface is None:
            raise CommandError(
                f"where {obj} is, is not known, so '{destination}' says nothing",
                at(destination.column),
            )
        x, y, z = self.scene.world.location(obj)  # type: ignore[misc]
        angle = DIRECTION_ANGLES[destination.relation]
        step = STEP
        while step >= GRID - 1e-9:
            spot = (x + step * math.cos(angle), y + step * math.sin(angle), z)
            if self.scene.fits(obj, surface, spot):
                return surface, _rounded(spot)
            step /= 2
        raise CommandError(
            f"{obj} cannot move {destination.relation.lower()}: something is in the way",
            at(destination.column),
            hint="or it would leave the surface or the arm's reach",
        )
