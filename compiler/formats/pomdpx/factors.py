"""POMDPX factor tables and the product (Bayes-net) expansion that joins them.

A ``<CondProb>`` or ``<Func>`` is a table over ``(parent values..., child value)`` filled by
``<Entry>`` blocks. An Instance token is a value (fixed), ``*`` (every value, the same
number) or ``-`` (enumerated by the table, row-major, last ``-`` fastest). A later Entry
overwrites an earlier one on the entries both cover, so each block is stored as a *clear* of
its region plus its non-zeros (as in :mod:`compiler.formats.cassandra.tables`); only non-zeros
are ever expanded.

:func:`expand` multiplies a set of partial assignments by one conditional factor: each
assignment is repeated once per non-zero of the row its parents select. Applied factor after
factor it builds the non-zeros of a joint ``T``, ``O`` or ``b0`` without enumerating the
product space.

Examples
--------
>>> f = FactorTable([2, 2])                              # P(x' | x), x and x' binary
>>> f.set_block([DASH, DASH], np.array([0.9, 0.1, 0.0, 1.0]), entry=0)
>>> f.set_block([1, DASH], np.array([0.5, 0.5]), entry=1)  # overwrites the row x = 1
>>> f.build()
>>> digits, p = expand({"x": np.array([0, 1])}, np.ones(2), f, ["x"], "x'")
>>> digits["x'"].tolist(), p.tolist()
([0, 1, 0, 1], [0.9, 0.1, 0.5, 0.5])
"""

from __future__ import annotations

import numpy as np

#: Instance tokens standing for "every value"
STAR = -1  # the same number for every value
DASH = -2  # enumerated by the table


