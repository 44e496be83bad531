"""The base of the world model: the actual facts, and the occupancy they imply.

The base holds the facts of the world as it is: first the description's, then every actual
change (a sensed value, a committed layer). Occupancy is derived from the facts, never kept
apart from them: the occupancy grid seen through a sequence of layers is painted by replaying
them over the base: furniture first, then each object's box where the facts put it, then the
explicit cell changes, layer by layer (:meth:`Base.paint`). So any sequence of layers (the
planner's "world before node N") gives a grid consistent with its facts, and removing a layer
removes its cell changes with it.

Examples
--------
>>> from runtime.world.loader import load_world
>>> base = Base(load_world("scenarios/worlds/one_rock.yaml"))
>>> base.facts[("Rock #12", "on")], base.names[-1]
('table', '<obstacle>')
>>> grid = base.paint(())
>>> int(grid[base.space.cell_of((0.55, 0.12, 0.64))]) == base.ids["Rock #12"]
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from runtime.world.description import WorldDescription
from runtime.world.facts import Fact, FactValue, Layer, normalized
from runtime.world.geometry import footprint, height
from runtime.world.space import Cell, CellIndex, Tessellation

#: The name of an occupant the robot sensed but did not identify (``SET-OCCUP`` of a cell).
OBSTACLE = "<obstacle>"
#: The subject of the facts about the hand.
HAND = "hand"
#: Attributes that place an object's box: a change of any moves its cells.
BOX_ATTRIBUTES = ("location", "size", "yaw", "pose")
#: Boxes whose cells are remembered (the cache is cleared past this many).
CELL_CACHE_SIZE = 4096


class Base:
    """The actual facts and explicit cell changes, and how to paint occupancy from them.

    Parameters
    ----------
    description : WorldDescription
    """

    def __init__(self, description: WorldDescription):
        self.description = description
        self.space = Tessellation(description.workspace)
        self.object_names = list(description.objects)
        self.surface_names = list(description.surfaces)
        #: Occupant index -> name: objects, then furniture, then the unidentified obstacle.
        self.names = [*self.object_names, *self.surface_names, OBSTACLE]
        self.ids = {name: index for index, name in enumerate(self.names)}
        self.facts: dict[Fact, FactValue] = initial_facts(description)
        self.cells: dict[Cell, int] = {}
        #: Counts actual changes, so cached grids know when they are stale.
        self.version = 0
        self._box_cells: dict[tuple[FactValue, ...], CellIndex] = {}
        self.furniture = self.space.empty_grid()
        for name, surface in description.surfaces.items():
            cells = self.space.box_cells(surface.footprint(), surface.bottom, surface.top)
            self.furniture[cells] = self.ids[name]

    def object_cells(self, box: Sequence[FactValue]) -> CellIndex | None:
        """The cells of a box given as (location, size, yaw, pose), None when not located."""
        location, size, yaw, pose = box
        if location is None or size is None:
            return None
        key = tuple(box)
        cells = self._box_cells.get(key)
        if cells is None:
            if len(self._box_cells) >= CELL_CACHE_SIZE:
                self._box_cells.clear()
            fp = footprint(location, size, float(yaw or 0.0), str(pose))  # type: ignore[arg-type]
            half = height(size, str(pose)) / 2  # type: ignore[arg-type]
            cells = self.space.box_cells(fp, location[2] - half, location[2] + half)  # type: ignore[index]
            self._box_cells[key] = cells
        return cells

    def box_of(self, subject: str, layers: Sequence[Layer]) -> tuple[FactValue, ...]:
        """An object's (location, size, yaw, pose) as seen through ``layers``."""
        return tuple(lookup(self, layers, (subject, a)) for a in BOX_ATTRIBUTES)

    # -- actual changes ----------------------------------------------------------------------
    def set(self, subject: str, attribute: str, value: FactValue | list[float]) -> None:
        """An actual change of a fact (sensed, or a committed layer's)."""
        value = normalized(attribute, value)
        if attribute in BOX_ATTRIBUTES and subject in self.ids:
            self._forget_cells_of(subject, {attribute: value})
        self.facts[(subject, attribute)] = value
        self.version += 1

    def set_cell(self, cell: Cell, occupant: int) -> None:
        """An actual change of one cell (``SET-EMPTY`` / ``SET-OCCUP``)."""
        self.cells[cell] = occupant
        self.version += 1

    def fold(self, layer: Layer) -> None:
        """Make a layer's changes part of the base (the layer itself is left as it was)."""
        for (subject, attribute), value in layer.facts.items():
            self.set(subject, attribute, value)
        for cell, occupant in layer.cells.items():
            self.set_cell(cell, occupant)

    def _forget_cells_of(self, subject: str, change: dict[str, FactValue]) -> None:
        """Drop explicit cell changes a newer box fact of ``subject`` overrides.

        The object's box is newer than an explicit change naming the object (it is no longer
        where that change put it) and than one in the cells the box now fills.
        """
        index = self.ids[subject]
        box = [change.get(a, self.facts.get((subject, a))) for a in BOX_ATTRIBUTES]
        cells = self.object_cells(box)
        covered = set(zip(*(c.tolist() for c in cells), strict=True)) if cells else set()
        for cell in [c for c, v in self.cells.items() if v == index or c in covered]:
            del self.cells[cell]

    # -- occupancy -----------------------------------------------------------------------
    def paint(self, layers: Sequence[Layer]) -> np.ndarray:
        """The occupancy grid of the base seen through ``layers`` (in that order).

        Returns
        -------
        numpy.ndarray
            A fresh int16 grid: occupant indices (:attr:`names`), :data:`EMPTY` elsewhere.
        """
        grid = self.furniture.copy()
        boxes = {
            name: [self.facts.get((name, a)) for a in BOX_ATTRIBUTES] for name in self.object_names
        }
        painted: dict[str, CellIndex] = {}
        for name, box in boxes.items():
            cells = self.object_cells(box)
            if cells is not None:
                grid[cells] = self.ids[name]
                painted[name] = cells
        for cell, occupant in self.cells.items():
            grid[cell] = occupant
        for layer in layers:
            moved = []
            for (subject, attribute), value in layer.facts.items():
                if attribute in BOX_ATTRIBUTES and subject in boxes:
                    boxes[subject][BOX_ATTRIBUTES.index(attribute)] = value
                    moved.append(subject)
            for name in dict.fromkeys(moved):
                self._repaint(grid, name, painted, boxes[name])
            for cell, occupant in layer.cells.items():
                grid[cell] = occupant
        return grid

    def _repaint(
        self, grid: np.ndarray, name: str, painted: dict[str, CellIndex], box: list[FactValue]
    ) -> None:
        index = self.ids[name]
        old = painted.pop(name, None)
        if old is not None:
            held = grid[old]
            grid[old] = np.where(held == index, self.furniture[old], held)
        cells = self.object_cells(box)
        if cells is not None:
            grid[cells] = index
            painted[name] = cells


