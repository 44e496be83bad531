"""Amortised-growth numpy arrays for solver stores (alpha sets, pairs, belief nodes).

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
            bigger = np.empty(max(size, 2 * self._data.size), dtype=self._data.dtype)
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
    """

    def __init__(self, rows: int, capacity: int = 64):
        self._data = np.empty((rows, capacity))
        self._size = 0

    def __len__(self) -> int:
        return self._size

    def append(self, column: np.ndarray) -> None:
        """Add one column."""
        if self._size == self._data.shape[1]:
            bigger = np.empty((self._data.shape[0], 2 * self._data.shape[1]))
            bigger[:, : self._size] = self._data[:, : self._size]
            self._data = bigger
        self._data[:, self._size] = column
        self._size += 1

    def view(self) -> np.ndarray:
        """The filled columns (a view)."""
        return self._data[:, : self._size]

    def rows(self, index: np.ndarray, start: int = 0) -> np.ndarray:
        """``view()[index, start:]`` (a gathered copy), cheap because storage is row-major."""
        return self._data[index, start : self._size]

    def replace(self, columns: np.ndarray) -> None:
        """Replace the content by the columns of ``columns`` (after pruning)."""
        self._size = 0
        capacity = max(64, 2 * columns.shape[1])
        self._data = np.empty((columns.shape[0], capacity))
        self._data[:, : columns.shape[1]] = columns
        self._size = columns.shape[1]
