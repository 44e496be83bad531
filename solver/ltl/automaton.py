"""Deterministic Rabin automata (state-based acceptance) over letters that are bit masks.

A letter is an ``int``: bit ``i`` is set when ``propositions[i]`` holds. The transition table
``transitions[q][letter]`` is total, so every automaton is deterministic and complete by
construction (a rejecting sink is an ordinary state). A run is accepting when, for some pair
``(fin, inf)``, it visits ``fin`` finitely often and ``inf`` infinitely often. In the product
with a model, ``inf`` becomes the ``Repeat`` set and ``fin`` the ``Avoid`` set.

Example
-------
>>> # F a: wait in 0 until a, then stay in 1; accept Inf({1})
>>> dra = RabinAutomaton(("a",), ((0, 1), (1, 1)), 0, (RabinPair(frozenset(), frozenset({1})),))
>>> dra.accepts_lasso([set(), set()], [{"a"}]), dra.accepts_lasso([], [set()])
(True, False)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import networkx as nx


@dataclass(frozen=True)
class RabinPair:
    """One Rabin pair: visit ``fin`` finitely often and ``inf`` infinitely often."""

    fin: frozenset[int]
    inf: frozenset[int]


@dataclass(frozen=True)
class RabinAutomaton:
    """A complete deterministic Rabin automaton.

    Parameters
    ----------
    propositions : tuple of str
        Bit ``i`` of a letter is ``propositions[i]``.
    transitions : tuple of tuple of int
        ``transitions[q][letter]``, one row of ``2 ** len(propositions)`` targets per state.
    initial : int
        The start state.
    pairs : tuple of RabinPair
        The acceptance condition (no pair: the empty language).
    construction : str
        How it was built (``"direct"``, ``"safra"``, ``"hoa"``, ...).
    formula : str
        The formula it recognises, fully parenthesised (informative).
    """

    propositions: tuple[str, ...]
    transitions: tuple[tuple[int, ...], ...]
    initial: int
    pairs: tuple[RabinPair, ...]
    construction: str = ""
    formula: str = ""
    _letters: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        letters = 1 << len(self.propositions)
        object.__setattr__(self, "_letters", letters)
        n = len(self.transitions)
        if not 0 <= self.initial < n:
            raise ValueError(f"initial state {self.initial} out of range 0..{n - 1}")
        for q, row in enumerate(self.transitions):
            if len(row) != letters or any(not 0 <= t < n for t in row):
                raise ValueError(f"state {q}: needs {letters} targets in 0..{n - 1}")
        for pair in self.pairs:
            if any(not 0 <= q < n for q in pair.fin | pair.inf):
                raise ValueError("a Rabin pair names a state out of range")

    @property
    def num_states(self) -> int:
        """Number of states (a rejecting sink included)."""
        return len(self.transitions)

    @property
    def num_letters(self) -> int:
        """``2 ** len(propositions)``."""
        return self._letters

    def letter(self, true_props: Iterable[str]) -> int:
        """The letter of a set of true propositions (unknown names are ignored).

        Example
        -------
        >>> RabinAutomaton(("a", "b"), ((0,) * 4,), 0, ()).letter({"b", "z"})
        2
        """
        wanted = set(true_props)
        return sum(1 << i for i, p in enumerate(self.propositions) if p in wanted)

    def step(self, state: int, true_props: Iterable[str]) -> int:
        """The successor of ``state`` on the letter where exactly ``true_props`` hold."""
        return self.transitions[state][self.letter(true_props)]

    def accepts_lasso(
        self, prefix: Sequence[Iterable[str]], cycle: Sequence[Iterable[str]]
    ) -> bool:
        """Whether the word ``prefix cycle cycle ...`` is accepted (``cycle`` non-empty)."""
        if not cycle:
            raise ValueError("the cycle of a lasso must not be empty")
        q = self.initial
        for letter in prefix:
            q = self.step(q, letter)
        letters = [self.letter(x) for x in cycle]
        seen: dict[int, int] = {}
        starts: list[int] = []
        while q not in seen:
            seen[q] = len(starts)
            starts.append(q)
            for a in letters:
                q = self.transitions[q][a]
        recurring: set[int] = set()
        for q0 in starts[seen[q] :]:
            for a in letters:
                q0 = self.transitions[q0][a]
                recurring.add(q0)
        return accepting(recurring, self.pairs)

    def is_complete(self) -> bool:
        """Every state has a target for every letter (true by construction; for tests)."""
        return all(len(row) == self.num_letters for row in self.transitions)


def accepting(recurring: Iterable[int], pairs: Iterable[RabinPair]) -> bool:
    """Whether a set of states visited infinitely often satisfies some pair.

    Example
    -------
    >>> accepting({1, 2}, [RabinPair(frozenset({0}), frozenset({2}))])
    True
    """
    states = set(recurring)
    return any(not states & pair.fin and states & pair.inf for pair in pairs)


def minimise(dra: RabinAutomaton) -> RabinAutomaton:
    """Keep the reachable states and merge states no acceptance set tells apart (Moore).

    The initial partition groups states by their membership in every ``fin`` and ``inf``
    set; refinement splits blocks whose successors fall in different blocks. Merged states
    accept the same words, so the language is kept; the result is not always the smallest
    DRA (that problem is NP-hard), but sinks and letter-tracking copies collapse.

    Example
    -------
    >>> pair = RabinPair(frozenset(), frozenset({1, 2}))
    >>> dra = RabinAutomaton(("a",), ((1, 2), (2, 1), (1, 2)), 0, (pair,))
    >>> minimise(dra).num_states
    2
    """
    order = _reachable(dra)
    live = live_states(dra, order)
    # every state from which no run is accepted is one sink, whatever sets it is in
    signature = {
        q: tuple((q in p.fin, q in p.inf) for p in dra.pairs) if q in live else None for q in order
    }
    block = _renumber({q: signature[q] for q in order})
    while True:
        refined = _renumber(
            {q: (block[q], tuple(block[t] for t in dra.transitions[q])) for q in order}
        )
        if len(set(refined.values())) == len(set(block.values())):
            break
        block = refined
    representative: dict[int, int] = {}
    for q in order:
        representative.setdefault(block[q], q)
    index = {b: i for i, b in enumerate(representative)}
    transitions = tuple(
        tuple(index[block[t]] for t in dra.transitions[q]) for q in representative.values()
    )
    pairs = []
    dead = frozenset(index[block[q]] for q in order if q not in live)
    for pair in dra.pairs:
        # no accepting run enters a dead state: put them in every fin, take them from inf
        fin = frozenset(index[block[q]] for q in order if q in pair.fin) | dead
        inf = frozenset(index[block[q]] for q in order if q in pair.inf) - dead
        if inf and RabinPair(fin, inf) not in pairs:
            pairs.append(RabinPair(fin, inf))
    return RabinAutomaton(
        dra.propositions,
        transitions,
        index[block[dra.initial]],
        tuple(pairs),
        dra.construction,
        dra.formula,
    )


def live_states(dra: RabinAutomaton, states: Iterable[int] | None = None) -> set[int]:
    """States from which some run is accepted (they reach an accepting cycle).

    Example
    -------
    >>> pair = RabinPair(frozenset({1}), frozenset({0}))
    >>> sorted(live_states(RabinAutomaton(("a",), ((0, 1), (1, 1)), 0, (pair,))))
    [0]
    """
    nodes = list(range(dra.num_states)) if states is None else list(states)
    graph = nx.DiGraph()
    graph.add_nodes_from(nodes)
    graph.add_edges_from((q, t) for q in nodes for t in set(dra.transitions[q]))
    good: set[int] = set()
    for pair in dra.pairs:
        allowed = graph.subgraph([q for q in nodes if q not in pair.fin])
        for component in nx.strongly_connected_components(allowed):
            nontrivial = len(component) > 1 or allowed.has_edge(*(2 * tuple(component)))
            if nontrivial and component & pair.inf:
                good |= component
    live = set(good).union(*(nx.ancestors(graph, q) for q in good))  # what can reach them
    return live


def _reachable(dra: RabinAutomaton) -> list[int]:
    """States reachable from the initial one, in breadth-first order."""
    order = [dra.initial]
    seen = {dra.initial}
    for q in order:
        for t in dra.transitions[q]:
            if t not in seen:
                seen.add(t)
                order.append(t)
    return order


def _renumber(keys: dict[int, object]) -> dict[int, int]:
    """Map each state to the index of its key in first-seen order."""
    ids: dict[object, int] = {}
    return {q: ids.setdefault(k, len(ids)) for q, k in keys.items()}
