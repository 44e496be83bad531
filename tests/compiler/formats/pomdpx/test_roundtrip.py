"""Model -> POMDPX -> Model gives the model back; the output passes SARSOP's XSD; the writer
finds the factored structure (true parents, identity, fullyObs) where there is one."""

import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from compiler.formats.pomdpx.file import fold_unrevealed, read, write
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from tests.compiler.formats.cassandra.test_roundtrip import models
from tests.conftest import SHARED

XSD = SHARED / "benchmarks" / "schemas" / "pomdpx.xsd"


def schema():
    xmlschema = pytest.importorskip("xmlschema")
    if not XSD.is_file():
        pytest.skip(f"the POMDPX schema is not at {XSD} (../shared is absent)")
    return xmlschema.XMLSchema(str(XSD))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models())
def test_random_models_round_trip_and_validate(model):
    assume(model.discount < 1.0)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "random.pomdpx"
        write(model, path)
        schema().validate(str(path))
        again = read(path)
    assert again.allclose(model)
    assert (again.states, again.actions, again.observations) == (
        model.states,
        model.actions,
        model.observations,
    )
    assert again.sense == model.sense


def product_model(seed=0):
    """Three state variables with local dynamics: the writer should find the structure."""
    rng = np.random.default_rng(seed)
    states = FactoredSpace(
        [
            Variable("room", ("hall", "lab", "dock"), observed=True),
            Variable("door", ("open", "shut")),
            Variable("battery", ("low", "high")),
        ]
    )
    actions = FactoredSpace.flat(["move", "push", "wait"], "action")
    observations = FactoredSpace(
        [Variable("seen", ("nothing", "door")), Variable("beep", ("off", "on"))]
    )

    def stochastic(*shape):
        table = rng.random(shape) + 0.1
        return table / table.sum(axis=-1, keepdims=True)

    move_room = stochastic(3, 3)  # room' | room under move
    push_door = stochastic(3, 2, 2)  # door' | room, door under push
    drain = stochastic(2, 2)  # battery' | battery under every action
    T = []
    for a in range(3):
        room = move_room if a == 0 else np.eye(3)
        door = push_door if a == 1 else np.broadcast_to(np.eye(2), (3, 2, 2))
        joint = np.einsum("ij,ikl,mn->ikmjln", room, door, drain).reshape(12, 12)
        T.append(joint)
    seen = stochastic(2, 2)  # seen | door'
    beep = stochastic(2, 2)  # beep | battery'
    O_joint = np.einsum("dx,by->dbxy", seen, beep)  # (door', battery', seen, beep)
    O = [np.tile(O_joint.reshape(4, 4), (3, 1))] * 3
    R = np.zeros((12, 3))
    R[:, 1] = -1.0
    R[states.select({"battery": "low"}), :] -= 5.0
    b0 = np.einsum("i,j,k->ijk", [1.0, 0, 0], [0.5, 0.5], [0.2, 0.8]).ravel()
    model = Model(states, actions, observations, T, O, R, b0, 0.9, name="rover")
    fold_unrevealed(model)  # the rover sees its room (observed means O reveals it)
    return model


def cond_probs(text):
    return dict(re.findall(r"<Var>(\w+)</Var><Parent>([^<]*)</Parent>", text))


def test_factored_model_is_written_per_variable_over_true_parents(tmp_path):
    model = product_model()
    write(model, tmp_path / "rover.pomdpx")
    text = (tmp_path / "rover.pomdpx").read_text()
    assert text.count("<StateVar ") == 3 and text.count("<ObsVar ") == 3
    assert 'vnamePrev="room_0" vnameCurr="room_1" fullyObs="true"' in text
    assert 'vnamePrev="door_0" vnameCurr="door_1" fullyObs="false"' in text
    parents = cond_probs(text)
    assert parents["room_1"] == "action room_0"
    assert parents["door_1"] == "action room_0 door_0"
    assert parents["battery_1"] == "battery_0"
    assert parents["seen"] == "door_1" and parents["beep"] == "battery_1"
    assert parents["room_2"] == "room_1"  # the observed room, seen through O
    assert parents["reward"] == "action battery_0"
    assert parents["room_0"] == "null"
    # a variable an action leaves alone is written as identity, '*' over unused parents
    assert "<Instance>push - -</Instance><ProbTable>identity</ProbTable>" in text
    assert "<Instance>move * - -</Instance><ProbTable>identity</ProbTable>" in text
    assert "uniform" not in text
    schema().validate(str(tmp_path / "rover.pomdpx"))
    again = read(tmp_path / "rover.pomdpx")
    assert again.allclose(model) and again.states == model.states
    assert again.observed_variables == ["room"]


