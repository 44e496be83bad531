"""HSVI's search: sound bounds at every node, edge choice by weighted excess."""

from __future__ import annotations

import numpy as np

from compiler.ir.examples import random_model, tiger
from solver.search.hsvi import HSVI


def test_every_node_keeps_lower_below_upper() -> None:
    search = HSVI(random_model(8, 3, 3, seed=12, discount=0.9), seed=12)
    search.run(timeout=1.0, target_gap=1e-4)
    tree = search.tree
    visited = np.flatnonzero(tree.visits.view() > 0)
    assert visited.size > 1
    assert np.all(tree.lower.view()[visited] <= tree.upper.view()[visited] + 1e-9)
    # a node's lower bound is the value of a vector in the set
    for node in visited[:20]:
        search.refresh_lower(int(node))
        idx, vals = tree.belief(int(node))
        best = float((search.gamma.vectors()[:, idx] @ vals).max())
        assert best >= tree.lower.view()[node] - 1e-9


def test_select_edge_maximises_the_weighted_excess() -> None:
    search = HSVI(tiger())
    tree, root = search.tree, search.root
    edges = search.action_edges(root, 0)
    width = 0.3
    excess = (
        tree.edge_upper.view()[edges]
        - tree.edge_lower.view()[edges]
        - tree.edge_probability.view()[edges] * width
    )
    assert search.select_edge(root, 0, width) == edges[int(np.argmax(excess))]


def test_trials_stop_when_the_gap_is_closed() -> None:
    search = HSVI(tiger())
    policy = search.run(timeout=20.0, target_gap=1e-3)
    trials = policy.info["trials"]
    assert policy.upper - policy.lower <= 1e-3
    again = search.run(timeout=20.0, target_gap=1e-3)  # nothing left to do
    assert again.info["trials"] == trials
