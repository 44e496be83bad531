"""Checks every exporter runs before writing: no consumer can be trusted to check.

Storm reads DRN rows without summing them, pyRDDLGym checks a ``Discrete`` only on the branch
it samples, and classical planners never see probabilities at all, so a broken model would
be exported silently. :func:`require_well_formed` refuses it with the first offending row.

Examples
--------
>>> import numpy as np
>>> from compiler.model import Model
>>> from compiler.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
>>> Z = FactoredSpace.flat(["z"], "observation")
>>> m = Model(S, A, Z, [np.array([[1.0, 0.0], [0.5, 0.4]])], [np.ones((2, 1))],
...           np.zeros((2, 1)), [1.0, 0.0], 0.9)
>>> require_well_formed(m, "rddl")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
compiler.errors.ValidationError: error: cannot export to rddl: T[go] row 'b' sums to 0.9, not 1 ...
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..errors import ValidationError
from ..model import Model

#: Row sums may differ from 1 by this much (Cassandra's parsers allow 1e-5).
ROW_TOLERANCE = 1e-6


def _bad_row(matrix: sp.csr_matrix) -> tuple[int, str] | None:
    """The first row with a negative entry or a sum off 1, and what is wrong with it."""
    if matrix.nnz and matrix.data.min() < 0:
        first = int(np.flatnonzero(matrix.data < 0)[0])
        return int(np.searchsorted(matrix.indptr, first, side="right")) - 1, "has a negative entry"
    sums = np.asarray(matrix.sum(axis=1)).ravel()
    bad = np.flatnonzero(np.abs(sums - 1.0) > ROW_TOLERANCE)
    return (int(bad[0]), f"sums to {sums[bad[0]]:.6g}, not 1") if bad.size else None


def require_well_formed(model: Model, format_name: str) -> None:
    """Raise :class:`ValidationError` unless T, O and b0 are distributions and R, γ are finite.

    Parameters
    ----------
    model : Model
        The model about to be exported.
    format_name : str
        Named in the message (``"rddl"``, ``"drn"``, ...).

    Raises
    ------
    ValidationError
        Naming the first non-stochastic row (action and state names) or bad scalar.
    """
    prefix = f"cannot export to {format_name}: "
    for kind, mats in (("T", model.T), ("O", model.O)):
        for a, matrix in enumerate(mats):
            bad = _bad_row(matrix)
            if bad is not None:
                row, problem = bad
                raise ValidationError(
                    f"{prefix}{kind}[{model.actions.name(a)}] row "
                    f"'{model.states.name(row)}' {problem}",
                    hint="fix the model, e.g. normalise that row",
                )
    if abs(float(model.b0.sum()) - 1.0) > ROW_TOLERANCE or model.b0.min() < 0:
        raise ValidationError(f"{prefix}the initial belief b0 is not a distribution")
    if not np.all(np.isfinite(model.R)):
        raise ValidationError(f"{prefix}R holds a non-finite reward")
    if not 0.0 < model.discount <= 1.0:
        raise ValidationError(f"{prefix}discount {model.discount} is outside (0, 1]")
