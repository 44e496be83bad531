"""Fuzzy membership functions of the command language (Zadeh 1965; seed 003, section 6).

A vague word names a fuzzy set: "big" is not a size but a degree, in [0, 1], to which each
object is big *in this scene*. Every function here maps plain numbers (volumes, weights,
distances, angles) to a degree; :mod:`runtime.language.reference` feeds them the world
model's numbers. The shapes (docs/command-language.md has the same formulas):

* relative size: ``mu_big(s, s_ref) = 1 / (1 + (s_ref / s) ** SIZE_STEEPNESS)``, where ``s``
  is the object's linear size (cube root of its box's volume, or its length for "long") and
  ``s_ref`` the geometric mean of the other members of its class; 0.5 at the reference,
  increasing, ``mu_small = 1 - mu_big``;
* weight: ``mu_heavy(w) = 1 / (1 + (HEAVY_HALF * LIFT_LIMIT / w) ** 4)``: 0.5 at half the lift
  limit, 0.94 at the limit; ``mu_light = 1 - mu_heavy``;
* nearness: ``mu_near(d) = 1 / (1 + (d / NEAR_HALF) ** 2)`` of the gap ``d`` between two
  boxes: 1 in contact, 0.5 at ``NEAR_HALF`` = 0.15 m, decreasing; ``mu_far = 1 - mu_near``;
* direction: ``mu_direction(angle) = cos(angle) ** 2`` for ``|angle| < pi/2``, else 0, where
  ``angle`` is between the direction from the landmark to the object and the named direction
  (left is +y from the robot at the origin looking along +x): 1 straight left, 0.5 at 45 deg;
* resting on: ``mu_on(gap, outside) = mu_touch(gap) * mu_inside(outside)``: the vertical gap
  between the object's bottom and the landmark's top (``1 / (1 + (gap / ON_GAP) ** 2)``) and
  how far the object's centre lies outside the landmark's top (``1 / (1 + (out / ON_OUT) **
  2)``).

Degrees combine with ``min`` (AND, :func:`conjunction`).

Examples
--------
>>> round(mu_big(0.08, 0.04), 3), mu_big(0.05, 0.05), round(mu_near(0.15), 2)
(0.985, 0.5, 0.5)
"""

from __future__ import annotations

import math
from collections.abc import Iterable

#: Steepness of relative size: a linear size 25 % above the reference is big to 0.8.
SIZE_STEEPNESS = 6.0
#: "heavy" is 0.5 at this fraction of the lift limit.
HEAVY_HALF = 0.5
#: Gap between boxes (m) at which "near" is 0.5.
NEAR_HALF = 0.15
#: Vertical gap (m) at which "resting on" is 0.5.
ON_GAP = 0.01
#: Distance (m) of the centre outside the landmark's top at which "on" is 0.5.
ON_OUT = 0.02
#: Positions among the members of a class ("the left rock"): spread (m) of the logistic.
POSITION_SPREAD = 0.05

#: Colours that are partly alike (symmetric): a grey thing is a little black.
RELATED_COLORS = {
    frozenset(("grey", "black")): 0.3,
    frozenset(("grey", "white")): 0.3,
    frozenset(("red", "orange")): 0.5,
    frozenset(("yellow", "orange")): 0.5,
    frozenset(("brown", "orange")): 0.3,
    frozenset(("red", "purple")): 0.3,
    frozenset(("blue", "purple")): 0.3,
}
#: The degree of what cannot be told: a colour word for an object of unknown colour, a
#: spatial relation of an object whose location is unknown.
UNKNOWN = 0.5

#: Classes that are partly alike: "the block" is a little true of a rock.
RELATED_CLASSES = {
    frozenset(("rock", "block")): 0.3,
    frozenset(("bar", "block")): 0.2,
}


def mu_big(size: float, reference: float) -> float:
    """Degree to which ``size`` is big against ``reference`` (same units, both > 0).

    Examples
    --------
    >>> [round(mu_big(s, 1.0), 2) for s in (0.5, 0.8, 1.0, 1.25, 2.0)]
    [0.02, 0.21, 0.5, 0.79, 0.98]
    """
    return 1.0 / (1.0 + (reference / size) ** SIZE_STEEPNESS)


def mu_small(size: float, reference: float) -> float:
    """The complement of :func:`mu_big`.

    Examples
    --------
    >>> round(mu_small(0.5, 1.0), 2)
    0.98
    """
    return 1.0 - mu_big(size, reference)


