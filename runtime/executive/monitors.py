"""Wider-scope conditions (seed 003 section 4.4): the WHILE monitors of higher nodes.

A monitor attached to a node survives during the execution of all its descendants. The flags
of the net make the scope cheap to follow: when execution enters a node that is a *first
son*, it climbs the father links establishing the monitors of every father it reaches, until
it reaches a node that is not a first son (Figure 16); when a *last son* finishes, the climb
reveals the fathers whose scope ends, whose monitors are removed (and which have finished
too). Monitors of the top node are therefore alive for the whole task: global monitors such
as a reach limit.

Examples
--------
>>> from runtime.executive.net import ProceduralNet
>>> net = ProceduralNet("CARRY"); a, b = net.expand_top(["LIFT", "MOVE"])
>>> scopes = Scopes(lambda node: ["held"] if node.name == "CARRY" else [])
>>> [n.name for n in scopes.enter(a)], scopes.monitors
(['CARRY'], ['held'])
>>> scopes.leave(a), [n.name for n in scopes.leave(b)], scopes.monitors
([], ['CARRY'], [])
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Generic, TypeVar

from runtime.executive.net import Node

__all__ = ["Scopes"]

M = TypeVar("M")


class Scopes(Generic[M]):
    """The monitors alive at the current point of execution.

    Parameters
    ----------
    monitors_of : callable
        A node's own monitors (its plan's WHILE clauses, for a node that is not a tip).
    inherited : sequence, optional
        Monitors alive throughout (a re-plan's executive inherits its parent's global ones).
    """

    def __init__(self, monitors_of: Callable[[Node], Sequence[M]], inherited: Sequence[M] = ()):
        self.monitors_of = monitors_of
        self.inherited = list(inherited)
        self.owners: list[Node] = []  # outermost first

    @property
    def monitors(self) -> list[M]:
        """The alive monitors, innermost scope first, inherited ones last."""
        own = [m for owner in reversed(self.owners) for m in self.monitors_of(owner)]
        return own + self.inherited

    def enter(self, node: Node) -> list[Node]:
        """Execution enters ``node``: establish the monitors its first-son climb reaches.

        Returns
        -------
        list of Node
            The fathers whose monitors were established, innermost first.
        """
        reached = []
        cursor = node
        while cursor.first_son and cursor.father is not None:
            cursor = cursor.father
            if cursor not in self.owners:
                reached.append(cursor)
        if node.father is None and node not in self.owners:  # the command node itself
            reached.append(node)
        for owner in reversed(reached):
            self.owners.append(owner)
        return reached

    def leave(self, node: Node) -> list[Node]:
        """``node`` finished: remove the monitors of the fathers whose scope ends with it.

        Returns
        -------
        list of Node
            The fathers that finished with it, innermost first.
        """
        finished = []
        cursor = node
        while cursor.last_son and cursor.father is not None:
            cursor = cursor.father
            finished.append(cursor)
            if cursor in self.owners:
                self.owners.remove(cursor)
        return finished
