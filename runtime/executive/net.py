"""The procedural net (seed 003 sections 3.1-3.2, Figures 6-11 and the APPENDIX).

Each :class:`Node` is a step of the plan at some level of abstraction, linked to its father,
its previous and next brothers and its sons, with first-son / last-son flags (used by the
monitors' scopes, 4.4). The *time-links* (``prev`` / ``next``) thread, from a START to an END
indicator, the nodes of the lowest level developed so far: a complete plan at the current
level of detail after every expansion cycle.

:meth:`ProceduralNet.expand_top` is one cycle of the breadth-first algorithm of Figures 10-11:
a first-in-first-out node stack initialised with the command node; the node at its top is
expanded; its first son is time-linked to the predecessor of the node at the top, each son is
placed at the bottom of the stack, each next son is time-linked to the node at the bottom,
the last son to the successor of the node at the top; then the top is popped. The expanded
node leaves the time chain (a node without sons stays in it, like node 3 of the appendix).
Every link operation can be recorded in :attr:`ProceduralNet.log`.

Execution-time branching (4.6): a node may instead be expanded into several *alternative*
son sequences; it then stays in the time chain as a branch point and each alternative threads
its own chain between its own START and END, so the net has a "flat bottom".

Backward planning (3.5) edits sub-trees already in the net: :meth:`~ProceduralNet.delete`,
:meth:`~ProceduralNet.insert`, :meth:`~ProceduralNet.interchange`,
:meth:`~ProceduralNet.copy_features`, each re-threading the time-links.

Examples
--------
>>> net = ProceduralNet("TRANSFER")
>>> sons = net.expand_top(["PICKUP", "CARRY", "PUTDOWN"])
>>> net.chain_text()
'START -> 2 PICKUP -> 3 CARRY -> 4 PUTDOWN -> END'
>>> [s.first_son for s in sons], [s.last_son for s in sons]
([True, False, False], [False, False, True])
"""

from __future__ import annotations

import itertools
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field

__all__ = ["Alternative", "NetError", "Node", "ProceduralNet"]


class NetError(Exception):
    """An edit the net cannot make (deleting the command node, interchanging a node with its
    own ancestor, ...)."""


@dataclass(eq=False)
class Node:
    """One step of the plan (Figure 7). Sentinels (START, END) have ``id`` 0.

    Attributes
    ----------
    id : int
        Number in order of creation (the command node is 1).
    name : str
        The plan's name (``"?"`` for a deferred son until it is expanded, 3.6).
    params : dict
        The parameter list acted upon by the node.
    spec : object
        What the planner stores: the planning and execution procedures (its skeleton plan),
        a deferred condition, the evaluated goal, world-model changes and their layer.
    features : dict
        The feature list summarising the action.
    """

    id: int
    name: str
    params: dict = field(default_factory=dict)
    spec: object = None
    features: dict = field(default_factory=dict)
    father: Node | None = None
    prev_brother: Node | None = None
    next_brother: Node | None = None
    sons: list[Node] = field(default_factory=list)
    first_son: bool = False
    last_son: bool = False
    prev: Node | None = None
    next: Node | None = None
    alternatives: list[Alternative] = field(default_factory=list)
    alternative: Alternative | None = None  # the alternative this son belongs to
    in_chain: bool = False
    expanded: bool = False
    removed: bool = False

    @property
    def label(self) -> str:
        """``"5 DESCEND"``, or ``"START"`` / ``"END"`` for a sentinel."""
        return self.name if self.id == 0 else f"{self.id} {self.name}"

    def ancestors(self) -> Iterator[Node]:
        """The father, the grandfather, ... up to the command node."""
        node = self.father
        while node is not None:
            yield node
            node = node.father

    def subtree(self) -> Iterator[Node]:
        """This node and every descendant, breadth first (alternatives included)."""
        queue = deque([self])
        while queue:
            node = queue.popleft()
            yield node
            queue.extend(node.sons)
            for alternative in node.alternatives:
                queue.extend(alternative.sons)

    def __repr__(self) -> str:
        return f"Node({self.label})"


@dataclass(eq=False)
class Alternative:
    """One alternative son sequence of a branch node (4.6), with its own START and END."""

    index: int
    start: Node
    end: Node
    spec: object = None  # the planner's choice condition
    sons: list[Node] = field(default_factory=list)


