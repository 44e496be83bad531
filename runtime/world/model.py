"""The world model: what the robot believes (seed 003 section 5), with masked changes (5.4).

A :class:`WorldModel` is built from a :class:`~runtime.world.WorldDescription`. It answers
the queries of :class:`~runtime.world.queries.WorldQueries` through all its layers, keeps a
stack of :class:`~runtime.world.facts.Layer` (pushed by the planner, one per node, each masking
earlier values without copying anything), and gives read-only :class:`WorldView` s of the base
seen through any chosen sequence of layers: "the world as it will be before node N" is the
view through the layers of the nodes before N, in time order.

Changes made on the model itself (:meth:`WorldModel.set`, :meth:`~WorldModel.set_empty`,
:meth:`~WorldModel.set_occup` without a layer) are *actual*: they change the base, as a sensed
fact does at execution time; the layers above still mask them. Changes in a layer are
hypothetical until :meth:`~WorldModel.commit`; :meth:`~WorldModel.rollback` removes a layer
and everything it changed, cells included (occupancy is painted from the visible facts).

Examples
--------
>>> from runtime.world.loader import load_world
>>> world = WorldModel(load_world("scenarios/worlds/one_rock.yaml"))
>>> pickup = world.push_layer("PICKUP Rock #12")
>>> pickup.set("hand", "holding", "Rock #12")
>>> put = world.push_layer("PUTDOWN Rock #12")
>>> put.set("Rock #12", "location", world.free_spot("shelf", "Rock #12"))
>>> put.set("hand", "holding", None)
>>> world.which_obj((0.35, -0.55, 0.75)), world.view([pickup]).held()
('Rock #12', 'Rock #12')
>>> world.rollback(put)
>>> world.which_obj((0.35, -0.55, 0.75)), world.held()
(None, 'Rock #12')
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from compiler.errors import did_you_mean
from runtime.world.base import OBSTACLE, Base
from runtime.world.description import WorldDescription
from runtime.world.facts import (
    POSITION_TOLERANCE,
    RELATIVE_TOLERANCE,
    YAW_TOLERANCE,
    Fact,
    FactValue,
    Layer,
    Mismatch,
    compare,
)
from runtime.world.queries import WorldQueries
from runtime.world.space import EMPTY, Cell
from runtime.world.specs import WorldError


class WorldView(WorldQueries):
    """A read-only view: the base (as it is now) seen through a fixed sequence of layers.

    Made by :meth:`WorldModel.view` and :meth:`WorldModel.actual`. It sees later changes of
    the base and of its layers' contents, but not layers pushed after it was made.
    """

    def __init__(self, base: Base, layers: Iterable[Layer]):
        super().__init__(base)
        self._layers = tuple(layers)

    def _visible_layers(self) -> tuple[Layer, ...]:
        return self._layers

    @property
    def layers(self) -> tuple[Layer, ...]:
        """The layers this view looks through, bottom first."""
        return self._layers


class WorldModel(WorldQueries):
    """What the robot believes: facts, a tessellated space, and a stack of change layers.

    Parameters
    ----------
    description : WorldDescription
        The initial beliefs (a world file, see :func:`runtime.world.load_world`).
    """

    def __init__(self, description: WorldDescription):
        super().__init__(Base(description))
        self._stack: list[Layer] = []
        self._committed: set[int] = set()

    def _visible_layers(self) -> list[Layer]:
        return self._stack

    @property
    def description(self) -> WorldDescription:
        """The description the model was built from."""
        return self._base.description

    @property
    def layers(self) -> tuple[Layer, ...]:
        """The layers on the stack, bottom first."""
        return tuple(self._stack)

    # -- actual changes ----------------------------------------------------------------------
    def set(self, subject: str, attribute: str, value: FactValue | list[float]) -> None:
        """An actual change of a fact (sensed): it changes the base, under every layer."""
        self._base.set(subject, attribute, value)

    def set_empty(self, loc: Iterable[float], layer: Layer | None = None) -> None:
        """SET-EMPTY: mark the cell at ``loc`` empty (actual, or in ``layer``)."""
        self._set_cell(loc, EMPTY, layer)

    def set_occup(self, loc: Iterable[float], obj: str, layer: Layer | None = None) -> None:
        """SET-OCCUP: mark the cell at ``loc`` filled by ``obj`` (actual, or in ``layer``).

        ``obj`` is an object, a surface, or ``"<obstacle>"`` for something sensed there that
        the model cannot name.
        """
        if obj not in self._base.ids:
            raise WorldError(
                f"unknown object '{obj}'", hint=did_you_mean(obj, [*self._base.ids, OBSTACLE])
            )
        self._set_cell(loc, self._base.ids[obj], layer)

    def _set_cell(self, loc: Iterable[float], occupant: int, layer: Layer | None) -> None:
        cell = self.cell_of(loc)
        if cell is None:
            raise WorldError(f"location {tuple(loc)} is outside the workspace")
        self._cell_change(cell, occupant, layer)

    def _cell_change(self, cell: Cell, occupant: int, layer: Layer | None) -> None:
        if layer is None:
            self._base.set_cell(cell, occupant)
        else:
            layer.set_cell(cell, occupant)

    # -- layers (5.4) ------------------------------------------------------------------------
    def push_layer(self, label: str, hypothetical: bool = True) -> Layer:
        """Put a new, empty layer of changes on top of the stack and return it.

        Parameters
        ----------
        label : str
            What makes the changes (a node of the procedural net).
        hypothetical : bool
            True at planning time; False for actual changes made at execution time (seen by
            :meth:`actual`). Either kind stays a layer until :meth:`commit`.
        """
        layer = Layer(label, hypothetical)
        self._stack.append(layer)
        return layer

    def rollback(self, layer: Layer) -> None:
        """Remove a layer and everything it changed (facts and cells), wherever it lies."""
        self._stack.pop(self._index(layer))
        layer.closed = True

    def commit(self, layer: Layer) -> None:
        """Make a hypothetical layer actual.

        The layer stays in its place on the stack until every layer below it is committed;
        then it is folded into the base (and closed), so the stack stays short during
        execution.
        """
        self._index(layer)
        layer.hypothetical = False
        self._committed.add(layer.serial)
        while self._stack and self._stack[0].serial in self._committed:
            folded = self._stack.pop(0)
            self._committed.discard(folded.serial)
            self._base.fold(folded)
            folded.closed = True

    def _index(self, layer: Layer) -> int:
        for index, candidate in enumerate(self._stack):
            if candidate is layer:
                return index
        raise WorldError(
            f"layer '{layer.label}' is not on the stack (rolled back or committed already)"
        )

    def view(self, layers: Iterable[Layer] | None = None) -> WorldView:
        """A read-only view of the base seen through ``layers`` (default: the whole stack now).

        Parameters
        ----------
        layers : iterable of Layer, optional
            Bottom first: for "the world before node N", the layers of the nodes before N in
            time order. They need not be on the stack, nor in the stack's order.
        """
        return WorldView(self._base, self._stack if layers is None else layers)

    def actual(self) -> WorldView:
        """A view of the actual world: the base and the committed layers, no hypothesis."""
        return WorldView(self._base, [layer for layer in self._stack if not layer.hypothetical])

    def compare(
        self,
        layer: Layer,
        sensed: Mapping[Fact, FactValue],
        *,
        position_tolerance: float = POSITION_TOLERANCE,
        yaw_tolerance: float = YAW_TOLERANCE,
        relative_tolerance: float = RELATIVE_TOLERANCE,
    ) -> list[Mismatch]:
        """The hypothetical changes of ``layer`` that ``sensed`` contradicts (5.4).

        See :func:`runtime.world.facts.compare` for the tolerances (positions within 0.03 m,
        yaws within 0.15 rad modulo pi, other numbers within 10 %).
        """
        return compare(
            layer,
            sensed,
            position_tolerance=position_tolerance,
            yaw_tolerance=yaw_tolerance,
            relative_tolerance=relative_tolerance,
        )
