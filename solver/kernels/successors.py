"""Compiled children of a belief (numba): :meth:`SolverModel.successors` in one call.

Why compiled: building a node's children with numpy takes three ``np.unique`` (sorts), two
row gathers and a dozen small array operations, about 0.25 ms per node, which was a fifth
of RockSample_5_5's solving time. The loop below walks the same rows once, in the same
order, so the sums are formed in the same order and the results are bit-identical (tested).

Examples
--------
>>> kernel = compiled_successors()
>>> kernel is None or callable(kernel)
True
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np

from solver.kernels.jit import compile_kernel


def _successors(
    t_indptr: np.ndarray,
    t_indices: np.ndarray,
    t_data: np.ndarray,
    o_indptr: np.ndarray,
    o_indices: np.ndarray,
    o_data: np.ndarray,
    idx: np.ndarray,
    vals: np.ndarray,
    num_states: int,
    num_observations: int,
    min_probability: float,
    predicted: np.ndarray,
    key_slot: np.ndarray,
    child_slot: np.ndarray,
    state_slot: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """``(support, joint, child ids a*|O|+o, probabilities)`` of the belief ``(idx, vals)``.

    ``predicted`` (``|A||S|`` zeros) and the ``*_slot`` arrays (-1) are scratch, restored
    before returning.
    """
    # predictions p_a(s') for every a*|S|+s' the belief reaches, summed in row order
    total = 0
    for i in range(idx.size):
        total += t_indptr[idx[i] + 1] - t_indptr[idx[i]]
    keys = np.empty(total, dtype=np.int64)
    n_keys = 0
    for i in range(idx.size):
        s = idx[i]
        for j in range(t_indptr[s], t_indptr[s + 1]):
            k = t_indices[j]
            if key_slot[k] < 0:
                key_slot[k] = n_keys
                keys[n_keys] = k
                n_keys += 1
            predicted[k] += t_data[j] * vals[i]
    keys = np.sort(keys[:n_keys])
    # entries (child, s', P(o|b,a) tau(s')) in key order, child sums in the same order
    n_entries = 0
    for k in keys:
        n_entries += o_indptr[k + 1] - o_indptr[k]
    entry_child = np.empty(n_entries, dtype=np.int64)
    entry_state = np.empty(n_entries, dtype=np.int64)
    entry_value = np.empty(n_entries)
    children = np.empty(n_entries, dtype=np.int64)
    sums = np.zeros(n_entries)
    n_children = 0
    e = 0
    for k in keys:
        action = k // num_states
        state = k - action * num_states
        weight = predicted[k]
        for j in range(o_indptr[k], o_indptr[k + 1]):
            child = action * num_observations + o_indices[j]
            value = o_data[j] * weight
            entry_child[e] = child
            entry_state[e] = state
            entry_value[e] = value
            e += 1
            if child_slot[child] < 0:
                child_slot[child] = n_children
                children[n_children] = child
                n_children += 1
            sums[child_slot[child]] += value
    for k in keys:
        predicted[k] = 0.0
        key_slot[k] = -1
    # children sorted by (a, o); those of probability above the threshold become columns
    order = np.sort(children[:n_children])
    kept = np.empty(n_children, dtype=np.int64)
    probability = np.empty(n_children)
    m = 0
    for child in order:
        p = sums[child_slot[child]]
        if p > min_probability:
            kept[m] = child
            probability[m] = p
            m += 1
    for i in range(n_children):
        child_slot[children[i]] = -1
    for c in range(m):
        child_slot[kept[c]] = c
    # support: the states of the kept entries, sorted
    states = np.empty(n_entries, dtype=np.int64)
    n_support = 0
    for i in range(n_entries):
        if child_slot[entry_child[i]] >= 0 and state_slot[entry_state[i]] < 0:
            state_slot[entry_state[i]] = 0
            states[n_support] = entry_state[i]
            n_support += 1
    support = np.sort(states[:n_support])
    for r in range(n_support):
        state_slot[support[r]] = r
    joint = np.zeros((n_support, m))
    for i in range(n_entries):
        column = child_slot[entry_child[i]]
        if column >= 0:
            joint[state_slot[entry_state[i]], column] = entry_value[i]
    for r in range(n_support):
        state_slot[support[r]] = -1
    for c in range(m):
        child_slot[kept[c]] = -1
    return support, joint, kept[:m].copy(), probability[:m].copy()


@cache
def compiled_successors() -> Callable[..., Any] | None:
    """The numba-compiled successor kernel, or None when numba is not installed."""
    ptr, one_i, one_f = np.array([0, 1], dtype=np.int64), np.zeros(1, dtype=np.int64), np.ones(1)
    minus = np.full(1, -1, dtype=np.int64)
    return compile_kernel(
        _successors,
        *(ptr, one_i, one_f, ptr, one_i, one_f, one_i, one_f, 1, 1, 1e-10),
        *(np.zeros(1), minus, minus.copy(), minus.copy()),
    )
