"""The writer's output reads back identically (hypothesis over random models and names)."""

import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.errors import PomdpcWarning, ValidationError
from compiler.formats.cassandra.file import KEYWORDS, mangle_names, read, write
from compiler.formats.pomdpx.file import fold_unrevealed
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable

NAME_CHARS = st.characters(
    codec="utf-8", categories=["L", "N", "P", "S", "Zs"], include_characters="|-_:*#"
)
NAMES = st.text(NAME_CHARS, min_size=1, max_size=6)
AWKWARD = ["T", "reset", "a|b", "a_b", "1st", "x y", "s0", "café", "*", "-", "#c"]


@st.composite
def spaces(draw, kind):
    """A flat or (for states) factored space with arbitrary value names."""
    n_vars = draw(st.integers(1, 2)) if kind == "state" else 1
    variables = []
    for v in range(n_vars):
        size = draw(st.integers(1, 4))
        pool = st.sampled_from(AWKWARD) | NAMES
        values = draw(st.lists(pool, min_size=size, max_size=size, unique=True))
        name = kind if n_vars == 1 and draw(st.booleans()) else draw(NAMES) + str(v)
        variables.append(Variable(name, tuple(values), observed=draw(st.booleans())))
    return FactoredSpace(variables)


def stochastic(draw, rows, cols):
    """A random sparse row-stochastic matrix (every row has a non-zero)."""
    mask = np.array(draw(st.lists(st.booleans(), min_size=rows * cols, max_size=rows * cols)))
    mask = mask.reshape(rows, cols)
    mask[
        np.arange(rows), draw(st.lists(st.integers(0, cols - 1), min_size=rows, max_size=rows))
    ] = True
    weights = np.array(
        draw(st.lists(st.floats(0.01, 100.0), min_size=rows * cols, max_size=rows * cols))
    ).reshape(rows, cols)
    matrix = np.where(mask, weights, 0.0)
    return matrix / matrix.sum(axis=1, keepdims=True)


@st.composite
def models(draw):
    states, actions, observations = (
        draw(spaces("state")),
        draw(spaces("action")),
        draw(spaces("observation")),
    )
    n_s, n_a, n_z = states.size, actions.size, observations.size
    T = [stochastic(draw, n_s, n_s) for _ in range(n_a)]
    O = [stochastic(draw, n_s, n_z) for _ in range(n_a)]
    rewards = st.floats(-1e6, 1e6, allow_nan=False) | st.sampled_from([0.0, -0.0, 1e-300, -5e-324])
    R = np.array(draw(st.lists(rewards, min_size=n_s * n_a, max_size=n_s * n_a))).reshape(n_s, n_a)
    b0 = stochastic(draw, 1, n_s)[0]
    discount = draw(st.floats(0.01, 1.0))
    sense = draw(st.sampled_from(["reward", "cost"]))
    model = Model(states, actions, observations, T, O, R, b0, discount, sense=sense, name="random")
    fold_unrevealed(model)  # observed means O reveals it: a model every reader keeps as it is
    return model


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(models())
def test_random_models_read_back_identically(model):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "random.pomdp"
        write(model, path)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PomdpcWarning)  # discount 1.0 may be drawn
            again = read(path)
    assert again.allclose(model, rtol=0.0, atol=0.0)
    assert again.states == model.states
    assert again.actions == model.actions
    assert again.observations == model.observations
    assert again.sense == model.sense


@given(st.lists(st.sampled_from(AWKWARD) | NAMES, min_size=1, max_size=12, unique=True))
def test_mangled_names_are_legal_distinct_and_keep_legal_names(names):
    mangled = mangle_names(names)
    assert len(set(mangled)) == len(names)
    for before, after in zip(names, mangled, strict=True):
        assert after[0].isascii() and after[0].isalpha() and after not in KEYWORDS
        assert all(c.isascii() and (c.isalnum() or c in "_-") for c in after)
        legal = before.isascii() and before[0].isalpha() and before not in KEYWORDS
        if legal and all(c.isalnum() or c in "_-" for c in before):
            assert after == before


def test_factored_names_become_underscored_and_numbered_names_counts(tmp_path):
    states = FactoredSpace([Variable("room", ("A", "B")), Variable("door", ("open", "shut"))])
    actions = FactoredSpace.flat(["a0", "a1"], "action")
    observations = FactoredSpace.flat(["o0"], "observation")
    model = Model(
        states,
        actions,
        observations,
        [np.eye(4)] * 2,
        [np.ones((4, 1))] * 2,
        np.zeros((4, 2)),
        np.full(4, 0.25),
        0.9,
    )
    write(model, tmp_path / "f.pomdp")
    text = (tmp_path / "f.pomdp").read_text()
    assert "states: A_open A_shut B_open B_shut\n" in text
    assert "actions: 2\n" in text and "observations: 1\n" in text
    assert "T: 1 : B_shut : B_shut 1.0" in text
    again = read(tmp_path / "f.pomdp")
    assert again.states == states and again.metadata["counts"] == ["actions", "observations"]


def test_edited_names_make_the_header_ignored_with_a_warning(tmp_path):
    states = FactoredSpace([Variable("room", ("A", "B"))])
    model = Model(
        states,
        FactoredSpace.flat(["go"], "action"),
        FactoredSpace.flat(["z"], "observation"),
        [np.eye(2)],
        [np.ones((2, 1))],
        np.zeros((2, 1)),
        np.full(2, 0.5),
        0.9,
    )
    write(model, tmp_path / "f.pomdp")
    path = tmp_path / "f.pomdp"
    path.write_text(path.read_text().replace("states: A B", "states: A C").replace(": B ", ": C "))
    with pytest.warns(PomdpcWarning, match="ignored the '# pomdpc-names:' comment"):
        again = read(path)
    assert again.states.names() == ["A", "C"]


@pytest.mark.parametrize("field", ["R", "b0", "T"])
def test_writer_refuses_values_a_pomdp_file_cannot_hold(tmp_path, field):
    S = FactoredSpace.flat(["a", "b"])
    args = dict(
        states=S,
        actions=FactoredSpace.flat(["go"], "action"),
        observations=FactoredSpace.flat(["z"], "observation"),
        T=[np.eye(2)],
        O=[np.ones((2, 1))],
        R=np.zeros((2, 1)),
        b0=np.full(2, 0.5),
        discount=0.9,
    )
    args[field] = {
        "R": np.array([[np.nan], [0.0]]),
        "b0": np.array([1.5, -0.5]),
        "T": [np.array([[1.5, -0.5], [0.0, 1.0]])],
    }[field]
    with pytest.raises(ValidationError):
        write(Model(**args), tmp_path / "bad.pomdp")
    assert not (tmp_path / "bad.pomdp").exists()
