"""Checks every exporter runs before writing: no consumer can be trusted to check.

Storm reads DRN rows without summing them, pyRDDLGym checks a ``Discrete`` only on the branch
it samples, and classical planners never see probabilities at all, so a broken model would
be exported silently. :func:`require_well_formed` refuses it with the first error of
:func:`compiler.ir.check.check_model`.

Rows within the ``typed`` tolerance of :data:`compiler.ir.check.TOLERANCES` (the classic
benchmarks hold rows such as ``0.066667 * 15``) are accepted, and :func:`normalised` rescales
them to sum to 1 in double precision, which pyRDDLGym (``np.allclose``) and pypddl (sum at
most 1) need.

Examples
--------
>>> import numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
>>> Z = FactoredSpace.flat(["z"], "observation")
>>> m = Model(S, A, Z, [np.array([[1.0, 0.0], [0.5, 0.4]])], [np.ones((2, 1))],
...           np.zeros((2, 1)), [1.0, 0.0], 0.9)
>>> require_well_formed(m, "rddl")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
compiler.errors.ValidationError: error: cannot export to rddl: the T row of action 'go' from state 'b' sums to 0.9, not 1 ...
"""  # noqa: E501

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

from compiler.errors import ValidationError
from compiler.ir.check import TOLERANCES, Diagnostic, check_model, errors, row_sums
from compiler.ir.model import Model

#: Which error an export reports first: rows of T, then of O, then b0, R and the discount.
REPORT_ORDER = {"T": 0, "O": 1, "b0": 2, "R": 3}


def _rescaled(matrix: sp.csr_matrix) -> sp.csr_matrix:
    sums = row_sums(matrix)
    return sp.csr_matrix(sp.diags(1.0 / np.where(sums > 0, sums, 1.0)) @ matrix)


def normalised(model: Model, format_name: str) -> Model:
    """Check ``model`` (:func:`require_well_formed`) and return it with every row summing to 1.

    Parameters
    ----------
    model : Model
    format_name : str
        Named in error messages.

    Returns
    -------
    Model
        ``model`` itself if nothing needs rescaling, else a copy with rescaled T, O and b0.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["go"], "action")
    >>> m = Model(S, A, FactoredSpace.flat(["z"], "o"), [[[0.333333, 0.666666], [0, 1]]],
    ...           [np.ones((2, 1))], np.zeros((2, 1)), [1.0, 0.0], 0.9)
    >>> float(normalised(m, "drn").T[0].sum(axis=1).max())
    1.0
    """
    require_well_formed(model, format_name)
    exact = (
        all(np.array_equal(row_sums(m), np.ones(m.shape[0])) for m in (*model.T, *model.O))
        and float(model.b0.sum()) == 1.0
    )
    if exact:
        return model
    return dataclasses.replace(
        model,
        T=[_rescaled(t) for t in model.T],
        O=[_rescaled(o) for o in model.O],
        b0=model.b0 / model.b0.sum(),
    )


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

    Examples
    --------
    >>> from compiler.ir.examples import valve
    >>> require_well_formed(valve(), "drn")  # silent when the model is fine
    """
    found = errors(check_model(model, TOLERANCES.typed, reachability=False))
    if found:
        first = min(found, key=_report_rank)
        hint = "fix the model, e.g. normalise that row" if first.table in ("T", "O") else None
        raise ValidationError(f"cannot export to {format_name}: {first.message}", hint=hint)


def _report_rank(diagnostic: Diagnostic) -> int:
    return REPORT_ORDER.get(diagnostic.table or "", len(REPORT_ORDER))
