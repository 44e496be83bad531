"""The LTL abstract syntax: frozen dataclasses, printing, and the rewriting into Storm's syntax.

A formula is a tree of :class:`Formula` nodes. Printing is fully parenthesised, so the text
reads back to the same tree whatever the reader's precedence table. :func:`to_storm` rewrites
``W``, ``R``, ``->`` and ``<->`` away, because Storm's parser (stormpy 2.0.0) knows only
``! & | X F G U``, and quotes every proposition (``"a"``) as Storm's labels need (it also
writes ``! true`` as ``false`` and ``true & false`` as ``false``: Storm takes a Boolean
combination of constants alone for an unknown label):

- ``a -> b``  is ``!a | b``;
- ``a <-> b`` is ``(a & b) | (!a & !b)``;
- ``a W b``   is ``(a U b) | G a``;
- ``a R b``   is ``!(!a U !b)``.

Example
-------
>>> f = WeakUntil(Prop("a"), Implies(Prop("b"), Globally(Prop("c"))))
>>> to_text(f)
'(a W (b -> (G c)))'
>>> to_storm(f)
'(("a" U ((! "b") | (G "c"))) | (G "a"))'
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Formula:
    """Base of every LTL node."""


@dataclass(frozen=True)
class Const(Formula):
    """``true`` or ``false``."""

    value: bool


@dataclass(frozen=True)
class Prop(Formula):
    """An atomic proposition (a state label of the model)."""

    name: str


@dataclass(frozen=True)
class Unary(Formula):
    """An operator of one argument."""

    arg: Formula


@dataclass(frozen=True)
class Binary(Formula):
    """An operator of two arguments."""

    left: Formula
    right: Formula


class Not(Unary):
    """``! arg``."""


class Next(Unary):
    """``X arg``."""


class Finally(Unary):
    """``F arg`` (eventually)."""


class Globally(Unary):
    """``G arg`` (always)."""


class And(Binary):
    """``left & right``."""


class Or(Binary):
    """``left | right``."""


class Implies(Binary):
    """``left -> right``."""


class Iff(Binary):
    """``left <-> right``."""


class Until(Binary):
    """``left U right`` (strong until)."""


class WeakUntil(Binary):
    """``left W right`` (``left U right`` or ``G left``)."""


class Release(Binary):
    """``left R right`` (``!(!left U !right)``)."""


TRUE = Const(True)
FALSE = Const(False)

#: The printed symbol of each operator class.
SYMBOLS: dict[type, str] = {
    Not: "!",
    Next: "X",
    Finally: "F",
    Globally: "G",
    And: "&",
    Or: "|",
    Implies: "->",
    Iff: "<->",
    Until: "U",
    WeakUntil: "W",
    Release: "R",
}

TEMPORAL = (Next, Finally, Globally, Until, WeakUntil, Release)


def _name(name: str, quote: bool) -> str:
    if quote or not name.isidentifier() or not name[0].islower() and name[0] != "_":
        return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return name


def to_text(formula: Formula, *, quote: bool = False) -> str:
    """Print ``formula`` fully parenthesised in the syntax our parser reads.

    Parameters
    ----------
    formula : Formula
        The tree.
    quote : bool
        Quote every proposition (``"a"``); names that are not plain lower-case identifiers
        are always quoted.

    Returns
    -------
    str

    Example
    -------
    >>> to_text(And(Finally(Prop("b")), Globally(Not(Prop("HOLDING")))))
    '((F b) & (G (! "HOLDING")))'
    """
    if isinstance(formula, Const):
        return "true" if formula.value else "false"
    if isinstance(formula, Prop):
        return _name(formula.name, quote)
    if isinstance(formula, Unary):
        return f"({SYMBOLS[type(formula)]} {to_text(formula.arg, quote=quote)})"
    if isinstance(formula, Binary):
        left, right = to_text(formula.left, quote=quote), to_text(formula.right, quote=quote)
        return f"({left} {SYMBOLS[type(formula)]} {right})"
    raise TypeError(f"not an LTL formula: {formula!r}")


def to_core(formula: Formula) -> Formula:
    """Rewrite ``->``, ``<->``, ``W`` and ``R`` into ``! & | X F G U`` (same meaning).

    Example
    -------
    >>> to_text(to_core(Release(Prop("a"), Prop("b"))))
    '(! ((! a) U (! b)))'
    """
    if isinstance(formula, Const | Prop):
        return formula
    if isinstance(formula, Unary):
        return type(formula)(to_core(formula.arg))
    left, right = to_core(formula.left), to_core(formula.right)
    if isinstance(formula, Implies):
        return Or(Not(left), right)
    if isinstance(formula, Iff):
        return Or(And(left, right), And(Not(left), Not(right)))
    if isinstance(formula, WeakUntil):
        return Or(Until(left, right), Globally(left))
    if isinstance(formula, Release):
        return Not(Until(Not(left), Not(right)))
    return type(formula)(left, right)


def to_storm(formula: Formula) -> str:
    """The formula in Storm's syntax: only ``! & | X F G U``, parenthesised, labels quoted.

    Example
    -------
    >>> to_storm(Implies(Prop("a"), Finally(Prop("b"))))
    '((! "a") | (F "b"))'
    """
    return to_text(_fold_constants(to_core(formula)), quote=True)


def _fold_constants(formula: Formula) -> Formula:
    """Every Boolean combination of constants alone becomes its value.

    Storm 2.0.0 takes such a subformula (``! true``, ``true & false``) for a label of that
    name and rejects the property ("unknown label"), so its text never has one.
    """
    if is_propositional(formula) and not propositions(formula):
        return Const(evaluate(formula, set()))
    if isinstance(formula, Unary):
        return type(formula)(_fold_constants(formula.arg))
    if isinstance(formula, Binary):
        return type(formula)(_fold_constants(formula.left), _fold_constants(formula.right))
    return formula


def propositions(formula: Formula) -> tuple[str, ...]:
    """The proposition names of ``formula``, sorted.

    Example
    -------
    >>> propositions(Until(Prop("b"), And(Prop("a"), Prop("b"))))
    ('a', 'b')
    """
    found: set[str] = set()
    stack = [formula]
    while stack:
        node = stack.pop()
        if isinstance(node, Prop):
            found.add(node.name)
        elif isinstance(node, Unary):
            stack.append(node.arg)
        elif isinstance(node, Binary):
            stack.extend((node.left, node.right))
    return tuple(sorted(found))


def is_propositional(formula: Formula) -> bool:
    """Whether ``formula`` has no temporal operator.

    Example
    -------
    >>> is_propositional(Or(Prop("a"), Not(Prop("b")))), is_propositional(Next(Prop("a")))
    (True, False)
    """
    if isinstance(formula, TEMPORAL):
        return False
    if isinstance(formula, Unary):
        return is_propositional(formula.arg)
    if isinstance(formula, Binary):
        return is_propositional(formula.left) and is_propositional(formula.right)
    return True


def evaluate(formula: Formula, true_props: frozenset[str] | set[str]) -> bool:
    """Truth of a propositional ``formula`` in one letter (the set of true propositions).

    Example
    -------
    >>> evaluate(Implies(Prop("a"), Prop("b")), {"a"})
    False
    """
    if isinstance(formula, Const):
        return formula.value
    if isinstance(formula, Prop):
        return formula.name in true_props
    if isinstance(formula, Not):
        return not evaluate(formula.arg, true_props)
    if isinstance(formula, And):
        return evaluate(formula.left, true_props) and evaluate(formula.right, true_props)
    if isinstance(formula, Or):
        return evaluate(formula.left, true_props) or evaluate(formula.right, true_props)
    if isinstance(formula, Implies):
        return not evaluate(formula.left, true_props) or evaluate(formula.right, true_props)
    if isinstance(formula, Iff):
        return evaluate(formula.left, true_props) == evaluate(formula.right, true_props)
    raise ValueError(f"not propositional: {to_text(formula)}")


def depth(formula: Formula) -> int:
    """Operator nesting depth (a proposition or constant has depth 0).

    Example
    -------
    >>> depth(Globally(Finally(Prop("a"))))
    2
    """
    if isinstance(formula, Unary):
        return 1 + depth(formula.arg)
    if isinstance(formula, Binary):
        return 1 + max(depth(formula.left), depth(formula.right))
    return 0
