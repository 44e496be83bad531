"""A mutable sparse matrix for the lower tier: sorted flat keys and their values.

The lower tier applies many small edits (an entry, a row, a block) to matrices of up to
10^5 x 10^5 entries. :class:`SparseTable` stores only the non-zeros as a sorted array of flat
keys ``row * n_cols + col`` with a parallel value array, so that

- locating the entries of a set of rows is a vectorised binary search (``O(k log nnz)``),
- writing ``k`` entries costs one ``searchsorted`` plus one ``O(nnz)`` memory move,
- memory grows with the non-zeros only, never with ``n_rows * n_cols``.

Examples
--------
>>> t = SparseTable.identity(3)
>>> t.merge(np.array([1]), np.array([0.5]), "set")      # entry (0, 1)
>>> t.get(0, 0), t.get(0, 1), t.nnz
(1.0, 0.5, 4)
>>> t.to_csr().toarray()[0].tolist()
[1.0, 0.5, 0.0]
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import scipy.sparse as sp

MergeMode = Literal["set", "add", "multiply"]


def ragged_arange(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Concatenate ``arange(starts[i], starts[i] + counts[i])`` for every ``i``, vectorised.

    Parameters
    ----------
    starts, counts : numpy.ndarray of int
        Start and length of each run.

    Returns
    -------
    numpy.ndarray of int64

    Examples
    --------
    >>> ragged_arange(np.array([5, 0]), np.array([2, 3])).tolist()
    [5, 6, 0, 1, 2]
    """
    starts = np.asarray(starts, dtype=np.int64)
    counts = np.asarray(counts, dtype=np.int64)
    total = int(counts.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    run_offsets = np.repeat(np.cumsum(counts) - counts, counts)
    return np.repeat(starts, counts) + (np.arange(total, dtype=np.int64) - run_offsets)


def sum_duplicates(keys: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sort ``keys`` and add up the values of equal keys.

    A stable sort is used because the key arrays built by the lower tier are
    concatenations of a few sorted runs, which timsort merges in linear time.

    Examples
    --------
    >>> k, v = sum_duplicates(np.array([3, 1, 3]), np.array([1.0, 2.0, 4.0]))
    >>> k.tolist(), v.tolist()
    ([1, 3], [2.0, 5.0])
    """
    keys = np.asarray(keys, dtype=np.int64)
    values = np.asarray(values, dtype=np.float64)
    if keys.size == 0:
        return keys, values
    order = np.argsort(keys, kind="stable")
    keys, values = keys[order], values[order]
    starts = np.flatnonzero(np.concatenate(([True], keys[1:] != keys[:-1])))
    return keys[starts], np.add.reduceat(values, starts)


def union_keys(*arrays: np.ndarray) -> np.ndarray:
    """Sorted distinct union of key arrays (each usually sorted already).

    Examples
    --------
    >>> union_keys(np.array([1, 4]), np.array([4, 2])).tolist()
    [1, 2, 4]
    """
    merged = np.sort(np.concatenate([np.asarray(a, dtype=np.int64) for a in arrays]), kind="stable")
    if merged.size == 0:
        return merged
    return merged[np.concatenate(([True], merged[1:] != merged[:-1]))]


class SparseTable:
    """The non-zeros of one ``n_rows x n_cols`` matrix as sorted flat keys and values.

    Parameters
    ----------
    n_rows, n_cols : int
        The matrix shape.
    keys : numpy.ndarray of int64, optional
        Sorted, unique flat keys ``row * n_cols + col``.
    values : numpy.ndarray of float64, optional
        The value of each key.
    """

    def __init__(
        self,
        n_rows: int,
        n_cols: int,
        keys: np.ndarray | None = None,
        values: np.ndarray | None = None,
    ):
        self.n_rows = int(n_rows)
        self.n_cols = int(n_cols)
        self.keys = np.zeros(0, dtype=np.int64) if keys is None else np.asarray(keys, np.int64)
        self.values = (
            np.zeros(0, dtype=np.float64) if values is None else np.asarray(values, np.float64)
        )

    @classmethod
    def identity(cls, n: int) -> SparseTable:
        """The ``n x n`` identity (the frame axiom: every state stays where it is)."""
        diagonal = np.arange(n, dtype=np.int64)
        return cls(n, n, diagonal * n + diagonal, np.ones(n))

    @property
    def nnz(self) -> int:
        """Number of stored entries."""
        return int(self.keys.size)

    def copy(self) -> SparseTable:
        """An independent copy."""
        return SparseTable(self.n_rows, self.n_cols, self.keys.copy(), self.values.copy())

    # -- reading ---------------------------------------------------------------------
    def key(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Flat keys of ``(rows, cols)`` pairs."""
        return np.asarray(rows, dtype=np.int64) * self.n_cols + np.asarray(cols, dtype=np.int64)

    def split(self, keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rows and columns of flat keys."""
        return np.divmod(np.asarray(keys, dtype=np.int64), self.n_cols)

    def row_positions(self, rows: np.ndarray) -> np.ndarray:
        """Positions (into ``keys``) of every stored entry of the given sorted rows."""
        rows = np.asarray(rows, dtype=np.int64)
        starts = np.searchsorted(self.keys, rows * self.n_cols)
        ends = np.searchsorted(self.keys, (rows + 1) * self.n_cols)
        return ragged_arange(starts, ends - starts)

    def positions(self, rows: np.ndarray, col_mask: np.ndarray | None) -> np.ndarray:
        """Positions of stored entries in ``rows`` whose column passes ``col_mask``."""
        found = self.row_positions(rows)
        if col_mask is not None and found.size:
            found = found[col_mask[self.keys[found] % self.n_cols]]
        return found

    def lookup(self, keys: np.ndarray) -> np.ndarray:
        """Values at ``keys`` (0 where nothing is stored)."""
        keys = np.asarray(keys, dtype=np.int64)
        at = np.searchsorted(self.keys, keys)
        clipped = np.minimum(at, max(self.keys.size - 1, 0))
        present = (at < self.keys.size) & (self.keys[clipped] == keys) if self.keys.size else at < 0
        out = np.zeros(keys.size)
        out[present] = self.values[clipped[present]]
        return out

    def get(self, row: int, col: int) -> float:
        """The value at ``(row, col)``."""
        return float(self.lookup(np.array([int(row) * self.n_cols + int(col)]))[0])

    def row_sums(self) -> np.ndarray:
        """Sum of every row."""
        rows = self.keys // self.n_cols
        return np.bincount(rows, weights=self.values, minlength=self.n_rows)

    # -- writing ---------------------------------------------------------------------
    def merge(self, keys: np.ndarray, values: np.ndarray | float, mode: MergeMode) -> None:
        """Combine ``values`` into the entries at sorted unique ``keys``.

        ``"set"`` overwrites, ``"add"`` adds, ``"multiply"`` multiplies the stored value (an
        absent entry is 0 and stays 0).
        """
        keys = np.asarray(keys, dtype=np.int64)
        values = np.broadcast_to(np.asarray(values, dtype=np.float64), keys.shape)
        if keys.size == 0:
            return
        at = np.searchsorted(self.keys, keys)
        if self.keys.size:
            clipped = np.minimum(at, self.keys.size - 1)
            present = (at < self.keys.size) & (self.keys[clipped] == keys)
        else:
            clipped, present = at, np.zeros(keys.size, dtype=bool)
        hit = clipped[present]
        if mode == "set":
            self.values[hit] = values[present]
        elif mode == "add":
            self.values[hit] += values[present]
        elif mode == "multiply":
            self.values[hit] *= values[present]
            return
        else:  # pragma: no cover - guarded by the callers
            raise ValueError(f"unknown merge mode {mode!r}")
        absent = ~present
        if absent.any():
            # both runs are sorted: a stable argsort (timsort) merges them in linear time,
            # faster than np.insert's shifting when many entries are new
            merged = np.concatenate([self.keys, keys[absent]])
            order = np.argsort(merged, kind="stable")
            self.keys = merged[order]
            self.values = np.concatenate([self.values, values[absent]])[order]

    def add_entries(self, keys: np.ndarray, values: np.ndarray) -> None:
        """Add possibly unsorted, repeated ``keys``' values into the table."""
        if np.asarray(keys).size:
            unique, summed = sum_duplicates(keys, values)
            self.merge(unique, summed, "add")

    def delete(self, positions: np.ndarray) -> None:
        """Remove the entries at ``positions``."""
        if np.asarray(positions).size:
            self.keys = np.delete(self.keys, positions)
            self.values = np.delete(self.values, positions)

    def drop_zeros(self) -> None:
        """Forget entries whose value is exactly 0."""
        keep = self.values != 0.0
        if not keep.all():
            self.keys, self.values = self.keys[keep], self.values[keep]

    def to_csr(self) -> sp.csr_matrix:
        """The table as a sorted CSR matrix (assembled from COO, never densified)."""
        rows, cols = self.split(self.keys)
        return sp.csr_matrix((self.values, (rows, cols)), shape=(self.n_rows, self.n_cols))
