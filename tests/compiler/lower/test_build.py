"""The lower-tier functions one by one, on spaces small enough to check by hand."""

import numpy as np
import pytest

from compiler.errors import Location, ScenarioError
from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import Op, apply_ops, compile_ops, initial_belief

REGIONS = ("Region1", "Region2", "Region3")
HUMAN = ("Absent", "Facing", "Greeted")


def hri_space():
    return FactoredSpace([Variable("navigation", REGIONS), Variable("human", HUMAN)])


def dense(result, table="T", action=0):
    return getattr(result, table)[action].toarray()


def test_greeting_example_one_call_for_every_region():
    """Seed 002 IV.F: X|Facing -> X|Greeted with 0.8 for every region X, in one call."""
    S = hri_space()
    greet = Op(
        "set", "T", rows={"human": "Facing"}, params={"effect": {"human": "Greeted"}, "value": 0.8}
    )
    ignore = Op("set", "T", rows={"human": "Facing"}, params={"effect": {}, "value": 0.2})
    T = dense(apply_ops(S, [greet, ignore]))
    for region in REGIONS:
        facing = S.index(f"{region}|Facing")
        assert T[facing, S.index(f"{region}|Greeted")] == 0.8
        assert T[facing, facing] == 0.2
        assert T[facing].sum() == pytest.approx(1.0)
        for other in REGIONS:
            if other != region:  # the region (the other modality) is kept
                assert T[facing, S.index(f"{other}|Greeted")] == 0.0
    not_facing = S.select({"human": ["Absent", "Greeted"]})
    np.testing.assert_array_equal(T[np.ix_(not_facing, not_facing)], np.eye(not_facing.size))


def test_frame_axiom_is_the_default_for_every_action():
    S = hri_space()
    A = FactoredSpace.flat(["idle", "greet", "drive"], "action")
    result = apply_ops(S, [], actions=A)
    for a in range(A.size):
        np.testing.assert_array_equal(dense(result, "T", a), np.eye(S.size))
        assert result.O[a].nnz == 0
    assert not result.R.any()


def test_effect_changes_only_named_variables_and_cols_filter_end_states():
    S = hri_space()
    op = Op(
        "set",
        "T",
        rows="*",
        cols={"navigation": "Region2"},
        params={"effect": {"human": "Absent"}, "value": 0.5},
    )
    T = dense(apply_ops(S, [op]))
    src = S.index("Region2|Greeted")
    assert T[src, S.index("Region2|Absent")] == 0.5
    # from Region1 the end state Region1|Absent is outside cols, so nothing is written
    assert T[S.index("Region1|Greeted"), S.index("Region1|Absent")] == 0.0


def test_shift_effect_clips_at_the_ends():
    S = FactoredSpace([Variable("battery", ("0", "1", "2"))])
    T = dense(apply_ops(S, [Op("frame", "T", params={"effect": {"battery": {"shift": -1}}})]))
    assert T.tolist() == [[1, 0, 0], [1, 0, 0], [0, 1, 0]]


def test_entry_row_column_and_matrix_addressing():
    S = FactoredSpace.flat(["a", "b", "c"])
    ops = [
        Op("set", "T", rows="a", cols="c", params={"value": 0.3}),  # an entry
        Op("add", "T", rows="b", params={"value": 0.1}),  # a row
        Op("scale", "T", cols="a", params={"factor": 2.0}),  # a column
        Op("add", "T", params={"value": 1.0}),  # the whole matrix
    ]
    T = dense(apply_ops(S, ops))
    expected = np.eye(3)
    expected[0, 2] = 0.3
    expected[1] += 0.1
    expected[:, 0] *= 2.0
    expected += 1.0
    np.testing.assert_allclose(T, expected)


def test_action_patterns_select_several_actions():
    S = FactoredSpace.flat(["a", "b"])
    A = FactoredSpace([Variable("verb", ("open", "look")), Variable("side", ("left", "right"))])
    result = apply_ops(S, [Op("set", "R", actions="open|*", params={"value": -5})], actions=A)
    assert result.R[0].tolist() == [-5, -5, 0, 0]


def test_set_zero_clears_without_enumerating_the_block():
    S = FactoredSpace([Variable(f"v{i}", tuple("0123456789")) for i in range(5)])  # 10^5
    result = apply_ops(S, [Op("set", "T", rows={"v0": "3"}, params={"value": 0.0})])
    assert result.T[0].nnz == S.size - S.size // 10


