"""Heuristic search in belief space with two bounds: the engine under HSVI and SARSOP.

:class:`BoundSearch` owns the lower bound (an :class:`~solver.bounds.alpha_set.AlphaSet`
started from the blind policies), the upper bound (a
:class:`~solver.bounds.sawtooth.SawtoothBound` started from the fast-informed bound) and the
:class:`~solver.search.belief_tree.BeliefTree`. It provides the two backups at a node
(solvers.md §2) and the anytime loop; subclasses decide where trials go
(:meth:`BoundSearch.trial`).

Backups are incremental: an edge's lower bound is refreshed by scanning only the alpha
vectors added since the node was last backed up, and its upper bound only the newer
belief-value pairs. Only one alpha is built per lower-bound backup, for the best action.

Why this module is long: :class:`BoundSearch` is one class whose backups, refreshes and
pruning share the same struct-of-arrays stores in the solver's hot loop; split across modules
they would pass those stores back and forth.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> search = BoundSearch(tiger())
>>> search.lower_root() <= 19.3711 <= search.upper_root()
True
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import scipy.sparse as sp

from compiler.ir.model import Model
from solver.bounds.face_grid import FaceGrid
from solver.bounds.initial import blind_lower_bound, fast_informed_bound
from solver.bounds.momdp_alpha_set import MomdpAlphaSet, alpha_set_for, observed_split
from solver.bounds.sawtooth import SawtoothBound
from solver.growing import ranges
from solver.kernels.jit import COMPILED_FROM
from solver.kernels.sawtooth import compiled_superfluous
from solver.kernels.solver_model import SolverModel, Successors
from solver.kernels.successors import compiled_successors
from solver.kernels.upper import compiled_upper_backup
from solver.policy.alpha import AlphaVectorPolicy, BoundsHistory
from solver.progress import ProgressCallback, ProgressEvent
from solver.search.belief_tree import BeliefTree
from solver.search.graph_sweep import sweep_upper
from solver.search.memory import memory_report

#: An alpha vector is kept only if it raises the node's bound by more than this.
IMPROVEMENT = 1e-12
#: Path nodes with this much mass on one state get that corner backed up too.
CORNER_MASS = 0.5
#: The upper bound is swept over the explored graph (:mod:`solver.search.graph_sweep`) once this
#: many backups were done since the last sweep, per backed-up node: a sweep costs a few
#: vectorised passes over every edge, so it is amortised over a tenth as many backups.
SWEEP_EVERY_PER_NODE = 0.1
#: ... and never more often than every this many backups.
SWEEP_EVERY_MIN = 50
#: Nodes whose lower bounds are refreshed together while pruning (bounds the dense block).
REFRESH_CHUNK = 512
#: ... and at most about this many floats in the block of vectors one chunk gathers (8 MB):
#: 512 nodes of RockSample_7_8 over a few thousand states with 3,000 vectors made a
#: 100-300 MB temporary at each alpha prune, and 32 MB blocks were still a part of TagAvoid's
#: peak (the products are as vectorised in smaller chunks).
REFRESH_BLOCK_FLOATS = 1_000_000
#: With ``kernels="auto"``, the compiled kernels are loaded once the search has used this many
#: CPU seconds without meeting its target: loading numba and the cached kernels costs 0.75 s
#: of CPU (0.8-2.6 s of wall clock on 2 busy cores) and 110 MB, more than RockSample_4_4's
#: search needs in numpy to come within 1% of its value, while a longer search runs 2-3
#: times more backups per second with them. Paying the load once the search has lost about
#: as much by running without them (the ski-rental rule: at half the compiled speed, after
#: twice the load's CPU) keeps short solves free of it and costs long ones at most about
#: twice the load. CPU time, not wall time: the decision then does not depend on what else
#: the machine runs.
KERNEL_SWITCH_CPU_SECONDS = 1.5
#: ... but already after this much CPU where the numpy path runs fewer than
#: :data:`SLOW_NUMPY_BACKUPS_PER_SECOND` backups per CPU second: there the kernels run 5-8
#: times faster (4x5x2.95: 568 backups/s in numpy, ~4,500 compiled) and pay their load back
#: within a second, while fast numpy paths (RockSample_4_4: ~2,500/s, solved in 0.6 CPU s)
#: finish before the switch. (The switch was at 0.75 CPU s for every model: RockSample_4_4's
#: solve is about that long, so one process in two loaded numba, 2.2 s instead of 1.4 s.)
SLOW_NUMPY_PROBE_SECONDS = 0.2
SLOW_NUMPY_BACKUPS_PER_SECOND = 1500.0
#: Models of at most this many states get their face grid (:mod:`solver.bounds.face_grid`)
#: before the clock starts: at most 1,500 points, milliseconds. Larger ones get it once the
#: search has used :data:`GRID_SWITCH_CPU_SECONDS` without meeting its target: the waiter's
#: grid (8,979 points on 34 faces) takes 2-3 s to build and lowers the upper bound (15.05
#: against 15.51 after 20 s) but not the time the lower bound needs (the waiter's is within
#: 1% of its value after 80 backups either way), so a short solve should not wait for it.
EAGER_GRID_STATES = 10
#: CPU seconds of search after which the face grid of a larger model is built (on the clock):
#: about what building the waiter's costs (the ski-rental rule again). On the waiter, with
#: the lower bound's 1% mark at 2.1 s without a grid, 5.3 s with it built before the clock.
GRID_SWITCH_CPU_SECONDS = 2.5
#: The ``kernels`` option of :class:`BoundSearch`.
KERNEL_MODES = ("auto", "numpy", "compiled")
#: Alpha pruning may refresh at most this many nodes per backup done so far. A work budget,
#: not a share of the clock, so that a run with a given seed is reproducible: which vectors
#: are pruned, and when, changes the search that follows (a timed budget made RockSample_5_5
#: need anywhere from 860 to 6,400 backups to come within 1% of its value).
PRUNING_REFRESHES_PER_BACKUP = 1.0


def _grown(size: int, last: int) -> bool:
    """SARSOP's trigger: a pool is pruned once it exceeds ``max(last + 10, 1.1 last)``."""
    return size > max(last + 10, 1.1 * last)


