"""Statements of skeleton plans: the THEN / IF-FAIL parts and the entries of ``subplans``.

A statement list is statements separated by ``;``::

    stmt := "done"                      the primitive ends as intended
          | "retry"                     run the primitive again from its start
          | "fail" STRING               the node fails with this message (3.7)
          | "ask" STRING                planning is stuck on a question for the user (3.7)
          | "plan" NAME "(" args ")"    execution-time planning (4.5.2)
          | NAME "(" args ")"           a world-model change (SETLOC, SETHELD, ...)

A *clause* is ``CONDITION then STATEMENTS`` (UNTIL, DEFAULT-END) or ``CONDITION if-fail
STATEMENTS`` (WHILE), after the keywords of seed 003 section 4.3. Messages may name the
node's parameters in braces: ``fail "cannot reach {OBJ}"``.

Examples
--------
>>> clause = parse_clause("JAW_FORCE > 5 then SETHELD(OBJ); done", "THEN")
>>> clause.condition.left.name, [type(s).__name__ for s in clause.statements]
('JAW_FORCE', ['Change', 'Done'])
>>> parse_statements("plan PICKUP(OBJ)")[0].call.function
'PICKUP'
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from runtime.executive.expressions import Call, Expr, parse_in
from runtime.executive.tokens import ExpressionError, Tokens, describe

__all__ = [
    "Ask",
    "Change",
    "Clause",
    "Done",
    "Fail",
    "PlanStatement",
    "Retry",
    "Statement",
    "TEMPLATE_NAME",
    "parse_call",
    "parse_clause",
    "parse_statements",
    "parse_subplan",
    "render",
]

#: A parameter named inside a message or goal template: ``{OBJ}``.
TEMPLATE_NAME = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")


@dataclass(frozen=True)
class Statement:
    """One statement; ``offset`` is where it starts in the text."""

    offset: int


@dataclass(frozen=True)
class Done(Statement):
    """The primitive ends as intended."""


@dataclass(frozen=True)
class Retry(Statement):
    """Run the primitive again from its start."""


@dataclass(frozen=True)
class Fail(Statement):
    """The node fails with ``message`` (a template over the node's parameters)."""

    message: str


@dataclass(frozen=True)
class Ask(Statement):
    """Planning stops with ``question`` for the user (a template)."""

    question: str


@dataclass(frozen=True)
class PlanStatement(Statement):
    """``plan NAME(args)``: plan and execute ``call`` now (or create a son, in subplans)."""

    call: Call


@dataclass(frozen=True)
class Change(Statement):
    """A world-model change call (``SETLOC(OBJ, TARGET)``)."""

    call: Call


@dataclass(frozen=True)
class Clause:
    """``condition`` THEN / IF-FAIL ``statements`` (condition None for a bare IF-FAIL)."""

    condition: Expr | None
    statements: tuple[Statement, ...]
    text: str


def render(template: str, params: dict) -> str:
    """Fill ``{NAME}`` with the parameter's value (vectors with 3 decimals).

    >>> render("put {OBJ} at {TARGET}", {"OBJ": "Rock #12", "TARGET": (0.5, 0.1, 0.7)})
    'put Rock #12 at [0.500, 0.100, 0.700]'
    """

    def value(match: re.Match[str]) -> str:
        v = params.get(match.group(1), match.group(0))
        if isinstance(v, tuple) and all(isinstance(x, float) for x in v):
            return "[" + ", ".join(f"{x:.3f}" for x in v) + "]"
        return str(v)

    return TEMPLATE_NAME.sub(value, template)


def parse_statements(text: str) -> tuple[Statement, ...]:
    """Parse a whole statement list."""
    tokens = Tokens(text)
    statements = _statements(tokens)
    _expect_end(tokens)
    return statements


def parse_clause(text: str, keyword: str) -> Clause:
    """Parse ``CONDITION <keyword> STATEMENTS`` (keyword ``"THEN"`` or ``"IF-FAIL"``).

    >>> parse_clause("HOLDING", "IF-FAIL")
    Traceback (most recent call last):
    ...
    runtime.executive.tokens.ExpressionError: at offset 7: expected 'if-fail' after the condition, found the end
    """  # noqa: E501
    tokens = Tokens(text)
    condition = parse_in(tokens)
    if not tokens.at_keyword(keyword):
        raise ExpressionError(
            f"expected '{keyword.lower()}' after the condition, found {describe(tokens.peek)}",
            tokens.peek.offset,
        )
    tokens.advance()
    statements = _statements(tokens)
    _expect_end(tokens)
    return Clause(condition, statements, text)


def parse_call(text: str) -> Call:
    """Parse ``NAME(args)`` (a plan call, a primitive, a change), nothing else."""
    tokens = Tokens(text)
    call = _call(tokens)
    _expect_end(tokens)
    return call


def parse_subplan(text: str) -> Statement:
    """One entry of ``subplans``: ``NAME(args)`` or ``plan NAME(args)`` (a son), fail, ask."""
    tokens = Tokens(text)
    if tokens.peek.kind == "name" and tokens.peek.word in ("FAIL", "ASK", "PLAN"):
        statement = _statement(tokens)
    else:
        start = tokens.peek.offset
        statement = PlanStatement(start, _call(tokens))
    _expect_end(tokens)
    return statement


def _expect_end(tokens: Tokens) -> None:
    if tokens.peek.kind != "end":
        raise ExpressionError(f"unexpected {describe(tokens.peek)}", tokens.peek.offset)


def _statements(tokens: Tokens) -> tuple[Statement, ...]:
    statements = [_statement(tokens)]
    while tokens.at_op(";"):
        tokens.advance()
        statements.append(_statement(tokens))
    return tuple(statements)


def _statement(tokens: Tokens) -> Statement:
    token = tokens.peek
    if token.kind != "name":
        raise ExpressionError(
            f"expected a statement (done, retry, fail, ask, plan or a change), "
            f"found {describe(token)}",
            token.offset,
        )
    word = token.word
    if word in ("DONE", "RETRY") and not _called(tokens):
        tokens.advance()
        return Done(token.offset) if word == "DONE" else Retry(token.offset)
    if word in ("FAIL", "ASK") and not _called(tokens):
        tokens.advance()
        text = tokens.peek
        if text.kind != "string":
            raise ExpressionError(
                f"'{token.text}' needs a quoted message, found {describe(text)}", text.offset
            )
        tokens.advance()
        if word == "FAIL":
            return Fail(token.offset, text.text[1:-1])
        return Ask(token.offset, text.text[1:-1])
    if word == "PLAN" and not _called(tokens):
        tokens.advance()
        return PlanStatement(token.offset, _call(tokens))
    return Change(token.offset, _call(tokens))


def _called(tokens: Tokens) -> bool:
    """Whether the name under the cursor is followed by '(' (a call, not a keyword)."""
    following = tokens.tokens[tokens.position + 1]
    return following.kind == "op" and following.text == "("


def _call(tokens: Tokens) -> Call:
    token = tokens.peek
    if token.kind != "name" or not _called(tokens):
        raise ExpressionError(f"expected NAME(arguments), found {describe(token)}", token.offset)
    expression = parse_in(tokens)
    if not isinstance(expression, Call):
        raise ExpressionError("expected NAME(arguments) alone, not an expression", token.offset)
    return expression
