"""What PBVI and Perseus share: point backups over a fixed belief set, and the run frame.

Both keep only a lower bound (alpha vectors from the blind policies on); the history still
reports an upper bound at the initial belief, the fast-informed bound or, where beliefs stay
on few small faces, the tighter grid bound of :mod:`solver.bounds.face_grid`, so that ``lower <=
upper`` can be checked for every method.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> from solver.kernels.solver_model import SolverModel, sparse_belief
>>> run = PointBasedRun(tiger())
>>> alpha, action, value = point_backup(run.sm, run.gamma, *sparse_belief(run.sm.b0))
>>> int(action), bool(value >= run.value_at(run.sm.b0[None, :])[0])
(0, True)
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp

from compiler.ir.model import Model
from solver.bounds.alpha_set import AlphaSet
from solver.bounds.face_grid import FaceGrid
from solver.bounds.initial import blind_lower_bound, fast_informed_bound
from solver.kernels.jit import COMPILED_FROM
from solver.kernels.solver_model import SolverModel, Successors, sparse_belief
from solver.kernels.successors import compiled_successors
from solver.policy.alpha import AlphaVectorPolicy, BoundsHistory
from solver.progress import ProgressCallback, ProgressEvent


def point_backup(
    sm: SolverModel,
    gamma: AlphaSet,
    idx: np.ndarray,
    vals: np.ndarray,
    succ: Successors | None = None,
) -> tuple[np.ndarray, int, float]:
    """The Bellman backup of the alpha set at one sparse belief.

    ``succ`` may pass the belief's successors when the caller keeps them.

    Parameters
    ----------
    sm : SolverModel
    gamma : AlphaSet
        The current lower bound.
    idx, vals : numpy.ndarray
        The sparse belief.
    succ : Successors, optional

    Returns
    -------
    (numpy.ndarray, int, float)
        The new alpha vector, its action and its value at the belief (see the module
        example).
    """
    if succ is None:
        succ = sm.successors(idx, vals)
    child_value, child_best = gamma.best(succ.support, succ.joint)
    q_lower = succ.rewards + sm.discount * np.bincount(
        succ.actions, child_value, minlength=sm.num_actions
    )
    action = int(np.argmax(q_lower))
    here, best_here = gamma.best(idx, vals[:, None])
    alpha = sm.backup_from_children(
        action,
        gamma.vectors_t.view(),
        succ.actions,
        succ.observations,
        child_best,
        int(best_here[0]),
    )
    return alpha, action, float(alpha[idx] @ vals)


class SuccessorCache:
    """Successors of a fixed belief list, kept while they fit a float budget.

    Parameters
    ----------
    sm : SolverModel
    budget : int
        Floats of successor matrices kept (beyond that they are recomputed).
    """

    def __init__(self, sm: SolverModel, budget: int = 20_000_000):
        self.sm = sm
        self.budget = budget
        self._kept: dict[int, Successors] = {}

    def backup(self, gamma: AlphaSet, i: int, belief: np.ndarray) -> tuple[np.ndarray, int, float]:
        """:func:`point_backup` at ``belief``, the ``i``-th of the list."""
        idx, vals = sparse_belief(belief)
        succ = self._kept.get(i)
        if succ is None:
            succ = self.sm.successors(idx, vals)
            if succ.size <= self.budget:
                self._kept[i] = succ
                self.budget -= succ.size
        return point_backup(self.sm, gamma, idx, vals, succ)


def belief_matrix(beliefs: list[np.ndarray], num_states: int) -> sp.csr_matrix:
    """Stack dense beliefs as a CSR matrix ``(n, |S|)``.

    Examples
    --------
    >>> belief_matrix([np.array([1.0, 0.0]), np.array([0.5, 0.5])], 2).nnz
    3
    """
    return sp.csr_matrix(np.vstack(beliefs)) if beliefs else sp.csr_matrix((0, num_states))


class PointBasedRun:
    """Alpha set, history, timing and policy output of a point-based run.

    Parameters
    ----------
    model : Model
    seed : int
    progress : callable, optional
    face_grid : bool
        Report the grid bound as the upper bound where there is one.
    """

    method = "point-based"

    def __init__(
        self,
        model: Model,
        *,
        seed: int = 0,
        progress: ProgressCallback | None = None,
        face_grid: bool = True,
    ):
        self.sm = SolverModel(model)
        self.rng = np.random.default_rng(seed)
        self.progress = progress
        self.gamma = AlphaSet.of_vectors(blind_lower_bound(self.sm))
        if self.sm.num_states >= COMPILED_FROM:  # same children, bit for bit (tested)
            self.sm.use_compiled(compiled_successors())
        fib = fast_informed_bound(self.sm)
        self.upper = float((fib @ self.sm.b0).max())
        grid = FaceGrid.build(self.sm, fib) if face_grid else None
        if grid is not None:
            idx, vals = sparse_belief(self.sm.b0)
            self.upper = min(self.upper, float(grid.evaluate(idx, vals[:, None])[0]))
        self.history = BoundsHistory()
        self.backups = 0
        self.iterations = 0
        self.started = time.perf_counter()

    def value_at(self, beliefs: np.ndarray | sp.csr_matrix) -> np.ndarray:
        """``max_k alpha_k . b`` for every row."""
        return np.asarray(beliefs @ self.gamma.vectors_t.view()).max(axis=1)

    def lower(self) -> float:
        """Lower bound at the initial belief."""
        return float(self.value_at(self.sm.b0[None, :])[0])

    def elapsed(self) -> float:
        """Seconds since the run started."""
        return time.perf_counter() - self.started

    def record(self, beliefs: int) -> None:
        """Append ``(seconds, lower, upper)`` and report progress."""
        seconds, lower = self.elapsed(), self.lower()
        self.history.record(seconds, lower, self.upper)
        if self.progress is not None:
            self.progress(
                ProgressEvent(
                    seconds,
                    lower,
                    self.upper,
                    alphas=len(self.gamma),
                    beliefs=beliefs,
                    trials=self.iterations,
                    backups=self.backups,
                )
            )

    def replace_alphas(self, vectors: list[np.ndarray], actions: list[int]) -> None:
        """Make ``vectors`` (with ``actions``) the new alpha set."""
        new = AlphaSet(self.sm.num_states)
        for alpha, action in zip(vectors, actions, strict=True):
            new.add(alpha, action)
        self.gamma = new

    def policy(self, beliefs: int, *, interrupted: bool) -> AlphaVectorPolicy:
        """The alpha set as a policy with bounds, history and statistics."""
        seconds = self.elapsed()
        vectors, actions = self.gamma.policy_arrays()
        return AlphaVectorPolicy(
            vectors=vectors,
            actions=actions,
            lower=self.lower(),
            upper=self.upper,
            history=self.history,
            method=self.method,
            info={
                "backups": self.backups,
                "iterations": self.iterations,
                "alphas": len(self.gamma),
                "beliefs": beliefs,
                "seconds": seconds,
                "backups_per_second": self.backups / max(seconds, 1e-12),
                "interrupted": interrupted,
            },
        )
