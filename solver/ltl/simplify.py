"""Cheap equivalence-preserving rewrites applied before the general translation.

Constants fold (``a & true`` is ``a``, ``F false`` is ``false``, ``X true`` is ``true``),
double negation goes, ``a U a``, ``a W a``, ``a R a`` are ``a``, ``F F a``, ``G G a``,
``a & a``, ``a | a`` collapse,
``F G F a`` is ``G F a`` and ``G F G a`` is ``F G a``. Each rule is an LTL equivalence, so
the automaton of the result is one of the formula.

Example
-------
>>> from solver.ltl.parser import parse_ltl
>>> from solver.ltl.syntax import to_text
>>> to_text(simplify(parse_ltl("!!(F F a & true) | F G F b | (c U false)")))
'((F a) | (G (F b)))'
"""

from __future__ import annotations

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
    Not,
    Or,
    Prop,
    Release,
    Until,
    WeakUntil,
)


def simplify(formula: Formula) -> Formula:
    """Rewrite ``formula`` bottom-up with the rules of the module docstring.

    Parameters
    ----------
    formula : Formula

    Returns
    -------
    Formula
        Equivalent to ``formula``.
    """
    f = formula
    if isinstance(f, Const | Prop):
        return f
    if isinstance(f, Binary):
        return _binary(type(f), simplify(f.left), simplify(f.right))
    arg = simplify(f.arg)
    if isinstance(f, Not):
        if isinstance(arg, Const):
            return Const(not arg.value)
        return arg.arg if isinstance(arg, Not) else Not(arg)
    if isinstance(arg, Const):
        return arg  # X, F and G of a constant are the constant
    if isinstance(f, Finally | Globally):
        if type(arg) is type(f):
            return arg
        inner = getattr(arg, "arg", None)
        if isinstance(arg, Finally | Globally) and type(inner) is type(f):
            return arg  # F G F a = G F a, G F G a = F G a
    return type(f)(arg)


def _binary(op: type, left: Formula, right: Formula) -> Formula:
    if op in (And, Or):
        absorbing, neutral = (FALSE, TRUE) if op is And else (TRUE, FALSE)
        if absorbing in (left, right):
            return absorbing
        if left == neutral:
            return right
        if right == neutral or left == right:
            return left
        return op(left, right)
    if op is Implies:
        if left == FALSE or right == TRUE:
            return TRUE
        if left == TRUE:
            return right
    if op is Iff and left == right:
        return TRUE
    if op in (Until, WeakUntil, Release) and left == right:
        return left
    if op in (Until, WeakUntil, Release) and isinstance(right, Const):
        if op is not WeakUntil or right.value:
            return right  # a U true, a R true, a W true are true; a U false, a R false false
    if op is Until and left == FALSE or op is Release and left == TRUE:
        return right
    if op is Until and left == TRUE:
        return Finally(right)
    if op is Release and left == FALSE:
        return Globally(right)
    if op is WeakUntil and right == FALSE:
        return Globally(left)
    if op is WeakUntil and left == TRUE:
        return TRUE
    return op(left, right)
