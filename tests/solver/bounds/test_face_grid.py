"""The grid bound on reachable faces: interpolation, closure, soundness, use by the search."""

from __future__ import annotations

from math import comb

import numpy as np
import pytest
from hypothesis import given, reject, settings
from hypothesis import strategies as st

from compiler.errors import PomdpcWarning
from compiler.io import load_model
from compiler.ir.examples import TIGER_VALUE, doorbell, random_model, tiger
from solver.bounds.face_grid import FaceGrid, compositions, freudenthal, support_closure
from solver.bounds.initial import fast_informed_bound
from solver.exact import ExactSolverLimit, exact_value_iteration
from solver.kernels.solver_model import SolverModel
from solver.point_based.pbvi import PBVI
from solver.point_based.perseus import Perseus
from solver.search.hsvi import HSVI
from solver.search.sarsop import SARSOP
from tests.conftest import BENCHMARK_MODELS, needs_shared


@pytest.mark.parametrize(("total", "parts"), [(1, 1), (4, 1), (3, 2), (5, 3), (4, 5)])
def test_compositions_are_every_split_once(total: int, parts: int) -> None:
    rows = compositions(total, parts)
    assert rows.shape == (comb(total + parts - 1, parts - 1), parts)
    assert np.all(rows >= 0) and np.all(rows.sum(axis=1) == total)
    assert len({tuple(r) for r in rows.tolist()}) == len(rows)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), k=st.integers(1, 7), r=st.integers(1, 9))
def test_freudenthal_vertices_rebuild_the_belief(seed: int, k: int, r: int) -> None:
    rng = np.random.default_rng(seed)
    x = rng.dirichlet(np.ones(k), size=8)
    # and beliefs on the grid, on its edges and on sub-faces, where fractional parts tie
    on_grid = compositions(r, k)[rng.integers(0, comb(r + k - 1, k - 1), size=4)] / r
    x = np.vstack([x, on_grid, (on_grid[:2] + on_grid[2:]) / 2])
    if k > 1:  # a belief on a sub-face
        x[-1, 0] = 0.0
        x[-1, 1:] = rng.dirichlet(np.ones(k - 1))
    counts, weights = freudenthal(x, r)
    assert np.all(weights >= -1e-12)
    assert weights.sum(axis=1) == pytest.approx(np.ones(len(x)))
    used = weights > 1e-15
    assert np.all(counts[used] >= 0) and np.all(counts[used].sum(axis=1) == r)
    rebuilt = np.einsum("mj,mjk->mk", weights, counts / r)
    assert rebuilt == pytest.approx(x, abs=1e-12)


def test_closures_and_their_limits() -> None:
    # the tiger is never heard for sure: every belief keeps both states
    assert [f.tolist() for f in support_closure(SolverModel(tiger()), np.array([0, 1]))] == [[0, 1]]
    # a ring says "visitor" for sure, quiet after opening says "nobody", quiet after waiting
    # leaves both (the visitor rings only half the time)
    sm = SolverModel(doorbell(ring_if_present=0.5))
    faces = support_closure(sm, np.array([0]))
    assert [face.tolist() for face in faces] == [[0], [1], [0, 1]]
    assert support_closure(sm, np.array([0]), max_face_states=1) is None
    assert support_closure(sm, np.array([0]), max_faces=2) is None


def test_every_belief_the_search_reaches_lies_on_a_closure_face() -> None:
    model = random_model(5, 2, 3, seed=3)
    search = HSVI(model, face_grid=False)
    for _ in range(20):
        search.trial()
    faces = [set(f.tolist()) for f in support_closure(search.sm, np.flatnonzero(model.b0 > 0))]
    for node in range(len(search.tree)):
        states = set(search.tree.belief(node)[0].tolist())
        assert any(states <= face for face in faces)


