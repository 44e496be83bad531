"""Exact value iteration with incremental pruning, the test oracle for the point-based solvers.

One exact dynamic-programming backup of a set of alpha vectors ``V`` is

.. math::

    V' = \\operatorname{prune}\\Big(\\bigcup_a \\operatorname{prune}\\big(
          R_a \\oplus S_{a,1} \\oplus \\dots \\oplus S_{a,|O|}\\big)\\Big),
    \\qquad S_{a,o} = \\{\\gamma\\, T_a\\, \\mathrm{diag}(O_{a,\\cdot,o})\\, \\alpha
                       : \\alpha \\in V\\},

where the cross sums are pruned after each observation is added (*incremental pruning*,
Cassandra, Littman & Zhang, "Incremental Pruning: A Simple, Fast, Exact Method for Partially
Observable Markov Decision Processes", UAI 1997, section 4). Each ``prune`` removes pointwise
dominated vectors first and then keeps a vector only if some belief makes it beat the kept ones
by more than a tolerance: Lark's filter with one HiGHS linear programme per candidate, or, for a
few states, the same test at every vertex of the envelope at once (:mod:`solver.bounds.envelope`).

The number of vectors can grow exponentially with the horizon, so this is for tiny models
(a handful of states): it is what the point-based solvers are checked against.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> model = tiger()
>>> policy = exact_value_iteration(model, horizon=2)
>>> round(policy.value(model.b0), 4), model.actions.name(policy.action(model.b0))
(-1.95, 'listen')
"""

from __future__ import annotations

import time

import numpy as np
import scipy.sparse as sp

from compiler.errors import PomdpcError
from compiler.ir.model import Model
from solver.bounds.envelope import prune, sup_distance
from solver.policy.alpha import AlphaVectorPolicy, BoundsHistory

#: Largest number of numbers (vectors x states) one cross sum may hold before we give up.
MAX_CROSS_SUM_ENTRIES = 20_000_000


class ExactSolverLimit(PomdpcError):
    """Exact value iteration outgrew its limits (the model is too large for an exact solve)."""


# -- one backup --------------------------------------------------------------------------


