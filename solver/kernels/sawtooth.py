"""Compiled pruning of the sawtooth bound's pairs (numba), used by :class:`SawtoothBound`.

Why compiled: trying a pair against the others means walking, for each of its states, the
pairs listed under that state, and stopping at the first state a candidate lacks; numpy
would have to build the full (candidate entries x pairs) ratio matrix. (The sawtooth scan
itself is compiled inside the upper backup, :mod:`solver.kernels.upper`.)

Examples
--------
>>> kernel = compiled_superfluous()
>>> kernel is None or callable(kernel)
True
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache
from typing import Any

import numpy as np

from solver.kernels.jit import compile_kernel


def _superfluous(
    begin: np.ndarray,
    end: np.ndarray,
    indices: np.ndarray,
    data: np.ndarray,
    gain: np.ndarray,
    corners: np.ndarray,
    planes_t: np.ndarray,
    head: np.ndarray,
    following: np.ndarray,
    position: np.ndarray,
    keep: np.ndarray,
    tolerance: float,
    first: int,
) -> int:  # pragma: no cover - compiled
    """Clear ``keep`` for pairs ``first:`` the other kept pairs already bound as tightly.

    Pairs are tried oldest first, each against all pairs still kept (ZMDP's and SARSOP's
    ``prunePoints``): a pair stays only if its value is at least ``tolerance`` below the
    bound the others give at its own belief. Returns how many were dropped.
    """
    count = begin.size
    dropped = 0
    for p in range(first, count):
        if not keep[p]:
            continue
        lo, hi = begin[p], end[p]
        corner_value = 0.0
        for j in range(lo, hi):
            position[indices[j]] = j - lo
            corner_value += corners[indices[j]] * data[j]
        bound = corner_value
        if planes_t.shape[1] > 0:
            best_plane = -np.inf
            for k in range(planes_t.shape[1]):
                total = 0.0
                for j in range(lo, hi):
                    total += planes_t[indices[j], k] * data[j]
                best_plane = max(best_plane, total)
            bound = min(bound, best_plane)
        for j in range(lo, hi):
            q = head[indices[j]]
            while q >= 0:
                if q != p and keep[q] and gain[q] < 0.0:
                    phi = np.inf
                    for i in range(begin[q], end[q]):
                        row = position[indices[i]]
                        if row < 0:
                            phi = 0.0
                            break
                        phi = min(phi, data[lo + row] / data[i])
                    if phi > 0.0:
                        bound = min(bound, corner_value + phi * gain[q])
                q = following[q]
        for j in range(lo, hi):
            position[indices[j]] = -1
        if corner_value + gain[p] > bound - tolerance:
            keep[p] = False
            dropped += 1
    return dropped


@cache
def compiled_superfluous() -> Callable[..., Any] | None:
    """The numba-compiled pair pruning, or None when numba is not installed."""
    one_i, one_f = np.zeros(1, dtype=np.int64), np.ones(1)
    minus = np.full(1, -1, dtype=np.int64)
    return compile_kernel(
        _superfluous,
        *(one_i.copy(), np.ones(1, dtype=np.int64), one_i, one_f, -one_f, one_f),
        *(np.zeros((1, 0)), one_i, minus, minus.copy()),
        *(np.ones(1, dtype=np.bool_), 1e-10, 0),
    )
