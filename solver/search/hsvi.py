"""HSVI2: heuristic search value iteration (Smith & Simmons 2004, 2005).

Each trial starts at the initial belief with ``epsilon = f * (U(b0) - L(b0))`` (``f = 0.95``
as in ZMDP) and walks down while the node's excess uncertainty ``U - L - epsilon
discount^-t`` is positive: the action is the upper bound's greedy action and the observation
the one of largest weighted excess ``P(o) (U(tau) - L(tau) - epsilon discount^-(t+1))``. Nodes
are backed up on the way down and again, deepest first, on the way back. The upper bound is
the sawtooth interpolation over the fast-informed bound (:mod:`solver.bounds.sawtooth`).

Examples
--------
>>> from compiler.ir.examples import tiger
>>> policy = HSVI(tiger()).run(timeout=10.0, target_gap=1e-3)
>>> abs(policy.lower - 19.3711) < 0.01 and policy.upper - policy.lower <= 1e-3
True
"""

from __future__ import annotations

import numpy as np

from solver.search.engine import BoundSearch

#: Depth cap of a trial (reached only with discount close to 1).
MAX_DEPTH = 500


class HSVI(BoundSearch):
    """Trials guided by the upper bound and the weighted excess uncertainty."""

    method = "hsvi"
    #: Trial width relative to the root gap.
    improvement_factor = 0.95

    def select_edge(self, node: int, action: int, width: float) -> int:
        """Edge of ``action`` of largest ``P(o) (U - L) - P(o) width``, loops excluded; -1: none."""
        tree = self.tree
        edges = self.action_edges(node, action)
        if edges.size == 0:
            return -1
        excess = (
            tree.edge_upper.raw[edges]
            - tree.edge_lower.raw[edges]
            - tree.edge_probability.raw[edges] * width
        )
        # a loop leads back to the node itself, whose bounds the backups just settled
        excess[tree.edge_self.raw[edges]] = -np.inf
        best = int(np.argmax(excess))
        return int(edges[best]) if np.isfinite(excess[best]) else -1

    def trial(self) -> None:
        """Descend while the excess uncertainty is positive, then back up the path."""
        tree = self.tree
        gamma = self.sm.discount
        node = self.trial_root()
        self.refresh_lower(node)
        epsilon = self.improvement_factor * float(tree.upper.raw[node] - tree.lower.raw[node])
        path = [node]
        width = epsilon
        for _depth in range(MAX_DEPTH):
            if _depth:
                self.backup(node)
            if tree.upper.raw[node] - tree.lower.raw[node] <= width or self.out_of_time():
                break
            width /= gamma
            edge = self.select_edge(node, int(tree.upper_action.raw[node]), width)
            if edge < 0:
                break
            node = tree.child(node, edge)
            path.append(node)
        self.back_up_path(path)
