"""Tokens of the plan language: what conditions and statements are made of.

Shared by the expression parser (:mod:`runtime.executive.expressions`) and the statement
parser (:mod:`runtime.executive.statements`). Keywords (``AND OR NOT TRUE FALSE NONE THEN
IF-FAIL DEFAULT-END``) are case-insensitive; every token keeps its character offset so a
mistake is reported at its column.

Examples
--------
>>> [(t.kind, t.text) for t in tokenize("x if-fail 'a'")]
[('name', 'x'), ('keyword', 'if-fail'), ('string', "'a'"), ('end', '')]
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["KEYWORDS", "ExpressionError", "Token", "Tokens", "describe", "tokenize"]


class ExpressionError(Exception):
    """A mistake in an expression's text or in its evaluation, at character ``offset``.

    Parameters
    ----------
    message : str
        What is wrong.
    offset : int
        0-based character offset inside the expression text.
    hint : str, optional
        How to fix it (a did-you-mean).
    """

    def __init__(self, message: str, offset: int = 0, hint: str | None = None):
        self.message, self.offset, self.hint = message, offset, hint
        super().__init__(f"at offset {offset}: {message}" + (f" ({hint})" if hint else ""))


_TOKEN = re.compile(
    r"""(?P<space>\s+)
      | (?P<number>\d+\.\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|\d+(?:[eE][-+]?\d+)?)
      | (?P<string>'[^']*'|"[^"]*")
      | (?P<name>[A-Za-z_][A-Za-z0-9_]*(?:-(?:FAIL|END)\b)?)
      | (?P<op><=|>=|==|!=|[-+*/<>=()\[\],;])""",
    re.VERBOSE | re.IGNORECASE,
)
#: Words that are keywords wherever they appear (compared upper-cased).
KEYWORDS = frozenset(
    {"AND", "OR", "NOT", "TRUE", "FALSE", "NONE", "THEN", "IF-FAIL", "DEFAULT-END"}
)


@dataclass(frozen=True)
class Token:
    """One token: ``kind`` (number, string, name, keyword, op, end), its text and offset."""

    kind: str
    text: str
    offset: int

    @property
    def word(self) -> str:
        """A keyword or name upper-cased (how keywords are compared)."""
        return self.text.upper()


def tokenize(text: str) -> list[Token]:
    """Split ``text`` into tokens, ending with an ``end`` token.

    >>> [t.text for t in tokenize("AT(p, 0.01) then done")]
    ['AT', '(', 'p', ',', '0.01', ')', 'then', 'done', '']
    """
    tokens, offset = [], 0
    while offset < len(text):
        match = _TOKEN.match(text, offset)
        if match is None:
            raise ExpressionError(f"unexpected character {text[offset]!r}", offset)
        kind = match.lastgroup or "op"
        if kind != "space":
            word = match.group().upper()
            if kind == "name" and word in KEYWORDS:
                kind = "keyword"
            elif kind == "name" and "-" in word:  # NAME-FAIL that is no keyword: a minus
                match = re.compile(r"[A-Za-z_][A-Za-z0-9_]*").match(text, offset)
            tokens.append(Token(kind, match.group(), offset))
        offset = match.end()
    tokens.append(Token("end", "", len(text)))
    return tokens


class Tokens:
    """A cursor over tokens, shared by the expression and statement parsers."""

    def __init__(self, text: str):
        self.text = text
        self.tokens = tokenize(text)
        self.position = 0

    @property
    def peek(self) -> Token:
        return self.tokens[self.position]

    def advance(self) -> Token:
        token = self.tokens[self.position]
        self.position += token.kind != "end"
        return token

    def at_op(self, *ops: str) -> bool:
        return self.peek.kind == "op" and self.peek.text in ops

    def at_keyword(self, *words: str) -> bool:
        return self.peek.kind == "keyword" and self.peek.word in words

    def expect_op(self, op: str, why: str) -> Token:
        if not self.at_op(op):
            raise ExpressionError(
                f"expected '{op}' {why}, found {describe(self.peek)}", self.peek.offset
            )
        return self.advance()


def describe(token: Token) -> str:
    """How a token is named in messages."""
    return "the end" if token.kind == "end" else f"'{token.text}'"