class FactorTable:
    """A sparse table over ``(parents..., child)`` with overwrite semantics.

    Parameters
    ----------
    sizes : list of int
        The number of values of each parent, then of the child (1 for a ``<Func>``).
    """

    def __init__(self, sizes: list[int]):
        self.sizes = np.array(sizes, dtype=np.int64)
        self.strides = np.ones(len(sizes), dtype=np.int64)
        for i in range(len(sizes) - 2, -1, -1):
            self.strides[i] = self.strides[i + 1] * self.sizes[i + 1]
        self._stride_list = [int(s) for s in self.strides]
        self._keys: list[np.ndarray] = []
        self._values: list[np.ndarray] = []
        self._seqs: list[np.ndarray] = []
        self._single: tuple[list[int], list[float], list[int]] = ([], [], [])
        self._clears: list[tuple[tuple[bool, ...], int, int]] = []
        self.row_keys = np.zeros(0, dtype=np.int64)
        self.cols = np.zeros(0, dtype=np.int64)
        self.values = np.zeros(0)
        self.entries = np.zeros(0, dtype=np.int64)

    def dash_shape(self, positions: list[int]) -> tuple[int, ...]:
        """Shape of the table an Entry with these positions must give (its ``-`` sizes)."""
        return tuple(int(n) for p, n in zip(positions, self.sizes, strict=True) if p == DASH)

    def set_single(self, positions: list[int], value: float, entry: int) -> None:
        """An Entry naming one value per token: no region to clear, just one key.

        The fast path of files that list one Entry per non-zero (a flat joint model).
        """
        keys, values, seqs = self._single
        keys.append(sum(p * s for p, s in zip(positions, self._stride_list, strict=True)))
        values.append(value)
        seqs.append(2 * entry + 1)

    def set_identity(self, positions: list[int], entry: int) -> None:
        """``identity``: the child equals the last parent (both tokens ``-``), for every value
        of the other tokens; built from keys, never as a dense ``n x n`` matrix."""
        fixed = tuple(p >= 0 for p in positions)
        clear_key = int(sum(p * s for p, s in zip(positions, self.strides, strict=True) if p >= 0))
        self._clears.append((fixed, clear_key, 2 * entry))
        n = int(self.sizes[-1])
        keys = np.arange(n, dtype=np.int64) * (self.strides[-2] + self.strides[-1])
        for position, size, stride in zip(positions[:-2], self.sizes, self.strides, strict=False):
            if position >= 0:
                keys = keys + position * stride
            else:
                keys = (keys[:, None] + np.arange(size) * stride).ravel()
        self._keys.append(keys)
        self._values.append(np.ones(keys.size))
        self._seqs.append(np.full(keys.size, 2 * entry + 1, dtype=np.int64))

    def set_block(self, positions: list[int], values: np.ndarray, entry: int) -> None:
        """Apply one Entry: ``positions`` per token (index, :data:`STAR` or :data:`DASH`).

        ``values`` has ``prod(dash_shape)`` elements (one for an Entry without ``-``).
        ``entry`` numbers the Entries of this table in file order.
        """
        fixed = tuple(p >= 0 for p in positions)
        clear_key = int(sum(p * s for p, s in zip(positions, self.strides, strict=True) if p >= 0))
        self._clears.append((fixed, clear_key, 2 * entry))
        values = np.asarray(values, dtype=np.float64).reshape(self.dash_shape(positions))
        nonzero = np.nonzero(values) if values.ndim else ((),)
        amounts = values[nonzero] if values.ndim else np.array([float(values)])
        if values.ndim == 0 and amounts[0] == 0.0:
            return
        keys = np.zeros(amounts.size, dtype=np.int64)
        dash = 0
        for position, stride in zip(positions, self.strides, strict=True):
            if position >= 0:
                keys += position * stride
            elif position == DASH:
                keys += nonzero[dash] * stride
                dash += 1
        for position, size, stride in zip(positions, self.sizes, self.strides, strict=True):
            if position == STAR:  # the same numbers for every value of this token
                keys = (keys[:, None] + np.arange(size) * stride).ravel()
                amounts = np.repeat(amounts, size)
        self._keys.append(keys)
        self._values.append(amounts)
        self._seqs.append(np.full(keys.size, 2 * entry + 1, dtype=np.int64))

    def build(self) -> None:
        """Resolve the overwrites; afterwards ``row_keys``, ``cols``, ``values`` hold the
        non-zeros sorted by (parent configuration, child value)."""
        single_keys, single_values, single_seqs = self._single
        keys = np.concatenate([np.array(single_keys, dtype=np.int64), *self._keys])
        values = np.concatenate([np.array(single_values, dtype=np.float64), *self._values])
        seqs = np.concatenate([np.array(single_seqs, dtype=np.int64), *self._seqs])
        # the Entries' blocks are joined: drop them (RockSample_11_11's ObsFunction kept
        # 376 MB of them for the whole read)
        self._keys, self._values, self._seqs, self._single = [], [], [], ([], [], [])
        if not keys.size:
            return
        cleared = np.full(keys.size, -1, dtype=np.int64)
        by_pattern: dict[tuple[bool, ...], list[tuple[int, int]]] = {}
        for fixed, key, seq in self._clears:
            by_pattern.setdefault(fixed, []).append((key, seq))
        for fixed, clears in by_pattern.items():
            clear_keys = np.array([k for k, _ in clears], dtype=np.int64)
            clear_seqs = np.array([s for _, s in clears], dtype=np.int64)
            order = np.lexsort((clear_seqs, clear_keys))
            clear_keys, clear_seqs = clear_keys[order], clear_seqs[order]
            last = np.append(clear_keys[1:] != clear_keys[:-1], True)
            clear_keys, clear_seqs = clear_keys[last], clear_seqs[last]
            probe = self._fixed_part(keys, fixed)
            at = np.minimum(np.searchsorted(clear_keys, probe), clear_keys.size - 1)
            hit = clear_keys[at] == probe
            cleared = np.where(hit, np.maximum(cleared, clear_seqs[at]), cleared)
        alive = seqs > cleared
        keys, values, seqs = keys[alive], values[alive], seqs[alive]
        order = np.lexsort((seqs, keys))
        keys, values, seqs = keys[order], values[order], seqs[order]
        last = np.append(keys[1:] != keys[:-1], True) if keys.size else np.zeros(0, bool)
        keys, values, seqs = keys[last], values[last], seqs[last]
        child = int(self.sizes[-1])
        nonzero = values != 0.0
        self.row_keys, self.cols = keys[nonzero] // child, keys[nonzero] % child
        self.values = values[nonzero]
        self.entries = seqs[nonzero] // 2  # the Entry (file order) that wrote each non-zero
        self._clears = []

    def _fixed_part(self, keys: np.ndarray, fixed: tuple[bool, ...]) -> np.ndarray:
        """The part of each key made of the ``fixed`` tokens' digits.

        One token at a time: a ``(keys, tokens)`` matrix of digits was 1.3 GB for
        RockSample_11_11's ObsFunction (12 M keys x 14 tokens).
        """
        probe = np.zeros(keys.size, dtype=np.int64)
        for token in np.flatnonzero(np.array(fixed)):
            stride, size = self.strides[token], self.sizes[token]
            probe += (keys // stride) % size * stride
        return probe

    def parent_key(self, parent_digits: list[np.ndarray], count: int) -> np.ndarray:
        """The row keys of ``count`` parent configurations (one index array per parent)."""
        key = np.zeros(count, dtype=np.int64)
        child = int(self.sizes[-1])
        for digits, stride in zip(parent_digits, self.strides[:-1], strict=False):
            key = key + np.asarray(digits, dtype=np.int64) * (stride // child)
        return key

    def row_sums(self) -> tuple[np.ndarray, np.ndarray]:
        """``(row keys present, their sums over the child)``."""
        if self.row_keys.size == 0:
            return self.row_keys, self.values
        starts = np.flatnonzero(np.append(True, self.row_keys[1:] != self.row_keys[:-1]))
        return self.row_keys[starts], np.add.reduceat(self.values, starts)

    def last_entry(self, key: int) -> int:
        """The number (file order) of the last Entry that wrote a non-zero of row ``key``."""
        return int(self.entries[self.row_keys == key].max())

    def decode_row(self, key: int) -> list[int]:
        """Parent value indices of a row key."""
        child = int(self.sizes[-1])
        return [
            int(key * child // s % n)
            for s, n in zip(self.strides[:-1], self.sizes[:-1], strict=True)
        ]


def expand(
    digits: dict[str, np.ndarray],
    prob: np.ndarray,
    factor: FactorTable,
    parents: list[str],
    child: str,
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Multiply partial assignments by ``P(child | parents)`` (one row of non-zeros each).

    Parameters
    ----------
    digits : dict
        Variable name -> value index per assignment; must hold every parent.
    prob : numpy.ndarray
        Probability of each assignment so far.
    factor : FactorTable
        Built table over ``parents + [child]``.
    parents : list of str
    child : str

    Returns
    -------
    (dict, numpy.ndarray)
        The longer assignments (``child`` added) and their probabilities. Assignments whose
        parent configuration has no row are dropped; compare lengths to detect them.
    """
    key = factor.parent_key([digits[p] for p in parents], prob.size)
    lo = np.searchsorted(factor.row_keys, key, side="left")
    hi = np.searchsorted(factor.row_keys, key, side="right")
    counts = hi - lo
    repeat = np.repeat(np.arange(key.size), counts)
    offsets = np.arange(repeat.size) - np.repeat(np.cumsum(counts) - counts, counts)
    positions = np.repeat(lo, counts) + offsets
    out = {name: values[repeat] for name, values in digits.items()}
    out[child] = factor.cols[positions]
    return out, prob[repeat] * factor.values[positions]


def missing_rows(
    digits: dict[str, np.ndarray], factor: FactorTable, parents: list[str]
) -> np.ndarray:
    """Indices of assignments whose parent configuration has no row in ``factor``."""
    count = len(next(iter(digits.values())))
    key = factor.parent_key([digits[p] for p in parents], count)
    lo = np.searchsorted(factor.row_keys, key, side="left")
    hi = np.searchsorted(factor.row_keys, key, side="right")
    return np.flatnonzero(lo == hi)
