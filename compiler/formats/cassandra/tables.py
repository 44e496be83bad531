"""Tables filled by statements where a later statement overwrites earlier ones entry by entry.

Cassandra ``.pomdp`` files (and POMDPX ``<Entry>`` lists) assign probabilities and rewards by
statements that may cover one entry, a row, a column or a whole matrix, with ``*`` wildcards.
Nothing adds up: the value of an entry is the one written by the **last** statement covering
it. Expanding every wildcard would build dense ``|S| x |S|`` blocks of zeros (TagAvoid starts
with ``T: * : * : * 0.0``), so a block assignment is stored as a *clear* of the block (one
integer per action, row or column saying when it was last cleared) plus its non-zero entries.
An entry survives if no later clear covers it and no later entry has the same key.

Statement ``k`` clears at sequence number ``2k`` and writes its entries at ``2k + 1``, so a
statement's own clear never removes its own entries.

Examples
--------
>>> t = ProbabilityTable(n_actions=1, n_rows=2, n_cols=2)
>>> t.set_block(-1, -1, -1, 0.5, statement=0)   # T: * : * : * 0.5
>>> t.set_entry(0, 1, 0, 0.0, statement=1)      # T: 0 : 1 : 0 0.0
>>> t.set_row(0, 1, np.array([0.0, 1.0]), statement=2)
>>> t.build()[0].toarray().tolist()
[[0.5, 0.5], [0.0, 1.0]]
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

#: index meaning "every value" (a ``*`` in the file)
ALL = -1


def _seq_of(statement: int, *, clear: bool) -> int:
    return 2 * statement + (0 if clear else 1)


class ProbabilityTable:
    """Per-action ``(row, column)`` tables with overwrite semantics and block clears.

    Parameters
    ----------
    n_actions, n_rows, n_cols : int
        Shape: ``n_actions`` matrices of ``n_rows x n_cols``.

    Notes
    -----
    Indices are integers, :data:`ALL` (``-1``) standing for a wildcard. ``statement`` is the
    0-based number of the statement in the file, increasing through the file.
    """

    def __init__(self, n_actions: int, n_rows: int, n_cols: int):
        self.shape = (n_actions, n_rows, n_cols)
        self._matrix_clear = np.full(n_actions, -1, dtype=np.int64)
        self._row_clear = np.full((n_actions, n_rows), -1, dtype=np.int64)
        self._col_clear = np.full((n_actions, n_cols), -1, dtype=np.int64)
        # single entries go to plain lists (the hot path of big files), blocks to arrays
        self._a: list[int] = []
        self._r: list[int] = []
        self._c: list[int] = []
        self._v: list[float] = []
        self._seq: list[int] = []
        self._batches: list[tuple[np.ndarray, ...]] = []
        self._kept: tuple[np.ndarray, np.ndarray] | None = None

    # -- writing ---------------------------------------------------------------------
    def entry_lists(self) -> tuple:
        """``append`` methods of the single-entry columns (action, row, col, value, seq).

        For a parser's hot loop; a sequence number is ``2 * statement + 1``.
        """
        return (self._a.append, self._r.append, self._c.append, self._v.append, self._seq.append)

    def set_entry(self, a: int, r: int, c: int, value: float, statement: int) -> None:
        """Set one entry; ``a`` may be :data:`ALL`, ``r`` and ``c`` must be indices."""
        seq = _seq_of(statement, clear=False)
        if a == ALL:
            n_a = self.shape[0]
            self._a.extend(range(n_a))
            self._r.extend([r] * n_a)
            self._c.extend([c] * n_a)
            self._v.extend([value] * n_a)
            self._seq.extend([seq] * n_a)
        else:
            self._a.append(a)
            self._r.append(r)
            self._c.append(c)
            self._v.append(value)
            self._seq.append(seq)

    def set_block(self, a: int, r: int, c: int, value: float, statement: int) -> None:
        """Set every entry selected by ``(a, r, c)`` (any may be :data:`ALL`) to ``value``."""
        if r != ALL and c != ALL:
            self.set_entry(a, r, c, value, statement)
            return
        self._clear(a, r, c, statement)
        if value == 0.0:
            return
        rows = np.arange(self.shape[1]) if r == ALL else np.array([r])
        cols = np.arange(self.shape[2]) if c == ALL else np.array([c])
        rr, cc = np.meshgrid(rows, cols, indexing="ij")
        self._add_batch(a, rr.ravel(), cc.ravel(), np.full(rr.size, value), statement)

    def set_row(self, a: int, r: int, values: np.ndarray, statement: int) -> None:
        """Replace row ``r`` (or every row if :data:`ALL`) by the dense vector ``values``."""
        self._clear(a, r, ALL, statement)
        cols = np.flatnonzero(values)
        rows = np.arange(self.shape[1]) if r == ALL else np.array([r])
        self._add_batch(
            a,
            np.repeat(rows, cols.size),
            np.tile(cols, rows.size),
            np.tile(values[cols], rows.size),
            statement,
        )

    def set_matrix(
        self, a: int, rows: np.ndarray, cols: np.ndarray, values: np.ndarray, statement: int
    ) -> None:
        """Replace the whole matrix of action ``a`` by the given non-zeros (triplets)."""
        self._clear(a, ALL, ALL, statement)
        keep = values != 0.0
        self._add_batch(a, rows[keep], cols[keep], values[keep], statement)

    def _clear(self, a: int, r: int, c: int, statement: int) -> None:
        seq = _seq_of(statement, clear=True)
        actions = slice(None) if a == ALL else a
        # keep the latest clear: reset rows are filled in at the end, after later statements
        if r == ALL and c == ALL:
            self._matrix_clear[actions] = np.maximum(self._matrix_clear[actions], seq)
        elif c == ALL:
            self._row_clear[actions, r] = np.maximum(self._row_clear[actions, r], seq)
        else:
            self._col_clear[actions, c] = np.maximum(self._col_clear[actions, c], seq)

    def _add_batch(
        self, a: int, rows: np.ndarray, cols: np.ndarray, values: np.ndarray, statement: int
    ) -> None:
        rows = np.asarray(rows, dtype=np.int64)
        cols = np.asarray(cols, dtype=np.int64)
        values = np.asarray(values, dtype=np.float64)
        if a == ALL:
            n_a, n = self.shape[0], rows.size
            actions = np.repeat(np.arange(n_a, dtype=np.int64), n)
            rows, cols, values = np.tile(rows, n_a), np.tile(cols, n_a), np.tile(values, n_a)
        else:
            actions = np.full(rows.size, a, dtype=np.int64)
        seq = np.full(rows.size, _seq_of(statement, clear=False), dtype=np.int64)
        self._batches.append((actions, rows, cols, values, seq))

    # -- reading ---------------------------------------------------------------------
    def build(self) -> list[sp.csr_matrix]:
        """Resolve the overwrites and return one CSR matrix per action (zeros dropped)."""
        n_a, n_r, n_c = self.shape
        parts = [
            (
                np.array(self._a, dtype=np.int64),
                np.array(self._r, dtype=np.int64),
                np.array(self._c, dtype=np.int64),
                np.array(self._v, dtype=np.float64),
                np.array(self._seq, dtype=np.int64),
            ),
            *self._batches,
        ]
        a, r, c, v, seq = (np.concatenate(column) for column in zip(*parts, strict=True))
        cleared = np.maximum(
            self._matrix_clear[a], np.maximum(self._row_clear[a, r], self._col_clear[a, c])
        )
        alive = seq > cleared
        a, r, c, v, seq = a[alive], r[alive], c[alive], v[alive], seq[alive]
        key = (a * n_r + r) * n_c + c
        order = np.lexsort((seq, key))  # by key, then by time: the last of each key wins
        key = key[order]
        last = np.ones(key.size, dtype=bool)
        last[:-1] = key[1:] != key[:-1]
        winners = order[last]
        nonzero = v[winners] != 0.0
        winners = winners[nonzero]
        a, r, c, v, seq = a[winners], r[winners], c[winners], v[winners], seq[winners]
        self._kept = (a * n_r + r, seq)
        bounds = np.searchsorted(a, np.arange(n_a + 1))
        matrices = []
        for action in range(n_a):
            lo, hi = bounds[action], bounds[action + 1]
            counts = np.bincount(r[lo:hi], minlength=n_r)
            indptr = np.concatenate(([0], np.cumsum(counts)))
            matrices.append(sp.csr_matrix((v[lo:hi], c[lo:hi], indptr), shape=(n_r, n_c)))
        return matrices

    def last_statement(self, a: int, r: int) -> int | None:
        """Number of the last statement that wrote a non-zero of row ``r`` of action ``a``.

        Only valid after :meth:`build`; ``None`` when the row has no non-zero.
        """
        if self._kept is None:
            raise RuntimeError("call build() first")
        row_keys, seq = self._kept
        row_key = a * self.shape[1] + r
        lo, hi = np.searchsorted(row_keys, [row_key, row_key + 1])
        if lo == hi:
            return None
        return int(seq[lo:hi].max()) // 2


class RewardTable:
    """Rewards ``r(a, s, s', z)`` with overwrite semantics, folded into ``R(s, a)``.

    Statements with ``s' = *`` and ``z = *`` (nearly all real ones) fill a dense ``|A| x |S|``
    *base*; the others are kept as wildcard records and only matched, at the end, against the
    ``(s, s', z)`` triples where ``T[a][s, s'] * O[a][s', z] > 0``: entries of zero probability
    contribute nothing, so the fold never expands a wildcard over ``|S| x |S|``.

    The fold is ``R(s, a) = base(a, s) + sum T O (r - base(a, s))`` over the triples that a
    more specific statement overwrote; for stochastic rows that equals ``sum T O r`` (what
    pomdp-solve and SARSOP compute) while keeping ``R(s, a)`` exactly ``base(a, s)`` when no
    finer statement applies (no rounding noise, and states without outgoing transitions keep
    the reward the file gives them).

    Examples
    --------
    >>> rt = RewardTable(n_actions=1, n_states=2, n_observations=2)
    >>> rt.set(ALL, ALL, ALL, ALL, -1.0, statement=0)   # R: * : * : * : * -1
    >>> rt.set(0, 0, 1, ALL, 10.0, statement=1)         # R: 0 : 0 : 1 : * 10
    >>> T = [sp.csr_matrix([[0.5, 0.5], [0.0, 1.0]])]
    >>> O = [sp.csr_matrix([[1.0, 0.0], [0.0, 1.0]])]
    >>> rt.fold(T, O).ravel().tolist()
    [4.5, -1.0]
    """

    def __init__(self, n_actions: int, n_states: int, n_observations: int):
        self.shape = (n_actions, n_states, n_observations)
        self._base = np.zeros((n_actions, n_states))
        self._base_seq = np.full((n_actions, n_states), -1, dtype=np.int64)
        self._fine: list[list[float]] = [[], [], [], [], [], []]  # a, s, s', z, value, seq
        self._fine_batches: list[np.ndarray] = []

    def set(self, a: int, s: int, s2: int, z: int, value: float, statement: int) -> None:
        """``R: a : s : s' : z value`` (any index may be :data:`ALL`)."""
        seq = _seq_of(statement, clear=False)
        if s2 == ALL and z == ALL:
            index = (slice(None) if a == ALL else a, slice(None) if s == ALL else s)
            self._base[index] = value
            self._base_seq[index] = seq
            return
        for column, item in zip(self._fine, (a, s, s2, z, value, seq), strict=True):
            column.append(item)

    def set_row(self, a: int, s: int, s2: int, values: np.ndarray, statement: int) -> None:
        """``R: a : s : s' v_0 ... v_{|Z|-1}``: one value per observation."""
        n_z = values.size
        self._add(a, s, np.full(n_z, s2), np.arange(n_z), values, statement)

    def set_matrix(self, a: int, s: int, values: np.ndarray, statement: int) -> None:
        """``R: a : s`` followed by an ``|S| x |Z|`` matrix over ``(s', z)``."""
        s2, z = np.indices(values.shape)
        self._add(a, s, s2.ravel(), z.ravel(), values.ravel(), statement)

    def _add(
        self, a: int, s: int, s2: np.ndarray, z: np.ndarray, values: np.ndarray, statement: int
    ) -> None:
        n = values.size
        block = np.empty((6, n))
        block[0], block[1], block[2], block[3] = a, s, s2, z
        block[4], block[5] = values, _seq_of(statement, clear=False)
        self._fine_batches.append(block)

    def fold(self, T: list[sp.csr_matrix], O: list[sp.csr_matrix]) -> np.ndarray:
        """Return ``R(s, a)`` (shape ``|S| x |A|``) given the final ``T`` and ``O``."""
        R = self._base.T.copy()
        records = np.concatenate(
            [np.array(self._fine, dtype=np.float64), *self._fine_batches], axis=1
        )
        if records.shape[1] == 0:
            return R
        rec_a = records[0].astype(np.int64)
        for action in range(self.shape[0]):
            mine = (rec_a == action) | (rec_a == ALL)
            if mine.any():
                R[:, action] += self._fine_correction(
                    action, records[:, mine], T[action], O[action]
                )
        return R

    def _fine_correction(
        self, action: int, records: np.ndarray, T: sp.csr_matrix, O: sp.csr_matrix
    ) -> np.ndarray:
        n_s = self.shape[1]
        s, s2, z, weight = support_triples(T, O)
        base = self._base[action, s]
        best_seq = self._base_seq[action, s]
        best_val = base.copy()
        rec_s, rec_s2, rec_z = (records[i].astype(np.int64) for i in (1, 2, 3))
        rec_val, rec_seq = records[4], records[5].astype(np.int64)
        for fixed in _FINE_PATTERNS:
            group = (
                ((rec_s != ALL) == fixed[0])
                & ((rec_s2 != ALL) == fixed[1])
                & ((rec_z != ALL) == fixed[2])
            )
            if not group.any():
                continue
            keys = self._encode(rec_s[group], rec_s2[group], rec_z[group], fixed)
            seqs, vals = rec_seq[group], rec_val[group]
            order = np.lexsort((seqs, keys))
            keys, seqs, vals = keys[order], seqs[order], vals[order]
            last = np.ones(keys.size, dtype=bool)
            last[:-1] = keys[1:] != keys[:-1]
            keys, seqs, vals = keys[last], seqs[last], vals[last]
            probe = self._encode(s, s2, z, fixed)
            at = np.minimum(np.searchsorted(keys, probe), keys.size - 1)
            hit = (keys[at] == probe) & (seqs[at] > best_seq)
            best_seq = np.where(hit, seqs[at], best_seq)
            best_val = np.where(hit, vals[at], best_val)
        return np.bincount(s, weights=weight * (best_val - base), minlength=n_s)

    def _encode(
        self, s: np.ndarray, s2: np.ndarray, z: np.ndarray, fixed: tuple[bool, bool, bool]
    ) -> np.ndarray:
        """One integer key of the fixed coordinates of ``(s, s', z)`` (wildcards count 0)."""
        n_s, n_z = self.shape[1], self.shape[2]
        return ((s * fixed[0]) * n_s + s2 * fixed[1]) * n_z + z * fixed[2]


#: which of (s, s', z) a non-base reward record fixes (s' or z at least)
_FINE_PATTERNS = tuple(
    (fix_s, fix_s2, fix_z)
    for fix_s in (False, True)
    for fix_s2, fix_z in ((True, False), (False, True), (True, True))
)


def support_triples(
    T: sp.csr_matrix, O: sp.csr_matrix
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Triples ``(s, s', z)`` with ``T[s, s'] * O[s', z] > 0`` and that product."""
    s, s2, t = coo_arrays(T)
    per_row = np.diff(O.indptr)[s2]
    offsets = np.arange(per_row.sum()) - np.repeat(np.cumsum(per_row) - per_row, per_row)
    positions = np.repeat(O.indptr[:-1][s2], per_row) + offsets
    weight = np.repeat(t, per_row) * O.data[positions]
    return np.repeat(s, per_row), np.repeat(s2, per_row), O.indices[positions], weight


def coo_arrays(matrix: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rows = np.repeat(np.arange(matrix.shape[0]), np.diff(matrix.indptr))
    return rows, matrix.indices.astype(np.int64), matrix.data
