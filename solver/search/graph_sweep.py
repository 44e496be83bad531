"""Value iteration of the upper bound over the explored belief graph.

Trials back up one path at a time, so an improvement deep in the tree reaches the root only
after trials have passed through every node in between, and a loop (a robot that waits and
keeps seeing the same thing) needs one visit per turn around it. The nodes backed up so far
and their edges form a finite graph whose frontier edges carry sawtooth bounds: the Bellman
operator over that graph,

``U(b) <- max_a R(b, a) + discount * sum_o min(E(b, a, o), P(o | b, a) U(child))``

(``E`` the edge's cached bound, ``U(child)`` the child node's bound when the child is a node),
maps valid upper bounds to valid upper bounds and is a contraction, so iterating it converges
and every iterate is sound. A sweep is one vectorised pass over all edges: iterating to
convergence costs a few passes where trials would need thousands of backups. The lower bound
is not swept: its values must stay those of the alpha vectors the policy returns.

Examples
--------
>>> from solver.search.hsvi import HSVI
>>> from compiler.ir.examples import tiger
>>> search = HSVI(tiger())
>>> for _ in range(5):
...     search.trial()
>>> before = search.upper_root()
>>> improved = sweep_upper(search.tree, search.sm.discount)
>>> search.upper_root() <= before
True
"""

from __future__ import annotations

import numpy as np

from solver.search.belief_tree import BeliefTree

#: A sweep stops once no node bound moves by more than this.
SWEEP_TOLERANCE = 1e-7
#: ... or after this many passes.
MAX_SWEEPS = 200
#: Node bounds that fall by less than this do not count as improved.
IMPROVEMENT = 1e-12


def sweep_upper(
    tree: BeliefTree,
    discount: float,
    *,
    tolerance: float = SWEEP_TOLERANCE,
    max_sweeps: int = MAX_SWEEPS,
) -> np.ndarray:
    """Lower the upper bounds of the backed-up nodes to the fixed point over the explored graph.

    Parameters
    ----------
    tree : BeliefTree
        Its ``upper``, ``upper_action`` and ``edge_upper`` arrays are updated in place.
    discount : float
    tolerance : float
        Stop when no bound moves by more than this in a pass.
    max_sweeps : int

    Returns
    -------
    numpy.ndarray of int64
        The nodes whose bound fell (by more than 1e-12).
    """
    nodes = np.flatnonzero((tree.visits.view() > 0) & (tree.edge_start.view() >= 0))
    if nodes.size == 0:
        return nodes
    num_actions = tree.sm.num_actions
    size = nodes.size * num_actions
    # Only the edges to a node (``linked``) change during the sweep: the others add a constant
    # per (node, action), gathered once, block by block. The waiter's ~1M edges lead to ~10k
    # nodes, and the sweep's edge-length temporaries had made 40 MB of its peak.
    fixed = np.zeros(size)
    linked_edges, linked_key, linked_child = [], [], []
    first = 0
    for block in tree.edge_blocks(nodes):
        edges, owner = tree.edge_table(block)
        key = (owner + first) * num_actions + tree.edge_action.raw[edges]
        first += block.size
        child = tree.edge_child.raw[edges]
        link = child >= 0
        free = ~link
        fixed += np.bincount(key[free], tree.edge_upper.raw[edges[free]], minlength=size)
        linked_edges.append(edges[link])
        linked_key.append(key[link])
        linked_child.append(child[link])
    edges = np.concatenate(linked_edges)
    key = np.concatenate(linked_key)
    child = np.concatenate(linked_child)
    probability = tree.edge_probability.raw[edges]
    cached = tree.edge_upper.raw[edges]
    rewards = tree.rewards.raw[
        tree.reward_start.raw[nodes][:, None] + np.arange(num_actions)
    ].ravel()
    constant = rewards + discount * fixed

    bounds = tree.upper.view().copy()  # every node, so that children outside ``nodes`` count
    start = bounds[nodes].copy()
    for _ in range(max_sweeps):
        edge_bound = np.minimum(cached, probability * bounds[child])
        q = constant + discount * np.bincount(key, edge_bound, minlength=size)
        new = np.minimum(q.reshape(nodes.size, num_actions).max(axis=1), bounds[nodes])
        change = float((bounds[nodes] - new).max())
        bounds[nodes] = new
        if change <= tolerance:
            break
    edge_bound = np.minimum(cached, probability * bounds[child])
    tree.edge_upper.raw[edges] = edge_bound
    q = constant + discount * np.bincount(key, edge_bound, minlength=size)
    tree.upper_action.raw[nodes] = q.reshape(nodes.size, num_actions).argmax(axis=1)
    tree.upper.raw[nodes] = bounds[nodes]
    return nodes[bounds[nodes] < start - IMPROVEMENT]
