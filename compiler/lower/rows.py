"""Lower-tier functions that replace whole rows: ``frame`` (the frame axiom or a deterministic
effect), ``product`` (per-variable transition tables) and ``similarity`` (per-modality metrics).

Rows are built sparsely, one row-wise Kronecker product over the variables
(:func:`compiler.lower.effects.rowwise_product`), never over the product space.

Examples
--------
>>> from compiler.lower.build import Op, apply_ops
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"])
>>> apply_ops(S, [Op("product", "T", params={"factors": {"state": "uniform"}})]).T[0].toarray()
array([[0.5, 0.5],
       [0.5, 0.5]])
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp

from compiler.errors import did_you_mean
from compiler.lower.call import OpCall
from compiler.lower.effects import apply_effect, rowwise_product, variable_matrix
from compiler.lower.op import EFFECT_PARAM, parse_effect
from compiler.lower.table import union_keys


def _replace_rows(call: OpCall, keys: np.ndarray, values: np.ndarray) -> np.ndarray:
    if call.col_mask() is not None:
        call.fail(f"{call.op.function} defines whole rows; leave 'cols' as '*'")
    store = call.store
    found = store.row_positions(call.rows)
    old = store.keys[found]
    store.delete(found)
    store.add_entries(keys, values)
    return union_keys(old, keys)


def op_frame(call: OpCall) -> np.ndarray:
    """``frame``: reset the selected rows of T to the frame axiom (every variable stays).

    With ``effect`` the rows become the deterministic effect ``s -> effect(s)`` (named
    variables set, the others kept). Every T starts as the frame axiom, so ``frame`` is
    only needed to undo earlier ops or to write a deterministic effect.

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("door", ("open", "closed"))])
    >>> op = Op("frame", "T", params={"effect": {"door": "closed"}})
    >>> apply_ops(S, [op]).T[0].toarray().tolist()
    [[0.0, 1.0], [0.0, 1.0]]
    """
    parts = parse_effect(call.states, call.params.get(EFFECT_PARAM, {}))
    cols = apply_effect(call.states, call.rows, parts)
    return _replace_rows(call, call.store.key(call.rows, cols), np.ones(call.rows.size))


def op_product(call: OpCall) -> np.ndarray:
    """``product``: selected rows of T become the product of per-variable transition tables.

    ``factors: {variable: table}`` gives ``P(v' | v)`` for each listed variable (a nested
    list, ``{from: {to: p}}``, ``"identity"``, ``"uniform"`` or ``{gaussian: sigma}``);
    unlisted variables keep their value (frame axiom). Row ``s`` becomes
    ``T[s, s'] = prod_v P_v(s'_v | s_v)``, built sparsely (a row-wise Kronecker product).

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("x", ("0", "1")), Variable("y", ("0", "1"))])
    >>> op = Op("product", "T", params={"factors": {"x": [[0.5, 0.5], [0.0, 1.0]]}})
    >>> apply_ops(S, [op]).T[0].toarray()[0].tolist()       # from x=0,y=0
    [0.5, 0.0, 0.5, 0.0]
    """
    return _replace_rows(call, *call.once("rows", lambda: _product_rows(call)))


def _product_rows(call: OpCall) -> tuple[np.ndarray, np.ndarray]:
    spec = call.params.get("factors", {})
    if not isinstance(spec, Mapping):
        call.fail("parameter 'factors' must map variables to transition tables")
    for name in spec:
        call.select(call.states, {str(name): "*"}, "factors")  # unknown variable -> hint
    digits = call.states.decode(call.rows)
    factors = []
    for position, variable in enumerate(call.states.variables):
        table = spec.get(variable.name, "identity")
        matrix = variable_matrix(
            table,
            variable,
            variable,
            call.fail,
            f"factor '{variable.name}'",
            normalize_kernels=True,
        )
        factors.append((digits[:, position], matrix))
    rows, cols, values = rowwise_product(call.rows, factors, call.guard_size)
    return call.store.key(rows, cols), values


def op_similarity(call: OpCall) -> np.ndarray:
    """``similarity``: O rows from per-modality similarity metrics, combined as a product.

    ``metrics: {observation_variable: metric}`` where ``metric`` is a matrix over (values of
    the state variable of the same name) x (values of the observation variable), in any
    form :func:`op_product` accepts, or ``{state: state_variable, metric: ...}`` to name the
    observed state variable. Each modality gives ``O_mod(i, j) = m(i, j) / sum_j m(i, j)``
    (seed 002, IV.C); the end-state row ``s'`` is the product over observation variables,
    ``O[s', o] = prod_k O_k(s'_{src(k)}, o_k)``. Unlisted observation variables are
    uninformative (uniform).

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("speech", ("hello", "hold"))])
    >>> Z = FactoredSpace([Variable("speech", ("hello", "hold"))])
    >>> op = Op("similarity", "O", params={"metrics": {"speech": [[3, 1], [1, 3]]}})
    >>> apply_ops(S, [op], observations=Z).O[0].toarray().tolist()
    [[0.75, 0.25], [0.25, 0.75]]
    """
    return _replace_rows(call, *call.once("rows", lambda: _similarity_rows(call)))


def _similarity_rows(call: OpCall) -> tuple[np.ndarray, np.ndarray]:
    spec = call.params.get("metrics", {})
    if not isinstance(spec, Mapping):
        call.fail("parameter 'metrics' must map observation variables to similarity metrics")
    for name in spec:
        call.select(call.observations, {str(name): "*"}, "metrics")
    digits = call.states.decode(call.rows)
    factors = []
    for observed in call.observations.variables:
        if observed.name not in spec:
            uniform = np.full((1, observed.size), 1.0 / observed.size)
            factors.append((np.zeros(call.rows.size, dtype=np.int64), sp.csr_matrix(uniform)))
            continue
        metric = spec[observed.name]
        source = observed.name
        if isinstance(metric, Mapping) and "metric" in metric:
            source, metric = str(metric.get("state", source)), metric["metric"]
        position = _state_position(call, source, observed.name)
        state_variable = call.states.variables[position]
        what = f"metric '{observed.name}'"
        m = variable_matrix(
            metric, state_variable, observed, call.fail, what, normalize_kernels=False
        ).toarray()
        sums = m.sum(axis=1)
        if (sums <= 0).any():
            value = state_variable.values[int(np.flatnonzero(sums <= 0)[0])]
            call.fail(f"{what}: the row of state value '{value}' is all zero")
        factors.append((digits[:, position], sp.csr_matrix(m / sums[:, None])))
    unlisted = [z.name for z in call.observations.variables if z.name not in spec]
    hint = (
        (
            f"observation variables without a metric are uniform ({', '.join(unlisted)}); "
            "give them one, e.g. 'identity'"
        )
        if unlisted
        else "use sparser metrics"
    )
    rows, cols, values = rowwise_product(
        call.rows, factors, lambda count: call.guard_size(count, hint)
    )
    return call.store.key(rows, cols), values


def _state_position(call: OpCall, name: str, observed: str) -> int:
    known = [v.name for v in call.states.variables]
    if name not in known:
        call.fail(
            f"observation variable '{observed}' has no state variable '{name}' to observe",
            "name one with {state: VARIABLE, metric: ...}; " + did_you_mean(name, known),
        )
    return known.index(name)