def _q_values(
    actions: np.ndarray,
    edge_upper: np.ndarray,
    loops: np.ndarray,
    probability: np.ndarray,
    rewards: np.ndarray,
    node_upper: float,
    discount: float,
) -> np.ndarray:
    """:meth:`BoundSearch.upper_q_values` from the node's edge arrays."""
    num_actions = rewards.size
    if not loops.any():
        return rewards + discount * np.bincount(actions, edge_upper, minlength=num_actions)
    leaving = ~loops
    onward = rewards + discount * np.bincount(
        actions[leaving], edge_upper[leaving], minlength=num_actions
    )
    back = np.bincount(actions[loops], probability[loops], minlength=num_actions)
    fixed_point = float((onward / (1.0 - discount * back)).max())
    here = min(fixed_point, node_upper, (edge_upper[loops] / probability[loops]).min())
    return onward + discount * back * here


class Timer:
    """Wall-clock shares of the solver phases (for ``policy.info``)."""

    def __init__(self) -> None:
        self.shares: dict[str, float] = {}

    def add(self, phase: str, seconds: float) -> None:
        """Add ``seconds`` to ``phase``."""
        self.shares[phase] = self.shares.get(phase, 0.0) + seconds


class BoundSearch:
    """Bounds, belief tree, backups and the anytime loop.

    Parameters
    ----------
    model : Model
    seed : int
        Seed of the solver's random generator (tie breaking, sampling).
    progress : callable, optional
        Receives a :class:`~solver.progress.ProgressEvent` after each trial.
    face_grid : bool
        Use the grid bound of :mod:`solver.bounds.face_grid` too, where the model's beliefs stay
        on few small faces (it is skipped otherwise): built before the clock on models of at
        most :data:`EAGER_GRID_STATES` states, after :data:`GRID_SWITCH_CPU_SECONDS` of search
        (on the clock) on larger ones.
    kernels : {"auto", "numpy", "compiled"}
        ``"numpy"`` never loads numba; ``"compiled"`` loads the kernels of
        :mod:`solver.kernels` before the clock starts (models of :data:`COMPILED_FROM` states
        and more); ``"auto"`` starts in numpy and loads them after
        :data:`KERNEL_SWITCH_CPU_SECONDS` of search (on the clock). Both paths give the same
        bounds (tested); only the compiled one prunes superfluous pairs.
    momdp : bool or None
        Keep the lower bound's vectors per value of the fully observed state variables
        (:mod:`solver.bounds.momdp_alpha_set`): None (default) whenever the model allows it,
        False never, True or ValueError.
    """

    method = "search"

    def __init__(
        self,
        model: Model,
        *,
        seed: int = 0,
        progress: ProgressCallback | None = None,
        face_grid: bool = True,
        kernels: str = "auto",
        momdp: bool | None = None,
    ):
        if kernels not in KERNEL_MODES:
            raise ValueError(f"kernels must be one of {KERNEL_MODES}, not {kernels!r}")
        started = time.perf_counter()
        self.model = model
        self.sm = SolverModel(model)
        self.rng = np.random.default_rng(seed)
        self.progress = progress
        self.timer = Timer()
        self.gamma = alpha_set_for(model, self.sm, blind_lower_bound(self.sm), momdp)
        self.fib = fast_informed_bound(self.sm)
        # what the negligible transitions left out of the predictions may be worth at most
        self.sm.lost_value_cap = min(self.sm.lost_value_cap, float(self.fib.max()))
        self.tree = BeliefTree(self.sm)
        # every pair is a node's belief: the pairs keep ranges of the tree's belief entries
        self.upper = SawtoothBound(
            corners=self.fib.max(axis=0),
            planes=self.fib,
            compiled=False,
            beliefs=(self.tree.indices, self.tree.values),
        )
        self._upper_kernel = None
        # the kernels are worth loading at all only on models of COMPILED_FROM states and more
        self._kernels_pending = kernels != "numpy" and self.sm.num_states >= COMPILED_FROM
        if kernels == "compiled":
            self.load_kernels()
        self.grid = None
        self._grid_pending = face_grid
        if face_grid and self.sm.num_states <= EAGER_GRID_STATES:
            self.build_grid()
        # the MOMDP set has tested the split already (unrevealed_observed: 0.1 s on 250k states)
        if isinstance(self.gamma, MomdpAlphaSet):
            self.split = self.gamma.layout
        else:
            self.split = observed_split(model) if model.observed_variables else None
        self.roots, self.root_weights = self._roots(*self.tree.model_beliefs_root())
        self.root = int(self.roots[0])
        self._roots_seen = np.zeros(self.roots.size, dtype=np.int64)
        self._root_first_states = self.tree.indices.raw[self.tree.ptr.raw[self.roots]].copy()
        self._roots_epoch = self.gamma.epoch
        self._last_root = self.root
        self._root_children: list[np.ndarray] | None = None
        self.backups = 0
        self.trials = 0
        self._pairs_after_prune = 0
        self._alphas_after_prune = len(self.gamma)
        self._pruning_refreshes = 0
        self._backups_at_sweep = 0
        self._pairs_tried = 0  # pairs with a smaller id were tried by pair pruning already
        self.history = BoundsHistory()
        self.timer.add("initial bounds", time.perf_counter() - started)
        self._clock_start = time.perf_counter()
        self._cpu_start = time.process_time()
        for root in self.roots.tolist():
            self.backup(root)

    def _roots(self, idx: np.ndarray, vals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The root nodes and their weights: one root, or one per observed value at ``b0``.

        Observed variables that every observation reveals are seen at the start too (as the
        simulator has it, and SARSOP for a POMDPX), so ``V(b0) = sum_x P(x) V(b0 | x)``: a
        root per value ``x`` the initial belief gives mass to, weighted by ``P(x)``, whether
        the vectors are kept split or flat.
        """
        if self.split is None:
            return np.array([self.tree.add_belief(idx, vals)]), np.ones(1)
        part = self.split.x[idx]
        roots, weights = [], []
        for x in np.unique(part):
            mine = part == x
            weight = float(vals[mine].sum())
            roots.append(self.tree.add_belief(idx[mine], vals[mine] / weight))
            weights.append(weight)
        return np.array(roots, dtype=np.int64), np.array(weights)

    def back_up_other_roots(self) -> None:
        """After a trial, the lower-bound backup of every root it did not start from.

        As SARSOP does (``backupLBonly`` at each root when a trial ends): a root's new vector
        is built from its children's current best vectors, which the trials keep improving,
        so every observed value at ``b0`` gains from every trial at the price of one lower
        backup per root.
        """
        if self.roots.size == 1:
            return
        tree, gamma = self.tree, self.gamma
        if self._root_children is None:  # a root's children never change
            self._root_children = [np.unique(tree.expand(r).support) for r in self.roots]
        for root, children in zip(self.roots.tolist(), self._root_children, strict=True):
            if root == self._last_root or tree.upper.raw[root] <= tree.lower.raw[root]:
                continue
            unchanged = tree.lower_epoch.raw[root] == gamma.epoch and (
                gamma.newest(children).max() < tree.lower_stamp.raw[root]
            )
            if not unchanged:  # else no child can have a new best vector: the same backup
                self.backup_lower(root)

    def trial_root(self) -> int:
        """The root a trial starts from: the next one with a gap, in turn (as SARSOP does).

        Taking the root of largest weighted gap instead (HSVI's rule) sent TagAvoid.pomdpx's
        trials to few of its 29 robot cells: 1% of SARSOP's bound after 11.7 s, not 9.8 s
        (flat), and not within 12 s (split) instead of 8.4 s.
        """
        if self.roots.size == 1:
            return self.root
        self.refresh_roots()
        tree = self.tree
        gaps = tree.upper.raw[self.roots] - tree.lower.raw[self.roots]
        k = (int(np.flatnonzero(self.roots == self._last_root)[0]) + 1) % self.roots.size
        order = np.roll(np.arange(self.roots.size), -k)
        open_ = order[gaps[order] > 0]
        self._last_root = int(self.roots[open_[0] if open_.size else k])
        return self._last_root

    def load_kernels(self) -> bool:
        """Switch to the compiled kernels (loading numba now); False where numba is missing.

        Loading numba and the cached kernels takes 0.7-1.2 s (compiling them, the first time
        after an install, about 8 s). Models below :data:`COMPILED_FROM` states keep the
        numpy versions. The switch can happen at any point of a search: both paths give the
        same bounds.
        """
        self._kernels_pending = False
        if self.sm.num_states < COMPILED_FROM:
            return False
        kernels = (compiled_upper_backup, compiled_successors, compiled_superfluous)
        if not all(kernel() is not None for kernel in kernels):
            return False
        self.upper.compiled = True
        self._upper_kernel = compiled_upper_backup()
        self.sm.use_compiled(compiled_successors())
        return True

    def build_grid(self) -> bool:
        """Build the face grid now and lower every evaluated edge's bound to it.

        Before the search has a tree this only builds it. Later, every expanded node's edges
        take the minimum of their bound and the grid's, and a sweep of the explored graph
        (:meth:`sweep`) carries the improvement up to the root. False where the model's
        beliefs do not stay on few small faces (no grid).
        """
        self._grid_pending = False
        self.grid = FaceGrid.build(self.sm, self.fib)
        if self.grid is None or len(self.tree) == 0:
            return self.grid is not None
        tree = self.tree
        for node in np.flatnonzero(tree.edge_start.view() >= 0).tolist():
            edges = tree.edges(node)
            if edges.stop == edges.start or tree.edge_upper_stamp.raw[edges.start] < 0:
                continue  # no edges, or not evaluated yet (the first visit will use the grid)
            succ = tree.successors(node)
            grid_bound = self.grid.evaluate(succ.support, succ.joint)
            np.minimum(tree.edge_upper.raw[edges], grid_bound, out=tree.edge_upper.raw[edges])
        self.sweep()
        return True

    # -- bounds at nodes ------------------------------------------------------------
    def lower_root(self) -> float:
        """Lower bound at the initial belief (refreshed with vectors added since its backup)."""
        self.refresh_roots()
        return float(self.root_weights @ self.tree.lower.raw[self.roots])

    def refresh_roots(self) -> None:
        """:meth:`refresh_lower` of every root (one batched refresh where there are many).

        With a root per observed value, the roots are refreshed after every trial (the
        history, the next trial's root) but backed up only when a trial starts there: their
        own stamps (``_roots_seen``) skip the roots no vector since their last refresh can
        score, as a vector on another slice cannot.
        """
        if self.roots.size == 1:
            self.refresh_lower(self.root)
            return
        tree, gamma, roots = self.tree, self.gamma, self.roots
        if self._roots_epoch != gamma.epoch:
            self._roots_seen[:] = 0
            self._roots_epoch = gamma.epoch
        current = tree.lower_epoch.raw[roots] == gamma.epoch
        seen = np.where(current, np.maximum(self._roots_seen, tree.lower_stamp.raw[roots]), -1)
        stale = seen <= gamma.newest(self._root_first_states)
        if stale.any():
            self.refresh_lower_many(roots[stale])
        self._roots_seen[:] = len(gamma)

    def upper_root(self) -> float:
        """Upper bound at the initial belief."""
        return float(self.root_weights @ self.tree.upper.raw[self.roots])

    def refresh_lower(self, node: int) -> None:
        """Bring the node's lower bound and best alpha up to date with the alpha set."""
        tree, gamma = self.tree, self.gamma
        if tree.lower_epoch.raw[node] != gamma.epoch:
            self._restart_lower(np.array([node]))
        start = int(tree.lower_stamp.raw[node])
        if start >= len(gamma):  # no vector at all since (the cheap test, every backup)
            return
        idx, vals = tree.belief(node)
        if start > gamma.newest(idx[:1])[0]:  # none on the node's slice
            return
        value, best = gamma.best(idx, vals[:, None], start)
        if value[0] > tree.lower.raw[node]:
            tree.lower.raw[node] = value[0]
            tree.best_alpha.raw[node] = best[0]

    def backup_lower(self, node: int) -> None:
        """Refresh the edges' lower bounds, then add the best action's alpha if it helps."""
        started = time.perf_counter()
        tree, gamma, sm = self.tree, self.gamma, self.sm
        succ = tree.expand(node)
        self.refresh_lower(node)
        edges = tree.edges(node)
        start = int(tree.lower_stamp.raw[node])
        edge_lower = tree.edge_lower.raw[edges]
        edge_best = tree.edge_best.raw[edges]
        value, best = gamma.best(succ.support, succ.joint, start)
        better = value > edge_lower
        edge_lower[better] = value[better]
        edge_best[better] = best[better]
        tree.lower_stamp.raw[node] = len(gamma)
        actions = tree.edge_action.raw[edges]
        q_lower = succ.rewards + sm.discount * np.bincount(
            actions, edge_lower, minlength=sm.num_actions
        )
        action = int(np.argmax(q_lower))
        if q_lower[action] > tree.lower.raw[node] + IMPROVEMENT:
            idx, vals = tree.belief(node)
            alpha = gamma.backup(
                sm,
                action,
                actions,
                tree.edge_observation.raw[edges],
                edge_best,
                int(tree.best_alpha.raw[node]),
                idx,
                vals,
            )
            new_value = gamma.value_at(alpha, idx, vals)
            if new_value > tree.lower.raw[node] + IMPROVEMENT:
                position = gamma.add(alpha, action, idx)
                tree.lower.raw[node] = new_value
                tree.best_alpha.raw[node] = position
        self.timer.add("lower backup", time.perf_counter() - started)

    def backup_upper(self, node: int) -> None:
        """Lazy upper-bound backup; stores ``(b, U(b))`` when the bound improved.

        Only the greedy action's edges are refreshed with the pairs added since their last
        refresh, repeated while the greedy action changes (as SARSOP does): the other
        actions' cached Q-values stay valid upper bounds because pairs only lower them.
        """
        started = time.perf_counter()
        tree = self.tree
        succ = tree.expand(node)
        edges = tree.edges(node)
        stamps = tree.edge_upper_stamp.raw[edges]
        if stamps.size and stamps[0] < 0:  # first visit: corner and plane terms of every edge
            first = self.upper.base(succ.support, succ.joint)
            if self.grid is not None:
                np.minimum(first, self.grid.evaluate(succ.support, succ.joint), out=first)
            tree.edge_upper.raw[edges] = first
            stamps[:] = 0
        if self._upper_kernel is not None:
            action, q_upper = self._refresh_compiled(node, succ)
        else:
            action, q_upper = self._refresh_python(node, succ)
        tree.upper_action.raw[node] = action
        if q_upper[action] < tree.upper.raw[node] - IMPROVEMENT:
            tree.upper.raw[node] = q_upper[action]
            idx, vals = tree.belief(node)
            tree.pair.raw[node] = self.upper.add(
                idx, vals, float(q_upper[action]), owner=node, at=tree.span(node)
            )
        self.timer.add("upper backup", time.perf_counter() - started)

    def _refresh_python(self, node: int, succ: Successors) -> tuple[int, np.ndarray]:
        """Refresh the greedy action's edges until it stays greedy; ``(action, Q_U)``.

        The numpy path scans the new pairs for every stale edge at once (one call: numpy's
        cost is per call, not per column), then replays the lazy loop with those values, so
        the bounds are those of the compiled kernel, which scans only what the loop asks.
        Scanning pairs older than an edge's stamp again changes nothing: its cached bound
        already holds their minimum.
        """
        tree = self.tree
        edges = tree.edges(node)
        actions = tree.edge_action.raw[edges]
        edge_upper = tree.edge_upper.raw[edges]
        stamps = tree.edge_upper_stamp.raw[edges]
        loops = tree.edge_self.raw[edges]
        probability = tree.edge_probability.raw[edges]
        rewards = tree.node_rewards(node)
        node_upper = float(tree.upper.raw[node])
        next_id = self.upper.next_id
        stale = stamps < next_id
        fresh = edge_upper.copy()
        if stale.any():
            fresh[stale], _ = self.upper.evaluate(
                succ.support, succ.joint[:, stale], int(stamps[stale].min()), edge_upper[stale]
            )
        q_upper = _q_values(
            actions, edge_upper, loops, probability, rewards, node_upper, self.sm.discount
        )
        # a node's edges are sorted by action (Successors' order): one range per action
        bounds = np.searchsorted(actions, np.arange(self.sm.num_actions + 1)).tolist()
        while True:
            action = int(np.argmax(q_upper))
            lo, hi = bounds[action], bounds[action + 1]
            if lo == hi or stamps[lo] >= next_id:
                break
            edge_upper[lo:hi] = fresh[lo:hi]
            stamps[lo:hi] = next_id
            q_upper = _q_values(
                actions, edge_upper, loops, probability, rewards, node_upper, self.sm.discount
            )
        return action, q_upper

    def _refresh_compiled(self, node: int, succ: Successors) -> tuple[int, np.ndarray]:
        """:meth:`_refresh_python` in one call of :mod:`solver.kernels.upper`."""
        tree, upper = self.tree, self.upper
        edges = tree.edges(node)
        q_upper = np.empty(self.sm.num_actions)
        action, examined = self._upper_kernel(
            tree.edge_action.raw[edges],
            tree.edge_upper.raw[edges],
            tree.edge_upper_stamp.raw[edges],
            tree.edge_self.raw[edges],
            tree.edge_probability.raw[edges],
            tree.node_rewards(node),
            float(tree.upper.raw[node]),
            self.sm.discount,
            succ.joint,
            succ.support,
            upper.corners,
            upper.position_scratch,
            upper.begin.view(),
            upper.end.view(),
            upper.indices.view(),
            upper.data.view(),
            upper.gain.view(),
            upper.ids.view(),
            upper.bucket_head,
            upper.bucket_next.view(),
            upper.next_id,
            q_upper,
        )
        upper.entries_scanned += examined
        return int(action), q_upper

    def upper_q_values(self, node: int) -> np.ndarray:
        """``Q_U(b, a)`` of every action from the cached edges, loops back to ``b`` solved.

        With ``c_a`` the reward plus the discounted bounds of the edges that leave ``b`` and
        ``p_a`` the probability of coming back, ``V*(b) <= u = max_a c_a / (1 - discount
        p_a)`` (the fixed point of ``u = max_a c_a + discount p_a u``), so the edges that come
        back are bounded by ``min(u, U(b))`` instead of needing one backup per turn around
        the loop: with ``p = 0.8`` and discount 0.9 the plain backup shrinks the loop's gap by
        only 28% per visit.
        """
        tree = self.tree
        edges = tree.edges(node)
        return _q_values(
            tree.edge_action.raw[edges],
            tree.edge_upper.raw[edges],
            tree.edge_self.raw[edges],
            tree.edge_probability.raw[edges],
            tree.node_rewards(node),
            float(tree.upper.raw[node]),
            self.sm.discount,
        )

    def backup(self, node: int) -> None:
        """Both backups at ``node`` (expanding it on first visit)."""
        if not self.tree.is_expanded(node):
            started = time.perf_counter()
            self.tree.expand(node)
            self.timer.add("expansion", time.perf_counter() - started)
        self.backup_lower(node)
        self.backup_upper(node)
        self.tree.visits.raw[node] += 1
        self.backups += 1

    def back_up_path(self, path: list[int]) -> None:
        """Back up a trial's path deepest first, then the corners it came close to.

        A corner belief ``e_s`` backed up gives the pair ``(e_s, U(e_s))``, which lowers the
        sawtooth of every belief with mass on ``s`` as a better corner value would. The
        fast-informed corners are loose where observations are noisy, and trials that reach
        peaked beliefs never reach the exact corner, so the corners of path nodes with at
        least :data:`CORNER_MASS` on one state are backed up too.
        """
        for visited in reversed(path):
            self.backup(visited)
        corners = set()
        for visited in path:
            idx, vals = self.tree.belief(visited)
            k = int(np.argmax(vals))
            if vals[k] >= CORNER_MASS and vals.size > 1:
                corners.add(int(idx[k]))
        for state in sorted(corners):
            corner = self.tree.add_belief(np.array([state], dtype=np.int64), np.ones(1))
            self.backup(corner)

    # -- edge quantities used by trials -----------------------------------------------
    def action_edges(self, node: int, action: int) -> np.ndarray:
        """Global indices of the node's edges under ``action``."""
        edges = self.tree.edges(node)
        mine = np.flatnonzero(self.tree.edge_action.raw[edges] == action)
        return mine + edges.start

    # -- the anytime loop -----------------------------------------------------------
    def trial(self) -> None:  # pragma: no cover - abstract
        """One exploration from the root; backs up what it visits."""
        raise NotImplementedError

    def live_nodes(self) -> np.ndarray:
        """Nodes whose best alpha vectors pruning must keep: every backed-up node."""
        return np.flatnonzero(self.tree.visits.view() > 0)

    def maintain(self) -> None:
        """Sweep the upper bound now and then; prune the pair and alpha pools when they grew."""
        started = time.perf_counter()
        nodes = int(np.count_nonzero(self.tree.visits.view()))
        due = max(SWEEP_EVERY_MIN, SWEEP_EVERY_PER_NODE * nodes)
        if self.backups - self._backups_at_sweep >= due:
            self.sweep()
        self.timer.add("graph sweep", time.perf_counter() - started)
        started = time.perf_counter()
        if _grown(len(self.upper), self._pairs_after_prune):
            self.prune_pairs()
            self._pairs_after_prune = len(self.upper)
        self.timer.add("pair pruning", time.perf_counter() - started)
        started = time.perf_counter()
        within_budget = self._pruning_refreshes <= PRUNING_REFRESHES_PER_BACKUP * self.backups
        if within_budget and _grown(len(self.gamma), self._alphas_after_prune):
            self.prune_alphas()
            self._alphas_after_prune = len(self.gamma)
        self.timer.add("alpha pruning", time.perf_counter() - started)

    def sweep(self) -> int:
        """Sweep the upper bound over the explored graph; store pairs where it fell.

        Returns the number of nodes whose bound fell.
        """
        tree = self.tree
        improved = sweep_upper(tree, self.sm.discount)
        for node in improved.tolist():
            idx, vals = tree.belief(node)
            value = float(tree.upper.raw[node])
            tree.pair.raw[node] = self.upper.add(idx, vals, value, owner=node, at=tree.span(node))
        self._backups_at_sweep = self.backups
        return improved.size

    def prune_pairs(self) -> int:
        """Drop pairs superseded at their node, then those the others already bound as tightly."""
        owners = self.upper.owner.view()
        newest = self.tree.pair.raw[owners] == self.upper.ids.view()
        keep = self.upper.superfluous(newest | (owners < 0), since=self._pairs_tried)
        self._pairs_tried = self.upper.next_id
        return self.upper.keep(keep)

    def witness_edges(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Edges of the expanded ``nodes`` whose children count as witnesses.

        Returns ``(edges, owner, mask)``: every edge of the nodes, the position in ``nodes``
        of the node owning it, and which of them count (here all of them).
        """
        edges, owner = self.tree.edge_table(nodes)
        return edges, owner, np.ones(edges.size, dtype=bool)

    def _restart_lower(self, nodes: np.ndarray) -> None:
        """Forget the lower bounds cached at ``nodes`` and their edges (pruning moved vectors)."""
        tree = self.tree
        tree.lower_epoch.raw[nodes] = self.gamma.epoch
        tree.lower_stamp.raw[nodes] = 0
        tree.lower.raw[nodes] = -np.inf
        tree.best_alpha.raw[nodes] = -1
        for block in tree.edge_blocks(nodes[tree.edge_start.raw[nodes] >= 0]):
            tree.edge_lower.raw[tree.edge_table(block)[0]] = -np.inf

    def refresh_lower_many(self, nodes: np.ndarray) -> None:
        """:meth:`refresh_lower` of many nodes, as a few sparse-times-dense products."""
        tree, gamma = self.tree, self.gamma
        self._restart_lower(nodes[tree.lower_epoch.raw[nodes] != gamma.epoch])
        first_states = tree.indices.raw[tree.ptr.raw[nodes]]
        todo = nodes[tree.lower_stamp.raw[nodes] <= gamma.newest(first_states)]
        lengths = tree.ptr.raw[todo + 1] - tree.ptr.raw[todo]
        # the mean support times |Gamma| bounds a chunk's block on average (the union of
        # the supports is at most the sum of their lengths)
        per_node = max(1, int(lengths.mean()) if lengths.size else 1) * max(1, len(gamma))
        size = max(1, min(REFRESH_CHUNK, REFRESH_BLOCK_FLOATS // per_node))
        for chunk in np.array_split(todo, max(1, -(-todo.size // size))):
            if chunk.size == 0:
                continue
            starts, ends = tree.ptr.raw[chunk], tree.ptr.raw[chunk + 1]
            lengths = ends - starts
            entries = ranges(starts, lengths)
            states, column = np.unique(tree.indices.raw[entries], return_inverse=True)
            beliefs = sp.csr_matrix(
                (tree.values.raw[entries], column, np.concatenate([[0], np.cumsum(lengths)])),
                shape=(chunk.size, states.size),
            )
            value, best = gamma.best_rows(beliefs, states)
            better = value > tree.lower.raw[chunk]
            tree.lower.raw[chunk[better]] = value[better]
            tree.best_alpha.raw[chunk[better]] = best[better]

    def prune_alphas(self) -> int:
        """Keep only alpha vectors that are the best at a live node or at a valid child of one.

        The children count because a backup builds its vector from the children's best
        vectors (SARSOP's witnesses are its child nodes too); a child's cached best is used
        only when it is current (its lower bound was computed in this pruning epoch).
        """
        tree = self.tree
        live = self.live_nodes()
        self._pruning_refreshes += live.size
        self.refresh_lower_many(live)
        keep = np.zeros(len(self.gamma), dtype=bool)
        for block in tree.edge_blocks(live[tree.edge_start.raw[live] >= 0]):
            edges, _, valid = self.witness_edges(block)
            current = valid & np.isfinite(tree.edge_lower.raw[edges])
            keep[tree.edge_best.raw[edges][current]] = True
        best = tree.best_alpha.raw[live]
        keep[best[best >= 0]] = True
        return self.gamma.keep(keep)

    def elapsed(self) -> float:
        """Seconds since the search started (after the initial bounds)."""
        return time.perf_counter() - self._clock_start

    def record(self, *, report: bool = True) -> None:
        """Append the root bounds to the history and (unless ``report`` is False) report them."""
        seconds = self.elapsed()
        lower, upper = self.lower_root(), self.upper_root()
        self.history.record(seconds, lower, upper)
        if report and self.progress is not None:
            self.progress(
                ProgressEvent(
                    seconds,
                    lower,
                    upper,
                    alphas=len(self.gamma),
                    beliefs=len(self.tree),
                    trials=self.trials,
                    backups=self.backups,
                )
            )

    def run(self, *, timeout: float, target_gap: float) -> AlphaVectorPolicy:
        """Run trials until the root gap is below ``target_gap`` or ``timeout`` seconds pass.

        Ctrl-C (KeyboardInterrupt) stops the run and returns the best policy so far.
        """
        self.deadline = self._clock_start + timeout
        self.record()
        interrupted = False
        try:
            while (
                self.upper_root() - self.lower_root() > target_gap
                and time.perf_counter() < self.deadline
            ):
                self.trial()
                self.trials += 1
                self.back_up_other_roots()
                self.maintain()
                self.record()
                cpu = time.process_time() - self._cpu_start
                slow = (
                    cpu >= SLOW_NUMPY_PROBE_SECONDS
                    and self.backups < SLOW_NUMPY_BACKUPS_PER_SECOND * cpu
                )
                if self._kernels_pending and (cpu >= KERNEL_SWITCH_CPU_SECONDS or slow):
                    started = time.perf_counter()
                    self.load_kernels()
                    self.timer.add("kernel loading", time.perf_counter() - started)
                if self._grid_pending and cpu >= GRID_SWITCH_CPU_SECONDS:
                    started = time.perf_counter()
                    self.build_grid()
                    self.timer.add("face grid", time.perf_counter() - started)
        except KeyboardInterrupt:
            interrupted = True
            self.record(report=False)
        return self.policy(interrupted=interrupted)

    def out_of_time(self) -> bool:
        """True once the deadline of :meth:`run` has passed."""
        return time.perf_counter() >= getattr(self, "deadline", float("inf"))

    def stats(self) -> dict[str, Any]:
        """JSON-ready statistics of the run."""
        total = max(self.elapsed(), 1e-12)
        nnz = np.diff(self.tree.ptr.view())
        return {
            "backups": self.backups,
            "trials": self.trials,
            "alphas": len(self.gamma),
            "pairs": len(self.upper),
            "beliefs": len(self.tree),
            "seconds": total,
            "backups_per_second": self.backups / total,
            "mean_belief_nnz": float(nnz.mean()) if nnz.size else 0.0,
            "alpha_entries_scanned_per_backup": self.gamma.entries_scanned / max(self.backups, 1),
            "pair_entries_scanned_per_backup": self.upper.entries_scanned / max(self.backups, 1),
            "time_shares": {k: v / total for k, v in sorted(self.timer.shares.items())},
            "face_grid": None if self.grid is None else self.grid.summary(),
            # what ran before the clock (initial bounds, face grid; kernels with
            # kernels="compiled"): benchmarks add it to the times read off the history
            "seconds_before_clock": self.timer.shares.get("initial bounds", 0.0),
            "memory_bytes": memory_report(self),
        }

    def policy(self, *, interrupted: bool = False) -> AlphaVectorPolicy:
        """The current lower bound as a policy, with bounds, history and statistics."""
        info = self.stats()
        info["interrupted"] = interrupted
        return AlphaVectorPolicy(
            **self.gamma.policy_fields(),
            lower=self.lower_root(),
            upper=self.upper_root(),
            history=self.history,
            method=self.method,
            info=info,
        )
