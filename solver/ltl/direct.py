"""Direct DRA constructions for Boolean combinations of the robot-specification classes.

The classes (``p``, ``q`` propositional): safety ``G p``, guarantee ``F p``, recurrence
``G F p``, persistence ``F G p``, ``p U q``, ``p W q``, ``p R q`` and a plain ``p`` (the first
letter). Each is a deterministic complete automaton of at most three states with an
Emerson-Lei acceptance condition (a positive Boolean formula over ``Inf(S)`` and ``Fin(S)``).
``!``, ``&``, ``|``, ``->`` and ``<->`` over them combine the conditions (negation dualises
it, which is sound because every part is deterministic and complete). The product of the
parts is then made a Rabin automaton: the condition in disjunctive normal form gives one pair
per clause, its ``Fin`` sets united into the pair's ``fin``, and two or more ``Inf`` sets
degeneralised by a round-robin counter in the product state (the pair's ``inf`` is "the
counter just completed a round"). :func:`solver.ltl.automaton.minimise` finishes it.

Example
-------
>>> from solver.ltl.parser import parse_ltl
>>> [direct_dra(parse_ltl(f)).num_states for f in ("G F a & G F b & G !c", "F G b & G !c")]
[4, 3]
>>> direct_dra(parse_ltl("X a")) is None
True
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from solver.ltl.automaton import RabinAutomaton, RabinPair, minimise
from solver.ltl.syntax import (
    And,
    Finally,
    Formula,
    Globally,
    Iff,
    Implies,
    Not,
    Or,
    Release,
    Until,
    WeakUntil,
    evaluate,
    is_propositional,
    propositions,
    to_text,
)

#: A condition in disjunctive normal form: clauses of (Fin atoms, Inf atoms); an atom is
#: (part index, states of that part). ``[]`` is false, ``[((), ())]`` is true.
Atom = tuple[int, frozenset[int]]
Clause = tuple[tuple[Atom, ...], tuple[Atom, ...]]


@dataclass(frozen=True)
class Part:
    """A small deterministic complete automaton over the formula's letters."""

    transitions: tuple[tuple[int, ...], ...]
    initial: int


class _Builder:
    """Collects the parts of one formula and its condition over them."""

    def __init__(self, props: tuple[str, ...]):
        self.props = props
        self.parts: list[Part] = []
        self.letters = range(1 << len(props))

    def holds(self, p: Formula) -> list[bool]:
        """For each letter, whether propositional ``p`` holds in it."""
        return [
            evaluate(p, {x for i, x in enumerate(self.props) if letter >> i & 1})
            for letter in self.letters
        ]

    def part(self, rows: list[list[int]]) -> int:
        self.parts.append(Part(tuple(tuple(r) for r in rows), 0))
        return len(self.parts) - 1

    def build(self, f: Formula) -> list[Clause] | None:
        """The DNF condition of ``f``, or None when ``f`` is outside the direct class."""
        if is_propositional(f):
            return self.leaf(f)
        if isinstance(f, Not):
            inner = self.build(f.arg)
            return None if inner is None else _negate(inner)
        if isinstance(f, And | Or | Implies | Iff):
            left, right = self.build(f.left), self.build(f.right)
            if left is None or right is None:
                return None
            if isinstance(f, And):
                return _and(left, right)
            if isinstance(f, Or):
                return left + right
            if isinstance(f, Implies):
                return _negate(left) + right
            return _and(left, right) + _and(_negate(left), _negate(right))
        return self.leaf(f)

    def leaf(self, f: Formula) -> list[Clause] | None:
        if is_propositional(f):
            ok = self.holds(f)  # 0 start, 1 the first letter held, 2 it did not
            i = self.part([[1 if h else 2 for h in ok], [1] * len(ok), [2] * len(ok)])
            return [((), ((i, frozenset({1})),))]
        unary = isinstance(f, Globally | Finally)
        if unary and is_propositional(f.arg):
            ok = self.holds(f.arg)
            if isinstance(f, Globally):  # 0 fine, 1 violated for good
                i = self.part([[0 if h else 1 for h in ok], [1] * len(ok)])
                return [(((i, frozenset({1})),), ())]
            i = self.part([[1 if h else 0 for h in ok], [1] * len(ok)])  # 1: reached
            return [((), ((i, frozenset({1})),))]
        if unary and isinstance(f.arg, Globally | Finally) and type(f.arg) is not type(f):
            if not is_propositional(f.arg.arg):
                return None
            ok = self.holds(f.arg.arg)  # the state remembers whether the last letter held
            row = [1 if h else 0 for h in ok]
            i = self.part([row, row])
            if isinstance(f, Globally):  # G F p
                return [((), ((i, frozenset({1})),))]
            return [(((i, frozenset({0})),), ())]  # F G p
        if isinstance(f, Until | WeakUntil | Release):
            if not (is_propositional(f.left) and is_propositional(f.right)):
                return None
            left, right = self.holds(f.left), self.holds(f.right)
            if isinstance(f, Release):  # q holds up to and including the first p
                row = [(1 if p else 0) if q else 2 for p, q in zip(left, right, strict=True)]
            else:
                row = [1 if q else (0 if p else 2) for p, q in zip(left, right, strict=True)]
            i = self.part([row, [1] * len(row), [2] * len(row)])  # 0 wait, 1 met, 2 failed
            if isinstance(f, Until):
                return [((), ((i, frozenset({1})),))]
            return [(((i, frozenset({2})),), ())]
        return None


