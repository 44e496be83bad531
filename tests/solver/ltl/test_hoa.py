"""HOA v1: our writer read back by our reader, the specification's own examples, located errors."""

from __future__ import annotations

import random

import pytest

from solver.ltl.automaton import RabinPair
from solver.ltl.hoa import read_rabin, to_hoa, to_rabin
from solver.ltl.hoa_reader import HoaError, read_hoa, read_hoa_all
from solver.ltl.parser import parse_ltl
from solver.ltl.semantics import holds_on_lasso
from solver.ltl.syntax import to_text
from solver.ltl.translate import translate
from tests.solver.ltl.formulas import random_formula, random_lasso
from tests.solver.ltl.test_direct import THESIS

# The examples of the HOA v1 specification (adl/hoaf, README.md, section "Examples"), verbatim.
SPEC_RABIN_TRANSITIONS = """HOA: v1
States: 2
Start: 0
acc-name: Rabin 1
Acceptance: 2 (Fin(0) & Inf(1))
AP: 2 "a" "b"
--BODY--
State: 0 "a U b"   /* An example of named state */
  [0 & !1] 0 {0}
  [1] 1 {0}
State: 1
  [t] 1 {1}
--END--
"""

SPEC_RABIN_IMPLICIT = """HOA: v1
States: 3
Start: 0
acc-name: Rabin 1
Acceptance: 2 (Fin(0) & Inf(1))
AP: 2 "a" "b"
--BODY--
State: 0 "a U b" { 0 }
  2  /* !a  & !b */
  0  /*  a  & !b */
  1  /* !a  &  b */
  1  /*  a  &  b */
State: 1 { 1 }
  1 1 1 1       /* four transitions on one line */
State: 2 "sink state" { 0 }
  2 2 2 2
--END--
"""

SPEC_TGBA_IMPLICIT = """HOA: v1
name: "GFa & GFb"
States: 1
Start: 0
acc-name: generalized-Buchi 2
Acceptance: 2 (Inf(0) & Inf(1))
AP: 2 "a" "b"
--BODY--
State: 0
  0       /* !a  & !b */
  0 {0}   /*  a  & !b */
  0 {1}   /* !a  &  b */
  0 {0 1} /*  a  &  b */
--END--
"""

SPEC_TGBA_EXPLICIT = """HOA: v1
name: "GFa & GFb"
States: 1
Start: 0
acc-name: generalized-Buchi 2
Acceptance: 2 (Inf(0) & Inf(1))
AP: 2 "a" "b"
--BODY--
State: 0
[!0 & !1] 0
[0 & !1]  0 {0}
[!0 & 1]  0 {1}
[0 & 1]   0 {0 1}
--END--
"""

SPEC_TGBA_ALIASES = """HOA: v1
name: "GFa & GF(b & c)"
States: 1
Start: 0
acc-name: generalized-Buchi 2
Acceptance: 2 (Inf(0) & Inf(1))
AP: 3 "a" "b" "c"
Alias: @a 0
Alias: @bc 1 & 2
--BODY--
State: 0
[!@a & !@bc] 0
[@a & !@bc]  0 {0}
[!@a & @bc]  0 {1}
[@a & @bc]   0 {0 1}
--END--
"""

SPEC_BUCHI_STATE_LABELS = """HOA: v1
name: "GFa"
States: 2
Start: 0
Start: 1
acc-name: Buchi
Acceptance: 1 Inf(0)
AP: 1 "a"
--BODY--
State: [0] 0 {0}
  0 1
State: [!0] 1
  0 1
--END--
"""

SPEC_BUCHI_TRANSITIONS = """HOA: v1
States: 3
Start: 0
acc-name: Buchi
Acceptance: 1 Inf(0)
AP: 1 "a"
--BODY--
State: 0
 [0] 1
 [!0]  2
State: 1  /* former state 0 */
 [0] 1 {0}
 [!0] 2 {0}
State: 2  /* former state 1 */
 [0] 1
 [!0] 2
--END--
"""

SPEC_MIXED = """HOA: v1
name: "GFa | G(b <-> Xa)"
Start: 0
acc-name: Buchi
Acceptance: 1 Inf(0)
AP: 2 "a" "b"
properties: explicit-labels trans-labels
--BODY--
State: 0
 [t] 1
 [1] 2
 [!1] 3
State: 1 "GFa"
 [0] 1 {0}
 [!0] 1
State: 2 "a & G(b <-> Xa)" {0}
 [0&1] 2
 [0&!1] 3
State: 3 "!a & G(b <-> Xa)" {0}
 [!0&1] 2
 [!0&!1] 3
--END--
"""