def mu_heavy(weight: float, lift_limit: float) -> float:
    """Degree to which ``weight`` (kg) is heavy for an arm lifting up to ``lift_limit``.

    Examples
    --------
    >>> [round(mu_heavy(w, lift_limit=1.5), 2) for w in (0.1, 0.75, 1.5, 3.0)]
    [0.0, 0.5, 0.94, 1.0]
    """
    if weight <= 0:
        return 0.0
    return 1.0 / (1.0 + (HEAVY_HALF * lift_limit / weight) ** 4)


def mu_light(weight: float, lift_limit: float) -> float:
    """The complement of :func:`mu_heavy`."""
    return 1.0 - mu_heavy(weight, lift_limit)


def mu_near(gap: float) -> float:
    """Degree to which two boxes ``gap`` metres apart (0 = touching) are near.

    Examples
    --------
    >>> [round(mu_near(d), 2) for d in (0.0, 0.05, 0.15, 0.3, 1.0)]
    [1.0, 0.9, 0.5, 0.2, 0.02]
    """
    return 1.0 / (1.0 + (max(gap, 0.0) / NEAR_HALF) ** 2)


def mu_far(gap: float) -> float:
    """The complement of :func:`mu_near`."""
    return 1.0 - mu_near(gap)


def mu_direction(angle: float) -> float:
    """Degree to which a direction ``angle`` radians off the named one still is it.

    Examples
    --------
    >>> [round(mu_direction(a), 2) for a in (0.0, math.pi / 4, math.pi / 2, math.pi)]
    [1.0, 0.5, 0.0, 0.0]
    """
    angle = math.remainder(angle, 2 * math.pi)
    if abs(angle) >= math.pi / 2:
        return 0.0
    return math.cos(angle) ** 2


def mu_on(gap: float, outside: float) -> float:
    """Degree to which a box rests on a top: vertical ``gap`` and horizontal ``outside`` (m).

    Parameters
    ----------
    gap : float
        Object's bottom minus the landmark's top (0 = resting on it).
    outside : float
        How far the object's centre lies outside the landmark's top (0 = above it).

    Examples
    --------
    >>> mu_on(0.0, 0.0), round(mu_on(0.01, 0.0), 2), round(mu_on(0.2, 0.0), 3)
    (1.0, 0.5, 0.002)
    """
    touch = 1.0 / (1.0 + (abs(gap) / ON_GAP) ** 2)
    inside = 1.0 / (1.0 + (max(outside, 0.0) / ON_OUT) ** 2)
    return touch * inside


def mu_position(coordinate: float, reference: float, increasing: bool = True) -> float:
    """Degree to which a coordinate lies beyond the others' (``the left rock``: y above).

    A logistic of ``(coordinate - reference) / POSITION_SPREAD``; decreasing when
    ``increasing`` is False (``the right rock``: y below the others').

    Examples
    --------
    >>> mu_position(0.1, 0.1), round(mu_position(0.2, 0.1), 2)
    (0.5, 0.88)
    >>> round(mu_position(0.2, 0.1, increasing=False), 2)
    0.12
    """
    z = (coordinate - reference) / POSITION_SPREAD
    if not increasing:
        z = -z
    return 1.0 / (1.0 + math.exp(-z))


def mu_color(word: str, color: str | None) -> float:
    """Degree to which an object of colour ``color`` (None: unknown) is ``word``.

    Examples
    --------
    >>> mu_color("grey", "grey"), mu_color("grey", "black"), mu_color("red", "blue")
    (1.0, 0.3, 0.0)
    """
    if color is None:
        return UNKNOWN
    if color == word:
        return 1.0
    return RELATED_COLORS.get(frozenset((word, color)), 0.0)


def mu_class(noun: str, cls: str) -> float:
    """Degree to which an object of class ``cls`` is what ``noun`` names (``*``: anything).

    Examples
    --------
    >>> mu_class("rock", "rock"), mu_class("block", "rock"), mu_class("cup", "rock")
    (1.0, 0.3, 0.0)
    >>> mu_class("*", "cup")
    1.0
    """
    if noun in ("*", cls):
        return 1.0
    return RELATED_CLASSES.get(frozenset((noun, cls)), 0.0)


def conjunction(degrees: Iterable[float]) -> float:
    """Fuzzy AND: the minimum (1 for no degree at all).

    Examples
    --------
    >>> conjunction([0.9, 0.4, 1.0]), conjunction([])
    (0.4, 1.0)
    """
    return min(degrees, default=1.0)


def geometric_mean(values: Iterable[float]) -> float | None:
    """The geometric mean of positive values, None for none.

    Examples
    --------
    >>> geometric_mean([1.0, 4.0]), geometric_mean([])
    (2.0, None)
    """
    logs = [math.log(v) for v in values]
    if not logs:
        return None
    return math.exp(sum(logs) / len(logs))
