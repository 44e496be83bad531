"""Monte Carlo evaluation: agreement with exact and solver values, filters, sampling, seeds."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler.ir.belief import update as belief_update
from compiler.ir.examples import TIGER_VALUE, random_model, tiger
from solver.exact import exact_value_iteration
from solver.policy.alpha import AlphaVectorPolicy
from solver.simulation import BatchFilter, Controller, RowSampler, simulate


@pytest.fixture(scope="module")
def exact_tiger():
    return exact_value_iteration(tiger(), epsilon=1e-2)


def test_exact_tiger_policy_earns_its_value(exact_tiger):
    model = tiger()
    result = simulate(model, exact_tiger, episodes=3000, seed=11)
    assert result.truncation <= 1e-3  # the default horizon
    assert abs(result.mean - exact_tiger.value(model.b0)) <= result.ci95 + result.truncation
    assert 0.3 < result.ci95 < 1.5  # the spread of tiger returns, not a degenerate estimate


def test_sarsop_tiger_policy_agrees_with_its_lower_bound():
    from solver.solve import solve

    model = tiger()
    policy = solve(model, "sarsop", timeout=10.0, target_gap=1e-2, seed=0)
    assert policy.lower == pytest.approx(TIGER_VALUE, abs=0.1)
    result = simulate(model, policy, episodes=3000, horizon=200, seed=5)
    assert abs(result.mean - policy.lower) <= result.ci95 + result.truncation


def test_constant_policies_have_closed_form_returns():
    model = tiger()
    listen = simulate(model, AlphaVectorPolicy(np.zeros((1, 2)), [0]), episodes=10, horizon=40)
    assert listen.returns == pytest.approx(np.full(10, -(1 - 0.95**40) / 0.05))
    assert listen.ci95 == 0.0 and listen.horizon == 40


def test_same_seed_same_returns_other_seed_other_returns(exact_tiger):
    model = tiger()
    first = simulate(model, exact_tiger, episodes=200, horizon=60, seed=3)
    again = simulate(model, exact_tiger, episodes=200, horizon=60, seed=3)
    other = simulate(model, exact_tiger, episodes=200, horizon=60, seed=4)
    assert np.array_equal(first.returns, again.returns)
    assert not np.array_equal(first.returns, other.returns)


class _ByBelief:
    """A Policy that is not an AlphaVectorPolicy: the simulator must ask it belief by belief."""

    def __init__(self, inner: AlphaVectorPolicy):
        self.inner = inner
        self.calls = 0

    def action(self, belief):
        self.calls += 1
        return self.inner.action(belief)

    def value(self, belief):
        return self.inner.value(belief)


def test_any_policy_gives_the_vectorised_results(exact_tiger):
    model = tiger()
    wrapped = _ByBelief(exact_tiger)
    slow = simulate(model, wrapped, episodes=50, horizon=30, seed=8)
    fast = simulate(model, exact_tiger, episodes=50, horizon=30, seed=8)
    assert wrapped.calls == 50 * 30
    assert np.array_equal(slow.returns, fast.returns)


class _ListenTwiceThenOpen:
    """A three-node controller: listen, listen, then open the door opposite the majority."""

    def reset(self, episodes, observed):
        self.node = np.zeros(episodes, dtype=np.int64)
        self.heard_left = np.zeros(episodes, dtype=np.int64)

    def act(self):
        opened = np.where(self.heard_left >= 1, 2, 1)  # heard left at least once: open right
        return np.where(self.node < 2, 0, opened)

    def observe(self, actions, observations, observed):
        listened = actions == 0
        self.heard_left += listened & (observations == 0)
        self.node = np.where(listened, self.node + 1, 0)
        self.heard_left[~listened] = 0


def test_controllers_are_driven_without_beliefs():
    controller = _ListenTwiceThenOpen()
    assert isinstance(controller, Controller)
    result = simulate(tiger(), controller, episodes=4000, horizon=3, seed=2)
    # wrong door: tiger left and never heard left (0.15^2), or tiger right and heard left
    # at least once (1 - 0.85^2)
    p_wrong = 0.5 * 0.15**2 + 0.5 * (1 - 0.85**2)
    expected = -1 - 0.95 + 0.95**2 * (p_wrong * -100 + (1 - p_wrong) * 10)
    assert abs(result.mean - expected) <= result.ci95


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 5), st.integers(1, 3), st.integers(2, 4))
def test_batch_filter_matches_the_single_belief_update(seed, n_states, n_actions, n_obs):
    model = random_model(n_states, n_actions, n_obs, seed=seed)
    rng = np.random.default_rng(seed)
    beliefs = rng.dirichlet(np.ones(n_states), size=6)
    actions = rng.integers(0, n_actions, size=6)
    observations = rng.integers(0, n_obs, size=6)
    batch = BatchFilter(model, dense=True).update(beliefs, actions, observations)
    sparse = BatchFilter(model, dense=False).update(beliefs, actions, observations)
    np.testing.assert_allclose(sparse.toarray(), batch, atol=1e-12)
    for row, (b, a, o) in enumerate(zip(beliefs, actions, observations, strict=True)):
        single, probability = belief_update(model, b, int(a), int(o))
        expected = single if probability > 0 else single / single.sum()
        np.testing.assert_allclose(batch[row], expected, atol=1e-12)


@pytest.mark.parametrize("dense", [True, False])
def test_row_sampler_follows_the_distribution(dense):
    import scipy.sparse as sp

    matrix = sp.csr_matrix(np.array([[0.2, 0.0, 0.8], [0.0, 1.0, 0.0], [0.5, 0.25, 0.25]]))
    rows = np.repeat([0, 1, 2], 20_000)
    draws = RowSampler(matrix, dense=dense).sample(rows, np.random.default_rng(0))
    for r in range(3):
        counts = np.bincount(draws[rows == r], minlength=3) / 20_000
        expected = matrix[r].toarray().ravel()
        sigma = np.sqrt(expected * (1 - expected) / 20_000)
        assert np.all(np.abs(counts - expected) <= 4 * sigma + 1e-12)
    empty = RowSampler(sp.csr_matrix((2, 2)), dense=dense)
    with pytest.raises(ValueError, match="row 0 has no probability mass"):
        empty.sample(np.array([0]), np.random.default_rng(0))


def test_large_models_take_the_sparse_path():
    model = random_model(200, 2, 2, seed=1)
    assert not BatchFilter(model).dense and BatchFilter(random_model(5, 2, 2)).dense
    policy = AlphaVectorPolicy(np.random.default_rng(0).normal(size=(4, 200)), [0, 1, 0, 1])
    result = simulate(model, policy, episodes=30, horizon=10, seed=0)
    assert result.returns.shape == (30,) and np.isfinite(result.mean)


def test_bad_arguments():
    policy = AlphaVectorPolicy(np.zeros((1, 2)), [0])
    with pytest.raises(ValueError, match="episodes"):
        simulate(tiger(), policy, episodes=0)
    with pytest.raises(ValueError, match="explicit horizon"):
        simulate(tiger(discount=1.0), policy, episodes=1)
    with pytest.raises(ValueError, match="3 entries but the model has 2 states"):
        simulate(tiger(), AlphaVectorPolicy(np.zeros((1, 3)), [0]), episodes=1)
    single = simulate(tiger(discount=1.0), policy, episodes=1, horizon=3)
    assert single.mean == -3.0 and single.ci95 == float("inf")


class _Recorder(_ByBelief):
    def __init__(self, inner):
        super().__init__(inner)
        self.beliefs = []

    def action(self, belief):
        self.beliefs.append(np.array(belief))
        return super().action(belief)


@pytest.mark.parametrize("dense", [True, False])
def test_fully_observed_variables_condition_the_beliefs(dense):
    from tests.solver.policy.test_sarsop_xml import valve2

    model = valve2()
    model.b0 = np.array([0.4, 0.1, 0.4, 0.1])  # the power is unknown to the model's b0 ...
    conditioned = BatchFilter(model, dense=dense).condition(
        np.tile(model.b0, (2, 1)), np.array([0, 1])
    )
    conditioned = conditioned.toarray() if hasattr(conditioned, "toarray") else conditioned
    np.testing.assert_allclose(conditioned, [[0.8, 0.2, 0, 0], [0, 0, 0.8, 0.2]])
    # ... but seen at the start and after every step, so no belief the policy is asked
    # about mixes the two power values
    recorder = _Recorder(AlphaVectorPolicy(np.array([[0.0, 0.0, 1.0, 1.0]]), [2]))
    simulate(model, recorder, episodes=40, horizon=6, seed=0)
    assert len(recorder.beliefs) == 240
    for belief in recorder.beliefs:
        assert belief[:2].sum() in (0.0, pytest.approx(1.0))
    # toggling flips the power every step: both values are seen
    assert {round(b[:2].sum()) for b in recorder.beliefs} == {0, 1}


def test_initial_value_sees_the_observed_variables_first():
    from solver.policy.sarsop_xml import read_policy
    from solver.simulation import initial_value
    from tests.solver.policy.test_sarsop_xml import DATA, valve2

    model = valve2()
    model.b0 = np.array([0.5, 0.0, 0.25, 0.25])
    policy = read_policy(DATA / "valve2_momdp.policy", model)
    assert initial_value(model, policy) == pytest.approx(policy.info["momdp_value"])
    assert initial_value(tiger(), policy_for_tiger := AlphaVectorPolicy(np.eye(2), [0, 1])) == (
        policy_for_tiger.value(tiger().b0)
    )
