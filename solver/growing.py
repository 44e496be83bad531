"""Amortised-growth numpy arrays for solver stores (alpha sets, pairs, belief nodes).

Capacity grows by :data:`GROWTH` (not 2): a store holds at most a quarter more than it uses,
and while it grows the old and the new buffer together hold 2.25 times its content, not 3
times. That is what sets the peak of a big alpha set (RockSample_7_8: 12,545 states, 100 KB
per vector, 3,000 vectors). The extra copies cost little: each element is copied about
five times in all instead of twice, against the dozens of reads a backup makes of it.

Examples
--------
>>> g = GrowingArray(np.int64, [1, 2])
>>> g.append(3); g.extend([4, 5])
>>> g.view().tolist(), len(g)
([1, 2, 3, 4, 5], 5)
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

#: Capacity growth factor of the stores.
GROWTH = 1.25
#: A store grows by at least this many slots (so that small ones do not grow every append).
MIN_GROWTH = 16
#: A matrix is compacted in blocks of this many rows (bounds the temporary of :meth:`keep`).
KEEP_BLOCK_FLOATS = 1 << 20


def grown_capacity(size: int, capacity: int) -> int:
    """The capacity to grow to for holding ``size`` items (at least :data:`GROWTH` times).

    Examples
    --------
    >>> grown_capacity(17, 16), grown_capacity(1001, 1000), grown_capacity(5000, 1000)
    (32, 1250, 5000)
    """
    return max(size, int(GROWTH * capacity), capacity + MIN_GROWTH)


class GrowingArray:
    """A 1-d array with capacity doubling; :meth:`view` is the filled prefix (no copy)."""

    def __init__(self, dtype: type | np.dtype, initial: Iterable[float] = ()):
        values = np.asarray(list(initial), dtype=dtype)
        self._data = np.empty(max(16, values.size * 2), dtype=dtype)
        self._data[: values.size] = values
        self._size = values.size

    def __len__(self) -> int:
        return self._size

    def _reserve(self, size: int) -> None:
        if size > self._data.size:
            bigger = np.empty(grown_capacity(size, self._data.size), dtype=self._data.dtype)
            bigger[: self._size] = self._data[: self._size]
            self._data = bigger

    def append(self, value: float) -> None:
        """Add one value."""
        self._reserve(self._size + 1)
        self._data[self._size] = value
        self._size += 1

    def extend(self, values: np.ndarray | Iterable[float]) -> None:
        """Add many values."""
        values = np.asarray(values, dtype=self._data.dtype)
        self._reserve(self._size + values.size)
        self._data[self._size : self._size + values.size] = values
        self._size += values.size

    def view(self) -> np.ndarray:
        """The filled prefix (a view: valid until the next append)."""
        return self._data[: self._size]

    @property
    def raw(self) -> np.ndarray:
        """The whole buffer, filled prefix first, for indexing inside it without a view.

        ``g.raw[i]`` is ``g.view()[i]`` for any ``i < len(g)`` (or an in-range slice or index
        array) at a tenth of the cost: the solvers index node and edge arrays this way tens of
        times per backup.
        """
        return self._data

    def replace(self, values: np.ndarray) -> None:
        """Replace the whole content (after pruning)."""
        self._size = 0
        self.extend(values)


class GrowingMatrix:
    """Columns appended to a ``(rows, capacity)`` matrix; :meth:`view` is ``(rows, n)``.

    Examples
    --------
    >>> m = GrowingMatrix(2)
    >>> m.append(np.array([1.0, 2.0])); m.append(np.array([3.0, 4.0]))
    >>> m.view().tolist()
    [[1.0, 3.0], [2.0, 4.0]]
    >>> m.keep(np.array([False, True])); m.view().tolist()
    [[3.0], [4.0]]
    """

    def __init__(self, rows: int, capacity: int = 64):
        self._data = np.empty((rows, capacity))
        self._size = 0
        # True once shared_view() has handed the buffer out: keep/replace then move first
        self._shared = False

    def __len__(self) -> int:
        return self._size

    @property
    def capacity(self) -> int:
        """Columns the buffer holds before it must grow."""
        return int(self._data.shape[1])

    def _resize(self, capacity: int) -> None:
        """Move the filled columns to a buffer of ``capacity`` columns."""
        bigger = np.empty((self._data.shape[0], capacity))
        bigger[:, : self._size] = self._data[:, : self._size]
        self._data = bigger

    def append(self, column: np.ndarray) -> None:
        """Add one column."""
        if self._size == self._data.shape[1]:
            self._resize(grown_capacity(self._size + 1, self._data.shape[1]))
        self._data[:, self._size] = column
        self._size += 1

    def view(self) -> np.ndarray:
        """The filled columns (a view)."""
        return self._data[:, : self._size]

    def shared_view(self) -> np.ndarray:
        """:meth:`view` for a holder that outlives the store's changes (a solver's policy).

        The filled columns are not copied (RockSample_7_8's alpha set: 300 MB); the store
        stops writing into them instead: :meth:`keep` and :meth:`replace` move to a new
        buffer first, and :meth:`append` writes only columns past the view.

        Examples
        --------
        >>> m = GrowingMatrix(1)
        >>> m.append(np.array([1.0])); m.append(np.array([2.0]))
        >>> held = m.shared_view()
        >>> m.keep(np.array([False, True])); m.append(np.array([3.0]))
        >>> held.tolist(), m.view().tolist()
        ([[1.0, 2.0]], [[2.0, 3.0]])
        """
        self._shared = True
        return self.view()

    def rows(self, index: np.ndarray, start: int = 0) -> np.ndarray:
        """``view()[index, start:]`` (a gathered copy), cheap because storage is row-major."""
        return self._data[index, start : self._size]

    def _fitted_capacity(self, size: int) -> int:
        """The capacity to hold ``size`` columns after pruning: this one if not over twice it."""
        wanted = max(64, int(GROWTH * size))
        return self.capacity if size <= self.capacity <= 2 * wanted else wanted

    def replace(self, columns: np.ndarray) -> None:
        """Replace the content by the columns of ``columns`` (after pruning).

        The buffer is reused when the columns fit and it is not more than twice what they
        need: no second matrix of the kept vectors beside the one the caller passes.
        """
        count = columns.shape[1]
        if (
            self._shared
            or columns.shape[0] != self._data.shape[0]
            or self._fitted_capacity(count) != self.capacity
        ):
            self._data = np.empty((columns.shape[0], self._fitted_capacity(count)))
            self._shared = False
        self._data[:, :count] = columns
        self._size = count

    def keep(self, mask: np.ndarray) -> None:
        """Keep only the columns where ``mask`` holds, compacting the buffer in place.

        The same as ``replace(view()[:, mask])`` without a copy of the kept columns: rows are
        moved in blocks of :data:`KEEP_BLOCK_FLOATS` entries.
        """
        mask = np.asarray(mask, dtype=bool)
        if self._shared:  # a holder still reads these columns: compact into a new buffer
            self.replace(self._data[:, np.flatnonzero(mask)])
            return
        kept = np.flatnonzero(mask)
        count = kept.size
        rows = self._data.shape[0]
        block = max(1, KEEP_BLOCK_FLOATS // max(self._size, 1))
        for first in range(0, rows, block):
            last = min(rows, first + block)
            self._data[first:last, :count] = self._data[first:last, kept]
        self._size = count
        if self._fitted_capacity(count) != self.capacity:
            self._resize(self._fitted_capacity(count))
