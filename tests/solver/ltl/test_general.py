"""General LTL (tableau + Safra) and translate(): agreement with LTL semantics on lassos."""

from __future__ import annotations

import random

import numpy as np
import pytest

from compiler.errors import PomdpcError
from solver.ltl.product import chain_probability, label_letters, product_space
from solver.ltl.semantics import holds_on_lasso
from solver.ltl.simplify import simplify
from solver.ltl.translate import translate
from tests.solver.ltl.formulas import random_formula, random_lasso


def test_random_formulas_agree_with_semantics():
    rng = random.Random(11)
    for _ in range(120):
        formula = random_formula(rng, 4)
        for general in (False, True):
            dra = translate(formula, general=general)
            assert dra.is_complete()
            for _ in range(25):
                prefix, cycle = random_lasso(rng)
                expected = holds_on_lasso(formula, prefix, cycle)
                assert dra.accepts_lasso(prefix, cycle) == expected


def test_simplify_keeps_the_meaning():
    rng = random.Random(12)
    for _ in range(300):
        formula = random_formula(rng, 4)
        for _ in range(10):
            lasso = random_lasso(rng)
            assert holds_on_lasso(formula, *lasso) == holds_on_lasso(simplify(formula), *lasso)


def test_state_limit_is_a_clear_error():
    with pytest.raises(PomdpcError, match="too large"):
        translate("G (a -> X (b U c)) & G F (b & X X a)", max_states=5, general=True)


def test_unknown_proposition_suggests_the_nearest_label():
    dra = translate("F goal_reachd")
    with pytest.raises(PomdpcError, match="did you mean 'goal_reached'"):
        label_letters({"goal_reached": np.array([True])}, dra)


def test_repeat_and_avoid_sets_of_the_product():
    dra = translate("F b & G !c")
    letters = label_letters({"b": np.array([0, 1, 0], bool), "c": np.array([0, 0, 1], bool)}, dra)
    space = product_space(letters, dra)
    assert space.size == 3 * dra.num_states
    (pair,) = dra.pairs
    for s in range(3):
        for q in range(dra.num_states):
            assert space.repeat[0][space.index(s, q)] == (q in pair.inf)
            assert space.avoid[0][space.index(s, q)] == (q in pair.fin)
    dist = space.initial_distribution(np.array([0.5, 0.5, 0.0]))
    assert (
        dist.sum() == pytest.approx(1.0) and dist[space.index(1, space.initial_dra_state[1])] == 0.5
    )


def test_chain_probability_of_a_thesis_formula():
    P = np.array([[0.0, 0.7, 0.3, 0.0], [0.0, 0.0, 0.0, 1.0], [0, 0, 1.0, 0], [0, 1.0, 0, 0]])
    labels = {
        "a": np.array([0, 1, 0, 0], bool),
        "b": np.array([0, 0, 0, 1], bool),
        "c": np.array([0, 0, 1, 0], bool),
    }
    assert chain_probability(P, labels, 0, translate("G F a & G F b & G !c")) == pytest.approx(0.7)
