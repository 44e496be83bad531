"""Memberships of scene things in the fuzzy sets words name: adjectives and relations.

The numbers come from the world model through :class:`runtime.language.scene.Scene`; the
shapes are the functions of :mod:`runtime.language.fuzzy`. Relative adjectives compare a thing
with its *peers*, the other members of the class the noun names (``big`` in ``the big rock``
is big among the rocks of this scene); a thing without peers has every relative adjective to
degree 1 (the only bar is the big bar and the small one). Spatial relations are seen from the
robot, standing at the origin looking along +x: left is +y, in front of X is between the
robot and X (-x), behind X is beyond it (+x).

Examples
--------
>>> DIRECTION_ANGLES["LEFT_OF"], DIRECTION_ANGLES["BEHIND"]
(1.5707963267948966, 0.0)
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from runtime.language.fuzzy import (
    UNKNOWN,
    geometric_mean,
    mu_big,
    mu_color,
    mu_direction,
    mu_far,
    mu_heavy,
    mu_light,
    mu_near,
    mu_on,
    mu_position,
    mu_small,
)
from runtime.language.scene import Box, Scene, Thing

#: Direction (angle in the x-y plane, from +x towards +y) of each directional relation.
DIRECTION_ANGLES = {
    "LEFT_OF": math.pi / 2,
    "RIGHT_OF": -math.pi / 2,
    "FRONT_OF": math.pi,
    "BEHIND": 0.0,
    "LEFT": math.pi / 2,
    "RIGHT": -math.pi / 2,
    "FRONT": math.pi,
    "BACK": 0.0,
}


def dimensions(scene: Scene, thing: Thing) -> tuple[float, float, float]:
    """Length, width, depth of a thing's box (decreasing)."""
    if thing.is_surface:
        assert thing.box is not None
        sides = [h - lo for lo, h in zip(thing.box.low, thing.box.high, strict=True)]
        return tuple(sorted(sides, reverse=True))  # type: ignore[return-value]
    world = scene.world
    return world.length(thing.name), world.width(thing.name), world.depth(thing.name)


def linear_size(scene: Scene, thing: Thing) -> float:
    """The cube root of a thing's box volume: its size along one axis, in metres.

    Examples
    --------
    >>> round((0.08 * 0.065 * 0.05) ** (1 / 3), 4)
    0.0638
    """
    length, width, depth = dimensions(scene, thing)
    return (length * width * depth) ** (1 / 3)


def _position(scene: Scene, thing: Thing, adjective: str) -> float:
    """The coordinate a position adjective is about, increasing in its direction."""
    assert thing.box is not None
    x, y, _ = thing.box.center
    if adjective == "LEFT":
        return y
    if adjective == "RIGHT":
        return -y
    if adjective == "FRONT":
        return -x  # nearer the robot
    if adjective == "BACK":
        return x
    distance = math.hypot(x, y)  # NEAR / FAR: to the robot at the origin
    return -distance if adjective == "NEAR" else distance


def adjective_degree(scene: Scene, adjective: str, thing: Thing, peers: Sequence[Thing]) -> float:
    """Degree to which ``thing`` is ``adjective`` among ``peers`` (itself excluded).

    Parameters
    ----------
    scene : Scene
    adjective : str
        ``BIG``, ``SMALL``, ``LONG``, ``SHORT``, ``HEAVY``, ``LIGHT``, a colour word, or a
        position ``LEFT``, ``RIGHT``, ``FRONT``, ``BACK``, ``NEAR``, ``FAR``.
    thing : Thing
    peers : sequence of Thing
        The other members of the class.

    Returns
    -------
    float
        In [0, 1].
    """
    others = [p for p in peers if p.name != thing.name]
    if adjective in ("BIG", "SMALL", "LONG", "SHORT"):
        if adjective in ("BIG", "SMALL"):
            measure = linear_size
        else:

            def measure(scene: Scene, t: Thing) -> float:
                return dimensions(scene, t)[0]

        reference = geometric_mean(measure(scene, p) for p in others)
        if reference is None:
            return 1.0
        value = measure(scene, thing)
        grows = adjective in ("BIG", "LONG")
        return mu_big(value, reference) if grows else mu_small(value, reference)
    if adjective in ("HEAVY", "LIGHT"):
        if thing.is_surface:
            return 1.0 if adjective == "HEAVY" else 0.0
        weight = scene.world.weight(thing.name)
        limit = scene.world.lift_limit()
        return mu_heavy(weight, limit) if adjective == "HEAVY" else mu_light(weight, limit)
    if adjective in ("LEFT", "RIGHT", "FRONT", "BACK", "NEAR", "FAR"):
        if thing.box is None:
            return UNKNOWN
        placed = [p for p in others if p.box is not None]
        if not placed:
            return 1.0
        reference = sum(_position(scene, p, adjective) for p in placed) / len(placed)
        return mu_position(_position(scene, thing, adjective), reference)
    color = None if thing.is_surface else scene.world.color(thing.name)
    return mu_color(adjective, color)


def relation_degree(relation: str, subject: Box | None, landmark: Box | None) -> float:
    """Degree to which a box stands in ``relation`` to a landmark's box.

    Parameters
    ----------
    relation : str
        ``NEAR``, ``AT``, ``TO`` (near), ``FAR_FROM``, ``LEFT_OF``, ``RIGHT_OF``,
        ``FRONT_OF``, ``BEHIND`` (directions from the robot's view), ``ON``, ``IN``
        (resting on the landmark's top).
    subject, landmark : Box or None
        None for a thing whose location is not known (degree :data:`UNKNOWN`).

    Returns
    -------
    float
        In [0, 1].

    Examples
    --------
    >>> cup = Box((0.0, 0.0, 0.0), (0.1, 0.1, 0.1))
    >>> left = Box((0.0, 0.2, 0.0), (0.1, 0.3, 0.1))
    >>> relation_degree("LEFT_OF", left, cup), relation_degree("RIGHT_OF", left, cup)
    (1.0, 0.0)
    >>> round(relation_degree("NEAR", left, cup), 2)  # 0.1 m apart
    0.69
    """
    if subject is None or landmark is None:
        return UNKNOWN
    gap = subject.gap(landmark)
    if relation in ("NEAR", "AT", "TO"):
        return mu_near(gap)
    if relation == "FAR_FROM":
        return mu_far(gap)
    if relation in ("ON", "IN"):
        return mu_on(subject.low[2] - landmark.high[2], landmark.outside_top(subject.center))
    sx, sy, _ = subject.center
    lx, ly, _ = landmark.center
    if math.hypot(sx - lx, sy - ly) < 1e-9:
        return 0.0
    angle = math.atan2(sy - ly, sx - lx) - DIRECTION_ANGLES[relation]
    return mu_direction(angle)
