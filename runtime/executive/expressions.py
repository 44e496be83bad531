"""The small safe expression language of skeleton plans: conditions, arguments, statements.

Seed 003 writes its conditions as ``HEAVY (OBJ)``, ``HOLDING``, ``AT (LOC)``; plans here write
them the same way inside YAML strings. Text is parsed once, when the plan file is loaded, into
a tree of :class:`Expr` nodes that remember the character offset they start at (so a mistake
is reported at its own column of the YAML string); the tree is evaluated later against a
:class:`Scope` (the node's parameters and the vocabulary's functions). Nothing is ever passed
to Python's ``eval``.

Grammar (keywords case-insensitive)::

    expr    := or
    or      := and ("OR" and)*
    and     := not ("AND" not)*
    not     := "NOT" not | compare
    compare := sum (("<" | "<=" | ">" | ">=" | "==" | "=" | "!=") sum)?
    sum     := product (("+" | "-") product)*
    product := unary (("*" | "/") unary)*
    unary   := "-" unary | atom
    atom    := NUMBER | STRING | "TRUE" | "FALSE" | "NONE" | NAME | NAME "(" [expr ("," expr)*] ")"
             | "[" [expr ("," expr)*] "]" | "(" expr ")"

Values are floats, booleans, strings, ``None`` and vectors (tuples of floats; ``+``, ``-``
element-wise, ``*`` and ``/`` by a scalar). The statements of THEN / IF-FAIL parts are parsed
by :mod:`runtime.executive.statements` with the same tokenizer.

The parser is hand-written (recursive descent, one function per precedence level) rather
than a lark grammar: it is as short as grammar plus transformer, and it words its own errors
("expected ')' to close the call of 'AT'") at the exact column.

Examples
--------
>>> tree = parse("HEAVY(OBJ) and not (WEIGHT(OBJ) > 3)")
>>> tree.calls()
[('HEAVY', 1), ('WEIGHT', 1)]
>>> parse("[1, 2, 3] + 2 * [0, 0, 1]").evaluate(Constants({}))
(1.0, 2.0, 5.0)
>>> parse("AT(HAND,")
Traceback (most recent call last):
...
runtime.executive.tokens.ExpressionError: at offset 8: expected an expression, found the end
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from runtime.executive.tokens import ExpressionError, Tokens, describe

__all__ = [
    "Binary",
    "Call",
    "Compare",
    "Constants",
    "Expr",
    "ExpressionError",
    "Literal",
    "Logic",
    "Name",
    "Not",
    "Scope",
    "Value",
    "Vec",
    "parse",
    "parse_in",
]

#: What an expression may evaluate to: a number, a truth value, a text, nothing, a vector
#: (a tuple of floats) or a path (a tuple of vectors).
Value = float | bool | str | None | tuple


class Scope(Protocol):
    """What an expression is evaluated against: names (parameters) and functions."""

    def name(self, name: str) -> Value:
        """The value of a bare name (a parameter, or a function of no argument)."""
        ...

    def call(self, name: str, args: Sequence[Value]) -> Value:
        """The value of the function ``name`` applied to ``args``."""
        ...


@dataclass(frozen=True)
class Constants:
    """A scope of fixed names and no function (for constant expressions and doctests).

    >>> parse("X + 1").evaluate(Constants({"X": 2.0}))
    3.0
    """

    values: Mapping[str, Value]

    def name(self, name: str) -> Value:
        if name not in self.values:
            raise ExpressionError(f"unknown name '{name}'")
        return self.values[name]

    def call(self, name: str, args: Sequence[Value]) -> Value:
        raise ExpressionError(f"unknown function '{name}'")


# -- the tree ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Expr:
    """A parsed expression; ``offset`` is where its text starts."""

    offset: int

    def evaluate(self, scope: Scope) -> Value:
        """The expression's value in ``scope``."""
        raise NotImplementedError

    def children(self) -> tuple[Expr, ...]:
        return ()

    def walk(self) -> Iterator[Expr]:
        """This node and every node below it, depth first."""
        yield self
        for child in self.children():
            yield from child.walk()

    def calls(self) -> list[tuple[str, int]]:
        """``(function name, number of arguments)`` of every call, in text order."""
        return [(e.function, len(e.args)) for e in self.walk() if isinstance(e, Call)]


@dataclass(frozen=True)
class Literal(Expr):
    value: Value

    def evaluate(self, scope: Scope) -> Value:
        return self.value


