"""Effect algebra and per-variable matrices: how an op's ``effect``, ``factors`` and ``metrics``
become end-state indices and sparse row entries.

:func:`apply_effect` moves flat indices along a parsed effect (:func:`compiler.lower.op.
parse_effect`); :func:`variable_matrix` reads one per-variable table of a ``product`` or
``similarity``; :func:`rowwise_product` combines them into the rows of T or O without ever
building the product space.

Examples
--------
>>> from compiler.ir.space import Variable
>>> from compiler.lower.op import parse_effect
>>> S = FactoredSpace([Variable("nav", ("A", "B")), Variable("dialog", ("Facing", "Greeted"))])
>>> effect = parse_effect(S, {"dialog": "Greeted"})
>>> apply_effect(S, np.array([0, 2]), effect).tolist()    # A|Facing -> A|Greeted, B|...
[1, 3]
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, NoReturn

import numpy as np
import scipy.sparse as sp

from compiler.errors import did_you_mean
from compiler.ir import limits
from compiler.ir.space import FactoredSpace, PatternError, Variable
from compiler.lower.op import EffectPart
from compiler.lower.table import ragged_arange

#: ``fail(message, hint=None)`` raises; :meth:`compiler.lower.call.OpCall.fail` locates it.
Fail = Callable[..., NoReturn]


def apply_effect(space: FactoredSpace, indices: np.ndarray, parts: list[EffectPart]) -> np.ndarray:
    """Flat indices of ``indices`` with the effect applied to their variables.

    Parameters
    ----------
    space : FactoredSpace
        The space the indices are over (states for T, observations for O).
    indices : numpy.ndarray of int
    parts : list of EffectPart
        From :func:`compiler.lower.op.parse_effect`.

    Returns
    -------
    numpy.ndarray of int64

    Examples
    --------
    >>> S = FactoredSpace([Variable("battery", ("low", "mid", "full"))])
    >>> apply_effect(S, np.array([0, 1, 2]), [(0, "shift", 1)]).tolist()   # clipped at full
    [1, 2, 2]
    """
    if not parts:
        return np.asarray(indices, dtype=np.int64)
    digits = space.decode(np.asarray(indices, dtype=np.int64))
    for position, kind, argument in parts:
        if kind == "value":
            digits[:, position] = argument
        else:
            top = space.sizes[position] - 1
            digits[:, position] = np.clip(digits[:, position] + argument, 0, top)
    return np.asarray(space.encode(digits), dtype=np.int64).reshape(-1)


# -- per-variable matrices (product factors, similarity metrics) -----------------------------
def variable_matrix(
    spec: Any, rows: Variable, cols: Variable, fail: Fail, what: str, *, normalize_kernels: bool
) -> sp.csr_matrix:
    """Read a ``|rows| x |cols|`` non-negative matrix given per variable value.

    Accepted forms: ``"identity"``, ``"uniform"``, ``{"gaussian": sigma, "cutoff": c}``
    (over value indices, ``exp(-(i-j)^2 / 2 sigma^2)``, zero beyond ``c`` sigmas, default 3;
    a row whose window holds no value index is all zero), a nested list, or
    ``{row_value: {col_value: x}}`` / ``{row_value: [x, ...]}`` (missing entries are 0).
    ``"uniform"`` and ``gaussian`` rows are normalised when ``normalize_kernels``.

    Examples
    --------
    >>> door = Variable("door", ("open", "closed"))
    >>> spec = {"open": {"open": 0.9, "closed": 0.1}, "closed": [0.0, 1.0]}
    >>> variable_matrix(spec, door, door, None, "factor", normalize_kernels=True).toarray()
    array([[0.9, 0.1],
           [0. , 1. ]])
    """
    shape = (rows.size, cols.size)
    limit = limits.current().max_nonzeros
    if rows.size * cols.size > limit and not (isinstance(spec, str) and spec == "identity"):
        # every form but 'identity' is built dense first: refuse before allocating it
        fail(
            f"{what}: a {rows.size:,} x {cols.size:,} matrix would be built dense; "
            f"the limit is {limit:,} entries",
            "raise it with --max-nonzeros N or POMDPC_MAX_NONZEROS",
        )
    if isinstance(spec, str):
        if spec == "identity":
            if rows.size != cols.size:
                fail(f"{what}: 'identity' needs equal sizes, got {rows.size} and {cols.size}")
            return sp.identity(rows.size, format="csr")
        if spec == "uniform":
            return sp.csr_matrix(np.full(shape, 1.0 / cols.size if normalize_kernels else 1.0))
        fail(f"{what}: unknown matrix '{spec}'", did_you_mean(spec, ["identity", "uniform"]))
    if isinstance(spec, Mapping) and "gaussian" in spec:
        unknown = set(spec) - {"gaussian", "cutoff"}
        if unknown:
            fail(
                f"{what}: unknown key '{sorted(unknown)[0]}' in a gaussian matrix",
                "expected {gaussian: SIGMA, cutoff: SIGMAS}",
            )
        sigma = _finite(spec["gaussian"], fail, what)
        cutoff = _finite(spec.get("cutoff", 3.0), fail, what)
        if sigma <= 0 or cutoff <= 0:
            fail(f"{what}: gaussian sigma and cutoff must be positive")
        i, j = np.meshgrid(np.arange(rows.size), np.arange(cols.size), indexing="ij")
        dense = np.exp(-((i - j) ** 2) / (2.0 * sigma**2))
        dense[np.abs(i - j) > cutoff * sigma] = 0.0
        if normalize_kernels:
            dense /= dense.sum(axis=1, keepdims=True)
        return sp.csr_matrix(dense)
    if isinstance(spec, Mapping):
        dense = np.zeros(shape)
        for row_value, row_spec in spec.items():
            try:
                r = rows.index(row_value)
                if isinstance(row_spec, Mapping):
                    for col_value, x in row_spec.items():
                        dense[r, cols.index(col_value)] = _finite(x, fail, what)
                else:
                    dense[r] = _array(row_spec, (cols.size,), fail, what)
            except PatternError as exc:
                fail(f"{what}: {exc.message}", exc.hint or None)
    else:
        dense = _array(spec, shape, fail, what)
    if (dense < 0).any():
        fail(f"{what}: entries must be non-negative")
    return sp.csr_matrix(dense)


def _finite(x: Any, fail: Fail, what: str) -> float:
    try:
        value = float(x)
    except (TypeError, ValueError):
        fail(f"{what}: {x!r} is not a number")
    if not np.isfinite(value):
        fail(f"{what}: {x!r} is not finite")
    return value


def _array(spec: Any, shape: tuple[int, ...], fail: Fail, what: str) -> np.ndarray:
    try:
        array = np.asarray(spec, dtype=np.float64)
    except (TypeError, ValueError):
        fail(f"{what}: expected a matrix of numbers of shape {shape}")
    if array.shape != shape:
        fail(f"{what}: expected shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        fail(f"{what}: contains a non-finite number")
    return array


def rowwise_product(
    rows: np.ndarray,
    factors: list[tuple[np.ndarray, sp.csr_matrix]],
    limit: Callable[[int], None] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Row-wise Kronecker product of per-variable factors, for the given rows only.

    Each factor is ``(digits, F)``: ``digits[i]`` picks the row of ``F`` used for
    ``rows[i]`` (the value of the factor's parent variable in that state). Row ``rows[i]``
    of the result is ``kron(F1[digits1[i]], F2[digits2[i]], ...)``: the column index is
    mixed-radix over the factors in order (last fastest), matching
    :class:`~compiler.ir.space.FactoredSpace`. ``limit(n)`` is called with the number of
    entries before any is generated (it may raise).

    Returns
    -------
    (rows, cols, values) : numpy.ndarray
        COO entries sorted by row then column; only non-zeros are generated.

    Examples
    --------
    >>> F = sp.csr_matrix(np.array([[0.5, 0.5], [0.0, 1.0]]))
    >>> r, c, v = rowwise_product(np.array([7]), [(np.array([0]), F), (np.array([1]), F)])
    >>> r.tolist(), c.tolist(), v.tolist()
    ([7, 7], [1, 3], [0.5, 0.5])
    """
    rows = np.asarray(rows, dtype=np.int64)
    if limit is not None:
        per_row = np.ones(rows.size)
        for digits, factor in factors:
            per_row *= np.diff(sp.csr_matrix(factor).indptr)[np.asarray(digits, dtype=np.int64)]
        limit(int(per_row.sum()))
    origin = np.arange(rows.size, dtype=np.int64)
    out_cols = np.zeros(rows.size, dtype=np.int64)
    out_vals = np.ones(rows.size)
    for digits, factor in factors:
        factor = sp.csr_matrix(factor)
        factor.sum_duplicates()
        factor.sort_indices()
        chosen = np.asarray(digits, dtype=np.int64)[origin]
        starts = factor.indptr[chosen]
        counts = factor.indptr[chosen + 1] - starts
        if counts.size and counts.min() == 1 == counts.max():  # e.g. identity: no fan-out
            out_cols = out_cols * factor.shape[1] + factor.indices[starts]
            out_vals = out_vals * factor.data[starts]
            continue
        picked = ragged_arange(starts, counts)
        origin = np.repeat(origin, counts)
        out_cols = np.repeat(out_cols, counts) * factor.shape[1] + factor.indices[picked]
        out_vals = np.repeat(out_vals, counts) * factor.data[picked]
    return rows[origin], out_cols, out_vals
