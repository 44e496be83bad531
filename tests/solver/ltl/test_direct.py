"""Direct constructions: the thesis sizes, completeness, and agreement with LTL semantics."""

from __future__ import annotations

import random

import pytest

from solver.ltl.direct import direct_dra
from solver.ltl.parser import parse_ltl
from solver.ltl.semantics import holds_on_lasso
from tests.solver.ltl.formulas import random_lasso

THESIS = {"G F a & G F b & G !c": 6, "F G b & G !c": 4, "F b & G !c": 4}

DIRECT = [
    *THESIS,
    "!c U b",
    "a",
    "!a",
    "G a -> F b",
    "!(G F a)",
    "F G a <-> G F b",
    "a R b",
    "a W b",
    "!(a U b) | G F c",
    "(a R !b) <-> F G c",
    "G F a & G F b & G F c & G !(a & b)",
    "F G (a | b) | G F c",
    "G true",
    "F false",
]


@pytest.mark.parametrize(("text", "limit"), THESIS.items())
def test_thesis_sizes(text, limit):
    """Spot's size (Storm's log) plus at most one rejecting sink."""
    dra = direct_dra(parse_ltl(text))
    assert dra.num_states <= limit
    assert len(dra.pairs) == 1


@pytest.mark.parametrize("text", DIRECT)
def test_direct_agrees_with_semantics(text):
    formula = parse_ltl(text)
    dra = direct_dra(formula)
    assert dra is not None and dra.is_complete() and dra.construction == "direct"
    rng = random.Random(text)
    for _ in range(400):
        prefix, cycle = random_lasso(rng)
        assert dra.accepts_lasso(prefix, cycle) == holds_on_lasso(formula, prefix, cycle)


@pytest.mark.parametrize("text", ["X a", "G (a -> F b)", "F (a & X b)", "(F a) U b"])
def test_outside_the_class(text):
    assert direct_dra(parse_ltl(text)) is None
