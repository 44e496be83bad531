"""Perseus: randomised point-based value iteration (Spaan & Vlassis 2005).

A belief set ``B`` is gathered once by random walks from the initial belief. Each stage backs
up randomly chosen beliefs of ``B`` that the new value function does not yet improve, until
every belief in ``B`` is at least as good as before, so the value at every ``b`` in ``B``
(the initial belief included) never decreases.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> policy = Perseus(tiger(), num_beliefs=200).run(timeout=5.0, target_gap=1e-3)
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

#: The run stops after this many stages in a row raise no belief's value by
#: ``target_gap (1 - discount)`` (each stage picks other beliefs, so one is not enough).
IDLE_STAGES = 10
#: Belief collection stops after this many walks in a row found no new belief.
IDLE_WALKS = 10


def random_beliefs(run: PointBasedRun, count: int, horizon: int) -> list[np.ndarray]:
    """Up to ``count`` distinct beliefs from random-action walks of ``horizon`` steps from b0.

    The walk samples the observation from ``P(o | b, a)`` directly (no hidden state); it
    stops after ``5 * count`` steps, or once :data:`IDLE_WALKS` walks in a row found nothing
    new, so models with few reachable beliefs give a small set quickly.

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> run = PointBasedRun(tiger())
    >>> beliefs = random_beliefs(run, 5, horizon=10)
    >>> len(beliefs), beliefs[0].tolist()
    (5, [0.5, 0.5])
    """
    sm, rng = run.sm, run.rng
    beliefs = [sm.b0.copy()]
    seen = {np.round(sm.b0, 9).tobytes()}
    root = sparse_belief(sm.b0)
    idx, vals = root
    last_new = 0
    for step in range(5 * count):
        if len(beliefs) >= count or step - last_new > IDLE_WALKS * horizon:
            break
        if step % horizon == 0:
            idx, vals = root
        succ = sm.successors(idx, vals)
        action = int(rng.integers(sm.num_actions))
        mine = np.flatnonzero(succ.actions == action)
        if mine.size == 0:
            idx, vals = root
            continue
        weights = succ.probabilities[mine]
        k = int(rng.choice(mine, p=weights / weights.sum()))
        idx, vals = succ.child_belief(k)
        belief = np.zeros(sm.num_states)
        belief[idx] = vals
        key = np.round(belief, 9).tobytes()
        if key not in seen:
            seen.add(key)
            beliefs.append(belief)
            last_new = step
    return beliefs


class Perseus(PointBasedRun):
    """Randomised backups over a fixed random belief set.

    Parameters
    ----------
    model : Model
    num_beliefs : int
        Size of the belief set.
    horizon : int
        Length of each random walk.
    seed, progress, face_grid
        As for every solver.
    """

    method = "perseus"

    def __init__(
        self,
        model: Model,
        *,
        num_beliefs: int = 1000,
        horizon: int = 30,
        seed: int = 0,
        progress: ProgressCallback | None = None,
        face_grid: bool = True,
    ):
        super().__init__(model, seed=seed, progress=progress, face_grid=face_grid)
        self.beliefs = random_beliefs(self, num_beliefs, horizon)
        self.matrix = belief_matrix(self.beliefs, self.sm.num_states)
        self.cache = SuccessorCache(self.sm)

    def stage(self, deadline: float) -> float:
        """One Perseus stage; returns the largest value gain over the belief set."""
        old_values = self.value_at(self.matrix)
        old_best = np.asarray(self.matrix @ self.gamma.vectors_t.view()).argmax(axis=1)
        old_vectors = self.gamma.vectors_t.view()
        old_actions = self.gamma.actions.view()
        vectors: list[np.ndarray] = []
        actions: list[int] = []
        new_values = np.full(len(self.beliefs), -np.inf)
        pending = np.arange(len(self.beliefs))
        while pending.size and time.perf_counter() < deadline:
            i = int(self.rng.choice(pending))
            alpha, action, value = self.cache.backup(self.gamma, i, self.beliefs[i])
            self.backups += 1
            if value < old_values[i]:
                alpha, action = old_vectors[:, old_best[i]].copy(), int(old_actions[old_best[i]])
            vectors.append(alpha)
            actions.append(action)
            new_values = np.maximum(new_values, self.matrix @ alpha)
            pending = np.flatnonzero(new_values < old_values)
        if pending.size:  # out of time: keep the old vectors the stage has not replaced yet
            for i in np.unique(old_best[pending]):
                vectors.append(old_vectors[:, i].copy())
                actions.append(int(old_actions[i]))
        self.replace_alphas(vectors, actions)
        self.iterations += 1
        return float(np.max(self.value_at(self.matrix) - old_values))

    def run(self, *, timeout: float, target_gap: float) -> AlphaVectorPolicy:
        """Run stages until converged, the gap is closed, or ``timeout`` seconds pass."""
        deadline = self.started + timeout
        self.record(len(self.beliefs))
        interrupted = False
        idle = 0
        tolerance = target_gap * (1.0 - self.sm.discount)
        try:
            while time.perf_counter() < deadline and self.upper - self.lower() > target_gap:
                gain = self.stage(deadline)
                self.record(len(self.beliefs))
                idle = idle + 1 if gain < tolerance else 0
                if idle >= IDLE_STAGES:
                    break
        except KeyboardInterrupt:
            interrupted = True
        return self.policy(len(self.beliefs), interrupted=interrupted)
