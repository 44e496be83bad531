"""Lower-tier functions that do arithmetic on entries: ``set``, ``add``, ``scale``, ``multiply``,
``normalize``.

Each edits the selected entries of one action's table in place and returns the flat keys it
wrote; :data:`compiler.lower.functions.FUNCTIONS` names them. The examples run them through
:func:`compiler.lower.build.apply_ops` on a tiny space with a single action.

Examples
--------
>>> from compiler.lower.build import Op, apply_ops
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"])
>>> apply_ops(S, [Op("set", "R", rows="a", params={"value": 2.0})]).R[:, 0].tolist()
[2.0, 0.0]
"""

from __future__ import annotations

import numpy as np

from compiler.lower.call import OpCall
from compiler.lower.effects import apply_effect
from compiler.lower.op import EFFECT_PARAM, parse_effect


def _enumerated(call: OpCall, fixed: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Target keys and their ``value``/``values`` (or ``fixed``) for set, add and multiply.

    With an ``effect`` (``T`` only) the targets are ``(s, effect(s))`` for every selected
    from-state ``s`` whose end state passes ``cols``; otherwise the block ``rows x cols``.
    """
    rows, store = call.rows, call.store
    if EFFECT_PARAM in call.params:  # on T only (check_op)
        parts = parse_effect(call.states, call.params[EFFECT_PARAM])
        cols = apply_effect(call.states, rows, parts)
        values = _block(call, (rows.size,), fixed)
        mask = call.col_mask()
        if mask is not None:
            keep = mask[cols]
            rows, cols, values = rows[keep], cols[keep], values[keep]
        return store.key(rows, cols), values
    cols = call.col_indices()
    call.guard_size(rows.size * cols.size)
    values = _block(call, (rows.size, cols.size), fixed)
    return store.key(rows[:, None], cols[None, :]).ravel(), values.ravel()


def _block(call: OpCall, shape: tuple[int, ...], fixed: float | None) -> np.ndarray:
    return call.block(shape) if fixed is None else np.full(shape, fixed)


def op_set(call: OpCall) -> np.ndarray:
    """``set``: overwrite the selected entries with ``value`` (or a ``values`` block).

    Parameters (``Op.params``): ``value`` or ``values``; optional ``effect`` (``T`` only):
    ``{variable: value}`` naming the end state relative to each from-state, the other
    variables keeping their value ("apply across the other modalities").

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("nav", ("R1", "R2")),
    ...                    Variable("dialog", ("Facing", "Greeted"))])
    >>> greet = Op("set", "T", rows={"dialog": "Facing"},
    ...            params={"effect": {"dialog": "Greeted"}, "value": 0.8})
    >>> stay = Op("set", "T", rows={"dialog": "Facing"}, params={"effect": {}, "value": 0.2})
    >>> T = apply_ops(S, [greet, stay]).T[0]
    >>> row = T[S.index("R2|Facing")].toarray().ravel()
    >>> float(row[S.index("R2|Greeted")]), float(row[S.index("R2|Facing")])
    (0.8, 0.2)
    """
    if EFFECT_PARAM not in call.params and "value" in call.params and "values" not in call.params:
        if call.number("value") == 0.0:  # clearing: never enumerate the (possibly huge) block
            found = call.selected_positions()
            written = call.store.keys[found]
            call.store.delete(found)
            return written
    keys, values = _enumerated(call)
    call.store.merge(keys, values, "set")
    return keys


def op_add(call: OpCall) -> np.ndarray:
    """``add``: add ``value`` (or a ``values`` block) to the selected entries.

    Parameters: as :func:`op_set`.

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"])
    >>> apply_ops(S, [Op("add", "R", rows="b", params={"value": -1.5})]).R[:, 0].tolist()
    [0.0, -1.5]
    """
    keys, values = _enumerated(call)
    call.store.merge(keys, values, "add")
    return keys


def _scale_by(call: OpCall, factor: float) -> np.ndarray:
    if EFFECT_PARAM in call.params:
        keys, _ = _enumerated(call, factor)
        call.store.merge(keys, factor, "multiply")
        return keys
    found = call.selected_positions()
    call.store.values[found] *= factor
    return call.store.keys[found]


def op_scale(call: OpCall) -> np.ndarray:
    """``scale``: multiply the selected stored entries by ``factor`` (zeros stay zero).

    Parameters: ``factor``; optional ``effect`` as in :func:`op_set`.

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"])
    >>> apply_ops(S, [Op("scale", "T", params={"factor": 0.5})]).T[0].toarray().tolist()
    [[0.5, 0.0], [0.0, 0.5]]
    """
    return _scale_by(call, call.number("factor"))


def op_multiply(call: OpCall) -> np.ndarray:
    """``multiply``: multiply the selected entries elementwise by ``value`` or ``values``.

    A scalar ``value`` acts like :func:`op_scale`; a ``values`` block (shape rows x cols of
    the selection) multiplies entry by entry. Absent entries are 0 and stay 0.

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"])
    >>> ops = [Op("set", "R", params={"value": 2.0}),
    ...        Op("multiply", "R", params={"values": [[1.0], [3.0]]})]
    >>> apply_ops(S, ops).R[:, 0].tolist()
    [2.0, 6.0]
    """
    if "values" not in call.params:
        return _scale_by(call, call.number("value"))
    keys, values = _enumerated(call)
    call.store.merge(keys, values, "multiply")
    return keys


def op_normalize(call: OpCall) -> np.ndarray:
    """``normalize``: divide each selected row of T or O by its sum (all-zero rows stay).

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"])
    >>> ops = [Op("set", "T", rows="a", cols="b", params={"value": 3.0}),
    ...        Op("normalize", "T")]
    >>> apply_ops(S, ops).T[0].toarray().tolist()
    [[0.25, 0.75], [0.0, 1.0]]
    """
    if call.col_mask() is not None:
        call.fail("normalize works on whole rows; leave 'cols' as '*'")
    store = call.store
    found = store.row_positions(call.rows)
    row_of = store.keys[found] // store.n_cols
    sums = np.bincount(row_of, weights=store.values[found], minlength=store.n_rows)[row_of]
    nonzero = sums != 0.0
    store.values[found[nonzero]] /= sums[nonzero]
    return store.keys[found]
