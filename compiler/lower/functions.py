"""The lower-tier matrix functions (seed 002, IV.F): what each ``Op.function`` does.

Every function edits the matrix of one table (``T``, ``O`` or ``R``) of one action, restricted
to the rows an op's ``rows`` pattern selects (and the columns its ``cols`` pattern selects),
and returns the flat keys it wrote (for provenance and tracing). They are called by
:func:`compiler.lower.build.compile_ops` once per action the op's ``actions`` pattern selects; users
name them in scenario YAML (``function: set``) or build :class:`compiler.lower.build.Op` objects.

The examples use :func:`compiler.lower.build.apply_ops`, which runs a list of ops on a tiny space
with a single action.

Examples
--------
>>> sorted(FUNCTIONS)[:4]
['add', 'effect', 'frame', 'gaussian']
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from compiler.lower.call import OpCall, apply_effect, parse_effect, rowwise_product, variable_matrix
from compiler.lower.table import union_keys

Function = Callable[[OpCall], np.ndarray]


@dataclass(frozen=True)
class LowerFunction:
    """A registered lower-tier function: its implementation, tables and parameters."""

    apply: Function
    tables: str
    params: frozenset[str]
    summary: str


# -- entry arithmetic ------------------------------------------------------------------------
def _enumerated(call: OpCall, fixed: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Target keys and their ``value``/``values`` (or ``fixed``) for set, add and multiply.

    With an ``effect`` (``T`` only) the targets are ``(s, effect(s))`` for every selected
    from-state ``s`` whose end state passes ``cols``; otherwise the block ``rows x cols``.
    """
    rows, store = call.rows, call.store
    if "effect" in call.params:
        if call.table != "T":
            call.fail("'effect' (an end state relative to the from-state) applies to T only")
        parts = parse_effect(call.states, call.params["effect"], call.fail)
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


def _selected_positions(call: OpCall) -> np.ndarray:
    return call.store.positions(call.rows, call.col_mask())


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
    if "effect" not in call.params and "value" in call.params and "values" not in call.params:
        if call.number("value") == 0.0:  # clearing: never enumerate the (possibly huge) block
            found = _selected_positions(call)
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
    if "effect" in call.params:
        keys, _ = _enumerated(call, factor)
        call.store.merge(keys, factor, "multiply")
        return keys
    found = _selected_positions(call)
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


# -- whole rows ------------------------------------------------------------------------------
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
    if call.table != "T":
        call.fail("frame applies to T only")
    parts = parse_effect(call.states, call.params.get("effect", {}), call.fail)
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
    if call.table != "T":
        call.fail("product applies to T only")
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
    if call.table != "O":
        call.fail("similarity builds observation models: use it on table O")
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
    from compiler.errors import did_you_mean

    known = [v.name for v in call.states.variables]
    if name not in known:
        call.fail(
            f"observation variable '{observed}' has no state variable '{name}' to observe",
            "name one with {state: VARIABLE, metric: ...}; " + did_you_mean(name, known),
        )
    return known.index(name)


# -- redistributing the mass of each row -----------------------------------------------------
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
    if space is None:
        call.fail("effect moves probability mass: use it on T or O")
    parts = parse_effect(space, call.params.get("effect"), call.fail)
    p = call.number("probability", low=0.0, high=1.0)
    store = call.store
    found = _selected_positions(call)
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
    if space is None:
        call.fail("gaussian spreads probability mass: use it on T or O")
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
    found = _selected_positions(call)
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


def _column_variable(call: OpCall, space, name) -> int:  # noqa: ANN001
    from compiler.ir.space import PatternError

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


def _entry_params(*extra: str) -> frozenset[str]:
    return frozenset({"value", "values", "effect", *extra})


#: Every lower-tier function by name; ``tables`` lists the tables it may edit.
FUNCTIONS: dict[str, LowerFunction] = {
    "set": LowerFunction(op_set, "TOR", _entry_params(), "overwrite entries"),
    "add": LowerFunction(op_add, "TOR", _entry_params(), "add to entries"),
    "scale": LowerFunction(
        op_scale, "TOR", frozenset({"factor", "effect"}), "multiply stored entries by a factor"
    ),
    "multiply": LowerFunction(op_multiply, "TOR", _entry_params(), "multiply entrywise"),
    "normalize": LowerFunction(op_normalize, "TO", frozenset(), "divide rows by their sums"),
    "frame": LowerFunction(op_frame, "T", frozenset({"effect"}), "rows to the frame axiom"),
    "product": LowerFunction(
        op_product, "T", frozenset({"factors"}), "rows from per-variable transition tables"
    ),
    "similarity": LowerFunction(
        op_similarity, "O", frozenset({"metrics"}), "rows from per-modality similarity metrics"
    ),
    "effect": LowerFunction(
        op_effect, "TO", frozenset({"effect", "probability"}), "move mass along an effect"
    ),
    "gaussian": LowerFunction(
        op_gaussian,
        "TO",
        frozenset({"variable", "sigma", "shift", "cutoff", "boundary"}),
        "spread mass over an ordered variable",
    ),
    "interpolate": LowerFunction(
        op_interpolate, "TOR", frozenset({"toward", "weight"}), "blend with another action"
    ),
}
