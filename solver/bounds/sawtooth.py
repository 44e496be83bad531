"""The upper bound: sawtooth interpolation over belief-value pairs (solvers.md §3).

``U(x) = min(c.x, F(x), min_i [c.x + phi_i(x) (v_i - c.b_i)])`` with corner values ``c``,
``F(x) = max_a f_a . x`` the fast-informed planes and ``phi_i(x) = min_{s in supp(b_i)}
x(s) / b_i(s)``. Every term is homogeneous in ``x``, so the bound of an *unnormalised* child
column ``P(o) tau`` is ``P(o) U(tau)``: backups never divide.

A pair's belief is a range ``begin:end`` of two entry arrays: the bound's own, or, in the
search, the belief tree's (``beliefs=``), as every pair there is a node's belief: the pairs
then hold no copy of them (TagAvoid after 60 s: 17.8 MB of pair beliefs).

Pairs get monotonically increasing ids and each query scans only the pairs added since its
caller's last scan (a cache the C++ keeps for alpha vectors but not for pairs): every stored
pair is a valid bound forever, so cached minima stay sound and only shrink. Pruning removes
pairs from storage without touching ids.

Examples
--------
>>> import numpy as np
>>> ub = SawtoothBound(corners=np.array([10.0, 10.0]), planes=None)
>>> ub.add(np.array([0, 1]), np.array([0.5, 0.5]), 4.0)
0
>>> x = np.array([[0.5], [0.5]])
>>> values, stamp = ub.evaluate(np.array([0, 1]), x)
>>> values.tolist(), stamp
([4.0], 1)
"""

from __future__ import annotations

import numpy as np

from solver.growing import GrowingArray, ranges
from solver.kernels.sawtooth import compiled_superfluous

#: A pair is kept only if it is at least this much below what the other pairs give.
PRUNE_TOLERANCE = 1e-10


