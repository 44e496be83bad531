"""SARSOP: successive approximations of the reachable space under optimal policies.

Kurniawati, Hsu & Lee (2008), as implemented in AdaCompNUS/sarsop (solvers.md §1):

- trials target ``L_t = L(b0)``, ``U_t = L(b0) + epsilon`` with ``epsilon = 0.35 (U - L)`` at
  the root (SARSOP's default is 0.5; see :attr:`SARSOP.improvement_factor`) and propagate
  the targets down through the Bellman sum;
- *selective deep sampling*: a trial goes past the usual HSVI stopping point while the
  predicted value of the chosen child (from :class:`ValueBins`, a coarse learnt estimate of
  the optimal value over (initial upper bound, entropy)) says the target is still reachable;
- *pruning*: only nodes reachable under actions whose upper Q-value is not below the node's
  lower bound keep their alpha vectors alive (:meth:`SARSOP.live_nodes`), and pairs superseded
  at the same belief are dropped.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> policy = SARSOP(tiger()).run(timeout=10.0, target_gap=1e-3)
>>> abs(policy.lower - 19.3711) < 0.01 and policy.upper - policy.lower <= 1e-3
True
"""

from __future__ import annotations

import numpy as np

from solver.growing import GrowingArray
from solver.search.hsvi import HSVI, MAX_DEPTH


class ValueBins:
    """SARSOP's bins: mean lower bound of the nodes in cells of (first upper bound, entropy).

    Two grids (5x5 and 10x10) are kept; a prediction comes from the grid whose past
    predictions had the smaller squared error.

    Parameters
    ----------
    value_range : (float, float)
        Range of upper-bound values to grid.
    max_entropy : float
        ``log |S|``.

    Examples
    --------
    >>> bins = ValueBins((0.0, 10.0), np.log(4))
    >>> bins.update(0, first_upper=5.0, entropy=0.3, lower=2.0)
    >>> bins.predict(5.1, 0.31)
    2.0
    """

    SIZES = (5, 10)

    def __init__(self, value_range: tuple[float, float], max_entropy: float):
        self.low, high = value_range
        self.span = max(high - self.low, 1e-12)
        self.max_entropy = max(max_entropy, 1e-12)
        self.sums = [np.zeros((n, n)) for n in self.SIZES]
        self.counts = [np.zeros((n, n), dtype=np.int64) for n in self.SIZES]
        self.errors = np.zeros(len(self.SIZES))
        # per node: its cell in each grid (i * n + j, -1 before its first update) and the
        # lower bound it last added; arrays, not a dict of tuples (TagAvoid, 35,000 nodes
        # after 60 s: 14 MB of Python objects -> 0.5 MB)
        self._cell = [GrowingArray(np.int16) for _ in self.SIZES]
        self._previous = GrowingArray(np.float64)

    def _cells(self, first_upper: float, entropy: float) -> list[tuple[int, int]]:
        u = min(max((first_upper - self.low) / self.span, 0.0), 1.0)
        h = min(max(entropy / self.max_entropy, 0.0), 1.0)
        return [(min(int(u * n), n - 1), min(int(h * n), n - 1)) for n in self.SIZES]

    def predict(self, first_upper: float, entropy: float) -> float | None:
        """Estimated value of a belief with these features (None when its cells are empty)."""
        grid = int(np.argmin(self.errors))
        for g in (grid, 1 - grid):
            i, j = self._cells(first_upper, entropy)[g]
            if self.counts[g][i, j]:
                return float(self.sums[g][i, j] / self.counts[g][i, j])
        return None

    def update(self, node: int, *, first_upper: float, entropy: float, lower: float) -> None:
        """Record the node's latest lower bound (its cells are fixed at the first call)."""
        for store in self._cell:
            store.cover(node + 1, -1)
        self._previous.cover(node + 1, np.nan)
        member = self._cell[0].raw[node] >= 0
        if member:
            cells = [
                divmod(int(c.raw[node]), n) for c, n in zip(self._cell, self.SIZES, strict=True)
            ]
            previous = float(self._previous.raw[node])
        else:
            cells, previous = self._cells(first_upper, entropy), None
            for store, n, (i, j) in zip(self._cell, self.SIZES, cells, strict=True):
                store.raw[node] = i * n + j
        for g, (i, j) in enumerate(cells):
            if self.counts[g][i, j]:
                self.errors[g] += (self.sums[g][i, j] / self.counts[g][i, j] - lower) ** 2
            if previous is None:
                self.counts[g][i, j] += 1
                self.sums[g][i, j] += lower
            else:
                self.sums[g][i, j] += lower - previous
        self._previous.raw[node] = lower


def entropy(vals: np.ndarray) -> float:
    """Shannon entropy (nats) of a probability vector's non-zero entries.

    Examples
    --------
    >>> round(entropy(np.array([0.5, 0.5])), 4)
    0.6931
    """
    return float(-(vals * np.log(vals)).sum())


