"""Per-variable dynamics and per-modality observation models against brute-force joints."""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import Op, apply_ops


def random_space(sizes, prefix="v"):
    return FactoredSpace(
        Variable(f"{prefix}{i}", tuple(f"{prefix}{i}_{j}" for j in range(n)))
        for i, n in enumerate(sizes)
    )


def random_table(rng, rows, cols, sparsity=0.4):
    table = rng.random((rows, cols)) * (rng.random((rows, cols)) > sparsity)
    table[np.arange(rows), rng.integers(0, cols, rows)] += 0.1  # no empty row
    return table


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(1, 4), min_size=1, max_size=3), st.integers(0, 2**32 - 1))
def test_product_of_per_variable_dynamics_equals_the_brute_force_joint(sizes, seed):
    rng = np.random.default_rng(seed)
    space = random_space(sizes)
    listed = [v for v in space.variables if rng.random() < 0.7]
    tables = {v.name: random_table(rng, v.size, v.size) for v in listed}
    tables = {k: t / t.sum(axis=1, keepdims=True) for k, t in tables.items()}
    rows = {space.variables[0].name: space.variables[0].values[0]} if rng.random() < 0.5 else "*"
    op = Op(
        "product", "T", rows=rows, params={"factors": {k: t.tolist() for k, t in tables.items()}}
    )
    T = apply_ops(space, [op]).T[0].toarray()
    selected = set(space.select(rows).tolist())
    for s, s2 in itertools.product(range(space.size), repeat=2):
        if s not in selected:
            expected = float(s == s2)
        else:
            expected = 1.0
            for i, (d, d2) in enumerate(zip(space.decode(s), space.decode(s2), strict=True)):
                name = space.variables[i].name
                expected *= tables[name][d, d2] if name in tables else float(d == d2)
        assert T[s, s2] == pytest.approx(expected, rel=1e-12, abs=1e-15)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(1, 3), min_size=1, max_size=3), st.integers(0, 2**32 - 1))
def test_similarity_observation_model_equals_the_normalised_brute_force_product(sizes, seed):
    """O(s', o) = prod_k m_k(s'_k, o_k) / sum_j m_k(s'_k, j); unlisted modalities uniform."""
    rng = np.random.default_rng(seed)
    states = random_space(sizes)
    observations = random_space([rng.integers(1, 4) for _ in sizes], prefix="v")
    metrics = {}
    for z, s in zip(observations.variables, states.variables, strict=True):
        if rng.random() < 0.8:
            metrics[z.name] = random_table(rng, s.size, z.size)
    op = Op("similarity", "O", params={"metrics": {k: m.tolist() for k, m in metrics.items()}})
    O = apply_ops(states, [op], observations=observations).O[0].toarray()
    for s, o in itertools.product(range(states.size), range(observations.size)):
        expected = 1.0
        for k, z in enumerate(observations.variables):
            d, j = states.decode(s)[k], observations.decode(o)[k]
            if z.name in metrics:
                m = metrics[z.name]
                expected *= m[d, j] / m[d].sum()
            else:
                expected /= z.size
        assert O[s, o] == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_similarity_of_speech_utterances_follows_the_metric():
    """Seed 002 IV.C: similar-sounding utterances are confused more often."""
    words = ("hello robot", "hold position", "bring me the cup")
    states = FactoredSpace([Variable("speech", words), Variable("nav", ("Hall", "Kitchen"))])
    observations = FactoredSpace([Variable("speech", words)])
    metric = {
        "hello robot": {"hello robot": 6, "hold position": 3, "bring me the cup": 1},
        "hold position": {"hello robot": 3, "hold position": 6, "bring me the cup": 1},
        "bring me the cup": {"bring me the cup": 1},
    }
    op = Op("similarity", "O", params={"metrics": {"speech": metric}})
    O = apply_ops(states, [op], observations=observations).O[0].toarray()
    hello = states.index("hello robot|Kitchen")
    assert O[hello].tolist() == pytest.approx([0.6, 0.3, 0.1])
    assert O[states.index("bring me the cup|Hall")].tolist() == [0.0, 0.0, 1.0]


def test_similarity_can_name_the_observed_state_variable_and_rejects_zero_rows():
    from compiler.errors import ScenarioError

    states = FactoredSpace([Variable("activity", ("point", "walk"))])
    observations = FactoredSpace([Variable("gesture", ("point", "walk"))])
    op = Op(
        "similarity",
        "O",
        params={"metrics": {"gesture": {"state": "activity", "metric": {"gaussian": 1.0}}}},
    )
    O = apply_ops(states, [op], observations=observations).O[0].toarray()
    assert O[0, 0] > O[0, 1] > 0
    with pytest.raises(ScenarioError, match="no state variable 'gesture'"):
        apply_ops(
            states,
            [Op("similarity", "O", params={"metrics": {"gesture": "identity"}})],
            observations=observations,
        )
    zero = Op(
        "similarity",
        "O",
        params={"metrics": {"gesture": {"state": "activity", "metric": [[1, 0], [0, 0]]}}},
    )
    with pytest.raises(ScenarioError, match="state value 'walk' is all zero"):
        apply_ops(states, [zero], observations=observations)


def test_local_dynamics_on_a_large_space_stay_sparse():
    """10^5 states, per-variable local moves: nnz grows with the non-zeros, never |S|^2."""
    space = random_space([10] * 5)
    local = {"gaussian": 0.6}
    ops = [
        Op("product", "T", params={"factors": {"v0": local, "v3": local}}),
        Op(
            "effect",
            "T",
            rows={"v1": "v1_0"},
            params={"effect": {"v2": "v2_9"}, "probability": 0.5},
        ),
    ]
    T = apply_ops(space, ops).T[0]
    assert T.shape == (10**5, 10**5)
    assert T.nnz < 30 * 10**5
    np.testing.assert_allclose(np.asarray(T.sum(axis=1)).ravel(), 1.0)


@pytest.mark.parametrize("n_variables", [4, 5])
def test_compile_memory_grows_with_the_non_zeros_not_with_the_states_squared(n_variables):
    """Peak allocation per stored non-zero stays bounded from 10^4 to 10^5 states."""
    import tracemalloc

    from compiler.lower.build import compile_ops

    space = random_space([10] * n_variables)
    actions = FactoredSpace.flat(["a0", "a1", "a2", "a3"], "action")
    local = {"gaussian": 0.6}
    ops = [Op("product", "T", f"a{k}", params={"factors": {f"v{k}": local}}) for k in range(4)]
    ops.append(
        Op(
            "effect",
            "T",
            rows={"v1": "v1_0"},
            params={"effect": {"v2": {"shift": 1}}, "probability": 0.1},
        )
    )
    metrics = {v.name: "identity" for v in space.variables} | {"v0": local}
    ops.append(Op("similarity", "O", params={"metrics": metrics}))
    tracemalloc.start()
    try:
        model = compile_ops(space, actions, space, ops, b0="*", discount=0.9)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    nnz = model.nnz_T + model.nnz_O
    assert nnz < 30 * space.size
    assert peak / nnz < 80  # bytes per non-zero: a dense |S| x |S| would be 8 |S|^2 bytes
