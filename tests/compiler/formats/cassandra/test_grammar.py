"""Each feature of the Cassandra grammar (formats.md section 1) on a small file."""

import warnings

import numpy as np
import pytest

from compiler.errors import PomdpcWarning
from compiler.formats.cassandra.file import read

LEAKY_VALVE = """\
# leaky valve
discount: 0.95
values: reward
states: ok leaking
actions: wait inspect repair
observations: dry wet
start: 0.8 0.2
T: *
0.9 0.1
0.0 1.0
T: repair : * : ok 1.0
T: repair : * : leaking 0.0
O: * : * uniform
O: inspect : ok 0.9 0.1
O: inspect : leaking 0.2 0.8
R: * : leaking : * : * -10
R: inspect : ok : * : * -1
R: inspect : leaking : * : * -11
R: repair : * : * : * -5
"""

HEADER = "discount: 0.9\nstates: a b\nactions: go stay\nobservations: x y\n"


def load(tmp_path, text, name="m.pomdp", *, expect_warning=False):
    """Write ``text`` to a file and read it (asserting whether it warns)."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = read(path)
    located = [w for w in caught if issubclass(w.category, PomdpcWarning)]
    assert bool(located) == expect_warning, [str(w.message) for w in caught]
    return model


def dense(matrices):
    return np.array([m.toarray() for m in matrices])


def test_leaky_valve_entries(tmp_path):
    m = load(tmp_path, LEAKY_VALVE)
    assert m.states.names() == ["ok", "leaking"]
    assert m.actions.names() == ["wait", "inspect", "repair"]
    assert m.observations.names() == ["dry", "wet"]
    assert m.discount == 0.95 and m.sense == "reward"
    assert m.b0.tolist() == [0.8, 0.2]
    T = dense(m.T)
    assert T[0].tolist() == [[0.9, 0.1], [0.0, 1.0]]
    assert T[1].tolist() == [[0.9, 0.1], [0.0, 1.0]]
    assert T[2].tolist() == [[1.0, 0.0], [1.0, 0.0]]
    O = dense(m.O)
    assert O[0].tolist() == [[0.5, 0.5], [0.5, 0.5]]
    assert O[1].tolist() == [[0.9, 0.1], [0.2, 0.8]]
    # overwrite, not sum: R(repair, leaking) = -5, not -15
    assert m.R.tolist() == [[0.0, -1.0, -5.0], [-10.0, -11.0, -5.0]]


def test_counts_give_numbered_names_and_integer_references(tmp_path):
    text = """discount: 0.5