def test_huge_enumeration_is_refused_with_a_location():
    S = FactoredSpace([Variable(f"v{i}", tuple("0123456789")) for i in range(5)])
    op = Op("set", "T", params={"value": 0.1}, source=Location("big.yaml", 7, 3))
    with pytest.raises(ScenarioError, match=r"big\.yaml:7:3: error: op #0 \(set T\).*entries"):
        apply_ops(S, [op])


def test_scale_and_multiply_leave_zeros_zero():
    S = FactoredSpace.flat(["a", "b"])
    ops = [
        Op("scale", "T", params={"factor": 3.0}),
        Op("multiply", "T", params={"values": [[1.0, 5.0], [7.0, 0.5]]}),
    ]
    assert dense(apply_ops(S, ops)).tolist() == [[3.0, 0.0], [0.0, 1.5]]


def test_normalize_rows_and_all_zero_rows_stay_zero():
    S = FactoredSpace.flat(["a", "b", "c"])
    ops = [
        Op("set", "T", rows="a", params={"values": [1.0, 1.0, 2.0]}),
        Op("set", "T", rows="b", params={"value": 0.0}),
        Op("normalize", "T"),
    ]
    T = dense(apply_ops(S, ops))
    assert T.tolist() == [[0.25, 0.25, 0.5], [0, 0, 0], [0, 0, 1]]


def test_effect_function_moves_mass_and_keeps_row_sums():
    S = hri_space()
    ops = [
        Op(
            "effect",
            "T",
            rows={"human": "Facing"},
            params={"effect": {"human": "Greeted"}, "probability": 0.8},
        ),
        Op("effect", "T", params={"effect": {"human": "Absent"}, "probability": 0.1}),
    ]
    T = dense(apply_ops(S, ops))
    facing = S.index("Region3|Facing")
    assert T[facing, S.index("Region3|Greeted")] == pytest.approx(0.8 * 0.9)
    assert T[facing, facing] == pytest.approx(0.2 * 0.9)
    assert T[facing, S.index("Region3|Absent")] == pytest.approx(0.1)
    np.testing.assert_allclose(T.sum(axis=1), 1.0)


def test_gaussian_spread_renormalizes_at_the_ends_and_clips_on_request():
    S = FactoredSpace([Variable("pos", tuple("01234"))])
    kernel = np.exp(-(np.array([0.0, 1.0]) ** 2) / 2)
    T = dense(
        apply_ops(S, [Op("gaussian", "T", params={"variable": "pos", "sigma": 1.0, "cutoff": 1})])
    )
    assert T[0, :2] == pytest.approx(kernel / kernel.sum())
    np.testing.assert_allclose(T.sum(axis=1), 1.0)
    clipped = dense(
        apply_ops(
            S,
            [
                Op(
                    "gaussian",
                    "T",
                    params={
                        "variable": "pos",
                        "sigma": 1.0,
                        "cutoff": 1,
                        "shift": 1,
                        "boundary": "clip",
                    },
                )
            ],
        )
    )
    assert clipped[4, 4] == pytest.approx(1.0)  # all mass beyond the end piles on it
    np.testing.assert_allclose(clipped.sum(axis=1), 1.0)
    assert clipped[1].argmax() == 2  # the mean moved one value up


def test_gaussian_on_observations_spreads_over_an_observation_variable():
    S = FactoredSpace([Variable("pos", tuple("012"))])
    Z = FactoredSpace([Variable("seen", tuple("012"))])
    ops = [
        Op("similarity", "O", params={"metrics": {"seen": {"state": "pos", "metric": "identity"}}}),
        Op("gaussian", "O", params={"variable": "seen", "sigma": 0.5}),
    ]
    O = dense(apply_ops(S, ops, observations=Z), "O")
    np.testing.assert_allclose(O.sum(axis=1), 1.0)
    assert O[1, 1] > O[1, 0] > 0
    assert O[1, 0] == pytest.approx(O[1, 2])


def test_interpolate_blends_two_actions():
    S = FactoredSpace.flat(["a", "b"])
    A = FactoredSpace.flat(["careful", "fast"], "action")
    ops = [
        Op("set", "T", actions="fast", params={"values": [[0.0, 1.0], [0.0, 1.0]]}),
        Op(
            "interpolate",
            "T",
            actions="careful",
            rows="a",
            params={"toward": "fast", "weight": 0.4},
        ),
    ]
    T = dense(apply_ops(S, ops, actions=A))
    assert T.tolist() == [[0.6, 0.4], [0.0, 1.0]]


