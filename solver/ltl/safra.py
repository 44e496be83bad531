"""Safra's determinisation: a state-based Büchi automaton to a deterministic Rabin automaton.

A DRA state is a Safra tree: ordered nodes, each with a name, a non-empty set of NBA states
(its label, a bit mask) and a mark; children's labels are disjoint subsets of the parent's,
and their union is strictly smaller. On a letter (Safra 1988; Roggenbach's presentation):

1. remove every mark;
2. every node whose label meets the accepting states gets a new youngest child labelled
   with those states (a fresh name, unused in the tree before this step);
3. every label becomes its set of successors on the letter;
4. a state in the label of an older sibling (or of an older sibling of an ancestor) is
   removed from the younger node (horizontal merge);
5. nodes with an empty label go;
6. a node whose label is the union of its children's loses all its descendants and is
   marked (vertical merge).

The tree with an empty root is the rejecting sink. For each name ``i`` a Rabin pair:
``fin`` the trees without ``i``, ``inf`` the trees where ``i`` is marked. At most
``2 n`` names for an NBA of ``n`` states. The number of trees grows like ``n^O(n)``, so a
state limit turns a blow-up into a clear :class:`OverflowError`.

Example
-------
>>> from solver.ltl.parser import parse_ltl
>>> from solver.ltl.tableau import to_nba
>>> dra = determinise(to_nba(parse_ltl("F G a")))
>>> dra.accepts_lasso([set()], [{"a"}]), dra.accepts_lasso([], [{"a"}, set()])
(True, False)
"""

from __future__ import annotations

from solver.ltl.automaton import RabinAutomaton, RabinPair
from solver.ltl.tableau import Nba

#: (name, label bit mask, marked, children oldest first)
Tree = tuple[int, int, bool, tuple["Tree", ...]]


class _Step:
    """One NBA's successor function, with a cache of label successors."""

    def __init__(self, nba: Nba):
        self.nba = nba
        self.cache: dict[tuple[int, int], int] = {}

    def post(self, label: int, letter: int) -> int:
        key = (label, letter)
        if key not in self.cache:
            result, rest, q = 0, label, 0
            while rest:
                if rest & 1:
                    result |= self.nba.transitions[q][letter]
                rest >>= 1
                q += 1
            self.cache[key] = result
        return self.cache[key]

    def successor(self, tree: Tree | None, letter: int) -> Tree | None:
        if tree is None:
            return None
        used = set(_names(tree))
        fresh = (n for n in range(1, 4 * len(self.nba.transitions) + 3) if n not in used)
        grown = self._spawn(tree, fresh)
        moved = self._move(grown, letter)
        merged = _horizontal(moved, 0)
        if merged is None:
            return None
        return _vertical(merged)

    def _spawn(self, tree: Tree, fresh) -> Tree:
        name, label, _, children = tree
        kids = tuple(self._spawn(c, fresh) for c in children)
        accepting = label & self.nba.accepting
        if accepting:
            kids += ((next(fresh), accepting, False, ()),)
        return (name, label, False, kids)

    def _move(self, tree: Tree, letter: int) -> Tree:
        name, label, mark, children = tree
        return (
            name,
            self.post(label, letter),
            mark,
            tuple(self._move(c, letter) for c in children),
        )


def _names(tree: Tree):
    yield tree[0]
    for child in tree[3]:
        yield from _names(child)


def _horizontal(tree: Tree, forbidden: int) -> Tree | None:
    """Remove states claimed by older branches; drop nodes left empty."""
    name, label, mark, children = tree
    label &= ~forbidden
    if not label:
        return None
    kids = []
    claimed = forbidden
    for child in children:
        kept = _horizontal(child, claimed)
        claimed |= child[1]
        if kept is not None:
            kids.append(kept)
    return (name, label, mark, tuple(kids))


def _vertical(tree: Tree) -> Tree:
    name, label, mark, children = tree
    union = 0
    for child in children:
        union |= child[1]
    if children and union == label:
        return (name, label, True, ())
    return (name, label, mark, tuple(_vertical(c) for c in children))


def _marked(tree: Tree):
    if tree[2]:
        yield tree[0]
    for child in tree[3]:
        yield from _marked(child)


def determinise(nba: Nba, max_states: int = 20_000) -> RabinAutomaton:
    """Safra's construction (module docstring); the result is not minimised.

    Parameters
    ----------
    nba : Nba
        State-based Büchi automaton.
    max_states : int
        Raise ``OverflowError`` when more trees than this are reachable.

    Returns
    -------
    RabinAutomaton
        Construction ``"safra"``.
    """
    step = _Step(nba)
    letters = range(1 << len(nba.propositions))
    start: Tree | None = (1, 1 << nba.initial, False, ())
    index: dict[Tree | None, int] = {start: 0}
    order: list[Tree | None] = [start]
    rows = []
    for tree in order:
        row = []
        for letter in letters:
            target = step.successor(tree, letter)
            if target not in index:
                if len(index) >= max_states:
                    raise OverflowError(f"more than {max_states} Safra trees")
                index[target] = len(order)
                order.append(target)
            row.append(index[target])
        rows.append(tuple(row))
    names = sorted({n for tree in order if tree is not None for n in _names(tree)})
    present = [set(_names(t)) if t is not None else set() for t in order]
    marked = [set(_marked(t)) if t is not None else set() for t in order]
    pairs = tuple(
        RabinPair(
            frozenset(q for q in range(len(order)) if n not in present[q]),
            frozenset(q for q in range(len(order)) if n in marked[q]),
        )
        for n in names
    )
    return RabinAutomaton(nba.propositions, tuple(rows), 0, pairs, "safra")
