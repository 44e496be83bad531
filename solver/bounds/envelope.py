"""Upper envelopes of alpha-vector sets: pruning to a minimal set, and sup-norm distances.

A set of alpha vectors ``W`` defines the convex value function ``V(b) = max_w w . b``. Two
exact ways decide which vectors of a candidate set ``F`` matter:

- **Lark's filter** (White 1991; Cassandra, Littman & Zhang 1997, section 3): a linear
  programme per candidate finds a belief where it beats the kept vectors by the largest margin
  (:func:`witness_lp`, scipy's HiGHS). Works in any dimension; one LP per candidate.
- **Envelope vertices** (for a few states): ``phi . b - V_W(b)`` is concave and piecewise
  linear, so its maximum over the simplex lies at a vertex of ``V_W``'s linear pieces. Qhull
  enumerates those vertices once (:func:`envelope_vertices`), and one matrix product then
  tests every candidate at once. Exact, and far cheaper than an LP per candidate while the
  envelope has few vertices.

The LP filter runs after an exact pointwise-dominance pass; both give the same set (tested),
and :func:`prune` picks one by the number of states.

Examples
--------
>>> import numpy as np
>>> v = np.array([[1.0, 0.0], [0.0, 1.0], [0.4, 0.4], [0.6, 0.6]])
>>> prune(v).tolist(), prune(v, method="lp").tolist()
([0, 1, 3], [0, 1, 3])
"""

from __future__ import annotations

from typing import Literal

import numpy as np

#: Up to this many states :func:`prune` uses envelope vertices; above, Lark's LP filter.
VERTEX_METHOD_MAX_STATES = 6

PruneMethod = Literal["auto", "vertices", "lp"]


def witness_lp(vector: np.ndarray, others: np.ndarray) -> tuple[float, np.ndarray]:
    """Find the belief where ``vector`` beats every row of ``others`` by the largest margin.

    Solves ``max_{b, d} d`` subject to ``b . (vector - other) >= d`` for every other,
    ``sum(b) = 1`` and ``b >= 0`` with HiGHS.

    Parameters
    ----------
    vector : numpy.ndarray, shape (|S|,)
    others : numpy.ndarray, shape (K, |S|), K >= 1

    Returns
    -------
    (float, numpy.ndarray)
        The margin ``d`` (positive when ``vector`` is strictly best somewhere) and the belief.

    Examples
    --------
    >>> import numpy as np
    >>> d, b = witness_lp(np.array([0.6, 0.6]), np.array([[1.0, 0.0], [0.0, 1.0]]))
    >>> round(d, 6), b.round(6).tolist()
    (0.1, [0.5, 0.5])
    """
    from scipy.optimize import linprog

    n_states = vector.shape[0]
    differences = vector[None, :] - others
    # variables (b_1..b_n, d); minimise -d subject to d - b.(vector - other) <= 0
    a_ub = np.hstack([-differences, np.ones((differences.shape[0], 1))])
    a_eq = np.append(np.ones(n_states), 0.0)[None, :]
    cost = np.zeros(n_states + 1)
    cost[-1] = -1.0
    result = linprog(
        cost,
        A_ub=a_ub,
        b_ub=np.zeros(differences.shape[0]),
        A_eq=a_eq,
        b_eq=[1.0],
        bounds=[(0.0, 1.0)] * n_states + [(None, None)],
        method="highs",
    )
    if result.status != 0:  # pragma: no cover - the LP is always feasible and bounded
        raise RuntimeError(f"witness LP failed: {result.message}")
    belief = np.clip(result.x[:n_states], 0.0, None)
    return float(result.x[-1]), belief / belief.sum()