def test_cost_sense_negates_rewards_and_b0_forms():
    S = FactoredSpace([Variable("x", ("p", "q")), Variable("y", ("u", "v"))])
    A = FactoredSpace.flat(["go"], "action")
    m = compile_ops(
        S,
        A,
        S,
        [Op("set", "R", rows="p|*", params={"value": 2.0})],
        b0={"x": {"q": 1.0}},
        discount=0.9,
        sense="cost",
        labels={"at_p": {"x": "p"}},
    )
    assert m.R[:, 0].tolist() == [-2.0, -2.0, 0.0, 0.0]
    assert m.b0.tolist() == [0.0, 0.0, 0.5, 0.5]
    assert m.labels["at_p"].tolist() == [True, True, False, False]
    assert initial_belief(S, np.array([0.1, 0.2, 0.3, 0.4])).tolist() == [0.1, 0.2, 0.3, 0.4]


def test_provenance_records_footprint_and_source():
    S = hri_space()
    A = FactoredSpace.flat(["idle", "greet"], "action")
    op = Op(
        "set",
        "T",
        "greet",
        {"human": "Facing"},
        params={"effect": {"human": "Greeted"}, "value": 0.8},
        source=Location("waiter.yaml", 12, 7),
        origin={"rule": "Introduction0"},
    )
    m = compile_ops(S, A, S, [op], b0="*", discount=0.95)
    (record,) = m.provenance
    assert record["where"] == "waiter.yaml:12:7"
    assert record["applied_to"] == ["greet"]
    assert record["entries"] == len(REGIONS)
    assert record["origin"] == {"rule": "Introduction0"}
    assert Op.from_json(record) == op
    assert len({op, Op.from_json(record)}) == 1  # ops hash although their params are dicts


@pytest.mark.parametrize(
    ("op", "message"),
    [
        (Op("sett", "T"), "unknown function 'sett' (did you mean 'set'?)"),
        (Op("set", "Q", params={"value": 1}), "unknown table 'Q'"),
        (Op("similarity", "T", params={"metrics": {}}), "'similarity' cannot edit table T"),
        (
            Op("set", "T", params={"valeu": 1}),
            "unknown parameter 'valeu' for 'set' (did you mean 'value'?)",
        ),
        (
            Op("set", "T", rows={"human": "Facin"}, params={"value": 1}),
            "rows: unknown value 'Facin' for variable 'human' (did you mean 'Facing'?)",
        ),
        (Op("set", "T", rows={"humna": "Facing"}, params={"value": 1}), "unknown variable 'humna'"),
        (Op("set", "T", params={"value": "high"}), "'value' must be a number"),
        (Op("set", "T", params={"value": float("nan")}), "params.value is NaN"),
        (Op("set", "T", params={"value": 1, "values": [1]}), "exactly one of 'value'"),
        (
            Op("set", "T", rows="Region1|Facing", params={"values": [1, 2]}),
            "'values' has shape (2,)",
        ),
        (Op("set", "O", params={"effect": {}, "value": 1}), "applies to T only"),
        (
            Op("effect", "T", params={"effect": {"human": "Greeted"}, "probability": 1.5}),
            "outside [0, 1]",
        ),
        (
            Op("gaussian", "T", params={"variable": "navigaton", "sigma": 1}),
            "did you mean 'navigation'?",
        ),
        (Op("interpolate", "T", params={"toward": "gret", "weight": 0.5}), "did you mean 'greet'?"),
        (Op("set", "R", cols="Region1|Facing", params={"value": 1}), "'cols' must be '*'"),
        (
            Op("product", "T", params={"factors": {"human": [[1, 0], [0, 1]]}}),
            "expected shape (3, 3)",
        ),
    ],
)
def test_bad_ops_raise_located_errors(op, message):
    S = hri_space()
    A = FactoredSpace.flat(["idle", "greet"], "action")
    located = Op(
        op.function, op.table, op.actions, op.rows, op.cols, op.params, Location("s.yaml", 4, 9)
    )
    with pytest.raises(ScenarioError) as info:
        apply_ops(S, [located], actions=A)
    text = str(info.value)
    assert text.startswith("s.yaml:4:9: error: op #0")
    assert message in text


def test_initial_belief_forms_and_mistakes():
    S = FactoredSpace.flat(["a", "b", "c"])
    assert initial_belief(S, [1, 0, 0]).tolist() == [1.0, 0.0, 0.0]  # numbers: probabilities
    assert initial_belief(S, ["c", "a"]).tolist() == [0.5, 0.0, 0.5]  # names: uniform
    with pytest.raises(ScenarioError, match="initial belief: 2 probabilities given for 3"):
        compile_ops(S, S, S, [], b0=[0.5, 0.5], discount=0.9)
    with pytest.raises(ScenarioError, match="label 'x': unknown value 'e'"):
        compile_ops(S, S, S, [], b0="*", discount=0.9, labels={"x": "e"})