def _cross_sum(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Every sum of one row of ``first`` and one row of ``second``."""
    entries = first.shape[0] * second.shape[0] * first.shape[1]
    if entries > MAX_CROSS_SUM_ENTRIES:
        raise ExactSolverLimit(
            f"a cross sum of {first.shape[0]} x {second.shape[0]} vectors is too large",
            hint="exact value iteration is for tiny models; use a point-based method",
        )
    return (first[:, None, :] + second[None, :, :]).reshape(-1, first.shape[1])


def _projections(model: Model, action: int, vectors: np.ndarray) -> list[np.ndarray]:
    """``S_{a,o}`` for every observation: ``gamma * T_a diag(O_{a,.,o}) alpha`` per vector."""
    transition = model.T[action]
    observation = model.O[action].tocsc()
    out = []
    for obs in range(model.num_observations):
        weights = observation[:, obs].toarray().ravel()
        if not weights.any():
            continue  # never observed after this action: contributes nothing
        reach = transition @ sp.diags(weights)
        out.append(model.discount * np.asarray(reach @ vectors.T).T)
    return out


def backup(
    model: Model, vectors: np.ndarray, tolerance: float = 1e-9
) -> tuple[np.ndarray, np.ndarray]:
    """One exact dynamic-programming backup with incremental pruning.

    Parameters
    ----------
    model : Model
    vectors : numpy.ndarray, shape (K, |S|)
        The current value function.
    tolerance : float
        Pruning margin (see :func:`prune`).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        The new vectors ``(K', |S|)`` and the action of each.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.examples import tiger
    >>> new, actions = backup(tiger(), np.zeros((1, 2)))  # horizon 1: the immediate rewards
    >>> new.tolist(), actions.tolist()
    ([[-1.0, -1.0], [-100.0, 10.0], [10.0, -100.0]], [0, 1, 2])
    """
    blocks, actions = [], []
    for action in range(model.num_actions):
        sets = [s[prune(s, tolerance)] for s in _projections(model, action, vectors)]
        total = sets[0] if sets else np.zeros((1, model.num_states))
        for projected in sets[1:]:
            total = _cross_sum(total, projected)
            total = total[prune(total, tolerance)]
        blocks.append(total + model.R[:, action][None, :])
        actions.append(np.full(total.shape[0], action, dtype=np.int64))
    union = np.vstack(blocks)
    union_actions = np.concatenate(actions)
    keep = prune(union, tolerance)
    return union[keep], union_actions[keep]


# -- value iteration ---------------------------------------------------------------------


def exact_value_iteration(
    model: Model,
    *,
    horizon: int | None = None,
    epsilon: float = 1e-3,
    max_vectors: int = 2_000,
    max_iterations: int = 10_000,
    tolerance: float | None = None,
) -> AlphaVectorPolicy:
    """Solve a tiny POMDP exactly by value iteration with incremental pruning.

    Parameters
    ----------
    model : Model
    horizon : int, optional
        Number of backups from ``V_0 = 0``: the optimal ``horizon``-step value. Without it,
        iterate until the value function is within ``epsilon`` of the optimal
        infinite-horizon one (needs ``discount < 1``).
    epsilon : float
        Target sup-norm distance to the optimal value function (infinite horizon). Iteration
        stops once ``(discount * r + tolerance) / (1 - discount) <= epsilon``, where
        ``r = sup_b |V_{n+1}(b) - V_n(b)|``: the classic bound on ``|V_{n+1} - V*|``, widened
        by what pruning may lose per backup.
    max_vectors : int
        Give up (:class:`ExactSolverLimit`) when a value function needs more vectors.
    max_iterations : int
        Give up when the infinite-horizon iteration has not converged after this many backups.
    tolerance : float, optional
        Pruning margin; defaults to ``1e-9`` times the reward scale ``max|R| / (1 - discount)``
        (each backup then loses less than that much value).

    Returns
    -------
    AlphaVectorPolicy
        ``method="exact"``; ``lower`` and ``upper`` bound the optimal value at ``b0`` (equal
        for a finite horizon); ``info`` has ``iterations``, ``residual`` (the last sup-norm
        change) and ``converged``.

    Raises
    ------
    ExactSolverLimit
        When the model is too large for exact value iteration or it did not converge.

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> model = tiger(discount=0.75)
    >>> policy = exact_value_iteration(model, epsilon=1e-4)
    >>> round(policy.value(model.b0), 3), policy.info["converged"]
    (1.933, True)
    """
    if horizon is None and not model.discount < 1.0:
        raise ExactSolverLimit(
            f"an infinite-horizon solve needs a discount below 1 (this model has {model.discount})",
            hint="pass horizon=... for a finite-horizon value",
        )
    scale = max(1.0, float(np.abs(model.R).max()) / max(1e-12, 1.0 - min(model.discount, 0.999)))
    prune_tolerance = 1e-9 * scale if tolerance is None else tolerance
    if horizon is None and epsilon <= prune_tolerance / (1.0 - model.discount):
        raise ExactSolverLimit(
            f"epsilon={epsilon:g} is below what pruning with tolerance={prune_tolerance:g} "
            "can guarantee",
            hint=f"use epsilon > {prune_tolerance / (1.0 - model.discount):.3g} or a smaller "
            "tolerance",
        )

    vectors = np.zeros((1, model.num_states))
    actions = np.zeros(1, dtype=np.int64)
    history = BoundsHistory()
    lower, upper = -np.inf, np.inf
    residual = np.inf
    start = time.perf_counter()
    iterations = horizon if horizon is not None else max_iterations
    converged = False
    iteration = 0
    for iteration in range(1, iterations + 1):
        new_vectors, new_actions = backup(model, vectors, prune_tolerance)
        if new_vectors.shape[0] > max_vectors:
            raise ExactSolverLimit(
                f"exact value iteration needs {new_vectors.shape[0]} alpha vectors after "
                f"{iteration} backups (max_vectors={max_vectors})",
                hint="raise max_vectors, give a horizon, or use a point-based method",
            )
        if horizon is None:
            residual = sup_distance(new_vectors, vectors)
        vectors, actions = new_vectors, new_actions
        value = float(np.max(vectors @ model.b0))
        error = 0.0
        if horizon is None:
            error = (model.discount * residual + prune_tolerance) / (1.0 - model.discount)
        lower, upper = max(lower, value - error), min(upper, value + error)
        history.record(time.perf_counter() - start, lower, upper)
        if horizon is None and error <= epsilon:
            converged = True
            break
    if horizon is None and not converged:
        raise ExactSolverLimit(
            f"exact value iteration did not converge in {max_iterations} backups "
            f"(last change {residual:.3g})",
            hint="raise max_iterations or epsilon",
        )
    return AlphaVectorPolicy(
        vectors=vectors,
        actions=actions,
        lower=lower,
        upper=upper,
        history=history,
        method="exact",
        info={
            "iterations": iteration,
            "residual": float(residual) if horizon is None else None,
            "converged": converged if horizon is None else True,
            "horizon": horizon,
        },
    )
