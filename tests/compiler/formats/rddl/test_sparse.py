"""The sparse joint RDDL encoding: slots hold exactly each row's non-zeros, the cost model
predicts the ground and written entries of the tables really written, the choice is sparse
for RockSample-like rows and dense or factored where that is cheaper, and pyRDDLGym builds
and steps the sparse encoding (names stay unique, the b0 step still works)."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from compiler.formats.rddl import writer as rddl
from compiler.formats.rddl.sparse import Cost, choose, costs, joint_cpf, slots
from compiler.formats.rddl.tables import Fluent, Names
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace
from tests.compiler.formats.export_cases import load, tiger, valve2
from tests.conftest import BENCHMARK_MODELS, needs_shared


def random_stochastic(rng, rows: int, columns: int) -> sp.csr_matrix:
    mask = rng.random((rows, columns)) < 0.4
    mask[np.arange(rows), rng.integers(columns, size=rows)] = True  # no empty row
    weights = rng.random((rows, columns)) * mask
    return sp.csr_matrix(weights / weights.sum(axis=1, keepdims=True))


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 6), st.integers(1, 6), st.integers(1, 3), st.integers(0, 2**31))
def test_slots_hold_exactly_the_non_zeros_of_each_row(rows, columns, actions, seed):
    rng = np.random.default_rng(seed)
    mats = [random_stochastic(rng, rows, columns) for _ in range(actions)]
    found = slots(mats)
    assert found.k == max(int(np.diff(m.indptr).max()) for m in mats)
    for a, matrix in enumerate(mats):
        rebuilt = np.zeros((rows, columns))
        np.add.at(rebuilt, (np.arange(rows)[:, None], found.value[:, a]), found.prob[:, a])
        assert np.array_equal(rebuilt, matrix.toarray())
        filled = (found.prob[:, a] > 0).sum(axis=1)
        assert np.array_equal(filled, np.diff(matrix.indptr))  # padding has probability 0


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 6), st.integers(2, 6), st.integers(1, 3), st.integers(0, 2**31))
def test_costs_count_the_entries_of_the_tables_each_encoding_builds(rows, columns, actions, seed):
    rng = np.random.default_rng(seed)
    mats = [random_stochastic(rng, rows, columns) for _ in range(actions)]
    row_space = FactoredSpace.flat([f"s{i}" for i in range(rows)])
    state = Fluent("state", "state_t", tuple(row_space.names()))
    child = Fluent("child", "child_t", tuple(f"c{i}" for i in range(columns)))
    act = Fluent("act", "act_t", tuple(f"a{i}" for i in range(actions)))
    predicted = costs(mats)
    for encoding in ("dense", "sparse"):
        cpf = joint_cpf(
            "T",
            mats,
            row_space,
            [state, act],
            ["state", "act"],
            child,
            Names(),
            encoding,
        )
        assume(len(cpf.args) == 2)  # counted before parents are dropped: none may be
        built = Cost(sum(t.groundings for t in cpf.tables), sum(len(t.values) for t in cpf.tables))
        assert built == predicted[encoding]


def ring(n: int = 120) -> Model:
    """RockSample-like: four deterministic moves on a ring of ``n`` cells and a noisy binary
    check whose accuracy depends on the cell."""
    states = FactoredSpace.flat([f"c{i}" for i in range(n)])
    actions = FactoredSpace.flat(["left", "right", "jump", "back", "check"], "act")
    observations = FactoredSpace.flat(["none", "good", "bad"], "obs")
    cells = np.arange(n)
    moves = [
        sp.csr_matrix((np.ones(n), (cells, (cells + shift) % n)), shape=(n, n))
        for shift in (-1, 1, 5, -5)
    ]
    quiet = np.tile([1.0, 0.0, 0.0], (n, 1))
    accuracy = 0.6 + 0.3 * (cells % 4) / 3
    good = cells % 2 == 0
    check = np.stack([np.zeros(n), np.where(good, accuracy, 1 - accuracy), np.zeros(n)], 1)
    check[:, 2] = 1 - check[:, 1]
    return Model(
        states,
        actions,
        observations,
        [*moves, sp.identity(n, format="csr")],
        [quiet] * 4 + [check],
        np.tile([-1.0, -1.0, -2.0, -2.0, -0.5], (n, 1)),
        np.eye(n)[0],
        0.95,
        name="ring",
    )


def table_lines(text: str, prefix: str) -> int:
    return len(re.findall(rf"^    {prefix}\w*\(", text, re.M))


@pytest.mark.parametrize("encoding", ["dense", "sparse"])
def test_cost_model_predicts_the_tables_written(encoding):
    """For a table over every parent, the predicted ground and written entries are the
    ones of the tables written."""
    model = ring()
    export = rddl.build(model, encoding=encoding)
    predicted = costs(model.T)[encoding]
    assert export.encodings["state"] == encoding
    written = table_lines(export.instance, "TRANS_state")
    declared = re.findall(r"^    (TRANS_state\w*)\(([\w, ]+)\)", export.domain, re.M)
    sizes = {"state_t": model.num_states, "act_t": model.num_actions, "state_slot_t": 1}
    ground = sum(int(np.prod([sizes[t] for t in types.split(", ")])) for _, types in declared)
    assert Cost(ground, written) == predicted
    entries = re.findall(r"^    \w+(?:\([^)]*\))? = [^;]+;$", export.instance, re.M)
    assert export.written_entries == len(entries)


def test_rocksample_like_rows_are_written_sparse_and_dense_ones_dense():
    model = ring()
    export = rddl.build(model)
    # deterministic moves: 2 * 1 slot per row instead of 120 values; the binary check has
    # 3 values and 2 non-zeros, where two sparse tables would cost more
    assert export.encodings == {"state": "sparse", "obs": "dense"}
    assert choose(model.T) == "sparse" and choose(model.O) == "dense"
    assert export.ground_entries < rddl.build(model, encoding="dense").ground_entries / 20
    assert rddl.build(tiger()).encodings == {"state": "dense", "observation": "dense"}
    assert rddl.build(valve2()).encodings == {
        "power": "factored",
        "valve": "factored",
        "sensor": "dense",
    }


@needs_shared
def test_classic_benchmarks_get_the_encoding_their_rows_call_for():
    rocksample = rddl.build(load(BENCHMARK_MODELS / "RockSample_4_4.pomdp"))
    assert rocksample.encodings == {"state": "sparse", "observation": "dense"}
    hallway = rddl.build(load(BENCHMARK_MODELS / "Hallway.pomdp"))  # rows of up to 56 of 60
    assert hallway.encodings == {"state": "dense", "observation": "dense"}


def test_sparse_text_nests_the_slot_draw_in_the_value_table():
    export = rddl.build(tiger(), encoding="sparse")
    assert "state_slot_t : {@k1, @k2};" in export.domain
    assert re.search(
        r"TRANS_state_VALUE\(state_t, action_t, state_slot_t\) : "
        r"\{ non-fluent, state_t, default = @tiger_\w+ \};",
        export.domain,
    )
    assert (
        "TRANS_state_VALUE(state, action, Discrete_{?k : state_slot_t} "
        "TRANS_state_PROB(state, action, ?k))" in export.domain
    )
    # observations read the primed state
    assert "OBS_observation_PROB(state', action, ?k)" in export.domain


def make(export: rddl.RddlExport, folder):
    (folder / "m_domain.rddl").write_text(export.domain)
    (folder / "m_instance.rddl").write_text(export.instance)
    pyRDDLGym = pytest.importorskip("pyRDDLGym", reason="pyRDDLGym is not installed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return pyRDDLGym.make(str(folder / "m_domain.rddl"), str(folder / "m_instance.rddl"))


def test_slot_and_table_names_stay_unique_when_states_take_them(tmp_path):
    states = FactoredSpace.flat(["k1", "TRANS_state_PROB"])
    model = Model(
        states,
        FactoredSpace.flat(["go"], "act"),
        FactoredSpace.flat(["z"], "obs"),
        [np.array([[0.5, 0.5], [0.0, 1.0]])],
        [np.ones((2, 1))],
        np.zeros((2, 1)),
        [1.0, 0.0],
        0.9,
        name="clash",
    )
    export = rddl.build(model, encoding="sparse")
    slot_values = re.search(r"state_slot_t : \{([^}]*)\}", export.domain)[1]
    assert export.states[0].values == ("k1", "TRANS_state_PROB") and "@k1" not in slot_values
    assert "TRANS_state_PROB_2(state_t, state_slot_t) : { non-fluent" in export.domain
    env = make(export, tmp_path)
    env.reset(seed=0)
    for _ in range(5):
        env.step(export.action_dict(0))
        assert env.state["state"] in export.states[0].values


def test_unknown_encoding_is_refused():
    with pytest.raises(ValueError, match="encoding must be one of"):
        rddl.build(tiger(), encoding="compact")
