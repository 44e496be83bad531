"""Exact value iteration: hand-checked horizons, brute force over policy trees, tiger."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from compiler.ir.examples import TIGER_VALUE, random_model, tiger
from solver.exact import ExactSolverLimit, backup, exact_value_iteration
from tests.conftest import BENCHMARK_MODELS, needs_shared


def test_tiger_horizon_one_is_the_immediate_reward():
    policy = exact_value_iteration(tiger(), horizon=1)
    assert sorted(map(tuple, policy.vectors.tolist())) == [
        (-100.0, 10.0),
        (-1.0, -1.0),
        (10.0, -100.0),
    ]
    assert policy.value(np.array([0.5, 0.5])) == -1.0


def test_tiger_horizon_two_by_hand():
    # listen twice: -1 - 0.95; open the right door knowing the tiger is left, then listen:
    # 10 - 0.95; listen, then open right after hearing left: -1 + 0.95 (0.85 * 10 - 0.15)
    policy = exact_value_iteration(tiger(), horizon=2)
    assert policy.value(np.array([0.5, 0.5])) == pytest.approx(-1.95)
    assert policy.value(np.array([1.0, 0.0])) == pytest.approx(9.05)
    assert [6.9325, -16.0575] in np.round(policy.vectors, 10).tolist()
    assert policy.action(np.array([0.5, 0.5])) == 0  # listen
    assert policy.action(np.array([1.0, 0.0])) == 2  # open-right


def _policy_tree_vectors(model, horizon):
    """Alpha vectors of every policy tree of depth ``horizon`` (no pruning at all)."""
    vectors = np.zeros((1, model.num_states))
    for _ in range(horizon):
        new = []
        for a in range(model.num_actions):
            # projections[o][k] = gamma * sum_s' T[a][s, s'] O[a][s', o] vectors[k][s']
            projections = [
                model.discount * (model.T[a].toarray() * model.O[a][:, o].toarray().T) @ vectors.T
                for o in range(model.num_observations)
            ]
            for choice in itertools.product(range(vectors.shape[0]), repeat=model.num_observations):
                total = model.R[:, a].copy()
                for o, k in enumerate(choice):
                    total += projections[o][:, k]
                new.append(total)
        vectors = np.array(new)
    return vectors


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("horizon", [1, 2, 3, 4])
def test_agrees_with_brute_force_policy_trees(seed, horizon):
    model = random_model(2, 2, 2, seed=seed)
    trees = _policy_tree_vectors(model, horizon)
    assert trees.shape[0] == 2 ** (2**horizon - 1)  # |A|^(number of tree nodes)
    policy = exact_value_iteration(model, horizon=horizon)
    beliefs = np.column_stack([np.linspace(0, 1, 201), 1 - np.linspace(0, 1, 201)])
    np.testing.assert_allclose(
        (policy.vectors @ beliefs.T).max(axis=0), (trees @ beliefs.T).max(axis=0), atol=1e-9
    )
    assert policy.num_vectors <= trees.shape[0]


def test_tiger_converges_to_the_known_value():
    model = tiger()
    policy = exact_value_iteration(model, epsilon=1e-2)
    assert policy.info["converged"]
    assert policy.value(model.b0) == pytest.approx(TIGER_VALUE, abs=1e-2)
    # 19.3711 is rounded to 4 decimals
    assert policy.lower - 1e-4 <= TIGER_VALUE <= policy.upper + 1e-4
    assert policy.upper - policy.lower <= 2e-2
    history = policy.history
    assert all(np.diff(history.lower) >= 0) and all(np.diff(history.upper) <= 0)


def test_backup_of_a_fixed_point_keeps_it():
    model = random_model(3, 2, 2, seed=5)
    converged = exact_value_iteration(model, epsilon=1e-6)
    again, _ = backup(model, converged.vectors)
    beliefs = np.random.default_rng(0).dirichlet(np.ones(3), size=200)
    difference = (again @ beliefs.T).max(axis=0) - (converged.vectors @ beliefs.T).max(axis=0)
    assert np.abs(difference).max() <= 1e-7


def test_too_many_vectors_is_a_clear_error():
    with pytest.raises(ExactSolverLimit, match="max_vectors=3"):
        exact_value_iteration(tiger(), horizon=5, max_vectors=3)


def test_undiscounted_infinite_horizon_is_refused():
    with pytest.raises(ExactSolverLimit, match="discount below 1"):
        exact_value_iteration(tiger(discount=1.0))
    assert exact_value_iteration(tiger(discount=1.0), horizon=2).value(np.array([0.5, 0.5])) == (
        pytest.approx(-2.0)
    )


def _sarsop_reference(model_file: str) -> tuple[float, float]:
    """SARSOP's (LB, UB) at b0 for a model, from ../shared/benchmarks/REFERENCE.md."""
    table = (BENCHMARK_MODELS.parent / "REFERENCE.md").read_text()
    for line in table.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] == model_file and cells[1] == "solved":
            return float(cells[4]), float(cells[5])
    raise LookupError(model_file)


@needs_shared
@pytest.mark.parametrize("model_file", ["1d.POMDP", "three_state.pomdp", "term3.pomdp"])
def test_brackets_sarsop_on_tiny_benchmarks(model_file):
    import warnings

    from compiler.io import load_model

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = load_model(BENCHMARK_MODELS / model_file)
    policy = exact_value_iteration(model, epsilon=1e-3)
    sarsop_lower, sarsop_upper = _sarsop_reference(model_file)
    slack = 1e-5 * max(1.0, abs(sarsop_lower))  # SARSOP prints 6 significant digits
    # both pairs bound the same optimal value, so they must overlap
    assert sarsop_lower <= policy.upper + slack
    assert policy.lower <= sarsop_upper + slack
    assert policy.upper - policy.lower <= 2e-3


def test_unreachable_targets_are_refused_up_front():
    with pytest.raises(ExactSolverLimit, match="below what pruning with tolerance"):
        exact_value_iteration(tiger(), epsilon=1e-9)
    with pytest.raises(ExactSolverLimit, match="did not converge in 3 backups"):
        exact_value_iteration(tiger(), epsilon=1e-2, max_iterations=3)
