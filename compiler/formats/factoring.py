"""Recover per-variable structure from flat matrices, for the factored exporters.

The IR stores flat ``T[a]`` and ``O[a]``; factored formats (RDDL's per-fluent CPFs) want one
conditional table per variable with only its true parents. Two questions, answered exactly
(up to ``atol``) and without building any ``|S| x |S|`` dense matrix:

* :func:`factors` -- is each row of a matrix whose columns are a factored space the product of
  its per-variable marginals (the variables are independent given the row)?
* :func:`drop_independent_axes` -- which leading axes of a table does it actually depend on?

Examples
--------
>>> import scipy.sparse as sp
>>> from compiler.ir.space import FactoredSpace, Variable
>>> space = FactoredSpace([Variable("x", ("0", "1")), Variable("y", ("0", "1"))])
>>> row = np.outer([0.3, 0.7], [0.9, 0.1]).ravel()        # x and y independent
>>> matrix = sp.csr_matrix(np.tile(row, (4, 1)))
>>> factors(matrix, space, marginals(matrix, space))
True
>>> factors(sp.csr_matrix(np.tile([0.5, 0, 0, 0.5], (4, 1))), space,
...         marginals(sp.csr_matrix(np.tile([0.5, 0, 0, 0.5], (4, 1))), space))
False
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp

from compiler.ir.space import FactoredSpace

ATOL = 1e-9


def indicators(space: FactoredSpace) -> list[sp.csr_matrix]:
    """Per variable, the ``(|space|, k_i)`` 0/1 matrix mapping a flat element to its value.

    Examples
    --------
    >>> from compiler.ir.space import Variable
    >>> s = FactoredSpace([Variable("x", ("a", "b")), Variable("y", ("c", "d", "e"))])
    >>> indicators(s)[1].toarray()[4].tolist()
    [0.0, 1.0, 0.0]
    """
    digits = space.decode(np.arange(space.size))
    rows = np.arange(space.size)
    return [
        sp.csr_matrix((np.ones(space.size), (rows, digits[:, i])), shape=(space.size, int(k)))
        for i, k in enumerate(space.sizes)
    ]


def marginals(
    matrix: sp.spmatrix, space: FactoredSpace, onehots: Sequence[sp.csr_matrix] | None = None
) -> list[np.ndarray]:
    """Per column variable, the dense ``(rows, k_i)`` marginal of each row of ``matrix``.

    Parameters
    ----------
    matrix : sparse matrix
        Rows are distributions over the flat elements of ``space`` (its columns).
    space : FactoredSpace
        The space the columns enumerate.
    onehots : list of sparse matrices, optional
        :func:`indicators` of ``space`` if already computed.

    Returns
    -------
    list of numpy.ndarray
        ``marginals[i][r, v] = sum of matrix[r, c] over the columns c whose variable i is v``.

    Examples
    --------
    >>> from compiler.ir.space import Variable
    >>> s = FactoredSpace([Variable("x", ("a", "b")), Variable("y", ("c", "d"))])
    >>> marginals(sp.csr_matrix([[0.1, 0.2, 0.3, 0.4]]), s)[0].round(2).tolist()
    [[0.3, 0.7]]
    """
    onehots = indicators(space) if onehots is None else onehots
    csr = sp.csr_matrix(matrix)
    return [np.asarray((csr @ onehot).todense()) for onehot in onehots]


def factors(
    matrix: sp.spmatrix, space: FactoredSpace, margs: Sequence[np.ndarray], atol: float = ATOL
) -> bool:
    """True if every row of ``matrix`` equals the product of its marginals ``margs``.

    The product is compared on the stored entries, and its mass there must equal the row's
    mass, so the product puts nothing where ``matrix`` is zero.

    Parameters
    ----------
    matrix : sparse matrix
        Rows are distributions over ``space``.
    space : FactoredSpace
        The column space.
    margs : list of numpy.ndarray
        :func:`marginals` of ``matrix``.
    atol : float
        Absolute tolerance on each entry and on each row's mass.

    Returns
    -------
    bool

    Examples
    --------
    >>> from compiler.ir.space import Variable
    >>> s = FactoredSpace([Variable("x", ("a", "b"))])
    >>> m = sp.csr_matrix([[0.5, 0.5]]); factors(m, s, marginals(m, s))
    True
    """
    coo = sp.coo_matrix(matrix)
    if len(space.variables) == 1:
        return True
    digits = space.decode(coo.col)
    product = np.ones(coo.nnz)
    for i, marg in enumerate(margs):
        product *= marg[coo.row, digits[:, i]]
    if not np.allclose(product, coo.data, rtol=0.0, atol=atol):
        return False
    rows = coo.shape[0]
    mass_on_support = np.bincount(coo.row, weights=product, minlength=rows)
    row_mass = np.bincount(coo.row, weights=coo.data, minlength=rows)
    return bool(np.allclose(mass_on_support, row_mass, rtol=0.0, atol=atol))


def drop_independent_axes(
    table: np.ndarray, leading: int, atol: float = ATOL
) -> tuple[list[int], np.ndarray]:
    """Remove the leading axes along which ``table`` does not change.

    Parameters
    ----------
    table : numpy.ndarray
        A table whose first ``leading`` axes are conditioning variables (parents).
    leading : int
        How many axes may be dropped; later axes (the child's values) are always kept.
    atol : float
        Two slices closer than this count as equal.

    Returns
    -------
    (list of int, numpy.ndarray)
        The kept leading axes (increasing positions) and the table restricted to them.

    Examples
    --------
    >>> t = np.array([[[0.9, 0.1], [0.2, 0.8]]] * 3)   # axis 0 is irrelevant
    >>> kept, small = drop_independent_axes(t, 2)
    >>> kept, small.shape
    ([1], (2, 2))
    """
    kept: list[int] = []
    reduced = table
    axis = 0
    for original in range(leading):
        spread = reduced.max(axis=axis) - reduced.min(axis=axis)
        if reduced.shape[axis] > 1 and spread.size and float(spread.max()) > atol:
            kept.append(original)
            axis += 1
        else:
            reduced = np.take(reduced, 0, axis=axis)
    return kept, reduced
