"""Actual changes of the world model, and a finished node's promises checked against them (5.4).

At planning time a node's changes are hypothetical (its layer of the world model); at
execution time the THEN / IF-FAIL statements make *actual* changes, counted by a
:class:`Ledger`. When a node finishes, :meth:`Ledger.settle` compares its hypothetical changes
with what is sensed (the held object, from HOLDING: the only fact the hand senses directly)
and, when they agree, writes them into the model's base as actual and removes the layer. A
fact changed actually while the node ran keeps the actual value: what happened beats what was
planned (the location where the hand let go of an object, rather than the planned spot).

Why facts are written instead of calling ``WorldModel.commit``: that folds a layer into the
base only once every layer below it is committed, but nodes finish in execution order, not in
the order their layers were pushed (a father's layer lies below its sons').

Examples
--------
>>> from runtime.world import WorldModel, load_world
>>> world = WorldModel(load_world("scenarios/worlds/one_rock.yaml"))
>>> ledger = Ledger()
>>> ledger.change(world, [(("hand", "holding"), "Rock #12")])
>>> world.held(), ledger.count
('Rock #12', 1)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from runtime.executive.expressions import Value
from runtime.executive.robot import Readings
from runtime.executive.vocabulary import HAND, HELD, Fact, holding
from runtime.world import Layer, Mismatch, WorldModel

__all__ = ["Ledger"]


@dataclass
class Ledger:
    """The actual changes made so far (shared by an executive and its children)."""

    count: int = 0
    #: fact -> the count when it was last changed actually
    last: dict[Fact, int] = field(default_factory=dict)

    def change(self, world: WorldModel, changes: Sequence[tuple[Fact, Value]]) -> None:
        """Make ``changes`` actual (they change the base, under every hypothetical layer)."""
        for (subject, attribute), value in changes:
            world.set(subject, attribute, value)  # type: ignore[arg-type]
            self.count += 1
            self.last[(subject, attribute)] = self.count

    def settle(
        self, world: WorldModel, layer: Layer, readings: Readings, started: int
    ) -> list[Mismatch]:
        """Check a finished node's layer against the sensors; if it holds, make it actual.

        Parameters
        ----------
        world : WorldModel
        layer : Layer
            The node's hypothetical changes.
        readings : Readings
            The sensors now.
        started : int
            :attr:`count` when the node started.

        Returns
        -------
        list of Mismatch
            Empty when the node did what it promised (the layer is then gone).
        """
        sensed = {}
        if (HAND, HELD) in layer.facts:
            expected = layer.facts[(HAND, HELD)]
            believed = world.view([]).held()
            now = (expected or believed or "something") if holding(readings) else None
            sensed[(HAND, HELD)] = now
        mismatches = world.compare(layer, sensed)
        if mismatches:
            return mismatches
        for fact, value in layer.facts.items():
            if self.last.get(fact, -1) <= started:
                world.set(fact[0], fact[1], value)
        world.rollback(layer)
        return []