def lookup(base: Base, layers: Sequence[Layer], key: Fact, default: FactValue = None) -> FactValue:
    """The latest value of a fact: the topmost layer that changes it, else the base."""
    for layer in reversed(layers):
        facts = layer._facts  # the hot path of every query: no read-only proxy per call
        if key in facts:
            return facts[key]
    return base.facts.get(key, default)


def initial_facts(description: WorldDescription) -> dict[Fact, FactValue]:
    """The facts a description states: every object's features, the furniture, the hand.

    Examples
    --------
    >>> from runtime.world.loader import load_world
    >>> facts = initial_facts(load_world("scenarios/worlds/one_rock.yaml"))
    >>> facts[("Rock #12", "class")], facts[("shelf", "kind")], facts[(HAND, "holding")]
    ('rock', 'shelf', None)
    """
    facts: dict[Fact, FactValue] = {}
    for name, spec in description.objects.items():
        facts[(name, "class")] = spec.cls
        facts[(name, "size")] = tuple(spec.size)
        facts[(name, "on")] = spec.on
        facts[(name, "location")] = spec.location
        facts[(name, "yaw")] = spec.yaw
        facts[(name, "pose")] = spec.pose
        facts[(name, "weight")] = spec.weight
        facts[(name, "balance")] = spec.balance
        facts[(name, "surface")] = spec.surface
        facts[(name, "pliable")] = spec.pliable
        facts[(name, "breakable")] = spec.breakable
        facts[(name, "elastic")] = spec.elastic
        facts[(name, "color")] = spec.color
    for name, surface in description.surfaces.items():
        facts[(name, "kind")] = surface.kind
    facts[(HAND, "holding")] = None
    return facts