SPEC_ALTERNATING = """HOA: v1
name: "(Fa & G(b&Xc)) | c"
States: 4
Start: 0&2
Start: 3
acc-name: co-Buchi
Acceptance: 1 Fin(0)
AP: 3 "a" "b" "c"
--BODY--
State: 0 "Fa"
[t] 0 {0}
[0] 1
State: 1 "true"
[t] 1
State: 2 "G(b&Xc)"
[1] 2&3
State: 3 "c"
[2] 1
--END--
"""

SPEC_EXAMPLES = [
    SPEC_RABIN_TRANSITIONS,
    SPEC_RABIN_IMPLICIT,
    SPEC_TGBA_IMPLICIT,
    SPEC_TGBA_EXPLICIT,
    SPEC_TGBA_ALIASES,
    SPEC_BUCHI_STATE_LABELS,
    SPEC_BUCHI_TRANSITIONS,
    SPEC_MIXED,
    SPEC_ALTERNATING,
]


def _random_formulas(count: int) -> list:
    rng = random.Random(14)
    return [random_formula(rng, 4) for _ in range(count)]


@pytest.mark.parametrize("text", list(THESIS))
@pytest.mark.parametrize("general", [False, True])
def test_thesis_automata_round_trip(text, general):
    dra = translate(text, general=general)
    assert read_rabin(to_hoa(dra)) == dra


def test_random_automata_round_trip():
    for formula in _random_formulas(50):
        dra = translate(formula)
        back = read_rabin(to_hoa(dra))
        assert back == dra, to_text(formula)


def test_every_specification_example_parses():
    for text in SPEC_EXAMPLES:
        (aut,) = read_hoa_all(text)
        assert aut.edges


def test_a_stream_of_examples():
    automata = read_hoa_all(SPEC_RABIN_TRANSITIONS + SPEC_TGBA_ALIASES)
    assert [a.num_states for a in automata] == [2, 1]
    with pytest.raises(HoaError, match="expected one automaton, found 2"):
        read_hoa(SPEC_RABIN_TRANSITIONS + SPEC_TGBA_ALIASES)


def _check_a_until_b(dra):
    """Both Rabin examples of the specification recognise a U b."""
    rng = random.Random(5)
    formula = translate("a U b")
    for _ in range(300):
        prefix, cycle = random_lasso(rng)
        assert dra.accepts_lasso(prefix, cycle) == formula.accepts_lasso(prefix, cycle)


def test_transition_based_rabin_example():
    aut = read_hoa(SPEC_RABIN_TRANSITIONS)
    assert aut.state_names == ("a U b", "")
    assert [sorted(e.marks) for e in aut.edges] == [[0], [0], [1]]
    dra = to_rabin(aut)
    assert dra.construction == "hoa" and dra.is_complete()
    _check_a_until_b(dra)


def test_implicit_labels_state_based_rabin_example():
    dra = read_rabin(SPEC_RABIN_IMPLICIT)
    # state-based: the states are kept one to one, in the file's numbering
    assert dra.transitions == ((2, 0, 1, 1), (1, 1, 1, 1), (2, 2, 2, 2))
    assert dra.pairs == (RabinPair(frozenset({0, 2}), frozenset({1})),)
    _check_a_until_b(dra)


def test_aliases_expand_to_their_labels():
    aut = read_hoa(SPEC_TGBA_ALIASES)
    marks = {}
    for edge in aut.edges:
        for letter in range(8):
            if edge.label.holds(letter):
                assert letter not in marks
                marks[letter] = edge.marks
    a, bc = 1, 0b110
    assert marks[a | bc] == {0, 1} and marks[a] == {0} and marks[bc] == {1} and marks[0] == set()


def test_implicit_and_explicit_tgba_are_the_same():
    implicit, explicit = read_hoa(SPEC_TGBA_IMPLICIT), read_hoa(SPEC_TGBA_EXPLICIT)
    for letter in range(4):
        (one,) = [e for e in implicit.edges if e.label.holds(letter)]
        (two,) = [e for e in explicit.edges if e.label.holds(letter)]
        assert one.marks == two.marks and one.targets == two.targets


def test_generalised_buchi_is_not_rabin():
    with pytest.raises(HoaError, match="not Rabin: .* 2 Inf sets"):
        read_rabin(SPEC_TGBA_EXPLICIT)


def test_nondeterministic_examples_are_refused_with_a_location():
    with pytest.raises(HoaError, match="not deterministic: the initial states"):
        read_rabin(SPEC_BUCHI_STATE_LABELS)
    with pytest.raises(HoaError, match=r"hoa:11:2: error: not deterministic: state 0"):
        read_rabin(SPEC_MIXED)
    with pytest.raises(HoaError, match="not deterministic"):
        read_rabin(SPEC_ALTERNATING)


