"""Random LTL formulas and lassos for the tests (seeded)."""

from __future__ import annotations

import random

from solver.ltl import syntax

PROPS = (syntax.Prop("a"), syntax.Prop("b"), syntax.Prop("c"))
UNARY = (syntax.Not, syntax.Next, syntax.Finally, syntax.Globally)
BINARY = (
    syntax.And,
    syntax.Or,
    syntax.Implies,
    syntax.Iff,
    syntax.Until,
    syntax.WeakUntil,
    syntax.Release,
)


def random_formula(rng: random.Random, depth: int) -> syntax.Formula:
    """A random formula of depth <= ``depth`` over a, b, c with every operator."""
    if depth == 0 or rng.random() < 0.2:
        return rng.choice(PROPS + PROPS + (syntax.TRUE, syntax.FALSE))
    if rng.random() < 0.45:
        return rng.choice(UNARY)(random_formula(rng, depth - 1))
    op = rng.choice(BINARY)
    return op(random_formula(rng, depth - 1), random_formula(rng, depth - 1))


def random_lasso(rng: random.Random) -> tuple[list[set[str]], list[set[str]]]:
    """A prefix of 0-4 letters and a cycle of 1-4 letters over a, b, c."""

    def letter() -> set[str]:
        return {p for p in "abc" if rng.random() < 0.5}

    prefix = [letter() for _ in range(rng.randint(0, 4))]
    return prefix, [letter() for _ in range(rng.randint(1, 4))]