def pointwise_undominated(vectors: np.ndarray) -> np.ndarray:
    """Indices of the rows that no other row dominates pointwise.

    Row ``i`` goes when some row ``j`` is ``>=`` it in every state and either differs from it
    or is an identical copy that comes first. The comparison is exact on purpose: with a
    tolerance, chains of near-equal rows could each be dropped for a neighbour that is itself
    dropped, losing value. Near-duplicates are left to the filters, which have a margin.

    Parameters
    ----------
    vectors : numpy.ndarray, shape (K, |S|)

    Returns
    -------
    numpy.ndarray of int
        Sorted indices of the kept rows.

    Examples
    --------
    >>> import numpy as np
    >>> v = np.array([[1.0, 0.0], [0.5, -1.0], [0.0, 1.0], [1.0, 0.0]])
    >>> pointwise_undominated(v).tolist()
    [0, 2]
    """
    count = vectors.shape[0]
    dominated = np.zeros(count, dtype=bool)
    # chunks keep the (chunk, K, |S|) comparison under about 10^7 booleans
    chunk = max(1, 10_000_000 // max(1, count * vectors.shape[1]))
    order = np.arange(count)
    for start in range(0, count, chunk):
        rows = vectors[start : start + chunk]
        covers = np.all(vectors[None, :, :] >= rows[:, None, :], axis=2)
        equal = np.all(vectors[None, :, :] == rows[:, None, :], axis=2)
        earlier = order[None, :] < order[start : start + chunk, None]
        dominated[start : start + chunk] = np.any(covers & (~equal | earlier), axis=1)
    return np.flatnonzero(~dominated)


def best_at(vectors: np.ndarray, belief: np.ndarray) -> int:
    """Row maximising ``vector . belief``; ties go to the lexicographically largest row.

    Of rows tied at a belief, the lexicographic maximum is one that belongs to the minimal
    set, which is what both filters rely on when they move "the best vector here" into it.

    Examples
    --------
    >>> import numpy as np
    >>> best_at(np.array([[0.0, 2.0], [1.0, 1.0], [2.0, 0.0]]), np.array([0.5, 0.5]))
    2
    """
    values = vectors @ belief
    top = values.max()
    tied = np.flatnonzero(values >= top - 1e-12 * max(1.0, abs(top)))
    if tied.size == 1:
        return int(tied[0])
    return int(tied[np.lexsort(vectors[tied].T[::-1])[-1]])


def envelope_vertices(vectors: np.ndarray) -> np.ndarray:
    """Beliefs at the vertices of the linear pieces of ``V(b) = max_k vectors[k] . b``.

    Qhull intersects the halfspaces ``t >= w . b`` with the simplex (in the coordinates
    ``b_1 .. b_{n-1}, t``) under a cap; the corners of the intersection project onto the
    vertices of the pieces (and the simplex corners). The vectors are rescaled to ``[0, 1]``
    first, which changes no maximiser and keeps Qhull well conditioned.

    Parameters
    ----------
    vectors : numpy.ndarray, shape (K, |S|), K >= 1

    Returns
    -------
    numpy.ndarray, shape (M, |S|)
        Beliefs (rows sum to one).

    Examples
    --------
    >>> import numpy as np
    >>> b = envelope_vertices(np.array([[1.0, 0.0], [0.0, 1.0]]))
    >>> sorted(b[:, 0].round(6).tolist())
    [0.0, 0.0, 0.5, 1.0, 1.0]
    """
    from scipy.spatial import HalfspaceIntersection

    count, n_states = vectors.shape
    if n_states == 1:
        return np.ones((1, 1))
    low, high = float(vectors.min()), float(vectors.max())
    scaled = (vectors - low) / (high - low) if high > low else np.zeros_like(vectors)
    cap = 2.0  # every scaled value is in [0, 1]
    # rows (a, c) of a . x + c <= 0 with x = (b_1 .. b_{n-1}, t) and b_0 = 1 - sum(b_i)
    envelope = np.hstack([scaled[:, 1:] - scaled[:, :1], -np.ones((count, 1)), scaled[:, :1]])
    nonnegative = np.hstack([-np.eye(n_states - 1), np.zeros((n_states - 1, 2))])
    total = np.concatenate([np.ones(n_states - 1), [0.0, -1.0]])[None, :]
    top = np.concatenate([np.zeros(n_states - 1), [1.0, -cap]])[None, :]
    halfspaces = np.vstack([envelope, nonnegative, total, top])
    centre = np.full(n_states, 1.0 / n_states)
    interior = np.append(centre[1:], (float(np.max(scaled @ centre)) + cap) / 2.0)
    corners = HalfspaceIntersection(halfspaces, interior).intersections[:, : n_states - 1]
    beliefs = np.hstack([1.0 - corners.sum(axis=1, keepdims=True), corners])
    beliefs = np.clip(beliefs, 0.0, None)
    return beliefs / beliefs.sum(axis=1, keepdims=True)


def _corner_seeds(vectors: np.ndarray) -> list[int]:
    """The best vector at each corner of the simplex (always in the minimal set)."""
    eye = np.eye(vectors.shape[1])
    return list(dict.fromkeys(best_at(vectors, corner) for corner in eye))


def _lark_filter(vectors: np.ndarray, tolerance: float) -> list[int]:
    kept = _corner_seeds(vectors)
    remaining = sorted(set(range(vectors.shape[0])) - set(kept))
    while remaining:
        margin, belief = witness_lp(vectors[remaining[0]], vectors[kept])
        if margin <= tolerance:
            remaining.pop(0)
            continue
        best = remaining[best_at(vectors[remaining], belief)]
        kept.append(best)
        remaining.remove(best)
    return kept


def _vertex_filter(vectors: np.ndarray, tolerance: float) -> list[int]:
    kept = _corner_seeds(vectors)
    while True:
        beliefs = envelope_vertices(vectors[kept])
        values = vectors @ beliefs.T
        gain = values - values[kept].max(axis=0)
        improvable = np.flatnonzero(gain.max(axis=0) > tolerance)
        if improvable.size == 0:
            return kept
        # the best candidate at a belief where some candidate beats the kept set is in the
        # minimal set; adding one per such vertex converges in a few rounds
        new = {best_at(vectors, beliefs[column]) for column in improvable}
        kept.extend(sorted(new - set(kept)))


def prune(vectors: np.ndarray, tolerance: float = 1e-9, method: PruneMethod = "auto") -> np.ndarray:
    """Indices of a minimal subset of ``vectors`` with the same upper envelope.

    Parameters
    ----------
    vectors : numpy.ndarray, shape (K, |S|)
    tolerance : float
        Margin a vector must win by somewhere to be kept; dropping one that wins by less
        lowers the envelope by less than ``tolerance``.
    method : {"auto", "vertices", "lp"}
        ``"vertices"`` (Qhull vertex enumeration) or ``"lp"`` (Lark's filter with one HiGHS
        LP per candidate); ``"auto"`` uses vertices up to :data:`VERTEX_METHOD_MAX_STATES`
        states.

    Returns
    -------
    numpy.ndarray of int
        Sorted indices into ``vectors``.

    Examples
    --------
    >>> import numpy as np
    >>> prune(np.array([[3.0, 0.0], [0.0, 3.0], [1.0, 1.0], [2.0, 2.0]])).tolist()
    [0, 1, 3]
    """
    vectors = np.asarray(vectors, dtype=np.float64)
    if vectors.shape[0] <= 1:
        return np.arange(vectors.shape[0])
    if method == "vertices" or (method == "auto" and vectors.shape[1] <= VERTEX_METHOD_MAX_STATES):
        from scipy.spatial import QhullError

        try:
            # one product per round tests every candidate; a pointwise pass (K^2) costs more
            return np.sort(np.array(_vertex_filter(vectors, tolerance), dtype=np.int64))
        except QhullError:
            if method == "vertices":
                raise
            # a degenerate envelope Qhull cannot handle: the LP filter is slower, not weaker
    candidates = pointwise_undominated(vectors)
    if candidates.size == 1:
        return candidates
    return np.sort(candidates[_lark_filter(vectors[candidates], tolerance)])


def sup_excess(upper: np.ndarray, lower: np.ndarray, method: PruneMethod = "auto") -> float:
    """``sup_b (max_i upper_i . b - max_j lower_j . b)`` over the belief simplex, exactly.

    Parameters
    ----------
    upper, lower : numpy.ndarray, shapes (K1, |S|) and (K2, |S|)
    method : {"auto", "vertices", "lp"}
        As in :func:`prune`: evaluate at the vertices of ``lower``'s envelope, or one witness
        LP per vector of ``upper``.

    Returns
    -------
    float

    Examples
    --------
    >>> import numpy as np
    >>> sup_excess(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([[0.5, 0.5]]))
    0.5
    """
    if method == "vertices" or (method == "auto" and lower.shape[1] <= VERTEX_METHOD_MAX_STATES):
        beliefs = envelope_vertices(lower)
        return float(np.max((upper @ beliefs.T).max(axis=0) - (lower @ beliefs.T).max(axis=0)))
    return max(witness_lp(vector, lower)[0] for vector in upper)


def sup_distance(first: np.ndarray, second: np.ndarray, method: PruneMethod = "auto") -> float:
    """``sup_b |V1(b) - V2(b)|`` of two value functions given by alpha vectors.

    Examples
    --------
    >>> import numpy as np
    >>> sup_distance(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([[0.5, 0.5]]))
    0.5
    """
    return max(sup_excess(first, second, method), sup_excess(second, first, method))