class SARSOP(HSVI):
    """HSVI's search with SARSOP's targets, selective deep sampling and reachability pruning."""

    method = "sarsop"
    #: SARSOP's default is 0.5. A narrower target sends trials deeper before they stop,
    #: which finds the lower bound's improving plans sooner (issue 16, item 2; same seed,
    #: backups until the lower bound at b0 is within 1% of SARSOP's 60 s bound): 4,330 -> 856
    #: on RockSample_5_5 (SARSOP: ~900), ~21,000 -> ~20,500 on 4x5x2.95, 7,687 -> 8,256 on
    #: Hallway, TagAvoid.pomdp within 1% after 3,978 backups where 0.5 was not in 8,116;
    #: 0.25 and 0.1 were as fast on RockSample_5_5 but slower on 4x5x2.95.
    improvement_factor = 0.35

    def __init__(self, *args, **kwargs):  # noqa: ANN002, ANN003
        super().__init__(*args, **kwargs)
        low = self.gamma.lowest()
        self.bins = ValueBins((low, float(self.upper.corners.max())), np.log(self.sm.num_states))
        self._first_upper = GrowingArray(np.float64)  # per node, NaN until first asked

    def _features(self, node: int, upper_guess: float) -> tuple[float, float]:
        store = self._first_upper
        store.cover(node + 1, np.nan)
        first = float(store.raw[node])
        if first != first:  # NaN: the node's first upper bound is this one
            first = store.raw[node] = upper_guess
        return first, entropy(self.tree.belief(node)[1])

    def _record_bins(self, node: int) -> None:
        tree = self.tree
        first, h = self._features(node, float(tree.upper.raw[node]))
        self.bins.update(node, first_upper=first, entropy=h, lower=float(tree.lower.raw[node]))

    def trial(self) -> None:
        """One SARSOP trial from the root with propagated targets."""
        tree = self.tree
        gamma = self.sm.discount
        root = self.trial_root()
        self.refresh_lower(root)
        lower0, upper0 = float(tree.lower.raw[root]), float(tree.upper.raw[root])
        epsilon = self.improvement_factor * (upper0 - lower0)
        target_low, target_high = lower0, lower0 + epsilon
        node, path, width = root, [root], epsilon
        for depth in range(MAX_DEPTH):
            if depth:
                self.backup(node)
                self._record_bins(node)
            low, high = float(tree.lower.raw[node]), float(tree.upper.raw[node])
            if high - low <= 0.5 * width or self.out_of_time():
                break
            action = int(tree.upper_action.raw[node])
            edge = self.select_edge(node, action, width / gamma)
            if edge < 0:
                break
            edges = self.action_edges(node, action)
            probability = float(tree.edge_probability.raw[edge])
            child_low = float(tree.edge_lower.raw[edge])
            child_high = float(tree.edge_upper.raw[edge])
            others_low = float(tree.edge_lower.raw[edges].sum()) - child_low
            others_high = float(tree.edge_upper.raw[edges].sum()) - child_high
            reward = float(tree.node_rewards(node)[action])
            child = tree.child(node, edge)
            first, h = self._features(child, child_high / probability)
            guess = self.bins.predict(first, h)
            predicted = child_high if guess is None else probability * guess
            predicted = min(max(predicted, child_low), child_high)
            q_high = reward + gamma * (others_high + child_high)
            if reward + gamma * (others_low + predicted) > target_low:
                pass  # the prediction says the target is still reachable: go deeper
            elif high - low <= width or q_high <= max(target_high, low + width):
                break
            target_low = ((target_low - reward) / gamma - others_low) / probability
            target_high = ((target_high - reward) / gamma - others_high) / probability
            width /= gamma
            node = child
            path.append(node)
        self.back_up_path(path)

    def witness_edges(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Edges under actions that may be optimal, ``Q_U(b, a) >= L(b)``, for many nodes.

        ``Q_U`` is the plain backup of the cached edge bounds (loops not closed): a looser
        bound that keeps at least the edges :meth:`BoundSearch.upper_q_values` would keep.
        """
        tree, sm = self.tree, self.sm
        edges, owner = tree.edge_table(nodes)
        actions = tree.edge_action.raw[edges]
        key = owner * sm.num_actions + actions
        rewards = tree.rewards.raw[
            tree.reward_start.raw[nodes][:, None] + np.arange(sm.num_actions)
        ].ravel()
        q_upper = rewards + sm.discount * np.bincount(
            key, tree.edge_upper.raw[edges], minlength=rewards.size
        )
        return edges, owner, q_upper[key] >= tree.lower.raw[nodes][owner]

    def live_nodes(self) -> np.ndarray:
        """Backed-up nodes reachable through actions with ``Q_U(b, a) >= L(b)``."""
        tree = self.tree
        seen = np.zeros(len(tree), dtype=bool)
        seen[self.roots] = True
        frontier = self.roots.copy()
        while frontier.size:
            frontier = frontier[
                (tree.edge_start.raw[frontier] >= 0) & (tree.visits.raw[frontier] > 0)
            ]
            found = []
            for block in tree.edge_blocks(frontier):
                edges, _, valid = self.witness_edges(block)
                children = tree.edge_child.raw[edges][valid]
                found.append(children[children >= 0])
            children = np.unique(np.concatenate(found)) if found else frontier[:0]
            frontier = children[~seen[children]]
            seen[frontier] = True
        return np.flatnonzero(seen & (tree.visits.view() > 0))
