"""Pruning and distances of alpha-vector sets: the vertex and LP methods agree."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from solver.bounds.envelope import envelope_vertices, prune, sup_distance, witness_lp


def vector_sets(max_states=4):
    return st.integers(2, max_states).flatmap(
        lambda n: arrays(
            np.float64,
            st.tuples(st.integers(1, 25), st.just(n)),
            elements=st.floats(-10, 10, allow_nan=False).map(lambda x: round(x, 2)),
        )
    )


def _envelope(vectors, beliefs):
    return (vectors @ beliefs.T).max(axis=0)


@settings(max_examples=60, deadline=None)
@given(vector_sets())
def test_both_methods_keep_the_same_envelope(vectors):
    beliefs = np.random.default_rng(0).dirichlet(np.ones(vectors.shape[1]), size=300)
    beliefs = np.vstack([beliefs, np.eye(vectors.shape[1])])
    by_vertices = prune(vectors, 1e-9, method="vertices")
    by_lp = prune(vectors, 1e-9, method="lp")
    full = _envelope(vectors, beliefs)
    for kept in (by_vertices, by_lp):
        np.testing.assert_allclose(_envelope(vectors[kept], beliefs), full, atol=1e-7)
    # both sets are minimal: every kept vector is strictly best somewhere
    for kept in (by_vertices, by_lp):
        for i, k in enumerate(kept):
            others = np.delete(vectors[kept], i, axis=0)
            if others.size:
                assert witness_lp(vectors[k], others)[0] > 1e-9
    assert len(by_vertices) == len(by_lp)


def test_duplicates_and_dominated_vectors_go():
    vectors = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.4, 0.4], [0.6, 0.6], [0.2, 0.6]])
    for method in ("vertices", "lp"):
        kept = prune(vectors, method=method)
        assert sorted(map(tuple, vectors[kept].tolist())) == [(0.0, 1.0), (0.6, 0.6), (1.0, 0.0)]


def test_tolerance_drops_vectors_that_win_by_less():
    vectors = np.array([[1.0, 0.0], [0.0, 1.0], [0.5 + 1e-6, 0.5 + 1e-6], [0.5, 0.5]])
    assert prune(vectors, 1e-9).tolist() == [0, 1, 2]
    assert len(prune(vectors, 1e-3)) == 2


def test_vertices_of_three_state_envelope_include_corners():
    beliefs = envelope_vertices(np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
    np.testing.assert_allclose(beliefs.sum(axis=1), 1.0)
    rounded = {tuple(b) for b in np.round(beliefs, 9).tolist()}
    assert {(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)} <= rounded
    assert (0.5, 0.5, 0.0) in rounded and (0.333333333, 0.333333333, 0.333333333) in rounded


@settings(max_examples=40, deadline=None)
@given(vector_sets(3), vector_sets(3))
def test_sup_distance_methods_agree_and_bound_sampled_gaps(first, second):
    if first.shape[1] != second.shape[1]:
        second = np.resize(second, (second.shape[0], first.shape[1]))
    beliefs = np.random.default_rng(1).dirichlet(np.ones(first.shape[1]), size=300)
    sampled = np.abs(_envelope(first, beliefs) - _envelope(second, beliefs)).max()
    exact = sup_distance(first, second, method="vertices")
    assert exact >= sampled - 1e-9
    assert exact == pytest.approx(sup_distance(first, second, method="lp"), abs=1e-6)


def test_falls_back_to_the_lp_filter_when_qhull_fails(monkeypatch):
    from scipy.spatial import QhullError

    import solver.bounds.envelope as envelope

    def refuse(vectors):
        raise QhullError("QH6154 initial simplex is flat")

    vectors = np.random.default_rng(3).normal(size=(30, 3))
    expected = prune(vectors, method="lp")
    monkeypatch.setattr(envelope, "envelope_vertices", refuse)
    assert prune(vectors).tolist() == expected.tolist()
    with pytest.raises(QhullError):
        prune(vectors, method="vertices")
