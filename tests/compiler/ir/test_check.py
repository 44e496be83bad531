"""compiler.ir.check: every check fires on a model broken in exactly that way."""

import numpy as np
import pytest
import scipy.sparse as sp

from compiler.errors import Location, ValidationError
from compiler.ir.check import (
    TOLERANCES,
    check_model,
    format_diagnostics,
    raise_on_errors,
    reachable_states,
    validate_model,
)
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import Op, compile_ops
from compiler.scenario.check import explain_rows

S = FactoredSpace.flat(["home", "away", "lost"])
A = FactoredSpace.flat(["stay", "go"], "action")
Z = FactoredSpace.flat(["quiet", "noisy"], "observation")


def model(T=None, O=None, R=None, b0=(1.0, 0.0, 0.0), discount=0.95):
    cycle = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    T = T if T is not None else [np.eye(3), cycle]
    O = O if O is not None else [np.full((3, 2), 0.5)] * 2
    R = R if R is not None else np.zeros((3, 2))
    return Model(S, A, Z, T, O, R, np.array(b0), discount)


def messages(m, severity=None, **options):
    return [
        d.message for d in check_model(m, **options) if severity is None or d.severity == severity
    ]


def test_a_good_model_has_no_findings():
    assert check_model(model()) == []
    assert validate_model(model()) == []


def test_non_stochastic_rows_name_action_and_state():
    T = [np.eye(3), np.array([[0.0, 0.9, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])]
    found = messages(model(T=T), "error")
    assert "the T row of action 'go' from state 'home' sums to 0.9, not 1" in found
    assert "the T row of action 'go' from state 'lost' sums to 0, not 1" in found


def test_observation_rows_negative_and_non_finite_entries():
    O = [np.array([[0.5, 0.5], [1.2, -0.2], [0.5, 0.5]]), np.full((3, 2), 0.5)]
    found = messages(model(O=O), "error")
    assert (
        "the O row of action 'stay' at end state 'away' gives 'noisy' the negative probability -0.2"
        in found
    )
    T = [np.eye(3), np.array([[np.nan, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])]
    assert any("the non-finite probability nan" in text for text in messages(model(T=T), "error"))


def test_rewards_belief_and_discount():
    R = np.zeros((3, 2))
    R[1, 0] = np.inf
    assert messages(model(R=R), "error") == ["reward of state 'away' under action 'stay' is inf"]
    assert messages(model(b0=(0.5, 0.4, 0.0)), "error") == ["the initial belief sums to 0.9, not 1"]
    assert messages(model(b0=(1.5, -0.5, 0.0)), "error") == [
        "the initial belief of state 'away' is -0.5"
    ]
    assert messages(model(discount=1.5), "error") == ["discount 1.5 is outside (0, 1]"]
    assert messages(model(discount=1.0), "warning") == [
        "discount is 1 (undiscounted); point-based solvers need a discount below 1"
    ]


def test_tolerance_is_a_parameter():
    T = [np.eye(3), np.array([[0.0, 1.000004, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])]
    assert messages(model(T=T), "error")
    assert not messages(model(T=T), "error", atol=TOLERANCES.typed)


def test_unreachable_states_and_never_emitted_observations_are_warnings():
    T = [np.eye(3), np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])]
    O = [np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])] * 2
    found = check_model(model(T=T, O=O))
    assert [d.severity for d in found] == ["warning", "warning"]
    assert [d.message for d in found] == [
        "state 'lost' is unreachable from the initial belief (1 of 3 states)",
        "observation 'noisy' never emitted from a reachable state under any action",
    ]
    assert reachable_states(model(T=T, O=O)).tolist() == [True, True, False]


def test_reachability_on_a_long_chain_is_exact_and_vectorised():
    n = 20_000
    successor = np.minimum(np.arange(n) + 1, n - 1)  # the end is absorbing
    chain = sp.csr_matrix((np.ones(n), (np.arange(n), successor)), shape=(n, n))
    space = FactoredSpace.numbered(n, "s")
    b0 = np.zeros(n)
    b0[n // 2] = 1.0
    m = Model(
        space,
        FactoredSpace.flat(["next"], "action"),
        FactoredSpace.flat(["o"], "z"),
        [chain],
        [sp.csr_matrix(np.ones((n, 1)))],
        np.zeros((n, 1)),
        b0,
        0.9,
    )
    reachable = reachable_states(m)
    assert reachable.sum() == n - n // 2 and not reachable[: n // 2].any()


def test_bad_rows_of_a_compiled_model_name_the_ops_and_are_located_at_the_last_one():
    states = FactoredSpace(
        [Variable("nav", ("R1", "R2")), Variable("human", ("Facing", "Greeted"))]
    )
    actions = FactoredSpace.flat(["greet"], "action")
    ops = [
        Op(
            "set",
            "T",
            rows={"human": "Facing"},
            params={"effect": {"human": "Greeted"}, "value": 0.8},
            source=Location("w.yaml", 5, 3),
        ),
        Op("set", "O", params={"value": 1.0}, source=Location("w.yaml", 9, 3)),
    ]
    m = compile_ops(states, actions, FactoredSpace.flat(["o"], "z"), ops, b0="*", discount=0.9)
    found = explain_rows(m, check_model(m))
    assert [d.state for d in found] == ["R1|Facing", "R2|Facing"]
    assert found[0].location == Location("w.yaml", 5, 3)
    assert found[0].ops == ("'set' at w.yaml:5:3",)
    text = format_diagnostics(found, "w.yaml")
    assert text.splitlines()[0] == (
        "w.yaml:5:3: error: the T row of action 'greet' from state 'R1|Facing' sums to 1.8, "
        "not 1 (written by 'set' at w.yaml:5:3)"
    )
    with pytest.raises(ValidationError) as info:
        raise_on_errors(explain_rows(m, check_model(m)))
    assert str(info.value).startswith(
        "w.yaml:5:3: error: the T row of action 'greet' from state 'R1|Facing'"
    )
    assert "(and 1 more errors)" in str(info.value)


def test_reports_are_capped_and_counted():
    n = 30
    space = FactoredSpace.numbered(n, "s")
    m = Model(
        space,
        FactoredSpace.flat(["a"], "action"),
        FactoredSpace.flat(["o"], "z"),
        [sp.csr_matrix((n, n))],
        [np.ones((n, 1))],
        np.zeros((n, 1)),
        np.full(n, 1 / n),
        0.9,
    )
    found = messages(m, "error", max_reports=5)
    assert len(found) == 6
    assert found[-1] == "... and 25 more T rows of 'a' not summing to 1"


def test_a_label_that_holds_nowhere_is_a_warning():
    m = model()
    m.labels["goal"] = np.zeros(3, dtype=bool)
    assert messages(m, "warning") == ["label 'goal' holds in no state"]


def test_only_the_first_bad_rows_are_explained():
    states = FactoredSpace.numbered(30, "s")
    actions = FactoredSpace.flat(["a", "b"], "action")
    ops = [Op("add", "T", params={"value": 0.1}, source=Location("big.yaml", 2, 3))]
    m = compile_ops(states, actions, FactoredSpace.flat(["o"], "z"), ops, b0="*", discount=0.9)
    explained = explain_rows(m, check_model(m, max_reports=5), budget=5)
    rows = [d for d in explained if d.code == "row-sum" and d.table == "T"]
    assert len(rows) == 10  # 5 reported per action
    assert [bool(d.ops) for d in rows] == [True] * 5 + [False] * 5
