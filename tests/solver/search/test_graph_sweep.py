"""Value iteration of the upper bound over the explored graph stays sound and tightens."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.ir.examples import doorbell, random_model
from solver.search.graph_sweep import sweep_upper
from solver.search.hsvi import HSVI

exact = pytest.importorskip("solver.exact", reason="solver/exact.py absent")


@pytest.mark.parametrize("seed", [1, 4, 9])
def test_swept_bounds_stay_above_the_exact_value_at_every_node(seed: int) -> None:
    model = random_model(3, 2, 3, seed=seed, discount=0.8)
    oracle = exact.exact_value_iteration(model, horizon=60)
    search = HSVI(model, seed=seed)
    for _ in range(15):
        search.trial()
    tree = search.tree
    before = tree.upper.view().copy()
    sweep_upper(tree, model.discount)
    after = tree.upper.view()
    visited = np.flatnonzero(tree.visits.view() > 0)
    assert np.all(after[visited] <= before[visited] + 1e-12)
    for node in visited:
        value = oracle.value(tree.dense_belief(int(node)))
        assert after[node] >= value - 1e-6
    # the edge caches hold P(o) U(child) where the child is a node
    for node in visited[:10]:
        edges = tree.edges(int(node))
        child = tree.edge_child.view()[edges]
        linked = child >= 0
        probability = tree.edge_probability.view()[edges][linked]
        assert np.all(
            tree.edge_upper.view()[edges][linked] <= probability * after[child[linked]] + 1e-12
        )


def test_a_loop_reaches_its_fixed_point_in_one_sweep() -> None:
    model = doorbell()
    oracle = exact.exact_value_iteration(model, horizon=400)
    search = HSVI(model)  # backs up the root once
    for _ in range(3):
        search.trial()
    sweep_upper(search.tree, model.discount, tolerance=1e-12, max_sweeps=10_000)
    # the root's bound is now the fixed point of the explored graph, and still sound
    assert search.upper_root() >= oracle.value(model.b0) - 1e-6
    repeat = search.upper_root()
    sweep_upper(search.tree, model.discount, tolerance=1e-12, max_sweeps=10_000)
    assert search.upper_root() == pytest.approx(repeat, abs=1e-9)
