"""What a world file describes: the arm, the tessellated workspace, furniture and objects.

Frozen records read by :func:`runtime.world.load_world` (the format is ``docs/world-format.md``).
They describe the world as the robot believes it at the start; the simulation builds its ground
truth from the same records (an object at ``at: unknown`` has no believed location, only the
``true_location`` the simulation uses). Units: metres, kilograms, radians; z is up.

Examples
--------
>>> rock = ObjectSpec("Rock #1", "rock", (0.06, 0.05, 0.04), "table", (0.5, 0.0, 0.645))
>>> rock.length, rock.height, rock.footprint().half_extent()
(0.06, 0.04, (0.03, 0.025))
"""

from __future__ import annotations

from dataclasses import dataclass, field

from compiler.errors import PomdpcError
from runtime.world.geometry import Footprint, Vector, footprint, height

#: The kinds of furniture a world may have (each is a box whose top objects rest on).
SURFACE_KINDS = ("table", "shelf", "vehicle", "tray", "box")
#: The values of the physical features of seed 003 section 5.3.4.
BALANCES = ("even", "uneven")
TEXTURES = ("smooth", "rough", "irregular")
PLIABILITIES = ("hard", "firm", "soft")
ELASTICITIES = ("elastic", "plastic")


class WorldError(PomdpcError, ValueError):
    """A question or change the world model cannot answer or make (an unknown object name)."""


@dataclass(frozen=True)
class ArmSpec:
    """Where the arm stands and how far it reaches (``ARM-REACH``, 5.2).

    Parameters
    ----------
    base : Vector
        The arm's base on the table top.
    reach : float
        Largest distance from ``shoulder`` the hand can reach.
    shoulder : Vector
        The point reach is measured from.
    lift_limit : float
        Heaviest object the arm lifts, kilograms: heavier ones are pushed (``HEAVY``, the
        executive's PUT plan; "heavy" in the command language is graded against it).
    """

    base: Vector
    reach: float
    shoulder: Vector
    lift_limit: float = 1.5


@dataclass(frozen=True)
class WorkspaceSpec:
    """The tessellated box of section 5.2: cubes of ``cell`` metres from ``low`` to ``high``.

    Examples
    --------
    >>> WorkspaceSpec((0.0, 0.0, 0.0), (1.0, 0.5, 0.25), 0.05).shape
    (20, 10, 5)
    """

    low: Vector
    high: Vector
    cell: float

    @property
    def shape(self) -> tuple[int, int, int]:
        """Cells along x, y, z (a partial cell at the far side counts as one)."""
        return tuple(  # type: ignore[return-value]
            max(1, int(-(-round((h - lo) / self.cell, 9) // 1)))
            for lo, h in zip(self.low, self.high, strict=True)
        )

    def contains(self, point: Vector) -> bool:
        """True when ``point`` lies in the workspace box (faces included)."""
        return all(lo <= p <= h for lo, p, h in zip(self.low, point, self.high, strict=True))


@dataclass(frozen=True)
class SurfaceSpec:
    """A piece of furniture: a fixed box whose top objects stand on.

    Examples
    --------
    >>> shelf = SurfaceSpec("shelf", "shelf", (0.35, -0.55, 0.72), (0.3, 0.2, 0.02))
    >>> round(shelf.top, 3), shelf.top_low, shelf.top_high
    (0.73, (0.2, -0.65), (0.5, -0.45))
    """

    name: str
    kind: str
    center: Vector
    size: Vector

    @property
    def top(self) -> float:
        """z of the top face."""
        return self.center[2] + self.size[2] / 2

    @property
    def bottom(self) -> float:
        """z of the bottom face."""
        return self.center[2] - self.size[2] / 2

    @property
    def top_low(self) -> tuple[float, float]:
        """The (x, y) corner of the top area nearest the origin."""
        return (
            round(self.center[0] - self.size[0] / 2, 12),
            round(self.center[1] - self.size[1] / 2, 12),
        )

    @property
    def top_high(self) -> tuple[float, float]:
        """The far (x, y) corner of the top area."""
        return (
            round(self.center[0] + self.size[0] / 2, 12),
            round(self.center[1] + self.size[1] / 2, 12),
        )

    def footprint(self) -> Footprint:
        """The top area as a footprint (surfaces are axis-aligned)."""
        return Footprint(self.center[0], self.center[1], self.size[0] / 2, self.size[1] / 2, 0.0)


@dataclass(frozen=True)
class ObjectSpec:
    """An object by its enclosing box and physical features (seed 003 section 5.3).

    Parameters
    ----------
    name : str
        As the user names it ("Rock #12").
    cls : str
        The class nouns refer to ("rock", "bar", "cup", ...).
    size : (float, float, float)
        Length, width, depth of the enclosing box, decreasing (5.3.1).
    on : str
        The surface it rests on.
    location : Vector or None
        The centre of the box; None when the robot does not know where it is.
    yaw : float
        Orientation about z of the footprint's first axis (the length axis when lying).
    pose : {"lying", "standing"}
        Lying: depth vertical; standing: length vertical.
    weight : float
        Kilograms.
    balance, surface, pliable, elastic : str
        The features of 5.3.4 (``surface`` is the texture: smooth, rough, irregular).
    breakable : bool
    color : str or None
    true_location : Vector or None
        Where the object really is (for the simulation); equals ``location`` when it is known.
    """

    name: str
    cls: str
    size: tuple[float, float, float]
    on: str
    location: Vector | None
    yaw: float = 0.0
    pose: str = "lying"
    weight: float = 0.1
    balance: str = "even"
    surface: str = "smooth"
    pliable: str = "hard"
    breakable: bool = False
    elastic: str = "plastic"
    color: str | None = None
    true_location: Vector | None = field(default=None)

    def __post_init__(self) -> None:
        if self.true_location is None and self.location is not None:
            object.__setattr__(self, "true_location", self.location)

    @property
    def length(self) -> float:
        """The longest side."""
        return self.size[0]

    @property
    def width(self) -> float:
        """The middle side."""
        return self.size[1]

    @property
    def depth(self) -> float:
        """The shortest side."""
        return self.size[2]

    @property
    def height(self) -> float:
        """The vertical side in its pose (depth lying, length standing)."""
        return height(self.size, self.pose)

    def footprint(self, location: Vector | None = None) -> Footprint:
        """The box's footprint at ``location`` (default: its true location)."""
        where = location if location is not None else self.true_location
        if where is None:
            raise ValueError(f"object '{self.name}' has no location")
        return footprint(where, self.size, self.yaw, self.pose)


@dataclass(frozen=True)
class PlacementSpec:
    """What ``--seed K`` randomises: which objects, on which surface, inside which region.

    Parameters
    ----------
    on : str
        The surface.
    low, high : (float, float)
        The region (x, y) box centres are drawn from.
    objects : tuple of str
        The objects placed at random.
    clearance : float
        Free gap kept between boxes.
    """

    on: str
    low: tuple[float, float]
    high: tuple[float, float]
    objects: tuple[str, ...]
    clearance: float = 0.02
