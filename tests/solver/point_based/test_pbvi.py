"""PBVI and Perseus: belief sets and monotone point-based backups."""

from __future__ import annotations

import time

import numpy as np

from compiler.ir.examples import random_model
from solver.point_based.pbvi import MIN_DISTANCE, PBVI
from solver.point_based.perseus import Perseus, random_beliefs


def test_pbvi_expansion_adds_distinct_probability_vectors() -> None:
    run = PBVI(random_model(6, 3, 3, seed=4), seed=4)
    for _ in range(3):
        run.expand()
    beliefs = np.vstack(run.beliefs)
    assert len(beliefs) > 1
    assert np.allclose(beliefs.sum(axis=1), 1.0) and np.all(beliefs >= 0)
    gaps = np.abs(beliefs[:, None, :] - beliefs[None, :, :]).sum(axis=2)
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() > MIN_DISTANCE


def test_pbvi_expansion_and_convergence_check_stop_at_the_deadline() -> None:
    # the anytime contract: neither may run past the solver's timeout (they used to run
    # to completion, which overran a 10 s timeout on the waiter by 9 s)
    run = PBVI(random_model(6, 3, 3, seed=4), seed=4)
    past = time.perf_counter() - 1.0
    run.expand(past)
    assert len(run.beliefs) == 1
    vectors = run.gamma.vectors_t.view().copy()
    assert run.sweeps_converged(1e-9, past) is False
    assert np.array_equal(run.gamma.vectors_t.view(), vectors)  # the cut sweep changed nothing
    run.expand()
    assert len(run.beliefs) > 1


def test_pbvi_sweeps_never_lower_the_value_of_a_set_belief() -> None:
    run = PBVI(random_model(6, 3, 3, seed=7), seed=7)
    run.expand()
    run.expand()
    beliefs = np.vstack(run.beliefs)
    before = run.value_at(beliefs)
    for _ in range(4):
        run.sweep(float("inf"))
        after = run.value_at(beliefs)
        assert np.all(after >= before - 1e-12)
        before = after


def test_perseus_stages_never_lower_the_value_of_a_set_belief() -> None:
    run = Perseus(random_model(6, 3, 3, seed=9), num_beliefs=60, seed=9)
    before = run.value_at(run.matrix)
    for _ in range(5):
        run.stage(float("inf"))
        after = run.value_at(run.matrix)
        assert np.all(after >= before - 1e-12)
        before = after


def test_random_beliefs_are_distinct_and_start_with_b0() -> None:
    run = Perseus(random_model(5, 2, 3, seed=1), num_beliefs=10, seed=1)
    beliefs = random_beliefs(run, 40, horizon=10)
    assert np.array_equal(beliefs[0], run.sm.b0)
    keys = {np.round(b, 9).tobytes() for b in beliefs}
    assert len(keys) == len(beliefs) <= 40
