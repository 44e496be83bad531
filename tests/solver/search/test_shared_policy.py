"""A search's policy shares the alpha set's buffer; the tree's keys and edges are compact."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.ir.examples import random_model
from solver.growing import GrowingMatrix
from solver.search.belief_tree import EDGE_INDEX, KEY_DIGEST_BYTES
from solver.search.sarsop import SARSOP


def test_a_shared_view_keeps_its_values_through_keep_replace_and_append() -> None:
    rng = np.random.default_rng(5)
    columns = rng.normal(size=(40, 70))
    matrix = GrowingMatrix(40, capacity=8)
    for k in range(70):
        matrix.append(columns[:, k])
    held = matrix.shared_view()
    assert np.shares_memory(held, matrix._data)  # no copy
    mask = rng.random(70) < 0.5
    matrix.keep(mask)
    assert not np.shares_memory(held, matrix._data)
    assert np.array_equal(held, columns)
    assert np.array_equal(matrix.view(), columns[:, mask])
    # once moved, the store compacts in place again
    again = matrix._data
    matrix.keep(np.arange(len(matrix)) % 2 == 0)
    assert matrix._data is again or matrix.capacity < again.shape[1]
    shared = matrix.shared_view()
    expected = shared.copy()
    matrix.replace(columns[:, :3])
    matrix.append(columns[:, 3])
    assert np.array_equal(shared, expected)
    assert np.array_equal(matrix.view(), columns[:, :4])


def test_the_policy_holds_the_alpha_set_without_a_copy_and_keeps_it_after_pruning() -> None:
    search = SARSOP(random_model(25, 3, 3, seed=2, discount=0.95), kernels="numpy")
    for _ in range(20):
        search.trial()
        search.maintain()
    policy = search.policy()
    assert np.shares_memory(policy.vectors, search.gamma.vectors_t._data)
    assert np.array_equal(policy.vectors, search.gamma.vectors())
    assert np.array_equal(policy.actions, search.gamma.actions.view())
    before = policy.vectors.copy()
    search.gamma.keep(np.arange(len(search.gamma)) % 2 == 0)  # an in-place prune
    for _ in range(20):
        search.trial()
        search.maintain()
    assert np.array_equal(policy.vectors, before)
    belief = np.full(25, 1 / 25)
    assert policy.value(belief) == pytest.approx(float(max(before @ belief)), rel=1e-12)


def test_beliefs_are_found_by_fixed_size_digests_and_edges_are_int32() -> None:
    search = SARSOP(random_model(25, 3, 3, seed=2, discount=0.95), kernels="numpy")
    for _ in range(10):
        search.trial()
    tree = search.tree
    assert {len(key) for key in tree._keys} == {KEY_DIGEST_BYTES}
    for node in range(len(tree)):
        assert tree.find(*tree.belief(node)) == node
        idx, vals = tree.belief(node)
        assert tree.add_belief(idx.copy(), vals.copy()) == node
    assert len(tree._keys) == len(tree)
    for name in ("edge_action", "edge_observation", "edge_best", "edge_child", "edge_upper_stamp"):
        assert getattr(tree, name).view().dtype == EDGE_INDEX
