"""The initial bounds stop on MacQueen's bounds: still bounds, within the tolerance, sooner."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import example, given, settings
from hypothesis import strategies as st

from compiler.ir.examples import random_model
from solver.bounds.initial import (
    _informed_operator,
    blind_lower_bound,
    fast_informed_bound,
    mdp_upper_bound,
)
from solver.kernels.solver_model import SolverModel


def _model(transitions: np.ndarray, rewards: np.ndarray, discount: float, lost=None):  # noqa: ANN001, ANN202
    """The parts of a SolverModel the initial bounds read: T_kept, lost, R, discount."""
    num_actions, num_states, _ = transitions.shape
    return SimpleNamespace(
        num_states=num_states,
        num_actions=num_actions,
        discount=discount,
        T_kept=[sp.csr_matrix(t) for t in transitions],
        lost=lost,
        R=rewards,
    )


def _random(seed: int, states: int, actions: int, discount: float, negligible: bool):  # noqa: ANN202
    rng = np.random.default_rng(seed)
    transitions = rng.dirichlet(np.ones(states) * 0.3, size=(actions, states))
    lost = None
    if negligible:  # move a little mass out of the kept rows, as SolverModel does
        moved = transitions * rng.uniform(0.0, 1e-3, size=transitions.shape)
        transitions = transitions - moved
        lost = moved.sum(axis=2).T  # (|S|, |A|)
    rewards = rng.uniform(-10.0, 10.0, size=(states, actions))
    return _model(transitions, rewards, discount, lost)


def _plain_blind(sm: SimpleNamespace, sweeps: int) -> np.ndarray:
    """The blind iteration without shifts, run to its fixed point (the reference)."""
    alpha = np.tile(np.minimum(sm.R.min(axis=0), 0.0)[:, None] / (1 - sm.discount), sm.num_states)
    for _ in range(sweeps):
        onward = np.stack([t @ a for t, a in zip(sm.T_kept, alpha, strict=True)])
        if sm.lost is not None:
            onward += sm.lost.T * alpha.min(axis=1)[:, None]
        alpha = np.maximum(sm.R.T + sm.discount * onward, alpha)
    return alpha


def _plain_mdp(sm: SimpleNamespace, sweeps: int) -> np.ndarray:
    """Value iteration from above without shifts (the reference)."""
    q = np.full((sm.num_states, sm.num_actions), max(sm.R.max(), 0.0) / (1 - sm.discount))
    for _ in range(sweeps):
        value = q.max(axis=1)
        onward = np.stack([t @ value for t in sm.T_kept], axis=1)
        if sm.lost is not None:
            onward += sm.lost * value.max()
        q = np.minimum(sm.R + sm.discount * onward, q)
    return q


@settings(max_examples=20, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    states=st.integers(1, 6),
    actions=st.integers(1, 3),
    discount=st.sampled_from([0.5, 0.9, 0.95]),
    negligible=st.booleans(),
)
def test_the_shifted_iterates_bound_the_fixed_points_within_the_tolerance(
    seed: int, states: int, actions: int, discount: float, negligible: bool
) -> None:
    sm = _random(seed, states, actions, discount, negligible)
    blind, exact_blind = blind_lower_bound(sm, tolerance=1e-6), _plain_blind(sm, 3000)
    assert np.all(blind <= exact_blind + 1e-9)
    assert np.all(blind >= exact_blind - 1e-5)
    mdp, exact_mdp = mdp_upper_bound(sm, tolerance=1e-6), _plain_mdp(sm, 3000)
    assert np.all(mdp >= exact_mdp - 1e-9)
    assert np.all(mdp <= exact_mdp + 1e-5)


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), sweeps=st.integers(1, 6))
def test_every_early_stop_is_still_a_bound(seed: int, sweeps: int) -> None:
    sm = _random(seed, 4, 2, 0.95, negligible=seed % 2 == 0)
    exact_blind, exact_mdp = _plain_blind(sm, 3000), _plain_mdp(sm, 3000)
    assert np.all(blind_lower_bound(sm, max_iterations=sweeps) <= exact_blind + 1e-9)
    assert np.all(mdp_upper_bound(sm, max_iterations=sweeps) >= exact_mdp - 1e-9)


def _corridor(length: int, discount: float = 0.95):  # noqa: ANN202
    """Walk right along a corridor (-1 a step) to an absorbing exit (10 on arrival, then 0);
    or stay, at -1 (0 at the exit).

    Staying is the identity chain, whose values rise by ``discount^k`` from the start apart
    from each other, which no shift speeds up: the blind bound starts such states at their
    value, ``R(s, a) / (1 - discount)``.
    """
    states = length + 1
    right, stay = np.zeros((states, states)), np.eye(states)
    for s in range(length):
        right[s, s + 1] = 1.0
    right[length, length] = 1.0
    rewards = np.zeros((states, 2))
    rewards[:length, 0] = -1.0
    rewards[length - 1, 0] = 10.0
    rewards[:length, 1] = -1.0
    return _model(np.stack([right, stay]), rewards, discount)


def test_chains_that_reach_an_absorbing_state_need_only_their_length_in_sweeps() -> None:
    # plain iteration from the start 10 / (1 - 0.95) = 200 is still 200 * 0.95^30 = 43 away
    # after 30 sweeps (the blind one from -20, 4 away); the shifted iterates are exact once
    # every path has reached the exit
    sm = _corridor(length=8)
    exact_blind, exact_mdp = _plain_blind(sm, 3000), _plain_mdp(sm, 3000)
    assert blind_lower_bound(sm, max_iterations=30) == pytest.approx(exact_blind, abs=1e-6)
    assert mdp_upper_bound(sm, max_iterations=30) == pytest.approx(exact_mdp, abs=1e-6)
    # what the shift saves: the plain iterations are still far off after 30 sweeps
    assert np.abs(_plain_blind(sm, 30) - exact_blind).max() > 1.0
    assert np.abs(_plain_mdp(sm, 30) - exact_mdp).max() > 1.0


def _plain_fib(sm: SolverModel, sweeps: int) -> np.ndarray:
    """The fast-informed iteration from the exact MDP Q-values, without shifts.

    As the other references, it bounds the negligible transitions left out of ``T_kept``
    by their mass times the largest value (a random model with one of 5e-7 lay 2e-5 above
    the reference that left them out).
    """
    operator, row_action, row_state = _informed_operator(sm)
    flat = row_action * sm.num_states + row_state
    lost = np.zeros(flat.max() + 1) if sm.lost is None else sm.lost.T.ravel()
    q = _plain_mdp(sm, 3000)
    for _ in range(sweeps):
        future = np.bincount(flat, (operator @ q).max(axis=1), minlength=flat.max() + 1)
        future += lost * q.max()
        new = (sm.R.T.reshape(-1) + sm.discount * future).reshape(sm.num_actions, -1).T
        q = np.minimum(new, q)
    return q.T


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 10_000), states=st.integers(2, 5), sweeps=st.integers(1, 40))
@example(seed=1741, states=2, sweeps=1)  # a transition of 5e-7, left out of T_kept
def test_the_fast_informed_bound_stays_above_its_fixed_point(
    seed: int, states: int, sweeps: int
) -> None:
    sm = SolverModel(random_model(states, 2, 2, seed=seed, discount=0.9))
    exact = _plain_fib(sm, 3000)
    assert np.all(fast_informed_bound(sm, max_iterations=sweeps) >= exact - 1e-9)
    assert fast_informed_bound(sm, tolerance=1e-7) == pytest.approx(exact, abs=1e-6)
