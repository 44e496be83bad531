"""LTL semantics on ultimately periodic words (lassos): the reference the automata are tested by.

A lasso is ``prefix cycle cycle ...``; its positions are ``0 .. len(prefix)+len(cycle)-1``
and the last one is followed by position ``len(prefix)``. Every subformula gets a truth vector
over the positions: ``U`` is the least fixpoint of ``right or (left and next)``.

Example
-------
>>> from solver.ltl.parser import parse_ltl
>>> holds_on_lasso(parse_ltl("F G b & G !c"), [{"a"}], [{"b"}])
True
>>> holds_on_lasso(parse_ltl("G F a"), [{"a"}], [set()])
False
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from solver.ltl.syntax import (
    And,
    Binary,
    Const,
    Finally,
    Formula,
    Globally,
    Next,
    Not,
    Or,
    Prop,
    Until,
    to_core,
)


def holds_on_lasso(
    formula: Formula, prefix: Sequence[Iterable[str]], cycle: Sequence[Iterable[str]]
) -> bool:
    """Whether the word ``prefix (cycle)^omega`` satisfies ``formula`` at position 0.

    Parameters
    ----------
    formula : Formula
        Any LTL formula.
    prefix, cycle : sequences of sets of proposition names
        The letters; ``cycle`` must not be empty.

    Returns
    -------
    bool
    """
    if not cycle:
        raise ValueError("the cycle of a lasso must not be empty")
    word = [set(x) for x in prefix] + [set(x) for x in cycle]
    n, loop = len(word), len(prefix)
    succ = [i + 1 for i in range(n - 1)] + [loop]
    return _truth(to_core(formula), word, succ)[0]


def _truth(f: Formula, word: list[set[str]], succ: list[int]) -> list[bool]:
    n = len(word)
    if isinstance(f, Const):
        return [f.value] * n
    if isinstance(f, Prop):
        return [f.name in letter for letter in word]
    if isinstance(f, Not):
        return [not v for v in _truth(f.arg, word, succ)]
    if isinstance(f, Next):
        inner = _truth(f.arg, word, succ)
        return [inner[succ[i]] for i in range(n)]
    if isinstance(f, Finally):
        return _until([True] * n, _truth(f.arg, word, succ), succ)
    if isinstance(f, Globally):
        inner = [not v for v in _truth(f.arg, word, succ)]
        return [not v for v in _until([True] * n, inner, succ)]
    assert isinstance(f, Binary)
    left, right = _truth(f.left, word, succ), _truth(f.right, word, succ)
    if isinstance(f, And):
        return [a and b for a, b in zip(left, right, strict=True)]
    if isinstance(f, Or):
        return [a or b for a, b in zip(left, right, strict=True)]
    assert isinstance(f, Until)
    return _until(left, right, succ)


def _until(left: list[bool], right: list[bool], succ: list[int]) -> list[bool]:
    """Least fixpoint of ``v = right or (left and v[succ])``."""
    value = list(right)
    changed = True
    while changed:
        changed = False
        for i in range(len(value) - 1, -1, -1):
            if not value[i] and left[i] and value[succ[i]]:
                value[i] = changed = True
    return value
