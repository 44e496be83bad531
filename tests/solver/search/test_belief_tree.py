"""The belief DAG: de-duplication and the edges that loop back to their node."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.ir.examples import doorbell, random_model, tiger
from solver.kernels.solver_model import SolverModel
from solver.search import belief_tree
from solver.search.belief_tree import BeliefTree, self_loops


def test_waiting_and_hearing_nothing_loops_back_to_nobody_there() -> None:
    sm = SolverModel(doorbell())
    tree = BeliefTree(sm)
    root = tree.add_belief(*tree.model_beliefs_root())
    succ = tree.expand(root)
    edges = tree.edges(root)
    loops = tree.edge_self.view()[edges]
    actions, observations = succ.actions.tolist(), succ.observations.tolist()
    looping = {(a, o) for a, o, loop in zip(actions, observations, loops, strict=True) if loop}
    assert looping == {(0, 0), (1, 0)}  # wait + quiet, open + quiet
    assert np.all(tree.edge_child.view()[edges][loops] == root)
    assert np.all(tree.edge_child.view()[edges][~loops] == -1)


def test_a_noisy_bell_makes_quiet_informative_so_nothing_loops() -> None:
    sm = SolverModel(doorbell(ring_if_present=0.9))
    idx, vals = np.array([0]), np.array([1.0])
    # after waiting, "quiet" leaves a little doubt: not the corner again
    loops = self_loops(idx, vals, sm.successors(idx, vals))
    succ = sm.successors(idx, vals)
    wait_quiet = np.flatnonzero((succ.actions == 0) & (succ.observations == 0))
    assert not loops[wait_quiet].any()


def test_a_belief_whose_support_is_not_among_the_children_has_no_loop() -> None:
    sm = SolverModel(tiger())
    idx, vals = np.array([0]), np.array([1.0])
    succ = sm.successors(idx, vals)
    # listening keeps the tiger where it is: the child after hearing it left is the corner
    loops = self_loops(idx, vals, succ)
    listen_left = np.flatnonzero((succ.actions == 0) & (succ.observations == 0))
    assert loops[listen_left].all()
    # opening resets to uniform: never the corner
    assert not loops[succ.actions > 0].any()


def test_cached_successors_are_the_computed_ones_bit_for_bit() -> None:
    sm = SolverModel(random_model(25, 3, 4, seed=7, discount=0.9))
    tree = BeliefTree(sm)
    root = tree.add_belief(*tree.model_beliefs_root())
    computed = tree.expand(root)
    children = [tree.child(root, edge) for edge in range(tree.edges(root).stop)]
    for node in (root, *children[:5]):
        fresh = sm.successors(*tree.belief(node))
        tree.expand(node)
        assert node in tree._successors
        cached = tree.successors(node)
        for name in ("support", "joint", "actions", "observations", "probabilities", "rewards"):
            assert np.array_equal(getattr(cached, name), getattr(fresh, name)), name
        assert np.array_equal(cached.upper_rewards, fresh.upper_rewards)
    cached = tree.successors(root)
    cached.joint[:] = -1.0  # a caller's scribbles do not reach the cache
    assert np.array_equal(tree.successors(root).joint, computed.joint)


def test_past_the_cache_budget_successors_are_recomputed(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(belief_tree, "SUCCESSOR_CACHE_BYTES", 0)
    sm = SolverModel(tiger())
    tree = BeliefTree(sm)
    root = tree.add_belief(*tree.model_beliefs_root())
    computed = tree.expand(root)
    assert tree._successors == {}
    assert np.array_equal(tree.successors(root).joint, computed.joint)
