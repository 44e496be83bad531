"""LTL to a Büchi automaton: a tableau (Couvreur's expansion) and degeneralisation.

1. :func:`nnf`: negation normal form over ``& | X F G U R`` and literals
   (``a W b`` is ``b R (a | b)``).
2. :func:`tableau`: a state is a set of NNF formulas that must hold from now on. Expanding it
   (``a U b = b | (a & X(a U b))``, ``a R b = (a & b) | (b & X(a R b))``, ``F b = b | X F b``,
   ``G b = b & X G b``) gives covers: a conjunction of literals for the current letter and
   the formulas for the next state. A cover that takes the ``X`` branch of an until
   *postpones* it; the transition lies in the acceptance set of each until it does not
   postpone (a transition-based generalised Büchi automaton, TGBA, Couvreur 1999).
3. :func:`degeneralise`: a state-based Büchi automaton (NBA) of states (tableau state,
   index of the next acceptance set to see, "a round just ended"); the last are accepting.
   States that cannot reach an accepting cycle are dropped.

Example
-------
>>> from solver.ltl.parser import parse_ltl
>>> nba = to_nba(parse_ltl("G F a"))
>>> len(nba.transitions) <= 4, nba.propositions
(True, ('a',))
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx

from solver.ltl.simplify import simplify
from solver.ltl.syntax import (
    FALSE,
    TRUE,
    And,
    Binary,
    Const,
    Finally,
    Formula,
    Globally,
    Iff,
    Implies,
    Next,
    Not,
    Or,
    Prop,
    Release,
    Until,
    WeakUntil,
    propositions,
)


@dataclass(frozen=True)
class Nba:
    """A state-based Büchi automaton over bit-mask letters.

    ``transitions[q][letter]`` is the set of successors as a bit mask over states;
    ``accepting`` a bit mask; ``initial`` one state.
    """

    propositions: tuple[str, ...]
    transitions: tuple[tuple[int, ...], ...]
    initial: int
    accepting: int


def nnf(formula: Formula, negate: bool = False) -> Formula:
    """Negation normal form over ``& | X F G U R``, negation on propositions only.

    Example
    -------
    >>> from solver.ltl.parser import parse_ltl
    >>> from solver.ltl.syntax import to_text
    >>> to_text(nnf(parse_ltl("!(a U G b)")))
    '((! a) R (F (! b)))'
    """
    f = formula
    if isinstance(f, Const):
        return Const(f.value != negate)
    if isinstance(f, Prop):
        return Not(f) if negate else f
    if isinstance(f, Not):
        return nnf(f.arg, not negate)
    if isinstance(f, Next):
        return Next(nnf(f.arg, negate))
    if isinstance(f, Finally | Globally):
        flip = {Finally: Globally, Globally: Finally}
        return (flip[type(f)] if negate else type(f))(nnf(f.arg, negate))
    assert isinstance(f, Binary)
    if isinstance(f, Implies):
        return nnf(Or(Not(f.left), f.right), negate)
    if isinstance(f, Iff):
        return nnf(Or(And(f.left, f.right), And(Not(f.left), Not(f.right))), negate)
    if isinstance(f, WeakUntil):
        return nnf(Release(f.right, Or(f.left, f.right)), negate)
    left, right = nnf(f.left, negate), nnf(f.right, negate)
    dual = {And: Or, Or: And, Until: Release, Release: Until}
    return (dual[type(f)] if negate else type(f))(left, right)


Cover = tuple[frozenset[tuple[str, bool]], frozenset[Formula], frozenset[Formula]]


def expand(obligations: frozenset[Formula]) -> list[Cover]:
    """The covers of a tableau state: (literals now, formulas next, untils postponed)."""
    covers: list[Cover] = []
    stack: list[tuple[list[Formula], dict[str, bool], set[Formula], set[Formula], set[Formula]]]
    stack = [(list(obligations), {}, set(), set(), set())]
    while stack:
        todo, now, nxt, postponed, done = stack.pop()
        while todo:
            f = todo.pop()
            if f in done:
                continue
            done.add(f)
            if isinstance(f, Const):
                if not f.value:
                    break
            elif isinstance(f, Prop | Not):
                name = f.name if isinstance(f, Prop) else f.arg.name
                value = isinstance(f, Prop)
                if now.setdefault(name, value) != value:
                    break
            elif isinstance(f, And):
                todo += [f.left, f.right]
            elif isinstance(f, Globally):
                todo.append(f.arg)
                nxt.add(f)
            elif isinstance(f, Next):
                nxt.add(f.arg)
            else:  # Or, Until, Finally, Release: two branches
                if isinstance(f, Or):
                    first, second, later, postpone = [f.left], [f.right], False, False
                elif isinstance(f, Until):
                    first, second, later, postpone = [f.right], [f.left], True, True
                elif isinstance(f, Finally):
                    first, second, later, postpone = [f.arg], [], True, True
                else:
                    first, second, later, postpone = [f.left, f.right], [f.right], True, False
                alt_next = nxt | {f} if later else set(nxt)
                alt_postponed = postponed | {f} if postpone else set(postponed)
                stack.append((todo + second, dict(now), alt_next, alt_postponed, set(done)))
                todo += first
        else:
            literals = frozenset(now.items())
            covers.append((literals, frozenset(nxt), frozenset(postponed)))
    return list(dict.fromkeys(covers))


def _eventualities(formula: Formula) -> list[Formula]:
    """The ``U`` and ``F`` subformulas: one acceptance set each."""
    found: list[Formula] = []
    stack = [formula]
    while stack:
        f = stack.pop()
        if isinstance(f, Until | Finally) and f not in found:
            found.append(f)
        if isinstance(f, Binary):
            stack += [f.left, f.right]
        elif isinstance(f, Not | Next | Finally | Globally):
            stack.append(f.arg)
    return found


def to_nba(formula: Formula, max_states: int = 20_000) -> Nba:
    """A state-based Büchi automaton for ``formula`` (tableau, then degeneralisation).

    Parameters
    ----------
    formula : Formula
        Any LTL formula.
    max_states : int
        Raise ``OverflowError`` past this many NBA states.

    Returns
    -------
    Nba
    """
    props = propositions(formula)
    position = {p: i for i, p in enumerate(props)}
    letters = 1 << len(props)
    root = nnf(simplify(formula))
    sets = _eventualities(root)
    k = len(sets)
    start = (frozenset({root}), 0, k == 0)
    index = {start: 0}
    order = [start]
    rows: list[list[int]] = []
    cover_cache: dict[frozenset[Formula], list[Cover]] = {}
    for obligations, counter, _ in order:
        row = [0] * letters
        if obligations not in cover_cache:
            cover_cache[obligations] = expand(obligations)
        for literals, nxt, postponed in cover_cache[obligations]:
            if k == 0:
                target = (nxt, 0, True)
            else:
                c = counter
                while c < k and sets[c] not in postponed:
                    c += 1
                target = (nxt, 0, True) if c == k else (nxt, c, False)
            if target not in index:
                if len(index) >= max_states:
                    raise OverflowError(f"more than {max_states} Büchi states")
                index[target] = len(order)
                order.append(target)
            bit = 1 << index[target]
            for letter in range(letters):
                if all(bool(letter >> position[p] & 1) == v for p, v in literals):
                    row[letter] |= bit
        rows.append(row)
    accepting = sum(1 << i for i, (_, _, flag) in enumerate(order) if flag)
    return _trim(Nba(props, tuple(tuple(r) for r in rows), 0, accepting))


def _trim(nba: Nba) -> Nba:
    """Drop the states that reach no accepting cycle (they accept nothing)."""
    n = len(nba.transitions)
    graph = nx.DiGraph()
    graph.add_nodes_from(range(n))
    for q, row in enumerate(nba.transitions):
        mask = 0
        for targets in row:
            mask |= targets
        graph.add_edges_from((q, t) for t in range(n) if mask >> t & 1)
    good: set[int] = set()
    for component in nx.strongly_connected_components(graph):
        q = next(iter(component))
        cyclic = len(component) > 1 or graph.has_edge(q, q)
        if cyclic and any(nba.accepting >> s & 1 for s in component):
            good |= component
    live = set(good).union(*(nx.ancestors(graph, q) for q in good))  # what can reach them
    keep = sorted(live | {nba.initial})
    new = {q: i for i, q in enumerate(keep)}

    def remap(mask: int) -> int:
        return sum(1 << new[t] for t in keep if mask >> t & 1 and t in live)

    rows = tuple(tuple(remap(m) for m in nba.transitions[q]) for q in keep)
    return Nba(nba.propositions, rows, new[nba.initial], remap(nba.accepting))


__all__ = ["FALSE", "TRUE", "Nba", "expand", "nnf", "to_nba"]