class SawtoothBound:
    """Belief-value pairs with corner values; queries over batches of unnormalised beliefs.

    Parameters
    ----------
    corners : numpy.ndarray, shape (|S|,)
        Upper bounds on the value of each state (the corners of the simplex).
    planes : numpy.ndarray, shape (k, |S|), optional
        Upper-bound planes (fast-informed bound); ``max_k plane . x`` joins the minimum.
    compiled : bool
        Prune superfluous pairs with the numba kernel of :mod:`solver.kernels.sawtooth`
        (:meth:`superfluous`); without it only superseded pairs are dropped.
    beliefs : (GrowingArray, GrowingArray), optional
        The states and probabilities (int64, float64) that hold the beliefs of the pairs,
        owned by someone else (the belief tree), who only ever appends to them: :meth:`add`
        then takes the pair's range in them (``at``) instead of copying the belief.
    """

    def __init__(
        self,
        corners: np.ndarray,
        planes: np.ndarray | None,
        *,
        compiled: bool = True,
        beliefs: tuple[GrowingArray, GrowingArray] | None = None,
    ):
        self.corners = np.asarray(corners, dtype=np.float64)
        self.planes_t = None if planes is None else np.ascontiguousarray(planes.T)
        self.position_scratch = np.full(self.corners.size, -1, dtype=np.int64)
        self.compiled = compiled
        self.shared = beliefs is not None
        if beliefs is None:
            beliefs = (GrowingArray(np.int64), GrowingArray(np.float64))
        self.indices, self.data = beliefs
        self.begin = GrowingArray(np.int64)  # the pair's belief: indices[begin:end]
        self.end = GrowingArray(np.int64)
        self.gain = GrowingArray(np.float64)  # v_i - c.b_i (<= 0 for useful pairs)
        self.ids = GrowingArray(np.int64)
        self.owner = GrowingArray(np.int64)  # belief-tree node of the pair, or -1
        # pairs listed by their first (smallest) state, newest first: a pair can lower a
        # belief's bound only if the belief holds all of the pair's states, so a query need
        # only walk the lists of the states it holds
        self.bucket_head = np.full(self.corners.size, -1, dtype=np.int64)
        self.bucket_next = GrowingArray(np.int64)
        self.next_id = 0
        self.entries_scanned = 0

    def __len__(self) -> int:
        return len(self.ids)

    # -- building -------------------------------------------------------------------
    def add(
        self,
        idx: np.ndarray,
        vals: np.ndarray,
        value: float,
        owner: int = -1,
        at: tuple[int, int] | None = None,
    ) -> int:
        """Store the pair ``(b, value)`` for the sparse belief ``(idx, vals)``; returns its id.

        With shared ``beliefs``, ``at`` is the range ``(begin, end)`` of ``(idx, vals)`` in
        them, and nothing is copied.
        """
        if self.shared:
            if at is None:
                raise ValueError("a bound over shared beliefs needs the pair's range (at=)")
            begin, end = at
        else:
            begin = len(self.indices)
            self.indices.extend(idx)
            self.data.extend(vals)
            end = len(self.indices)
        self.begin.append(begin)
        self.end.append(end)
        self.gain.append(value - float(self.corners[idx] @ vals))
        self.ids.append(self.next_id)
        self.owner.append(owner)
        first = int(idx[0])
        self.bucket_next.append(self.bucket_head[first])
        self.bucket_head[first] = len(self.ids) - 1
        self.next_id += 1
        return self.next_id - 1

    def base(self, support: np.ndarray, columns: np.ndarray) -> np.ndarray:
        """``min(c.x, F(x))`` for every column ``x`` over ``support``."""
        value = self.corners[support] @ columns
        if self.planes_t is not None:
            value = np.minimum(value, (self.planes_t[support].T @ columns).max(axis=0))
        return value

    # -- queries --------------------------------------------------------------------
    def evaluate(
        self,
        support: np.ndarray,
        columns: np.ndarray,
        since: int = 0,
        previous: np.ndarray | None = None,
    ) -> tuple[np.ndarray, int]:
        """Upper bounds of the columns, scanning pairs with id ``>= since``.

        Parameters
        ----------
        support : numpy.ndarray of int64, shape (n,)
            Sorted states the columns live on.
        columns : numpy.ndarray, shape (n, m)
            Unnormalised beliefs.
        since : int
            Id of the first pair not yet folded into ``previous``.
        previous : numpy.ndarray, shape (m,), optional
            Bounds from an earlier call (``since > 0``); without it the corner and plane terms
            are computed.

        Returns
        -------
        (numpy.ndarray, int)
            The bounds and the stamp to pass as ``since`` next time.
        """
        values = self.base(support, columns) if previous is None else previous.copy()
        ids = self.ids.view()
        first = int(np.searchsorted(ids, since))
        count = ids.size
        if first >= count:
            return values, self.next_id
        self._scan(support, columns, first, count, values)
        return values, self.next_id

    def entries(self, first: int = 0, count: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Positions in ``indices``/``data`` of pairs ``first:count``'s entries, and lengths.

        Examples
        --------
        >>> ub = SawtoothBound(corners=np.array([10.0, 10.0]), planes=None)
        >>> ub.add(np.array([1]), np.array([1.0]), 4.0)
        0
        >>> ub.add(np.array([0, 1]), np.ones(2) / 2, 6.0)
        1
        >>> [a.tolist() for a in ub.entries()]
        [[0, 1, 2], [1, 2]]
        """
        begin = self.begin.view()[first:count]
        lengths = self.end.view()[first:count] - begin
        return ranges(begin, lengths), lengths

    def _scan(self, support, columns, first, count, values) -> None:  # noqa: ANN001
        entries, lengths = self.entries(first, count)
        position = self.position_scratch
        position[support] = np.arange(support.size)
        try:
            local = position[self.indices.raw[entries]]
        finally:
            position[support] = -1
        starts = np.cumsum(lengths) - lengths
        inside = np.minimum.reduceat(local, starts) >= 0
        self.entries_scanned += entries.size
        if inside.any():
            entry_mask = np.repeat(inside, lengths)
            fitted_lengths = lengths[inside]
            ratios = columns[local[entry_mask]] / self.data.raw[entries[entry_mask]][:, None]
            fitted_starts = np.cumsum(fitted_lengths) - fitted_lengths
            phi = np.minimum.reduceat(ratios, fitted_starts, axis=0)
            correction = (phi * self.gain.view()[first:count][inside][:, None]).min(axis=0)
            corner_value = self.corners[support] @ columns
            np.minimum(values, corner_value + correction, out=values)

    # -- pruning --------------------------------------------------------------------
    def superfluous(
        self, keep: np.ndarray, since: int = 0, tolerance: float = PRUNE_TOLERANCE
    ) -> np.ndarray:
        """Clear ``keep`` where a pair is no tighter at its own belief than the others kept.

        As SARSOP (after ZMDP) does, pairs are tried oldest first against all pairs still
        kept; about half the pairs of the waiter go. Only pairs of id ``since`` or later are
        tried (SARSOP tries all each time, a cost quadratic in the pairs of one face).
        Dropping a pair only loosens the bound, so it stays sound. Runs only with the
        compiled kernels (models of 20 states and more); otherwise ``keep`` is returned
        unchanged.

        Examples
        --------
        >>> ub = SawtoothBound(corners=np.array([10.0, 10.0]), planes=None)
        >>> ub.add(np.array([0, 1]), np.array([0.5, 0.5]), 4.0)
        0
        >>> ub.add(np.array([0, 1]), np.array([0.5, 0.5]), 6.0)  # looser at the same belief
        1
        >>> ub.superfluous(np.ones(2, dtype=bool)).tolist() in ([True, False], [True, True])
        True
        """
        kernel = compiled_superfluous() if self.compiled else None
        keep = np.array(keep, dtype=bool)
        if kernel is None or len(self) == 0:
            return keep
        planes_t = self.planes_t if self.planes_t is not None else np.zeros((self.corners.size, 0))
        kernel(
            self.begin.view(),
            self.end.view(),
            self.indices.view(),
            self.data.view(),
            self.gain.view(),
            self.corners,
            np.ascontiguousarray(planes_t),
            self.bucket_head,
            self.bucket_next.view(),
            self.position_scratch,
            keep,
            tolerance,
            int(np.searchsorted(self.ids.view(), since)),
        )
        return keep

    def keep(self, mask: np.ndarray) -> int:
        """Drop the pairs where ``mask`` is False; returns how many were dropped."""
        mask = np.asarray(mask, dtype=bool)
        if mask.all():
            return 0
        if self.shared:  # the beliefs are not ours: only the ranges go
            for column in (self.begin, self.end):
                column.replace(column.view()[mask])
        else:
            entries, lengths = self.entries()
            kept = entries[np.repeat(mask, lengths)]
            self.indices.replace(self.indices.view()[kept])
            self.data.replace(self.data.view()[kept])
            ends = np.cumsum(lengths[mask])
            self.begin.replace(ends - lengths[mask])
            self.end.replace(ends)
        for column in (self.gain, self.ids, self.owner):
            column.replace(column.view()[mask])
        self._rebuild_buckets()
        return int((~mask).sum())

    def _rebuild_buckets(self) -> None:
        """Relink every pair into the list of its first state (after pruning moved them)."""
        count = len(self.begin)
        first = self.indices.raw[self.begin.view()] if count else np.zeros(0, dtype=np.int64)
        order = np.lexsort((np.arange(count), first))  # by state, then position
        same = np.zeros(count, dtype=bool)
        same[1:] = first[order][1:] == first[order][:-1]
        following = np.full(count, -1, dtype=np.int64)
        following[order[1:][same[1:]]] = order[:-1][same[1:]]
        self.bucket_next.replace(following)
        self.bucket_head[:] = -1
        last = np.ones(count, dtype=bool)
        last[:-1] = ~same[1:]
        self.bucket_head[first[order][last]] = order[last]