@settings(max_examples=12, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    states=st.integers(2, 4),
    actions=st.integers(1, 3),
    observations=st.integers(1, 3),
)
def test_grid_bound_is_above_the_optimal_value(
    seed: int, states: int, actions: int, observations: int
) -> None:
    model = random_model(states, actions, observations, seed=seed, discount=0.8)
    sm = SolverModel(model)
    planes = fast_informed_bound(sm)
    grid = FaceGrid.build(sm, planes, point_budget=200)
    assert grid is not None
    try:
        exact = exact_value_iteration(model, epsilon=1e-4, max_vectors=200)
    except ExactSolverLimit:
        reject()  # the oracle cannot solve this one exactly: not a case for the test
    rng = np.random.default_rng(seed)
    beliefs = rng.dirichlet(np.ones(states), size=30)
    support = np.arange(states)
    bound = grid.evaluate(support, beliefs.T)
    optimal = (beliefs @ exact.vectors.T).max(axis=1)
    assert np.all(bound >= optimal - 1e-4)  # exact VI is within 1e-4 of V*
    # homogeneous: the bound of P * b is P * U(b)
    assert grid.evaluate(support, 0.3 * beliefs.T) == pytest.approx(0.3 * bound)
    # value iteration only lowered the fast-informed start at the grid points
    for index in range(grid.num_points):
        point_states, point_values = grid.point(index)
        assert grid.values[index] <= (planes[:, point_states] @ point_values).max() + 1e-9


def test_tiger_grid_is_close_to_the_optimum() -> None:
    sm = SolverModel(tiger())
    grid = FaceGrid.build(sm, fast_informed_bound(sm), point_budget=200)
    root = float(grid.evaluate(np.array([0, 1]), sm.b0[:, None])[0])
    assert TIGER_VALUE <= root <= TIGER_VALUE + 0.02  # the fast-informed bound is 87.2


def test_a_belief_off_every_face_gets_no_grid_value() -> None:
    sm = SolverModel(doorbell(ring_if_present=0.5))
    grid = FaceGrid.build(sm, fast_informed_bound(sm))
    faces = [face.tolist() for face in grid.faces]
    assert faces == [[0], [1], [0, 1]]
    # beliefs keep their own numbers when some numbers are absent
    belief, _, weight = grid.vertices(np.array([0, 2, 2]), np.array([0, 0, 1]), np.ones(3))
    assert sorted(set(belief.tolist())) == [0, 2]
    assert np.bincount(belief, weight).tolist() == [1.0, 0.0, 2.0]
    restricted = FaceGrid(grid.faces[:1], grid.resolutions[:1], 2)
    bound = restricted.evaluate(np.array([0, 1]), np.array([[0.0, 0.5], [1.0, 0.5]]))
    assert np.isinf(bound).all()


def test_models_with_large_faces_get_no_grid() -> None:
    model = random_model(20, 2, 2, seed=0)
    sm = SolverModel(model)
    assert FaceGrid.build(sm, fast_informed_bound(sm)) is None


def test_the_search_starts_lower_with_the_grid_and_stays_sound() -> None:
    with_grid = SARSOP(tiger(), face_grid=True)
    without = SARSOP(tiger(), face_grid=False)
    assert with_grid.grid is not None and without.grid is None
    assert TIGER_VALUE <= with_grid.upper_root() < without.upper_root()
    policy = with_grid.run(timeout=10.0, target_gap=1e-3)
    assert policy.lower <= TIGER_VALUE + 1e-6 <= policy.upper + 2e-6
    assert policy.upper - policy.lower <= 1e-3
    assert policy.info["face_grid"]["faces"] == 1 and policy.info["face_grid"]["points"] == 300
    assert without.policy().info["face_grid"] is None


def test_pbvi_and_perseus_report_the_grid_bound() -> None:
    fib_root = float((fast_informed_bound(SolverModel(tiger())) @ np.array([0.5, 0.5])).max())
    for method in (PBVI, Perseus):
        assert TIGER_VALUE <= method(tiger()).upper < TIGER_VALUE + 0.02 < fib_root
        assert method(tiger(), face_grid=False).upper == pytest.approx(fib_root)


@needs_shared
def test_a_model_with_dead_end_states_gets_a_sound_grid() -> None:
    # mini-hall2's state s12 has no outgoing transitions (empty T rows): a face holding
    # only it lands nowhere (the closure used to fail there)
    with pytest.warns(PomdpcWarning, match="no outgoing transitions"):
        model = load_model(BENCHMARK_MODELS / "mini-hall2.pomdp")
    sm = SolverModel(model)
    grid = FaceGrid.build(sm, fast_informed_bound(sm))
    assert grid is not None and grid.num_faces > 1
    search = SARSOP(model)
    policy = search.run(timeout=2.0, target_gap=1e-3)
    assert policy.lower <= policy.upper + 1e-9
