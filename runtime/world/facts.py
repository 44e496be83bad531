"""Facts and the layers of changes that mask them (seed 003 section 5.4, Figure 21).

A fact is a value under a key ``(subject, attribute)``: ``("Rock #12", "location")``,
``("hand", "holding")``. The *base* holds the world as it is (the description's facts, then
what execution changed); a :class:`Layer` holds the changes one plan step makes, and each of
its values masks the value of the same fact below it, so the latest value of a fact is found
by looking down the layers to the base, and nothing is ever copied. Explicit changes to
cells of the tessellation (``SET-EMPTY``, ``SET-OCCUP``) live in a layer beside its facts.

At planning time the changes are hypothetical; at execution time the executive compares a
finished step's hypothetical changes with what was sensed (:func:`compare`) and commits the
layer (it becomes actual) or rolls it back.

Examples
--------
>>> layer = Layer("PICKUP Rock #12")
>>> layer.set("hand", "holding", "Rock #12")
>>> dict(layer.facts), layer.hypothetical
({('hand', 'holding'): 'Rock #12'}, True)
>>> compare(layer, {("hand", "holding"): None})
[Mismatch(subject='hand', attribute='holding', expected='Rock #12', sensed=None)]
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from runtime.world.space import Cell
from runtime.world.specs import WorldError

#: A fact's key: (subject, attribute).
Fact = tuple[str, str]
#: The values facts hold: names, numbers, flags, vectors (``size``, ``location``), or None.
FactValue = str | float | bool | tuple[float, ...] | None

#: How far a sensed position may lie from the expected one and still match, metres: about
#: half the width of a small rock, larger than the simulation's settling and sensing error
#: (a few millimetres) and smaller than the gap between two objects of a placement.
POSITION_TOLERANCE = 0.03
#: How far a sensed yaw may turn from the expected one, radians (a box turned by pi is the
#: same box, so yaws are compared modulo pi).
YAW_TOLERANCE = 0.15
#: Relative tolerance of other numbers (a weight sensed through the wrist force).
RELATIVE_TOLERANCE = 0.1
#: Attributes whose values are positions.
POSITION_ATTRIBUTES = ("location",)

_serial = itertools.count(1)


class Layer:
    """One set of changes that masks the facts below it (one block of Figure 21).

    Made by :meth:`runtime.world.WorldModel.push_layer`, which places it on top of the
    model's stack; a layer made directly (as in the tests) is a free set of changes that
    :meth:`~runtime.world.WorldModel.view` can still look through.

    Parameters
    ----------
    label : str
        What made the changes (a node of the procedural net, "PICKUP Rock #12").
    hypothetical : bool
        True at planning time; :meth:`~runtime.world.WorldModel.commit` makes it actual.

    Examples
    --------
    >>> layer = Layer("PUTDOWN")
    >>> layer.set("Rock #12", "location", [0.35, -0.55, 0.7525])
    >>> layer.get("Rock #12", "location"), layer.version
    ((0.35, -0.55, 0.7525), 1)
    """

    def __init__(self, label: str, hypothetical: bool = True):
        self.label = label
        self.hypothetical = hypothetical
        #: A number that is different for every layer (in order of creation).
        self.serial = next(_serial)
        #: Counts the changes made, so a cached grid knows when it is stale.
        self.version = 0
        #: Set when the layer is rolled back or folded into the base: it takes no more changes.
        self.closed = False
        self._facts: dict[Fact, FactValue] = {}
        self._cells: dict[Cell, int] = {}

    @property
    def facts(self) -> Mapping[Fact, FactValue]:
        """The facts this layer changes, read-only."""
        return MappingProxyType(self._facts)

    @property
    def cells(self) -> Mapping[Cell, int]:
        """The cells this layer sets explicitly (to an occupant's index or -1), read-only."""
        return MappingProxyType(self._cells)

    def set(self, subject: str, attribute: str, value: FactValue | list[float]) -> None:
        """Change one fact in this layer (it masks the same fact below).

        A ``location`` or ``size`` is kept as a tuple of floats (or None).
        """
        self._check_open()
        self._facts[(subject, attribute)] = normalized(attribute, value)
        self.version += 1

    def get(self, subject: str, attribute: str, default: FactValue = None) -> FactValue:
        """This layer's own value of a fact, or ``default`` when it does not change it."""
        return self._facts.get((subject, attribute), default)

    def set_cell(self, cell: Cell, occupant: int) -> None:
        """Set one cell to an occupant's index (or -1, empty); see ``WorldModel.set_occup``."""
        self._check_open()
        self._cells[cell] = occupant
        self.version += 1

    def _check_open(self) -> None:
        if self.closed:
            raise WorldError(
                f"layer '{self.label}' was rolled back or committed: it takes no changes"
            )

    def __repr__(self) -> str:
        kind = "hypothetical" if self.hypothetical else "actual"
        return f"Layer({self.label!r}, {kind}, {len(self._facts)} facts, {len(self._cells)} cells)"


def normalized(attribute: str, value: FactValue | list[float]) -> FactValue:
    """A fact's value as stored: vectors as tuples of floats.

    Examples
    --------
    >>> normalized("location", [1, 2, 3]), normalized("weight", 0.25)
    ((1.0, 2.0, 3.0), 0.25)
    """
    if attribute in ("location", "size") and value is not None:
        if isinstance(value, str | bool | int | float) or len(value) != 3:
            raise ValueError(f"a {attribute} is three numbers (x, y, z), not {value!r}")
        return tuple(float(v) for v in value)
    if isinstance(value, list):
        return tuple(value)
    return value


@dataclass(frozen=True)
class Mismatch:
    """A fact whose sensed value differs from the hypothetical one.

    Examples
    --------
    >>> print(Mismatch("hand", "holding", "Rock #12", None))
    HOLDING(hand): expected 'Rock #12', sensed None
    """

    subject: str
    attribute: str
    expected: FactValue
    sensed: FactValue

    def __str__(self) -> str:
        return (
            f"{self.attribute.upper()}({self.subject}): expected {self.expected!r}, "
            f"sensed {self.sensed!r}"
        )


def compare(
    layer: Layer,
    sensed: Mapping[Fact, FactValue],
    *,
    position_tolerance: float = POSITION_TOLERANCE,
    yaw_tolerance: float = YAW_TOLERANCE,
    relative_tolerance: float = RELATIVE_TOLERANCE,
) -> list[Mismatch]:
    """The facts a layer changed that the sensed world does not confirm (seed 003, 5.4).

    Only facts both in the layer and in ``sensed`` are compared (what was not sensed is not
    contradicted). Positions match within ``position_tolerance`` metres (Euclidean), yaws
    within ``yaw_tolerance`` radians modulo pi, other numbers within ``relative_tolerance``
    of the expected value; everything else must be equal.

    Parameters
    ----------
    layer : Layer
        The hypothetical changes of a finished step.
    sensed : mapping of (subject, attribute) to value
        What the sensors say now.

    Returns
    -------
    list of Mismatch
        In the layer's order; empty when the step did what it was planned to do.

    Examples
    --------
    >>> layer = Layer("PUTDOWN")
    >>> layer.set("Rock #12", "location", (0.35, -0.55, 0.75))
    >>> compare(layer, {("Rock #12", "location"): (0.36, -0.55, 0.75)})
    []
    >>> len(compare(layer, {("Rock #12", "location"): (0.45, -0.55, 0.75)}))
    1
    """
    mismatches = []
    for (subject, attribute), expected in layer.facts.items():
        if (subject, attribute) not in sensed:
            continue
        value = normalized(attribute, sensed[(subject, attribute)])
        if not _matches(
            attribute, expected, value, position_tolerance, yaw_tolerance, relative_tolerance
        ):
            mismatches.append(Mismatch(subject, attribute, expected, value))
    return mismatches


def _matches(
    attribute: str,
    expected: FactValue,
    sensed: FactValue,
    position_tolerance: float,
    yaw_tolerance: float,
    relative_tolerance: float,
) -> bool:
    if expected is None or sensed is None:
        return expected is sensed
    if attribute in POSITION_ATTRIBUTES:
        return math.dist(expected, sensed) <= position_tolerance  # type: ignore[arg-type]
    if attribute == "yaw":
        turn = (float(sensed) - float(expected)) % math.pi  # type: ignore[arg-type]
        return min(turn, math.pi - turn) <= yaw_tolerance
    numbers = (int, float)
    if isinstance(expected, numbers) and isinstance(sensed, numbers):
        if isinstance(expected, bool) or isinstance(sensed, bool):
            return expected == sensed
        return math.isclose(expected, sensed, rel_tol=relative_tolerance, abs_tol=1e-9)
    return expected == sensed