#: A condition with more clauses than this is left to the general construction.
MAX_CLAUSES = 64


def _and(left: list[Clause], right: list[Clause]) -> list[Clause]:
    if len(left) * len(right) > MAX_CLAUSES:
        raise _TooLarge
    return _simplify([(a[0] + b[0], a[1] + b[1]) for a, b in itertools.product(left, right)])


class _TooLarge(Exception):
    """The condition's normal form grew past MAX_CLAUSES."""


def _negate(dnf: list[Clause]) -> list[Clause]:
    """De Morgan: not (OR of ANDs) is the AND over clauses of (OR of dual atoms)."""
    result: list[Clause] = [((), ())]
    for fins, infs in dnf:
        dual: list[Clause] = [((), (atom,)) for atom in fins] + [((atom,), ()) for atom in infs]
        result = _and(result, dual)
    return result


def direct_dra(formula: Formula, max_states: int = 100_000) -> RabinAutomaton | None:
    """A DRA for ``formula`` by the direct construction, or None if it is outside the class.

    Parameters
    ----------
    formula : Formula
        The specification.
    max_states : int
        Give up (return None) when the product grows past this many states.

    Returns
    -------
    RabinAutomaton or None
    """
    props = propositions(formula)
    builder = _Builder(props)
    try:
        dnf = builder.build(formula)
    except _TooLarge:
        return None
    if dnf is None or len(dnf) > MAX_CLAUSES:
        return None
    dnf = _simplify(dnf)
    parts = builder.parts
    rounds = [len(infs) if len(infs) >= 2 else 0 for _, infs in dnf]
    start = tuple(p.initial for p in parts) + (0,) * len(dnf)
    index = {start: 0}
    order = [start]
    rows: list[tuple[int, ...]] = []
    for state in order:
        row = []
        for letter in builder.letters:
            target = [p.transitions[s][letter] for p, s in zip(parts, state, strict=False)]
            for clause, counter, k in zip(dnf, state[len(parts) :], rounds, strict=True):
                target.append(_advance(counter, k, clause[1], target) if k else 0)
            key = tuple(target)
            if key not in index:
                if len(index) >= max_states:
                    return None
                index[key] = len(order)
                order.append(key)
            row.append(index[key])
        rows.append(tuple(row))
    pairs = []
    for j, (fins, infs) in enumerate(dnf):
        fin = frozenset(n for n, s in enumerate(order) if any(s[i] in st for i, st in fins))
        if rounds[j]:
            inf = frozenset(n for n, s in enumerate(order) if s[len(parts) + j] == rounds[j])
        else:
            inf = frozenset(n for n, s in enumerate(order) if all(s[i] in st for i, st in infs))
        pairs.append(RabinPair(fin, inf))
    dra = RabinAutomaton(props, tuple(rows), 0, tuple(pairs), "direct", to_text(formula))
    return minimise(dra)


def _advance(counter: int, rounds: int, infs: tuple[Atom, ...], target: list[int]) -> int:
    """The round-robin counter after entering ``target``; ``rounds`` means a round ended."""
    counter = 0 if counter == rounds else counter
    while counter < rounds and target[infs[counter][0]] in infs[counter][1]:
        counter += 1
    return counter


def _simplify(dnf: list[Clause]) -> list[Clause]:
    """Drop repeated atoms and repeated clauses (keeps the counters short)."""
    seen: list[Clause] = []
    for fins, infs in dnf:
        clause = (tuple(dict.fromkeys(fins)), tuple(dict.fromkeys(infs)))
        if clause not in seen:
            seen.append(clause)
    return seen
