"""Property tests of the lower tier on random small factored spaces and random op lists."""

import itertools

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import Op, apply_ops, trace_entry

ACTIONS = FactoredSpace.flat(["a0", "a1"], "action")
PROBABILITY = st.floats(0.05, 1.0)


@st.composite
def spaces(draw):
    sizes = draw(st.lists(st.integers(1, 3), min_size=1, max_size=3))
    return FactoredSpace(
        Variable(f"v{i}", tuple(f"x{i}{j}" for j in range(n))) for i, n in enumerate(sizes)
    )


@st.composite
def patterns(draw, space):
    pattern = {}
    for variable in space.variables:
        if draw(st.booleans()):
            chosen = draw(st.lists(st.sampled_from(variable.values), min_size=1, unique=True))
            pattern[variable.name] = chosen
    return pattern


@st.composite
def effects(draw, space):
    effect = {}
    for variable in space.variables:
        if draw(st.booleans()):
            effect[variable.name] = draw(st.sampled_from(variable.values))
    return effect


@st.composite
def stochastic_matrices(draw, n):
    rows = [draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n)) for _ in range(n)]
    matrix = np.array(rows) + 1e-3  # every row keeps some mass
    return (matrix / matrix.sum(axis=1, keepdims=True)).tolist()


@st.composite
def mass_preserving_ops(draw, space, table="T"):
    """Ops that keep stochastic rows stochastic."""
    kind = draw(
        st.sampled_from(
            ["effect", "gaussian", "interpolate"] + (["frame", "product"] if table == "T" else [])
        )
    )
    actions = draw(st.sampled_from(["*", "a0", "a1"]))
    rows = draw(patterns(space))
    col_space = space
    if kind == "effect":
        params = {"effect": draw(effects(col_space)), "probability": draw(PROBABILITY)}
    elif kind == "gaussian":
        variable = draw(st.sampled_from(col_space.variables))
        params = {
            "variable": variable.name,
            "sigma": draw(st.floats(0.3, 2.0)),
            "shift": draw(st.integers(-1, 1)),
            "boundary": draw(st.sampled_from(["renormalize", "clip"])),
        }
    elif kind == "interpolate":
        params = {"toward": draw(st.sampled_from(["a0", "a1"])), "weight": draw(PROBABILITY)}
    elif kind == "frame":
        params = {"effect": draw(effects(space))}
    else:
        chosen = draw(st.lists(st.sampled_from(space.variables), min_size=1, unique=True))
        params = {"factors": {v.name: draw(stochastic_matrices(v.size)) for v in chosen}}
    return Op(kind, table, actions, rows, "*", params)


@st.composite
def arithmetic_ops(draw, space):
    """set / add / scale / multiply with positive numbers on random patterns."""
    kind = draw(st.sampled_from(["set", "add", "scale", "multiply"]))
    actions = draw(st.sampled_from(["*", "a0", "a1"]))
    rows, cols = draw(patterns(space)), draw(patterns(space))
    params = (
        {"factor": draw(st.floats(0.1, 2.0))}
        if kind == "scale"
        else {"value": draw(st.floats(0.01, 1.0))}
    )
    if kind in ("set", "add") and draw(st.booleans()):
        return Op(kind, "T", actions, rows, cols, {**params, "effect": draw(effects(space))})
    return Op(kind, "T", actions, rows, cols, params)


@st.composite
def models(draw, mixed=True):
    space = draw(spaces())
    pool = [mass_preserving_ops(space)] + ([arithmetic_ops(space)] if mixed else [])
    ops = draw(st.lists(st.one_of(*pool), max_size=8))
    return space, ops


def assert_stochastic(matrices):
    for matrix in matrices:
        np.testing.assert_allclose(np.asarray(matrix.sum(axis=1)).ravel(), 1.0, atol=1e-12)
        assert (matrix.data >= 0).all()


@settings(max_examples=60, deadline=None)
@given(models(mixed=True))
def test_random_compositions_then_normalize_give_stochastic_rows(case):
    space, ops = case
    result = apply_ops(space, ops + [Op("normalize", "T")], actions=ACTIONS)
    assert_stochastic(result.T)


@settings(max_examples=60, deadline=None)
@given(models(mixed=False))
def test_mass_preserving_functions_keep_rows_stochastic_without_normalize(case):
    space, ops = case
    assert_stochastic(apply_ops(space, ops, actions=ACTIONS).T)


@settings(max_examples=40, deadline=None)
@given(st.data())
def test_random_observation_ops_then_normalize_give_stochastic_rows(data):
    space = data.draw(spaces())
    metrics = {v.name: data.draw(stochastic_matrices(v.size)) for v in space.variables}
    ops = [Op("similarity", "O", params={"metrics": metrics})]
    ops += data.draw(st.lists(mass_preserving_ops(space, "O"), max_size=5))
    ops.append(
        Op(
            "scale",
            "O",
            rows=data.draw(patterns(space)),
            params={"factor": data.draw(st.floats(0.1, 3.0))},
        )
    )
    ops.append(Op("normalize", "O"))
    assert_stochastic(apply_ops(space, ops, actions=ACTIONS, observations=space).O)


def dense_reference(space, ops):
    """Entry arithmetic evaluated densely, entry by entry, straight from the definitions."""
    T = [np.eye(space.size) for _ in range(ACTIONS.size)]
    for op in ops:
        rows, cols = space.select(op.rows), set(space.select(op.cols).tolist())
        for a in ACTIONS.select(op.actions):
            for r in rows:
                if "effect" in op.params:
                    values = space.values_of(r)
                    values.update(op.params["effect"])
                    targets = [space.index([values[v.name] for v in space.variables])]
                    targets = [c for c in targets if c in cols]
                else:
                    targets = sorted(cols)
                for c in targets:
                    if op.function == "set":
                        T[a][r, c] = op.params["value"]
                    elif op.function == "add":
                        T[a][r, c] += op.params["value"]
                    elif op.function == "scale":
                        T[a][r, c] *= op.params["factor"]
                    else:
                        T[a][r, c] *= op.params["value"]
    return T


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_sparse_entry_arithmetic_equals_the_dense_definition(data):
    space = data.draw(spaces())
    ops = data.draw(st.lists(arithmetic_ops(space), max_size=6))
    result = apply_ops(space, ops, actions=ACTIONS)
    for mine, reference in zip(result.T, dense_reference(space, ops), strict=True):
        np.testing.assert_allclose(mine.toarray(), reference, rtol=1e-12, atol=1e-15)


@settings(max_examples=40, deadline=None)
@given(models(mixed=True), st.data())
def test_trace_ends_at_the_compiled_value(case, data):
    space, ops = case
    result = apply_ops(space, ops, actions=ACTIONS)
    a = data.draw(st.integers(0, ACTIONS.size - 1))
    r = data.draw(st.integers(0, space.size - 1))
    c = data.draw(st.integers(0, space.size - 1))
    steps = trace_entry(
        (space, ACTIONS, FactoredSpace.flat(["none"], "observation")), "T", a, r, c, ops=ops
    )
    final = result.T[a][r, c]
    if steps:
        assert steps[-1].value_after == final
        for before, after in itertools.pairwise(steps):
            assert before.value_after == after.value_before
    else:
        assert final == (1.0 if r == c else 0.0)