class ProceduralNet:
    """A procedural net grown breadth first from one command node.

    Parameters
    ----------
    name : str
        The command node's name.
    params : dict, optional
        Its parameters.
    spec : object, optional
        What the planner stores at it.
    """

    def __init__(self, name: str, params: dict | None = None, spec: object = None):
        self._numbers = itertools.count(1)
        self.start, self.end = Node(0, "START"), Node(0, "END")
        self.root = self._new(name, params, spec)
        self.stack: deque[Node] = deque([self.root])
        #: Every link operation in order: ("create", n), ("link", a, b), ("place", n), ("pop", n).
        self.log: list[tuple] = []
        self._link(self.start, self.root, log=False)
        self._link(self.root, self.end, log=False)
        self.count = 1

    # -- building -------------------------------------------------------------------------
    def _new(self, name: str, params: dict | None, spec: object) -> Node:
        return Node(next(self._numbers), name, dict(params or {}), spec)

    def _link(self, a: Node, b: Node, log: bool = True) -> None:
        a.next, b.prev = b, a
        a.in_chain = a.in_chain or a.id != 0
        b.in_chain = b.in_chain or b.id != 0
        if log:
            self.log.append(("link", a.label, b.label))

    @property
    def top(self) -> Node | None:
        """The node to be expanded next (top of the FIFO node stack), None when complete."""
        return self.stack[0] if self.stack else None

    @property
    def complete(self) -> bool:
        """True when every node has been expanded."""
        return not self.stack

    def expand_top(self, sons: Sequence[tuple[str, dict, object] | str]) -> list[Node]:
        """Expand the node at the top of the stack into ``sons`` and pop it (one cycle).

        Parameters
        ----------
        sons : sequence of (name, params, spec) or name
            The sons in time order; none leaves the node in the time chain as a tip.

        Returns
        -------
        list of Node
            The new sons.

        Examples
        --------
        >>> net = ProceduralNet("A")
        >>> _ = net.expand_top(["B"]); net.chain_text()
        'START -> 2 B -> END'
        """
        top = self.stack[0]
        made = self._thread(top, top.prev, top.next, sons, None)
        if made:
            top.in_chain, top.prev, top.next = False, None, None
        top.sons = made
        self._finish(top)
        return made

    def expand_top_alternatives(
        self, alternatives: Sequence[tuple[object, Sequence[tuple[str, dict, object] | str]]]
    ) -> list[Alternative]:
        """Expand the top node into alternative son sequences (4.6) and pop it.

        The node stays in the time chain (a branch point); alternative k threads its sons
        between its own START and END.

        Parameters
        ----------
        alternatives : sequence of (spec, sons)
            Each alternative's choice condition (stored) and sons.

        Returns
        -------
        list of Alternative
        """
        top = self.stack[0]
        made = []
        for index, (spec, sons) in enumerate(alternatives):
            start = Node(0, f"START{top.id}.{index + 1}")
            end = Node(0, f"END{top.id}.{index + 1}")
            self._link(start, end, log=False)
            alternative = Alternative(index, start, end, spec)
            alternative.sons = self._thread(top, start, end, sons, alternative)
            made.append(alternative)
        top.alternatives = made
        self._finish(top)
        return made

    def _thread(
        self,
        father: Node,
        predecessor: Node,
        successor: Node,
        sons: Sequence[tuple[str, dict, object] | str],
        alternative: Alternative | None,
    ) -> list[Node]:
        """Create and time-link sons exactly as Figure 11 and the appendix do."""
        made: list[Node] = []
        for index, son_spec in enumerate(sons):
            name, params, spec = (son_spec, {}, None) if isinstance(son_spec, str) else son_spec
            son = self._new(name, params, spec)
            self.count += 1
            son.father, son.alternative = father, alternative
            son.first_son, son.last_son = index == 0, index == len(sons) - 1
            self.log.append(("create", son.label))
            if son.first_son:  # "time-link it to the predecessor of the node at the top"
                self._link(predecessor, son)
            else:  # "time-link it to the node at the bottom of the stack"
                self._link(made[-1], son)
                son.prev_brother, made[-1].next_brother = made[-1], son
            self.stack.append(son)  # "place son on the bottom of the stack"
            self.log.append(("place", son.label))
            if son.last_son:  # "time-link son to the successor of the node at the top"
                self._link(son, successor)
            made.append(son)
        return made

    def _finish(self, top: Node) -> None:
        top.expanded = True
        self.stack.popleft()
        self.log.append(("pop", top.label))

    def rename(self, node: Node, name: str, params: dict, spec: object) -> None:
        """Give a deferred node its name when it is about to be expanded (3.6)."""
        node.name, node.params, node.spec = name, dict(params), spec

    # -- reading --------------------------------------------------------------------------
    def chain(self, start: Node | None = None) -> Iterator[Node]:
        """The nodes time-linked after ``start`` (default START), up to an END."""
        node = (start or self.start).next
        while node is not None and node.id != 0:
            yield node
            node = node.next

    def chain_text(self, start: Node | None = None) -> str:
        """``"START -> 5 DESCEND -> ... -> END"``."""
        first = start or self.start
        nodes = [first, *self.chain(first)]
        closing = nodes[-1].next
        labels = [first.name, *(n.label for n in nodes[1:])]
        labels.append(closing.name if closing is not None else "END")
        return " -> ".join(labels)

    def nodes(self) -> Iterator[Node]:
        """Every node, breadth first."""
        return self.root.subtree()

    def levels(self) -> list[list[Node]]:
        """The nodes level by level (level 0 holds the command node)."""
        levels: list[list[Node]] = []
        frontier = [self.root]
        while frontier:
            levels.append(frontier)
            frontier = [
                son
                for node in frontier
                for son in (*node.sons, *(s for a in node.alternatives for s in a.sons))
            ]
        return levels

    def render(self, describe: Callable[[Node], str] | None = None) -> str:
        """The net level by level, then the time chain (``pomdpc do`` prints this).

        Parameters
        ----------
        describe : callable, optional
            A node's text after its label (its goal); nothing by default.

        Examples
        --------
        >>> net = ProceduralNet("A"); _ = net.expand_top(["B", "C"])
        >>> print(net.render())
        level 0: 1 A
        level 1: 2 B, 3 C
        time chain: START -> 2 B -> 3 C -> END
        """
        lines = []
        for depth, level in enumerate(self.levels()):
            items = []
            for node in level:
                text = node.label
                if describe is not None:
                    text += f" [{describe(node)}]"
                if node.alternative is not None:
                    text += f" (alternative {node.alternative.index + 1} of {node.father.id})"
                items.append(text)
            lines.append(f"level {depth}: " + ", ".join(items))
        lines.append("time chain: " + self.chain_text())
        return "\n".join(lines)

    # -- backward planning (3.5) ----------------------------------------------------------
    def segment(self, node: Node) -> tuple[Node, Node] | None:
        """The first and last chain nodes of ``node``'s sub-tree (None if it has none)."""
        if node.in_chain:
            return node, node
        ends = [s for s in (self.segment(son) for son in node.sons) if s is not None]
        return (ends[0][0], ends[-1][1]) if ends else None

    def delete(self, node: Node) -> list[Node]:
        """Delete ``node``'s sub-tree; the time chain closes over the gap.

        Returns
        -------
        list of Node
            The removed nodes (the planner rolls back their world-model layers).

        Examples
        --------
        >>> net = ProceduralNet("A"); b, c, d = net.expand_top(["B", "C", "D"])
        >>> _ = net.delete(c); net.chain_text(), d.prev_brother.name, b.last_son
        ('START -> 2 B -> 4 D -> END', 'B', False)
        """
        if node.father is None:
            raise NetError("the command node cannot be deleted")
        span = self.segment(node)
        if span is not None:
            before, after = span[0].prev, span[1].next
            self._link(before, after)
        brothers = self._brothers(node)
        brothers.remove(node)
        self._rethread_brothers(brothers)
        removed = list(node.subtree())
        for gone in removed:
            gone.removed, gone.in_chain = True, False
            if gone in self.stack:
                self.stack.remove(gone)
        self.log.append(("delete", node.label))
        return removed

    def insert(
        self,
        name: str,
        params: dict,
        spec: object,
        *,
        before: Node | None = None,
        after: Node | None = None,
    ) -> Node:
        """Insert a new node as a brother just before or after ``before`` / ``after``.

        The new node is numbered next, time-linked around the neighbour's sub-tree and
        placed at the bottom of the stack to be expanded in turn.

        Examples
        --------
        >>> net = ProceduralNet("A"); b, c = net.expand_top(["B", "C"])
        >>> n = net.insert("X", {}, None, after=b); net.chain_text()
        'START -> 2 B -> 4 X -> 3 C -> END'
        """
        neighbour = before or after
        if neighbour is None or neighbour.father is None:
            raise NetError("insert needs a neighbour that has a father")
        node = self._new(name, params, None)
        node.spec, node.father, node.alternative = spec, neighbour.father, neighbour.alternative
        self.count += 1
        self.log.append(("create", node.label))
        span = self.segment(neighbour)
        if span is None:
            raise NetError(f"{neighbour.label} has nothing left in the time chain")
        if before is not None:
            left, right = span[0].prev, span[0]
        else:
            left, right = span[1], span[1].next
        self._link(left, node)
        self._link(node, right)
        brothers = self._brothers(neighbour)
        brothers.insert(brothers.index(neighbour) + (after is not None), node)
        self._rethread_brothers(brothers)
        self.stack.append(node)
        self.log.append(("place", node.label))
        return node

    def interchange(self, a: Node, b: Node) -> None:
        """Swap two sub-trees: their places among their brothers and in the time chain.

        Examples
        --------
        >>> net = ProceduralNet("A"); b, c, d = net.expand_top(["B", "C", "D"])
        >>> net.interchange(b, d); net.chain_text(), d.first_son, b.last_son
        ('START -> 4 D -> 3 C -> 2 B -> END', True, True)
        """
        if a is b or a in b.ancestors() or b in a.ancestors():
            raise NetError(f"cannot interchange {a.label} with {b.label}: one contains the other")
        span_a, span_b = self.segment(a), self.segment(b)
        if span_a is None or span_b is None:
            raise NetError("cannot interchange a sub-tree that has nothing in the time chain")
        head, order, tail = self._chain_of(span_a[0])
        if span_b[0] not in order:
            raise NetError(f"{a.label} and {b.label} lie in different time chains")
        ia = (order.index(span_a[0]), order.index(span_a[1]) + 1)
        ib = (order.index(span_b[0]), order.index(span_b[1]) + 1)
        (i, j), (k, m) = sorted([ia, ib])
        order = order[:i] + order[k:m] + order[j:k] + order[i:j] + order[m:]
        previous = head
        for node in order:
            self._link(previous, node)
            previous = node
        self._link(previous, tail)
        brothers_a, brothers_b = self._brothers(a), self._brothers(b)
        index_a, index_b = brothers_a.index(a), brothers_b.index(b)
        brothers_a[index_a], brothers_b[index_b] = b, a
        a.father, b.father = b.father, a.father
        a.alternative, b.alternative = b.alternative, a.alternative
        self._rethread_brothers(brothers_a)
        self._rethread_brothers(brothers_b)
        self.log.append(("interchange", a.label, b.label))

    @staticmethod
    def copy_features(source: Node, target: Node) -> None:
        """Copy ``source``'s features onto ``target`` (existing keys overwritten)."""
        target.features.update(source.features)

    def _brothers(self, node: Node) -> list[Node]:
        if node.alternative is not None:
            return node.alternative.sons
        assert node.father is not None
        return node.father.sons

    @staticmethod
    def _rethread_brothers(brothers: list[Node]) -> None:
        for index, node in enumerate(brothers):
            node.first_son, node.last_son = index == 0, index == len(brothers) - 1
            node.prev_brother = brothers[index - 1] if index > 0 else None
            node.next_brother = brothers[index + 1] if index + 1 < len(brothers) else None

    @staticmethod
    def _chain_of(node: Node) -> tuple[Node, list[Node], Node]:
        """The START sentinel of ``node``'s chain, the chain's nodes in order, its END."""
        head = node
        while head.id != 0:
            head = head.prev
        order, cursor = [], head.next
        while cursor.id != 0:
            order.append(cursor)
            cursor = cursor.next
        return head, order, cursor