def test_state_labels_and_several_starts():
    aut = read_hoa(SPEC_BUCHI_STATE_LABELS)
    assert aut.start == ((0,), (1,))
    (first, second) = aut.edges_of(0)
    assert first.label.holds(1) and not first.label.holds(0) and first.marks == {0}
    assert second.targets == (1,)


def test_mixed_acceptance_and_alternation():
    mixed = read_hoa(SPEC_MIXED)
    assert mixed.num_states == 4  # no States: header, so the highest state number + 1
    assert all(e.marks == {0} for e in mixed.edges if e.source in (2, 3))
    alternating = read_hoa(SPEC_ALTERNATING)
    assert alternating.start == ((0, 2), (3,))
    assert [e.targets for e in alternating.edges_of(2)] == [(2, 3)]
    assert alternating.acceptance.op == "Fin"


def test_deterministic_transition_based_buchi_reads_as_rabin():
    """The spec's transition-based Büchi automaton of G F a: Inf(0) -> one pair."""
    dra = read_rabin(SPEC_BUCHI_TRANSITIONS)
    rng = random.Random(6)
    for _ in range(300):
        prefix, cycle = random_lasso(rng)
        expected = holds_on_lasso(parse_ltl("G F a"), prefix, cycle)
        assert dra.accepts_lasso(prefix, cycle) == expected


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("HOA: v2 Acceptance: 0 t --BODY-- --END--", "1:6", "unsupported HOA version 'v2'"),
        ("HOA: v1\nAcceptance: 1 Inf(1)\n--BODY-- --END--", "2:19", "acceptance set 1 does not"),
        ('HOA: v1 AP: 2 "a" Acceptance: 0 t --BODY-- --END--', "1:13", "'AP: 2' lists 1"),
        ("HOA: v1 States: 1 --BODY-- --END--", "1:1", "missing header 'Acceptance:'"),
        (
            "HOA: v1 Acceptance: 0 t\n--BODY--\nState: 0 [0] 0 --END--",
            "3:11",
            "atomic proposition 0",
        ),
        (
            'HOA: v1 AP: 1 "a" Alias: @aa 0 Acceptance: 0 t --BODY-- State: 0 [@ab] 0 --END--',
            "1:67",
            "unknown alias '@ab' \\(did you mean '@aa'\\?\\)",
        ),
        ("HOA: v1 States: 1 Acceptance: 0 t --BODY-- State: 0 [t] 1 --END--", "1:57", "state 1"),
        (
            "HOA: v1 Acceptance: 0 t --BODY-- State: 0 0 0 --END--",
            "1:43",
            "state 0 has 2 unlabelled edges",
        ),
        (
            "HOA: v1 Acceptance: 0 t --BODY-- State: 0 [t] 0 0 --END--",
            "1:49",
            "edge of state 0 without a label",
        ),
        (
            "HOA: v1 Acceptance: 0 t States: 1 States: 2 --BODY-- --END--",
            "1:35",
            "duplicate header",
        ),
        ("HOA: v1 Acceptance: 0 t --BODY-- State: 0 [t] 0", "1:48", "unexpected end of input"),
        ("HOA: v1 Acceptance: 0 t --BODY-- State: 0 [t &] 0 --END--", "1:47", "unexpected ']'"),
        ("HOA: v1 /* open /* nested */ Acceptance: 0 t", "1:9", "unterminated comment"),
        (
            "HOA: v1 Acceptance: 0 t --BODY-- State: 0 [t] 0 ? --END--",
            "1:49",
            "unexpected character '\\?'",
        ),
    ],
)
def test_errors_are_located(text, where, message):
    with pytest.raises(HoaError, match=f"^hoa:{where}: error: {message}"):
        read_hoa(text)


def test_comments_nest_and_strings_keep_their_slashes():
    text = 'HOA: v1 /* a /* b */ c */ name: "x /* y" Acceptance: 0 t --BODY-- --END--'
    assert read_hoa(text).name == "x /* y"


def test_unknown_header_items_are_ignored():
    text = 'HOA: v1 Acceptance: 0 t spot-extra: 1 "s" t my_item: --BODY-- --END--'
    assert read_hoa(text).num_states == 0


def test_file_name_in_the_location():
    with pytest.raises(HoaError, match="^aut.hoa:1:6: error"):
        read_hoa("HOA: v9 --BODY-- --END--", source="aut.hoa")
