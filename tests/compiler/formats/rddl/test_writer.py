"""RDDL export: pyRDDLGym parses and compiles the domain and instance of every bundled scenario
and every classic benchmark under 5,000 states, builds a POMDP environment and steps every
action; the exporter's count of ground entries is pyRDDLGym's own; factored models keep
per-variable CPFs with their true parents, flat ones get the cheaper of the dense and sparse
joint encodings; the b0 ``started`` step is reward-free and uninformative."""

from __future__ import annotations

import dataclasses
import re
import warnings

import numpy as np
import pytest

from compiler.formats.rddl import tables as rddl_tables
from compiler.formats.rddl import writer as rddl
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace
from tests.compiler.formats.export_cases import (
    benchmark_files,
    load,
    refused,
    scenario_files,
    tiger,
    valve2,
)

pyRDDLGym = pytest.importorskip("pyRDDLGym", reason="pyRDDLGym is not installed")


def make_env(model: Model, tmp_path, encoding: str = "auto"):
    export = rddl.write(model, tmp_path / f"{model.name}_domain.rddl", encoding=encoding)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pyRDDLGym's parser-table and renderer notices
        env = pyRDDLGym.make(
            str(tmp_path / f"{model.name}_domain.rddl"),
            str(tmp_path / f"{model.name}_instance.rddl"),
        )
    return export, env


def step_every_action(model: Model, export: rddl.RddlExport, env) -> None:
    assert env.sampler.is_pomdp
    observation, _ = env.reset(seed=0)
    assert all(value is None for value in observation.values())
    if export.started:
        env.step(export.action_dict(0))
    for a in range(model.num_actions):
        before = export.state_index(env.state)
        observation, reward, *_ = env.step(export.action_dict(a))
        after = export.state_index(env.state)
        assert model.T[a][before, after] > 0
        assert model.O[a][after, export.observation_index(observation)] > 0
        assert reward == pytest.approx(model.R[before, a])


def ground_non_fluents(env) -> int:
    """How many ground non-fluent entries pyRDDLGym built."""
    lifted = env.model
    return sum(
        len(groundings)
        for name, groundings in lifted.variable_groundings.items()
        if lifted.variable_types[name] == "non-fluent"
    )


MODEL_FILES = scenario_files() + benchmark_files() + benchmark_files(("*.pomdpx",))


@pytest.mark.parametrize("encoding", ["auto", "dense", "sparse"])
@pytest.mark.parametrize("model", [tiger(), valve2()], ids=["tiger", "valve2"])
def test_pyrddlgym_builds_a_pomdp_and_steps_every_action(model, encoding, tmp_path):
    export, env = make_env(model, tmp_path, encoding)
    step_every_action(model, export, env)
    assert export.ground_entries == ground_non_fluents(env)


@pytest.mark.parametrize("path", MODEL_FILES, ids=[p.name for p in MODEL_FILES])
def test_every_scenario_and_benchmark_compiles_in_pyrddlgym(path, tmp_path):
    """Including TagAvoid, fourth, RockSample_5_5 and _5_7, whose dense joint tables
    (|S|^2 |A| ground entries, 123 million for RockSample_5_7) pyRDDLGym could not build
    in test time."""
    model = load(path)
    if refused(model, rddl.write, tmp_path / "refused_domain.rddl"):
        return
    export, env = make_env(model, tmp_path)
    step_every_action(model, export, env)
    assert export.ground_entries == ground_non_fluents(env)


def test_factored_model_keeps_true_parents(tmp_path):
    export = rddl.build(valve2())
    assert [f.name for f in export.states] == ["power", "valve"]
    declared = dict(re.findall(r"(\w+)\(([\w, ]+)\) : \{ non-fluent", export.domain))
    assert declared["TRANS_power"] == "power_t, act_t, power_t"  # power ignores the valve
    assert declared["TRANS_valve"] == "power_t, valve_t, act_t, valve_t"
    assert declared["OBS_sensor"] == "valve_t, act_t, sensor_t"  # reads valve' only
    assert declared["REWARD"] == "valve_t, act_t"
    assert "sensor = if (first)" in export.domain and "valve'" in export.domain


def test_correlated_dynamics_fall_back_to_one_joint_fluent():
    model = valve2()
    swap = np.zeros((4, 4))
    swap[:, [0, 3]] = 0.5  # power and valve move together: not a product of marginals
    model.T[0] = swap
    model = dataclasses.replace(model, T=model.T)
    export = rddl.build(model)
    assert [f.name for f in export.states] == ["state"]
    assert export.states[0].values == ("off_ok", "off_leaking", "on_ok", "on_leaking")


def test_point_b0_needs_no_started_flag(tmp_path):
    model = tiger()
    model.b0 = np.array([0.0, 1.0])
    export, env = make_env(model, tmp_path)
    assert not export.started and "started" not in export.domain
    assert "init-state { state = @tiger_right; };" in export.instance
    env.reset(seed=0)
    assert env.state["state"] == "tiger_right"


@pytest.mark.parametrize("encoding", ["dense", "sparse"])
def test_started_step_samples_b0_silently(encoding, tmp_path):
    """The first step pays nothing, always emits the first observation, and draws b0."""
    model = tiger()
    export, env = make_env(model, tmp_path, encoding)
    starts = []
    for seed in range(40):
        env.reset(seed=seed)
        observation, reward, *_ = env.step(export.action_dict(2))  # open-right
        assert reward == 0.0
        assert export.observation_index(observation) == 0
        starts.append(export.state_index(env.state))
    assert set(starts) == {0, 1}


def test_names_are_mangled_and_unique_across_types():
    export = rddl.build(tiger())
    assert export.states[0].values == ("tiger_left", "tiger_right")
    assert export.observations[0].values == ("observation_tiger_left", "observation_tiger_right")
    assert export.action.values == ("listen", "open_left", "open_right")


def test_numbers_are_written_without_exponents(tmp_path):
    model = tiger()
    tiny = 1e-12
    model.O[0] = model.O[0].multiply(0) + np.array([[1 - tiny, tiny], [tiny, 1 - tiny]])
    model = dataclasses.replace(model, O=model.O)
    export, env = make_env(model, tmp_path)
    assert "0.000000000001" in export.instance
    step_every_action(model, export, env)


def test_single_valued_spaces_and_constant_reward(tmp_path):
    states = FactoredSpace.flat(["a", "b"])
    model = Model(
        states,
        FactoredSpace.flat(["wait"], "action"),
        FactoredSpace.flat(["nothing"], "observation"),
        [np.array([[0.5, 0.5], [0.0, 1.0]])],
        [np.ones((2, 1))],
        np.full((2, 1), -1.0),
        [1.0, 0.0],
        0.9,
        name="single",
    )
    export, env = make_env(model, tmp_path)
    assert "REWARD = -1.0;" in export.instance
    step_every_action(model, export, env)


@pytest.mark.parametrize("model", [tiger(), valve2()], ids=["joint-state", "factored-state"])
def test_tables_written_straight_from_sparse_matrices(model, tmp_path, monkeypatch):
    """Joint tables too big to densify keep every parent and still compile and step."""
    monkeypatch.setattr(rddl_tables, "DENSE_LIMIT", 0)
    export, env = make_env(model, tmp_path)
    declared = dict(re.findall(r"(\w+)\(([\w, ]+)\) : \{ non-fluent", export.domain))
    state_types = ", ".join(f.type_name for f in export.states)
    assert declared["OBS_" + export.observations[0].name].startswith(state_types + ", ")
    step_every_action(model, export, env)
