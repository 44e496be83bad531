"""PBVI: point-based value iteration with belief-set expansion (Pineau, Gordon & Thrun 2003).

The belief set starts as ``{b0}``. Each iteration backs up every belief of the set once (a
vector kept only where it does not lose value, so the value at each belief, b0 included,
never decreases), then expands the set: from every belief, one successor is simulated per
action and the one farthest (L1) from the set is added, which roughly doubles the set.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> policy = PBVI(tiger()).run(timeout=5.0, target_gap=1e-3)
>>> bool(19.0 < policy.lower <= 19.3711 <= policy.upper)  # the grid bound: 19.37137
True
"""

from __future__ import annotations

import time

import numpy as np

from compiler.ir.model import Model
from solver.kernels.solver_model import sparse_belief
from solver.point_based.common import PointBasedRun, SuccessorCache, belief_matrix
from solver.policy.alpha import AlphaVectorPolicy
from solver.progress import ProgressCallback

#: A successor closer than this (L1) to the set is not added: it would cost a backup per
#: sweep for a value the set already pins down.
MIN_DISTANCE = 1e-4


class PBVI(PointBasedRun):
    """Full backups over a belief set that grows by stochastic simulation.

    Parameters
    ----------
    model : Model
    backups_per_expansion : int
        Sweeps over the set between two expansions.
    max_beliefs : int
        The set stops growing at this size.
    seed, progress, face_grid
        As for every solver.
    """

    method = "pbvi"

    def __init__(
        self,
        model: Model,
        *,
        backups_per_expansion: int = 3,
        max_beliefs: int = 4000,
        seed: int = 0,
        progress: ProgressCallback | None = None,
        face_grid: bool = True,
    ):
        super().__init__(model, seed=seed, progress=progress, face_grid=face_grid)
        self.sweeps = backups_per_expansion
        self.max_beliefs = max_beliefs
        self.beliefs = [self.sm.b0.copy()]
        self.cache = SuccessorCache(self.sm)  # beliefs are only appended: indices stay valid

    def sweep(self, deadline: float) -> bool:
        """Back up every belief once; False if the deadline cut the sweep short."""
        matrix = belief_matrix(self.beliefs, self.sm.num_states)
        old_values = self.value_at(matrix)
        scores = np.asarray(matrix @ self.gamma.vectors_t.view())
        old_best = scores.argmax(axis=1)
        vectors, actions = [], []
        for i, belief in enumerate(self.beliefs):
            if time.perf_counter() >= deadline:
                return False
            alpha, action, value = self.cache.backup(self.gamma, i, belief)
            self.backups += 1
            if value + 1e-12 < old_values[i]:
                k = int(old_best[i])
                alpha, action = (
                    self.gamma.vectors_t.view()[:, k].copy(),
                    int(self.gamma.actions.view()[k]),
                )
            vectors.append(alpha)
            actions.append(action)
        self.replace_alphas(vectors, actions)
        self.iterations += 1
        return True

    def expand(self, deadline: float = float("inf")) -> None:
        """Add, for each belief, its simulated successor farthest from the set (until deadline)."""
        sm, rng = self.sm, self.rng
        current = np.vstack(self.beliefs)
        added = []
        for belief in list(self.beliefs):
            full = len(self.beliefs) + len(added) >= self.max_beliefs
            if full or time.perf_counter() >= deadline:
                break
            candidates = []
            for action in range(sm.num_actions):
                state = rng.choice(sm.num_states, p=belief / belief.sum())
                row = sm.T[action].getrow(state)
                if row.nnz == 0:
                    continue
                nxt = int(rng.choice(row.indices, p=row.data / row.data.sum()))
                obs_row = sm.O[action].getrow(nxt)
                obs = int(rng.choice(obs_row.indices, p=obs_row.data / obs_row.data.sum()))
                idx, vals, probability = sm.successor_belief(*sparse_belief(belief), action, obs)
                if probability > 0.0:
                    child = np.zeros(sm.num_states)
                    child[idx] = vals
                    candidates.append(child)
            if not candidates:
                continue
            pool = np.vstack([current, *added]) if added else current
            distance = [np.abs(pool - c).sum(axis=1).min() for c in candidates]
            best = int(np.argmax(distance))
            if distance[best] > MIN_DISTANCE:
                added.append(candidates[best])
        self.beliefs.extend(added)

    def run(self, *, timeout: float, target_gap: float) -> AlphaVectorPolicy:
        """Alternate sweeps and expansions until ``timeout``, the gap closes, or converged."""
        deadline = self.started + timeout
        self.record(len(self.beliefs))
        interrupted = False
        try:
            while time.perf_counter() < deadline and self.upper - self.lower() > target_gap:
                for _ in range(self.sweeps):
                    if not self.sweep(deadline):
                        break
                    self.record(len(self.beliefs))
                if time.perf_counter() < deadline:
                    before = len(self.beliefs)
                    self.expand(deadline)
                    tolerance = target_gap * (1.0 - self.sm.discount)
                    if len(self.beliefs) == before and self.sweeps_converged(tolerance, deadline):
                        break
        except KeyboardInterrupt:
            interrupted = True
        return self.policy(len(self.beliefs), interrupted=interrupted)

    def sweeps_converged(self, tolerance: float, deadline: float = float("inf")) -> bool:
        """True when one more sweep raises no belief's value by ``tolerance`` or more.

        False when the deadline cuts that sweep short.

        With ``tolerance = target_gap (1 - discount)`` the values over the (final) set are
        within ``target_gap`` of the fixed point the sweeps converge to.
        """
        matrix = belief_matrix(self.beliefs, self.sm.num_states)
        before = self.value_at(matrix)
        if not self.sweep(deadline):
            return False
        return bool(np.max(self.value_at(matrix) - before) < tolerance)
