"""The LTL parser (lark, LALR): text to a :mod:`solver.ltl.syntax` tree, errors with the column.

Precedence, loosest first (the convention of Spot: unary operators bind tightest):

=============  ===================  ==============
level          operators            associativity
=============  ===================  ==============
1 (loosest)    ``->`` ``<->``       right
2              ``|``                left
3              ``&``                left
4              ``U`` ``W`` ``R``    right
5 (tightest)   ``!`` ``X`` ``F``    prefix
               ``G``
=============  ===================  ==============

So ``F G b & G !c`` is ``(F G b) & (G !c)``; Storm reads it as ``F G (b & G !c)``.
Propositions are identifiers that start with a lower-case letter or ``_`` (``at_room12``), or
any text in double quotes (``"HOLDING"``); ``true`` and ``false`` are the constants.
Operator letters need no space before a lower-case name: ``GFa`` is ``G F a``.

Example
-------
>>> from solver.ltl.syntax import to_text
>>> to_text(parse_ltl("F G b & G !c"))
'((F (G b)) & (G (! c)))'
>>> parse_ltl("G (a U b")
Traceback (most recent call last):
...
solver.ltl.parser.LtlError: ltl:1:9: error: expected ")"
"""

from __future__ import annotations

import lark

from compiler.errors import Location, PomdpcError
from solver.ltl.syntax import (
    FALSE,
    TRUE,
    And,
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
)

GRAMMAR = r"""
?start: implication
?implication: disjunction
    | disjunction "->" implication -> implies
    | disjunction "<->" implication -> iff
?disjunction: conjunction
    | disjunction "|" conjunction -> or_
?conjunction: binary
    | conjunction "&" binary -> and_
?binary: unary
    | unary "U" binary -> until
    | unary "W" binary -> weak_until
    | unary "R" binary -> release
?unary: atom
    | "!" unary -> not_
    | "X" unary -> next_
    | "F" unary -> finally_
    | "G" unary -> globally
?atom: NAME -> prop
    | STRING -> quoted
    | "true" -> true
    | "false" -> false
    | "(" implication ")"
NAME: /[a-z_][A-Za-z0-9_]*/
STRING: /"([^"\\]|\\.)*"/
%ignore /[ \t\r\n]+/
"""

#: How an expected terminal is named in an error message.
TERMINAL_TEXT = {
    "RPAR": '")"',
    "LPAR": '"("',
    "NAME": "a proposition",
    "STRING": "a proposition",
    "BANG": '"!"',
    "AMPERSAND": '"&"',
    "VBAR": '"|"',
    "__ANON_0": '"->"',
    "__ANON_1": '"<->"',
    "$END": "end of formula",
}


class LtlError(PomdpcError, ValueError):
    """An LTL formula that does not parse or cannot be translated."""


class _Build(lark.Transformer):
    """Lark tree to syntax nodes."""

    def prop(self, children: list[lark.Token]) -> Formula:
        return Prop(str(children[0]))

    def quoted(self, children: list[lark.Token]) -> Formula:
        text = str(children[0])[1:-1]
        return Prop(text.replace('\\"', '"').replace("\\\\", "\\"))

    def true(self, _children: list[object]) -> Formula:
        return TRUE

    def false(self, _children: list[object]) -> Formula:
        return FALSE

    def not_(self, c: list[Formula]) -> Formula:
        return Not(c[0])

    def next_(self, c: list[Formula]) -> Formula:
        return Next(c[0])

    def finally_(self, c: list[Formula]) -> Formula:
        return Finally(c[0])

    def globally(self, c: list[Formula]) -> Formula:
        return Globally(c[0])

    def and_(self, c: list[Formula]) -> Formula:
        return And(c[0], c[1])

    def or_(self, c: list[Formula]) -> Formula:
        return Or(c[0], c[1])

    def implies(self, c: list[Formula]) -> Formula:
        return Implies(c[0], c[1])

    def iff(self, c: list[Formula]) -> Formula:
        return Iff(c[0], c[1])

    def until(self, c: list[Formula]) -> Formula:
        return Until(c[0], c[1])

    def weak_until(self, c: list[Formula]) -> Formula:
        return WeakUntil(c[0], c[1])

    def release(self, c: list[Formula]) -> Formula:
        return Release(c[0], c[1])


_PARSER = lark.Lark(GRAMMAR, parser="lalr", transformer=_Build(), maybe_placeholders=False)


def _terminal_text(name: str) -> str:
    if name in TERMINAL_TEXT:
        return TERMINAL_TEXT[name]
    pattern = _PARSER.get_terminal(name).pattern
    return f'"{pattern.value}"' if isinstance(pattern, lark.lexer.PatternStr) else name


def _expected(names: set[str] | frozenset[str]) -> str:
    if "NAME" in names:
        return 'expected a proposition, "(" or a unary operator'
    words = sorted({_terminal_text(n) for n in names})
    if len(words) > 6:
        return 'expected a binary operator or ")"'
    if len(words) == 1:
        return f"expected {words[0]}"
    return "expected " + ", ".join(words[:-1]) + " or " + words[-1]


def _column(text: str, line: int, column: int | None) -> tuple[int, int]:
    """A 1-based (line, column); the end of the text when lark gives none."""
    if column is None or column < 1:
        lines = text.split("\n")
        return len(lines), len(lines[-1]) + 1
    return line, column


def parse_ltl(text: str, *, source: str = "ltl", line: int = 1, column: int = 1) -> Formula:
    """Parse an LTL formula.

    Parameters
    ----------
    text : str
        The formula.
    source, line, column : str, int, int
        Where ``text`` starts, for error locations (a scenario gives its YAML file and the
        node's mark; the default is ``ltl:1:1``).

    Returns
    -------
    Formula

    Raises
    ------
    LtlError
        At the offending line and column, e.g. ``ltl:1:9: error: expected ")"``.

    Example
    -------
    >>> parse_ltl("a U b U c") == Until(Prop("a"), Until(Prop("b"), Prop("c")))
    True
    """
    try:
        return _PARSER.parse(text)
    except lark.exceptions.UnexpectedToken as err:
        at_end = err.token.type == "$END"
        row, col = _column(text, err.line, None if at_end else err.column)
        message = _expected(err.accepts or err.expected)
        if not at_end:
            message = f"unexpected {str(err.token)!r}, {message}"
        raise _located(message, source, row, col, line, column) from None
    except lark.exceptions.UnexpectedCharacters as err:
        char = text[err.pos_in_stream] if err.pos_in_stream < len(text) else ""
        raise _located(
            f"unexpected character {char!r}",
            source,
            err.line,
            err.column,
            line,
            column,
            hint='quote propositions that start with a capital letter: "HOLDING"',
        ) from None
    except lark.exceptions.UnexpectedEOF as err:
        row, col = _column(text, 1, None)
        raise _located(_expected(set(err.expected)), source, row, col, line, column) from None


def _located(
    message: str,
    source: str,
    row: int,
    col: int,
    line: int,
    column: int,
    hint: str | None = None,
) -> LtlError:
    """The error at (row, col) of the formula shifted to where the formula starts."""
    shifted_col = col + column - 1 if row == 1 else col
    return LtlError(message, Location(source, line + row - 1, shifted_col), hint)