states: 3
actions: 2
observations: 2
T: 1 : 2 : 0 1.0
T: * : 0 : 0 1.0
T: * : 1 : 1 1.0
T: 0 : 2 : 2 1.0
O: * uniform
"""
    m = load(tmp_path, text)
    assert m.states.names() == ["s0", "s1", "s2"]
    assert m.actions.names() == ["a0", "a1"]
    assert m.observations.names() == ["o0", "o1"]
    assert m.metadata["counts"] == ["states", "actions", "observations"]
    assert m.T[1][2, 0] == 1.0 and m.T[0][2, 2] == 1.0


def test_integer_positions_are_valid_after_names(tmp_path):
    m = load(tmp_path, HEADER + "T: go : 0 : b 1.0 T: go : 1 : 0 1.0 T: 1 identity O: * uniform")
    assert dense(m.T)[0].tolist() == [[0.0, 1.0], [1.0, 0.0]]
    assert dense(m.T)[1].tolist() == [[1.0, 0.0], [0.0, 1.0]]


def test_wildcard_clear_then_entries_never_densify(tmp_path):
    # TagAvoid opens with T: * : * : * 0.0; the zeros must not be stored
    text = HEADER + "T: * : * : * 0.0\nT: * : a : b 1.0\nT: * : b : b 1.0\nO: * : * : x 1.0"
    m = load(tmp_path, text)
    assert m.nnz_T == 4 and m.nnz_O == 4
    assert dense(m.T)[1].tolist() == [[0.0, 1.0], [0.0, 1.0]]


def test_uniform_forms(tmp_path):
    text = HEADER + "T: go uniform\nT: stay : a uniform\nT: stay : b : b 1.0\nO: * uniform\n"
    text += "O: go : b uniform"
    m = load(tmp_path, text)
    assert dense(m.T)[0].tolist() == [[0.5, 0.5], [0.5, 0.5]]
    assert dense(m.T)[1].tolist() == [[0.5, 0.5], [0.0, 1.0]]
    assert dense(m.O)[0].tolist() == [[0.5, 0.5], [0.5, 0.5]]


def test_identity_and_reset(tmp_path):
    text = HEADER + "start: 0.25 0.75\nT: * identity\nT: go : b reset\nO: * uniform"
    m = load(tmp_path, text)
    assert dense(m.T)[0].tolist() == [[1.0, 0.0], [0.25, 0.75]]
    assert dense(m.T)[1].tolist() == [[1.0, 0.0], [0.0, 1.0]]


def test_matrices_and_rows_span_lines_and_share_the_header_line(tmp_path):
    text = HEADER + "T: go 0.5\n0.5 0.0\n  1.0 T: stay : a 1.0\n0.0\nT: stay : b 0 1\n"
    text += "O: * 1 0 0 1"
    m = load(tmp_path, text)
    assert dense(m.T)[0].tolist() == [[0.5, 0.5], [0.0, 1.0]]
    assert dense(m.T)[1].tolist() == [[1.0, 0.0], [0.0, 1.0]]
    assert dense(m.O)[1].tolist() == [[1.0, 0.0], [0.0, 1.0]]


def test_comments_anywhere(tmp_path):
    text = "# head\ndiscount: 0.9 # trailing\nstates: a b\nactions: go\nobservations: x\n"
    text += "T: go # inside the matrix\n1 0\n# a whole line\n0 1\nO: go uniform#glued\n"
    m = load(tmp_path, text)
    assert dense(m.T)[0].tolist() == [[1.0, 0.0], [0.0, 1.0]]


@pytest.mark.parametrize(
    ("start", "b0"),
    [
        ("", None),
        ("start: uniform", None),
        ("start: 0.2 0.3 0.5", [0.2, 0.3, 0.5]),
        ("start: c", [0.0, 0.0, 1.0]),
        ("start include: a c", [0.5, 0.0, 0.5]),
        ("start include: 1", [0.0, 1.0, 0.0]),
        ("start exclude: a", [0.0, 0.5, 0.5]),
    ],
    ids=["none", "uniform", "vector", "name", "include", "include-index", "exclude"],
)
def test_start_forms(tmp_path, start, b0):
    text = f"discount: 0.9 states: a b c actions: go observations: x\n{start}\n"
    text += "T: go identity O: go uniform"
    m = load(tmp_path, text)
    expected = [1 / 3] * 3 if b0 is None else b0
    assert np.allclose(m.b0, expected)


def test_start_single_index_reads_as_that_state_with_a_warning(tmp_path):
    text = "discount: 0.9 states: 3 actions: 1 observations: 1 start: 2 T: 0 identity O: 0 uniform"
    m = load(tmp_path, text, expect_warning=True)
    assert m.b0.tolist() == [0.0, 0.0, 1.0]


def test_values_cost_stores_negated_costs(tmp_path):
    text = HEADER.replace("discount: 0.9", "discount: 0.9 values: cost")
    text += "T: * identity O: * uniform R: go : a : * : * 3 R: * : b : * : * 1"
    m = load(tmp_path, text)
    assert m.sense == "cost"
    assert m.R.tolist() == [[-3.0, 0.0], [-1.0, -1.0]]


def test_rewards_on_end_state_and_observation_are_folded(tmp_path):
    text = HEADER + "T: go 0.25 0.75 0 1\nT: stay identity\nO: * 0.5 0.5 0.1 0.9\n"
    text += "R: go : a : b : y 8\n"  # only (a -> b, y) pays: 0.75 * 0.9 * 8 = 5.4
    text += "R: stay : a : a 1 3\n"  # per observation: 0.5 * 1 + 0.5 * 3 = 2
    text += "R: stay : b 0 0 10 20\n"  # matrix over (s', z): b -> b, 0.1 * 10 + 0.9 * 20 = 19
    m = load(tmp_path, text)
    assert m.R[:, 0] == pytest.approx([5.4, 0.0])
    assert m.R[:, 1] == pytest.approx([2.0, 19.0])


def test_reward_overwrites_follow_statement_order_across_specificity(tmp_path):
    base = HEADER + "T: * 0.5 0.5 0.5 0.5\nO: * : * : x 1.0\n"
    finer_last = base + "R: go : a : * : * 1\nR: go : a : b : * 5\n"
    coarser_last = base + "R: go : a : b : * 5\nR: go : a : * : * 1\n"
    assert load(tmp_path, finer_last, "f.pomdp").R[0, 0] == pytest.approx(0.5 * 1 + 0.5 * 5)
    assert load(tmp_path, coarser_last, "c.pomdp").R[0, 0] == pytest.approx(1.0)


def test_later_statements_overwrite_entry_by_entry(tmp_path):
    text = HEADER + "T: go identity\nT: go : a : b 1.0\nT: go : a : a 0.0\n"
    text += "T: stay : * 0.5 0.5\nT: stay : b : a 0.25\nT: stay : b : b 0.75\nO: * uniform"
    m = load(tmp_path, text)
    assert dense(m.T)[0].tolist() == [[0.0, 1.0], [0.0, 1.0]]
    assert dense(m.T)[1].tolist() == [[0.5, 0.5], [0.25, 0.75]]


def test_no_observations_is_an_mdp_observing_the_state(tmp_path):
    m = load(tmp_path, "discount: 0.9 states: a b actions: go T: go identity R: go : b : * : * 1")
    assert m.metadata["mdp"] is True
    assert m.observations.names() == ["a", "b"]
    assert dense(m.O)[0].tolist() == [[1.0, 0.0], [0.0, 1.0]]


def test_exponents_integers_and_crlf(tmp_path):
    text = (
        HEADER.replace("\n", "\r\n")
        + "T: * 1 0 5e-1 5.0E-1\r\nO: * uniform\r\nR: go : a : * : * -1.5e+2"
    )
    m = load(tmp_path, text)
    assert dense(m.T)[0].tolist() == [[1.0, 0.0], [0.5, 0.5]]
    assert m.R[0, 0] == -150.0


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (HEADER.replace("0.9", "1.0") + "T: * identity O: * uniform", "discount 1.0"),
        (HEADER + "values: rewards T: * identity O: * uniform", "'values: rewards'"),
        (HEADER + "start: 0.500004 0.500004 T: * identity O: * uniform", "sums to 1.000008"),
        (HEADER + "T: go identity T: stay : a : a 1.0 O: * uniform", "no outgoing transitions"),
    ],
    ids=["discount-1", "values-rewards", "start-sum", "empty-row"],
)
def test_quirks_load_with_a_located_warning_kept_in_metadata(tmp_path, text, fragment):
    m = load(tmp_path, text, expect_warning=True)
    (message,) = m.metadata["warnings"]
    assert message.startswith(f"{tmp_path / 'm.pomdp'}:") and ": warning: " in message
    assert fragment in message


def test_start_belief_off_by_rounding_is_renormalised(tmp_path):
    m = load(
        tmp_path,
        HEADER + "start: 0.500004 0.500004 T: * identity O: * uniform",
        expect_warning=True,
    )
    assert m.b0.sum() == pytest.approx(1.0, abs=1e-15)