@dataclass(frozen=True)
class Name(Expr):
    name: str

    def evaluate(self, scope: Scope) -> Value:
        return scope.name(self.name)


@dataclass(frozen=True)
class Call(Expr):
    function: str
    args: tuple[Expr, ...]

    def children(self) -> tuple[Expr, ...]:
        return self.args

    def evaluate(self, scope: Scope) -> Value:
        return scope.call(self.function, [a.evaluate(scope) for a in self.args])


@dataclass(frozen=True)
class Vec(Expr):
    items: tuple[Expr, ...]

    def children(self) -> tuple[Expr, ...]:
        return self.items

    def evaluate(self, scope: Scope) -> Value:
        values = [item.evaluate(scope) for item in self.items]
        if all(_is_number(v) for v in values):
            return tuple(float(v) for v in values)
        return tuple(values)


@dataclass(frozen=True)
class Not(Expr):
    operand: Expr

    def children(self) -> tuple[Expr, ...]:
        return (self.operand,)

    def evaluate(self, scope: Scope) -> Value:
        return not _truth(self.operand.evaluate(scope), self.operand.offset)


@dataclass(frozen=True)
class Infix(Expr):
    """A binary operator ``left op right``: the fields and children of the three kinds below."""

    op: str
    left: Expr
    right: Expr

    def children(self) -> tuple[Expr, ...]:
        return (self.left, self.right)


@dataclass(frozen=True)
class Logic(Infix):
    """``AND`` / ``OR``, short-circuit (a missing fact on the right is not asked for)."""

    def evaluate(self, scope: Scope) -> Value:
        left = _truth(self.left.evaluate(scope), self.left.offset)
        if left == (self.op == "OR"):
            return left
        return _truth(self.right.evaluate(scope), self.right.offset)


@dataclass(frozen=True)
class Compare(Infix):
    """``<``, ``<=``, ``>``, ``>=``, ``==`` (or ``=``), ``!=``."""

    def evaluate(self, scope: Scope) -> Value:
        a, b = self.left.evaluate(scope), self.right.evaluate(scope)
        if self.op in ("==", "="):
            return a == b
        if self.op == "!=":
            return a != b
        if not (_is_number(a) and _is_number(b)):
            raise ExpressionError(
                f"'{self.op}' compares numbers, not {_kind(a)} and {_kind(b)}", self.offset
            )
        return _ORDER[self.op](float(a), float(b))


@dataclass(frozen=True)
class Binary(Infix):
    """Arithmetic ``+ - * /`` on numbers and vectors."""

    def evaluate(self, scope: Scope) -> Value:
        return arithmetic(
            self.op, self.left.evaluate(scope), self.right.evaluate(scope), self.offset
        )


_ORDER: dict[str, Callable[[float, float], bool]] = {
    "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
}


