"""Lower-tier functions that redistribute the mass already in each row: ``effect``, ``gaussian``
and ``interpolate``.

Row sums are kept, so independent stochastic effects superimpose by composition in op order.

Examples
--------
>>> from compiler.lower.build import Op, apply_ops
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["a", "b"])
>>> op = Op("effect", "T", params={"effect": {"state": "b"}, "probability": 0.25})
>>> apply_ops(S, [op]).T[0].toarray().tolist()
[[0.75, 0.25], [0.0, 1.0]]
"""

from __future__ import annotations

from typing import Any

import numpy as np

from compiler.ir.space import FactoredSpace, PatternError
from compiler.lower.call import OpCall
from compiler.lower.effects import apply_effect
from compiler.lower.op import EFFECT_PARAM, parse_effect
from compiler.lower.table import union_keys


def op_effect(call: OpCall) -> np.ndarray:
    """``effect``: with ``probability`` p, move each selected entry's mass along an effect.

    For every stored entry ``(s, c)`` in the selection, ``p`` of its mass moves to
    ``effect(c)`` (the named variables of the column set, the others kept); ``1 - p`` stays.
    On ``T`` this composes a stochastic effect after the dynamics so far (superimposing
    independent building blocks), on ``O`` it shifts observation mass. Row sums are kept.

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("nav", ("R1", "R2")),
    ...                    Variable("dialog", ("Facing", "Greeted"))])
    >>> op = Op("effect", "T", rows={"dialog": "Facing"},
    ...         params={"effect": {"dialog": "Greeted"}, "probability": 0.8})
    >>> apply_ops(S, [op]).T[0].toarray()[S.index("R1|Facing")].round(3).tolist()
    [0.2, 0.8, 0.0, 0.0]
    """
    space = call.col_space
    assert space is not None  # T or O only (check_op)
    parts = parse_effect(space, call.params.get(EFFECT_PARAM))
    p = call.number("probability", low=0.0, high=1.0)
    store = call.store
    found = call.selected_positions()
    keys, values = store.keys[found].copy(), store.values[found].copy()
    rows, cols = store.split(keys)
    moved = store.key(rows, apply_effect(space, cols, parts))
    store.values[found] *= 1.0 - p
    store.add_entries(moved, p * values)
    return union_keys(keys, moved)


def op_gaussian(call: OpCall) -> np.ndarray:
    """``gaussian``: spread each selected entry's mass over an ordered variable.

    Parameters: ``variable`` (of the column space: states for T, observations for O),
    ``sigma`` > 0, ``shift`` (mean offset in values, default 0), ``cutoff`` (window half-width
    in sigmas, default 3), ``boundary``: ``"renormalize"`` (default: the kernel is cut at the
    ends and renormalised) or ``"clip"`` (mass beyond an end piles on the end value). An
    entry at value ``v`` sends weight ``exp(-(j - v - shift)^2 / 2 sigma^2)`` to value ``j``.

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("pos", ("0", "1", "2", "3", "4"))])
    >>> op = Op("gaussian", "T", params={"variable": "pos", "sigma": 1.0, "cutoff": 1})
    >>> apply_ops(S, [op]).T[0].toarray()[2].round(3).tolist()
    [0.0, 0.274, 0.452, 0.274, 0.0]
    """
    space = call.col_space
    assert space is not None  # T or O only (check_op)
    name = call.params.get("variable")
    position = _column_variable(call, space, name)
    sigma = call.number("sigma", positive=True)
    shift = call.number("shift", 0.0)
    cutoff = call.number("cutoff", 3.0, positive=True)
    boundary = call.params.get("boundary", "renormalize")
    if boundary not in ("renormalize", "clip"):
        call.fail(f"boundary must be 'renormalize' or 'clip', not {boundary!r}")
    size, stride = int(space.sizes[position]), int(space.strides[position])
    store = call.store
    found = call.selected_positions()
    keys, values = store.keys[found].copy(), store.values[found].copy()
    rows, cols = store.split(keys)
    digit = (cols // stride) % size
    # the window is centred on the mean (shift), cutoff sigmas either side
    offsets = np.arange(np.floor(shift - cutoff * sigma), np.ceil(shift + cutoff * sigma) + 1)
    kernel = np.exp(-((offsets - shift) ** 2) / (2.0 * sigma**2))
    target = digit[:, None] + offsets.astype(np.int64)[None, :]
    weights = np.broadcast_to(kernel, target.shape).copy()
    if boundary == "renormalize":
        weights[(target < 0) | (target >= size)] = 0.0
        totals = weights.sum(axis=1, keepdims=True)
        if (totals <= 0).any():
            call.fail(
                f"the gaussian window (shift {shift:g}) lies outside '{name}' entirely",
                "use boundary: clip or a smaller shift",
            )
        weights /= totals
    else:
        weights /= kernel.sum()
        target = np.clip(target, 0, size - 1)
    new_cols = cols[:, None] + (target - digit[:, None]) * stride
    new_keys = store.key(np.broadcast_to(rows[:, None], target.shape), new_cols).ravel()
    new_values = (values[:, None] * weights).ravel()
    keep = new_values > 0
    store.delete(found)
    store.add_entries(new_keys[keep], new_values[keep])
    return union_keys(keys, new_keys[keep])


def _column_variable(call: OpCall, space: FactoredSpace, name: Any) -> int:
    if name is None:
        call.fail("missing parameter 'variable' (an ordered variable of the column space)")
    try:
        return space.position(str(name))
    except PatternError as exc:
        call.fail(f"variable: {exc.message}", exc.hint or None)


def op_interpolate(call: OpCall) -> np.ndarray:
    """``interpolate``: blend the selection with another action's table of the same kind.

    ``toward`` names the other action, ``weight`` w in [0, 1]: each selected entry becomes
    ``(1 - w) * this + w * other`` (both as left by the ops so far). Stochastic rows stay
    stochastic.

    Examples
    --------
    >>> from compiler.lower.build import Op, apply_ops
    >>> from compiler.ir.space import FactoredSpace
    >>> S, A = FactoredSpace.flat(["a", "b"]), FactoredSpace.flat(["stay", "flip"], "action")
    >>> ops = [Op("set", "T", actions="flip", params={"values": [[0, 1], [1, 0]]}),
    ...        Op("interpolate", "T", actions="stay", params={"toward": "flip", "weight": 0.25})]
    >>> apply_ops(S, ops, actions=A).T[0].toarray().tolist()
    [[0.75, 0.25], [0.25, 0.75]]
    """
    other = call.other_table(call.other_action("toward"))
    w = call.number("weight", low=0.0, high=1.0)
    mask = call.col_mask()
    store = call.store
    theirs = other.positions(call.rows, mask)
    their_keys, their_values = other.keys[theirs].copy(), other.values[theirs].copy()
    mine = store.positions(call.rows, mask)
    my_keys, my_values = store.keys[mine].copy(), store.values[mine].copy()
    store.delete(mine)
    store.add_entries(
        np.concatenate([my_keys, their_keys]),
        np.concatenate([(1.0 - w) * my_values, w * their_values]),
    )
    return union_keys(my_keys, their_keys)