def test_correlated_dynamics_fall_back_to_one_joint_state_variable(tmp_path):
    model = product_model()
    swap = np.zeros((12, 12))
    swap[np.arange(12), (np.arange(12) + 5) % 12] = 1.0  # room, door and battery move together
    swap = 0.5 * swap + 0.5 * np.eye(12)
    model = Model(
        model.states,
        model.actions,
        model.observations,
        [swap] * 3,
        model.O,
        model.R,
        model.b0,
        model.discount,
    )
    write(model, tmp_path / "joint.pomdpx")
    text = (tmp_path / "joint.pomdpx").read_text()
    assert text.count("<StateVar ") == 1
    assert "<ValueEnum>hall_open_low hall_open_high" in text
    again = read(tmp_path / "joint.pomdpx")
    assert again.allclose(model) and again.states == model.states


SCENARIOS = sorted((Path(__file__).resolve().parents[4] / "scenarios").glob("*.yaml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.name for p in SCENARIOS])
def test_bundled_scenarios_round_trip_and_validate(path, tmp_path):
    from compiler.io import load_model

    model = load_model(path)
    write(model, tmp_path / "scenario.pomdpx")
    schema().validate(str(tmp_path / "scenario.pomdpx"))
    again = read(tmp_path / "scenario.pomdpx")
    assert again.allclose(model)
    assert again.states == model.states and again.observations == model.observations


@st.composite
def product_models(draw):
    """Random models whose T is a product of per-variable conditionals on random parents
    (some of them identity), so that the writer's structure recovery is exercised."""
    n_vars = draw(st.integers(2, 3))
    sizes = [draw(st.integers(1, 3)) for _ in range(n_vars)]
    n_a = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    states = FactoredSpace(
        Variable(f"v{i}", tuple(f"x{k}" for k in range(n)), observed=draw(st.booleans()))
        for i, n in enumerate(sizes)
    )
    digits = states.decode(np.arange(states.size))

    def conditional(parents, n_child):
        shape = [sizes[p] for p in parents] + [n_child]
        table = rng.random(shape) * (rng.random(shape) < 0.7) + 1e-3 * (rng.random(shape) < 0.2)
        table[..., 0] += 0.1  # no empty row
        return table / table.sum(axis=-1, keepdims=True)

    T = []
    for _ in range(n_a):
        joint = np.ones((states.size, states.size))
        for i, n in enumerate(sizes):
            if draw(st.booleans()):  # the action leaves this variable alone
                per_state = np.eye(n)[digits[:, i]]
            else:
                parents = sorted(draw(st.sets(st.integers(0, n_vars - 1))))
                table = conditional(parents, n)
                per_state = np.broadcast_to(
                    table[tuple(digits[:, p] for p in parents)], (states.size, n)
                )
            joint *= per_state[:, digits[:, i]]
        T.append(joint)
    n_z = draw(st.integers(1, 3))
    O = [conditional([i], n_z)[digits[:, i]] for i in [draw(st.integers(0, n_vars - 1))] * n_a]
    R = np.round(rng.normal(size=(states.size, n_a)), 3) * (rng.random((states.size, n_a)) < 0.5)
    b0 = np.ones(states.size)
    for i, n in enumerate(sizes):
        b0 *= conditional([], n)[digits[:, i]]
    model = Model(
        states,
        FactoredSpace.flat([f"a{k}" for k in range(n_a)], "action"),
        FactoredSpace.flat([f"z{k}" for k in range(n_z)], "observation"),
        T,
        O,
        R,
        b0,
        0.9,
        name="product",
    )
    fold_unrevealed(model)  # observed means O reveals it: a model the reader keeps as it is
    return model


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(product_models())
def test_random_product_models_are_written_factored_and_read_back(model):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "product.pomdpx"
        write(model, path)
        text = path.read_text()
        schema().validate(str(path))
        again = read(path)
    assert text.count("<StateVar ") == len(model.states.variables)
    assert again.allclose(model)
    assert again.states == model.states


def test_factored_action_space_is_one_joint_action_variable(tmp_path):
    model = product_model()
    actions = FactoredSpace([Variable("arm", ("up", "down", "rest")), Variable("speed", ("slow",))])
    model = Model(
        model.states,
        actions,
        model.observations,
        model.T,
        model.O,
        model.R,
        model.b0,
        model.discount,
    )
    write(model, tmp_path / "arms.pomdpx")
    text = (tmp_path / "arms.pomdpx").read_text()
    assert '<ActionVar vname="action"><ValueEnum>up_slow down_slow rest_slow</ValueEnum>' in text
    again = read(tmp_path / "arms.pomdpx")
    assert again.actions == actions and again.allclose(model)