def _is_number(value: Value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _is_vector(value: Value) -> bool:
    return isinstance(value, tuple) and all(_is_number(v) for v in value)


def _kind(value: Value) -> str:
    if _is_number(value):
        return "a number"
    if _is_vector(value):
        return "a vector"
    return {bool: "a truth value", str: "a text", type(None): "nothing"}.get(type(value), "a path")


def _truth(value: Value, offset: int) -> bool:
    if not isinstance(value, bool):
        raise ExpressionError(f"expected a truth value, not {_kind(value)}", offset)
    return value


def arithmetic(op: str, a: Value, b: Value, offset: int = 0) -> Value:
    """``a op b`` for numbers and vectors (element-wise ``+ -``, scalar ``* /``).

    >>> arithmetic("-", (1.0, 2.0, 3.0), (1.0, 1.0, 1.0)), arithmetic("/", (2.0, 4.0), 2.0)
    ((0.0, 1.0, 2.0), (1.0, 2.0))
    """
    if _is_number(a) and _is_number(b):
        if op == "/" and float(b) == 0.0:
            raise ExpressionError("division by zero", offset)
        return float({"+": a + b, "-": a - b, "*": a * b}[op] if op != "/" else a / b)
    if op in "+-" and _is_vector(a) and _is_vector(b) and len(a) == len(b):
        sign = 1.0 if op == "+" else -1.0
        return tuple(x + sign * y for x, y in zip(a, b, strict=True))
    if op == "*" and _is_number(a) and _is_vector(b):
        return tuple(float(a) * y for y in b)
    if op in "*/" and _is_vector(a) and _is_number(b):
        if op == "/" and float(b) == 0.0:
            raise ExpressionError("division by zero", offset)
        return tuple(x * float(b) if op == "*" else x / float(b) for x in a)
    raise ExpressionError(f"cannot apply '{op}' to {_kind(a)} and {_kind(b)}", offset)


# -- the parser ----------------------------------------------------------------------------


def parse(text: str) -> Expr:
    """Parse a whole expression.

    Parameters
    ----------
    text : str
        The expression as written in the plan file.

    Returns
    -------
    Expr

    Raises
    ------
    ExpressionError
        At the offset of the first token that does not fit.

    Examples
    --------
    >>> parse("NOT SEES('left', 0.005)").calls()
    [('SEES', 2)]
    >>> parse("1 +")
    Traceback (most recent call last):
    ...
    runtime.executive.tokens.ExpressionError: at offset 3: expected an expression, found the end
    """  # noqa: E501
    tokens = Tokens(text)
    tree = parse_in(tokens)
    if tokens.peek.kind != "end":
        raise ExpressionError(
            f"unexpected {describe(tokens.peek)} after the expression", tokens.peek.offset
        )
    return tree


def parse_in(tokens: Tokens) -> Expr:
    """Parse one expression from the cursor, leaving it on the first token after it."""
    return _or(tokens)


def _or(tokens: Tokens) -> Expr:
    left = _and(tokens)
    while tokens.at_keyword("OR"):
        tokens.advance()
        left = Logic(left.offset, "OR", left, _and(tokens))
    return left


def _and(tokens: Tokens) -> Expr:
    left = _not(tokens)
    while tokens.at_keyword("AND"):
        tokens.advance()
        left = Logic(left.offset, "AND", left, _not(tokens))
    return left


def _not(tokens: Tokens) -> Expr:
    if tokens.at_keyword("NOT"):
        start = tokens.advance().offset
        return Not(start, _not(tokens))
    return _compare(tokens)


def _compare(tokens: Tokens) -> Expr:
    left = _sum(tokens)
    if tokens.at_op("<", "<=", ">", ">=", "==", "=", "!="):
        op = tokens.advance().text
        left = Compare(left.offset, op, left, _sum(tokens))
    return left


def _left_associative(
    tokens: Tokens, ops: tuple[str, ...], operand: Callable[[Tokens], Expr]
) -> Expr:
    """``operand (op operand)*`` folded to the left: one level of the precedence ladder."""
    left = operand(tokens)
    while tokens.at_op(*ops):
        op = tokens.advance().text
        left = Binary(left.offset, op, left, operand(tokens))
    return left


def _sum(tokens: Tokens) -> Expr:
    return _left_associative(tokens, ("+", "-"), _product)


def _product(tokens: Tokens) -> Expr:
    return _left_associative(tokens, ("*", "/"), _unary)


def _unary(tokens: Tokens) -> Expr:
    if tokens.at_op("-"):
        start = tokens.advance().offset
        operand = _unary(tokens)
        return Binary(start, "*", Literal(start, -1.0), operand)
    return _atom(tokens)


def _atom(tokens: Tokens) -> Expr:
    token = tokens.peek
    if token.kind == "number":
        tokens.advance()
        return Literal(token.offset, float(token.text))
    if token.kind == "string":
        tokens.advance()
        return Literal(token.offset, token.text[1:-1])
    if token.kind == "keyword" and token.word in ("TRUE", "FALSE", "NONE"):
        tokens.advance()
        return Literal(token.offset, {"TRUE": True, "FALSE": False, "NONE": None}[token.word])
    if token.kind == "name":
        tokens.advance()
        if tokens.at_op("("):
            tokens.advance()
            args = _items(tokens, ")", f"to close the call of '{token.text}'")
            return Call(token.offset, token.text, args)
        return Name(token.offset, token.text)
    if tokens.at_op("["):
        tokens.advance()
        return Vec(token.offset, _items(tokens, "]", "to close the vector"))
    if tokens.at_op("("):
        tokens.advance()
        inner = _or(tokens)
        tokens.expect_op(")", "to close the parenthesis")
        return inner
    raise ExpressionError(f"expected an expression, found {describe(token)}", token.offset)


def _items(tokens: Tokens, closer: str, why: str) -> tuple[Expr, ...]:
    """Comma-separated expressions up to ``closer`` (consumed)."""
    items: list[Expr] = []
    if tokens.at_op(closer):
        tokens.advance()
        return ()
    while True:
        items.append(_or(tokens))
        if tokens.at_op(","):
            tokens.advance()
            continue
        tokens.expect_op(closer, why)
        return tuple(items)
