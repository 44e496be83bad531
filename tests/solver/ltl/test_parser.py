"""The LTL parser: precedence, printing back, Storm's syntax, errors with the column."""

from __future__ import annotations

import itertools
import random

import pytest

from compiler.errors import Location, PomdpcError
from solver.ltl.parser import parse_ltl
from solver.ltl.semantics import holds_on_lasso
from solver.ltl.syntax import (
    And,
    Finally,
    Globally,
    Implies,
    Not,
    Or,
    Prop,
    Release,
    Until,
    WeakUntil,
    to_core,
    to_storm,
    to_text,
)
from tests.solver.ltl.formulas import random_formula, random_lasso

a, b, c = Prop("a"), Prop("b"), Prop("c")


@pytest.mark.parametrize(
    ("text", "tree"),
    [
        ("F G b & G !c", And(Finally(Globally(b)), Globally(Not(c)))),
        ("GFa", Globally(Finally(a))),
        ("a | b & c", Or(a, And(b, c))),
        ("a & b | c", Or(And(a, b), c)),
        ("a -> b -> c", Implies(a, Implies(b, c))),
        ("a U b U c", Until(a, Until(b, c))),
        ("a U b & c", And(Until(a, b), c)),
        ("!a U b", Until(Not(a), b)),
        ("a W b R c", WeakUntil(a, Release(b, c))),
        ("a | b -> c", Implies(Or(a, b), c)),
        ('"HOLDING" & at_room12', And(Prop("HOLDING"), Prop("at_room12"))),
    ],
)
def test_precedence_follows_spot(text, tree):
    assert parse_ltl(text) == tree


def test_printing_reads_back_to_the_same_tree():
    rng = random.Random(3)
    for _ in range(300):
        f = random_formula(rng, 4)
        assert parse_ltl(to_text(f)) == f
        storm = parse_ltl(to_storm(f))
        for _ in range(5):
            lasso = random_lasso(rng)
            assert holds_on_lasso(storm, *lasso) == holds_on_lasso(f, *lasso)


def test_storm_text_uses_only_storm_operators():
    f = parse_ltl("(a W b) <-> (c R !a) -> X b")
    text = to_storm(f)
    assert not set("WR<>-") & set(text.replace('"', ""))
    assert text.count('"a"') >= 2


def test_core_rewriting_keeps_the_meaning():
    """W, R, ->, <-> rewritten: same truth on every lasso of length <= 3 over a, b."""
    letters = [set(s) for n in range(3) for s in itertools.combinations("ab", n)]
    for text in ["a W b", "a R b", "a -> b", "a <-> b", "(a W b) R (b <-> X a)"]:
        f = parse_ltl(text)
        for pre_len, cyc_len in [(0, 1), (1, 1), (1, 2), (2, 1)]:
            for word in itertools.product(letters, repeat=pre_len + cyc_len):
                pre, cyc = word[:pre_len], word[pre_len:]
                assert holds_on_lasso(f, pre, cyc) == holds_on_lasso(to_core(f), pre, cyc)


def test_known_meanings_of_the_rewrites():
    assert to_storm(parse_ltl("a W b")) == '(("a" U "b") | (G "a"))'
    assert to_storm(parse_ltl("a R b")) == '(! ((! "a") U (! "b")))'
    assert to_storm(parse_ltl("a -> b")) == '((! "a") | "b")'
    assert to_storm(parse_ltl("a <-> b")) == '(("a" & "b") | ((! "a") & (! "b")))'


@pytest.mark.parametrize(
    ("text", "column", "message"),
    [
        ("G (a U b", 9, 'expected ")"'),
        ("a & & b", 5, "unexpected '&'"),
        ("a b", 3, "unexpected 'b'"),
        ("G", 2, "expected a proposition"),
        ("a & Holding", 5, "unexpected character 'H'"),
        ("a $ b", 3, "unexpected character '$'"),
    ],
)
def test_errors_carry_the_column(text, column, message):
    with pytest.raises(PomdpcError) as info:
        parse_ltl(text)
    assert info.value.location == Location("ltl", 1, column)
    assert message in info.value.message


def test_error_message_of_the_issue():
    with pytest.raises(PomdpcError, match=r'^ltl:1:9: error: expected "\)"$'):
        parse_ltl("G (a U b")


def test_errors_shift_to_where_the_formula_starts():
    with pytest.raises(PomdpcError) as info:
        parse_ltl("G (a U b", source="scenario.yaml", line=12, column=20)
    assert info.value.location == Location("scenario.yaml", 12, 28)
