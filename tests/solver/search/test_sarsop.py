"""SARSOP (and HSVI) against exact answers on tiny models; anytime behaviour; persistence."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.ir.examples import random_model, tiger
from compiler.ir.model import Model
from solver import AlphaVectorPolicy, solve
from solver.search.sarsop import SARSOP, ValueBins


def finite_horizon_bracket(model: Model, horizon: int) -> tuple[float, float]:
    """Bounds on V*(b0) by enumerating every action-observation history up to ``horizon``.

    Level k holds the unnormalised beliefs of all (a, o) histories of length k; the leaves
    get the trivial bounds min(R)/(1-g) and max(R)/(1-g) scaled by their probability, and
    the levels are folded back with the Bellman max. The bracket has width
    g^horizon (max R - min R) / (1 - g).
    """
    g, n_a, n_o = model.discount, model.num_actions, model.num_observations
    T = np.stack([t.toarray() for t in model.T])  # (A, S, S)
    O = np.stack([o.toarray() for o in model.O])  # (A, S, O)
    levels = [model.b0[None, :]]
    for _ in range(horizon):
        b = levels[-1]  # (n, S) unnormalised
        predicted = np.einsum("ns,ast->nat", b, T)  # (n, A, S')
        children = predicted[:, :, None, :] * O.transpose(0, 2, 1)[None]  # (n, A, O, S')
        levels.append(children.reshape(-1, model.num_states))
    bounds = []
    for terminal in (model.R.min() / (1 - g), model.R.max() / (1 - g)):
        value = levels[-1].sum(axis=1) * terminal
        for depth in range(horizon - 1, -1, -1):
            b = levels[depth]
            future = value.reshape(b.shape[0], n_a, n_o).sum(axis=2)
            value = (b @ model.R + g * future).max(axis=1)
        bounds.append(float(value[0]))
    return bounds[0], bounds[1]


@pytest.mark.parametrize("method", ["sarsop", "hsvi"])
@pytest.mark.parametrize("seed", [3, 11])
def test_value_at_b0_matches_brute_force_enumeration(method: str, seed: int) -> None:
    model = random_model(3, 2, 2, seed=seed, discount=0.5)
    low, high = finite_horizon_bracket(model, horizon=10)
    assert high - low < 0.01
    policy = solve(model, method, timeout=20.0, target_gap=1e-6)
    assert policy.upper - policy.lower <= 1e-6
    assert low - 1e-9 <= policy.upper and policy.lower <= high + 1e-9
    assert policy.value(model.b0) == pytest.approx(policy.lower, abs=1e-12)


@pytest.mark.parametrize("method", ["sarsop", "hsvi"])
def test_value_at_b0_matches_exact_value_iteration(method: str) -> None:
    exact = pytest.importorskip("solver.exact", reason="solver/exact.py (H-solver-aux) absent")
    model = random_model(2, 2, 2, seed=5, discount=0.6)
    oracle = exact.exact_value_iteration(model, horizon=40)
    policy = solve(model, method, timeout=20.0, target_gap=1e-6)
    assert policy.lower == pytest.approx(oracle.value(model.b0), abs=1e-5)


def test_timeout_returns_the_best_policy_so_far() -> None:
    model = random_model(30, 4, 5, seed=2, discount=0.95)
    policy = solve(model, "sarsop", timeout=0.3, target_gap=0.0)
    assert policy.info["seconds"] < 5.0
    assert not policy.info["interrupted"]
    assert policy.lower <= policy.upper
    assert policy.value(model.b0) == pytest.approx(policy.lower)


@pytest.mark.parametrize("method", ["sarsop", "hsvi", "pbvi", "perseus"])
def test_ctrl_c_returns_the_best_policy_so_far(method: str) -> None:
    calls = []

    def interrupt_on_third_report(event: object) -> None:
        calls.append(event)
        if len(calls) == 3:
            raise KeyboardInterrupt

    policy = solve(tiger(), method, timeout=30.0, progress=interrupt_on_third_report)
    assert policy.info["interrupted"]
    assert policy.num_vectors >= 1
    assert policy.value(tiger().b0) >= -20.0 - 1e-9  # at least the blind bound


def test_saved_policies_load_back_bit_identically(tmp_path) -> None:  # noqa: ANN001
    policy = solve(tiger(), "sarsop", timeout=20.0)
    path = tmp_path / "tiger.npz"
    policy.save(path)
    loaded = AlphaVectorPolicy.load(path)
    assert loaded.vectors.tobytes() == policy.vectors.tobytes()
    assert loaded.actions.tobytes() == policy.actions.tobytes()
    assert loaded.history.as_array().tobytes() == policy.history.as_array().tobytes()
    assert (loaded.lower, loaded.upper, loaded.method) == (policy.lower, policy.upper, "sarsop")


def test_reachability_pruning_keeps_the_root_vector() -> None:
    search = SARSOP(tiger())
    search.run(timeout=20.0, target_gap=1e-3)
    before = search.lower_root()
    search.prune_alphas()
    search.refresh_lower(search.root)
    assert search.lower_root() == before
    assert search.root in search.live_nodes()


def test_bins_predict_from_the_grid_with_smaller_error() -> None:
    bins = ValueBins((0.0, 10.0), np.log(4))
    assert bins.predict(5.0, 0.5) is None
    bins.update(1, first_upper=5.0, entropy=0.5, lower=2.0)
    bins.update(2, first_upper=5.5, entropy=0.5, lower=4.0)
    assert bins.predict(5.2, 0.5) == pytest.approx(3.0)
    bins.update(1, first_upper=0.0, entropy=0.0, lower=3.0)  # cells stay those of the first call
    assert bins.predict(5.2, 0.5) == pytest.approx(3.5)
