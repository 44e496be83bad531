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


def ranges(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """The positions ``starts[i] : starts[i] + lengths[i]`` of every range, end to end.

    How the stores' rows (beliefs, a node's edges, a pair's entries) are gathered at once.

    Examples
    --------
    >>> ranges(np.array([5, 0]), np.array([2, 3])).tolist()
    [5, 6, 0, 1, 2]
    """
    offsets = np.cumsum(lengths) - lengths
    return np.arange(int(lengths.sum())) - np.repeat(offsets - starts, lengths)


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
            capacity = grown_capacity(size, self._data.size)
            try:  # in place (realloc) unless a view of the buffer is alive
                self._data.resize(capacity, refcheck=True)
            except ValueError:
                bigger = np.empty(capacity, dtype=self._data.dtype)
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

    def cover(self, size: int, fill: float) -> None:
        """Grow to at least ``size`` items, the added ones set to ``fill`` (per-node stores).

        Examples
        --------
        >>> g = GrowingArray(np.float64, [1.0])
        >>> g.cover(3, np.nan); g.cover(2, 0.0)
        >>> g.view().tolist()
        [1.0, nan, nan]
        """
        if size > self._size:
            self._reserve(size)
            self._data[self._size : size] = fill
            self._size = size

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
        self._allocate(rows, capacity)
        self._size = 0
        # True once shared_view() has handed the buffer out: keep/replace then move first
        self._shared = False
        #: Bytes copied into new buffers by growing or shrinking (0 where all was in place).
        self.copied_bytes = 0

    def _allocate(self, rows: int, capacity: int) -> None:
        """A fresh buffer: ``_flat`` owns the bytes, ``_data`` is its ``(rows, capacity)`` view."""
        self._flat = np.empty(rows * capacity)
        self._data = self._flat.reshape(rows, capacity)

    def __len__(self) -> int:
        return self._size

    @property
    def capacity(self) -> int:
        """Columns the buffer holds before it must grow."""
        return int(self._data.shape[1])

    def _resize(self, capacity: int) -> None:
        """Move the filled columns to a buffer of ``capacity`` columns.

        The buffer is reallocated in place where nothing else refers to it (``realloc``: a
        large block is remapped, not copied) and its rows moved apart or together inside
        it, so growing holds the new buffer only, not the old one beside it (RockSample_7_8:
        a 350 MB alpha set grew from 280 MB through 630 MB). Where a view of the buffer is
        alive (a policy's :meth:`shared_view`, a caller's :meth:`view`) it is copied.
        """
        rows, old = self._data.shape
        if not self._shared and rows > 1 and capacity != old:
            del self._data  # our own view of the buffer would block the reallocation
            try:
                if capacity > old:
                    self._flat.resize(rows * capacity, refcheck=True)
                    move_rows(self._flat, rows, old, capacity, self._size)
                else:
                    move_rows(self._flat, rows, old, capacity, self._size)
                    self._flat.resize(rows * capacity, refcheck=True)
            except ValueError:  # a view is alive: the buffer may not move
                pass
            else:
                self._data = self._flat.reshape(rows, capacity)
                return
            finally:
                if not hasattr(self, "_data"):
                    self._data = self._flat.reshape(rows, old)
        filled = self._data[:, : self._size]
        self._allocate(rows, capacity)
        self._data[:, : self._size] = filled
        self.copied_bytes += filled.nbytes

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
            self._allocate(columns.shape[0], self._fitted_capacity(count))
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


def move_rows(flat: np.ndarray, rows: int, old: int, new: int, filled: int) -> None:
    """Move the first ``filled`` entries of each row of a ``(rows, old)`` matrix stored in
    ``flat`` to where they lie in a ``(rows, new)`` matrix, in place.

    Rows move in blocks that do not overlap their destination (the last rows first when
    rows move apart, the first ones first when they move together), so no temporary is
    larger than a block and there are about ``log(rows) / log(new / old)`` blocks.

    Examples
    --------
    >>> flat = np.zeros(12); flat[:6] = np.arange(6)  # (3, 2) rows [0 1] [2 3] [4 5]
    >>> move_rows(flat, 3, 2, 4, 2); flat.reshape(3, 4)[:, :2].tolist()
    [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]]
    >>> move_rows(flat, 3, 4, 3, 2); flat[:9].reshape(3, 3)[:, :2].tolist()
    [[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]]
    """

    def move(first: int, last: int) -> None:
        source = flat[first * old : last * old].reshape(last - first, old)[:, :filled]
        target = flat[first * new : last * new].reshape(last - first, new)[:, :filled]
        target[...] = source  # numpy copies through a temporary where the two overlap

    if new > old:  # rows move apart: from the end, block [first, last) ends below last * old
        last = rows
        while last > 1:
            first = min(last - 1, max(1, -(-last * old // new)))
            move(first, last)
            last = first
    elif new < old:  # rows move together: from the start
        first = 1
        while first < rows:
            last = max(first + 1, min(rows, first * old // new))
            move(first, last)
            first = last
