"""Compiled upper-bound backup at one node (numba): the lazy loop of ``backup_upper``.

Why compiled: with only the sawtooth scan compiled, the upper backup still cost ~0.4
ms per node on the waiter (44% of the solver's time), most of it Python around three small
scans per backup: the greedy action changes after its edges are refreshed, so the loop runs
again, each time building index maps, corner values and Q-values with small numpy calls.
Here the whole loop is one call, and each child column scans only the pairs listed under a
state it holds (the bucket lists of :class:`~solver.bounds.sawtooth.SawtoothBound`), a pair being
useful only if the column holds all of its states, instead of every pair added since the
edge was last refreshed.

The numbers are those of the Python path (``BoundSearch.backup_upper`` with
``compiled=False``); a test runs both on the same trials.

Examples
--------
>>> kernel = compiled_upper_backup()
>>> kernel is None or callable(kernel)
True
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np

from solver.kernels.jit import compile_kernel


def _upper_backup(
    actions: np.ndarray,
    edge_upper: np.ndarray,
    stamps: np.ndarray,
    loops: np.ndarray,
    probability: np.ndarray,
    rewards: np.ndarray,
    node_upper: float,
    discount: float,
    joint: np.ndarray,
    support: np.ndarray,
    corners: np.ndarray,
    position: np.ndarray,
    begin: np.ndarray,
    end: np.ndarray,
    indices: np.ndarray,
    data: np.ndarray,
    gain: np.ndarray,
    ids: np.ndarray,
    head: np.ndarray,
    following: np.ndarray,
    next_id: int,
    q: np.ndarray,
) -> tuple[int, int]:  # pragma: no cover - compiled
    """Refresh the greedy action's edges until it stays greedy; returns (action, entries).

    ``edge_upper`` and ``stamps`` are updated in place and ``q`` receives the Q-values.
    """
    n = support.size
    m = actions.size
    local = np.empty(n, dtype=np.int64)
    mine = np.empty(m, dtype=np.int64)
    num_actions = rewards.size
    back = np.empty(num_actions)
    examined = 0
    while True:
        # Q_U of every action, loops back to the node closed as BoundSearch.upper_q_values
        back[:] = 0.0
        q[:] = 0.0
        here = node_upper
        any_loop = False
        for e in range(m):
            if loops[e]:
                any_loop = True
                back[actions[e]] += probability[e]
                here = min(here, edge_upper[e] / probability[e])
            else:
                q[actions[e]] += edge_upper[e]
        fixed_point = -np.inf
        for a in range(num_actions):
            q[a] = rewards[a] + discount * q[a]
            if any_loop:
                fixed_point = max(fixed_point, q[a] / (1.0 - discount * back[a]))
        if any_loop:
            here = min(here, fixed_point)
            for a in range(num_actions):
                q[a] += discount * back[a] * here
        action = int(np.argmax(q))
        # refresh the greedy action's edges with the pairs added since they were refreshed
        count = 0
        for e in range(m):
            if actions[e] == action:
                mine[count] = e
                count += 1
        if count == 0:
            break
        since = stamps[mine[0]]
        if since == next_id:
            break
        for c in range(count):
            e = mine[c]
            # the column's own support: a pair can lower it only if it holds all its states
            held = 0
            corner_value = 0.0
            for k in range(n):
                x = joint[k, e]
                if x > 0.0:
                    position[support[k]] = k
                    local[held] = k
                    held += 1
                    corner_value += corners[support[k]] * x
            best = edge_upper[e]
            for h in range(held):
                p = head[support[local[h]]]
                while p >= 0 and ids[p] >= since:
                    g = gain[p]
                    if g < 0.0:
                        lo = begin[p]
                        hi = end[p]
                        examined += hi - lo
                        phi = np.inf
                        for j in range(lo, hi):
                            row = position[indices[j]]
                            if row < 0:
                                phi = 0.0
                                break
                            r = joint[row, e] / data[j]
                            if r < phi:
                                phi = r
                        if phi > 0.0:
                            v = corner_value + phi * g
                            if v < best:
                                best = v
                    p = following[p]
            edge_upper[e] = best
            for h in range(held):
                position[support[local[h]]] = -1
        for c in range(count):
            stamps[mine[c]] = next_id
    return action, examined


@cache
def compiled_upper_backup() -> Callable[..., Any] | None:
    """The numba-compiled upper backup, or None when numba is not installed."""
    one_i, one_f = np.zeros(1, dtype=np.int64), np.ones(1)
    minus = np.full(1, -1, dtype=np.int64)
    # the tree's edge actions and stamps are int32 (belief_tree.EDGE_INDEX)
    edge_i = np.zeros(1, dtype=np.int32)
    return compile_kernel(
        _upper_backup,
        *(edge_i, one_f.copy(), edge_i.copy(), np.zeros(1, dtype=np.bool_), one_f, one_f, 1.0, 0.5),
        *(np.ones((1, 1)), one_i, one_f, minus, one_i.copy(), np.ones(1, dtype=np.int64)),
        *(one_i, one_f),
        *(-one_f, one_i, one_i, minus.copy(), 1, np.zeros(1)),
    )
