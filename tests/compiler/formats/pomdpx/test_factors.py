"""FactorTable (POMDPX Entries: values, ``*``, ``-``, identity, later Entries overwriting)
agrees with a naive dense table, and expand() with the product of dense conditionals."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from compiler.formats.pomdpx.factors import DASH, STAR, FactorTable, expand

VALUES = st.sampled_from([0.0, 0.25, 0.5, 1.0])


@st.composite
def entries(draw):
    sizes = draw(st.lists(st.integers(1, 3), min_size=1, max_size=4))
    blocks = []
    for _ in range(draw(st.integers(1, 8))):
        positions = [draw(st.sampled_from([STAR, DASH, *range(n)])) for n in sizes]
        identity = (
            len(sizes) >= 2
            and sizes[-1] == sizes[-2]
            and positions[-2:] == [DASH, DASH]
            and draw(st.booleans())
        )
        n_values = int(np.prod([n for p, n in zip(positions, sizes, strict=True) if p == DASH]))
        values = (
            None
            if identity
            else np.array(draw(st.lists(VALUES, min_size=n_values, max_size=n_values)))
        )
        blocks.append((positions, values))
    return sizes, blocks


def naive(sizes, blocks):
    table = np.zeros(sizes)
    for positions, values in blocks:
        index = tuple(slice(None) if p < 0 else p for p in positions)
        open_axes = [(p, n) for p, n in zip(positions, sizes, strict=True) if p < 0]
        if values is None:  # identity over the last two axes, whatever the others
            shape = [1] * (len(open_axes) - 2) + [sizes[-1], sizes[-1]]
            block = np.eye(sizes[-1]).reshape(shape)
        else:
            block = values.reshape([n if p == DASH else 1 for p, n in open_axes])
        table[index] = np.broadcast_to(block, [n for _, n in open_axes])
    return table


def dense(table, sizes):
    out = np.zeros(int(np.prod(sizes)))
    out[table.row_keys * sizes[-1] + table.cols] = table.values
    return out.reshape(sizes)


@given(entries())
def test_factor_table_resolves_entries_like_a_dense_table(case):
    sizes, blocks = case
    table = FactorTable(sizes)
    for number, (positions, values) in enumerate(blocks):
        if values is None:
            table.set_identity(positions, number)
        elif values.size == 1 and min(positions) >= 0:
            table.set_single(positions, float(values[0]), number)
        else:
            table.set_block(positions, values, number)
    table.build()
    assert np.array_equal(dense(table, sizes), naive(sizes, blocks))


def test_expand_multiplies_conditionals_row_by_row():
    rng = np.random.default_rng(3)
    px = rng.dirichlet(np.ones(3))
    py_x = rng.dirichlet(np.ones(2), size=3)
    fx, fy = FactorTable([3]), FactorTable([3, 2])
    fx.set_block([DASH], px, entry=0)
    fy.set_block([DASH, DASH], py_x.ravel(), entry=0)
    fx.build()
    fy.build()
    digits, p = expand({"start": np.zeros(1, dtype=np.int64)}, np.ones(1), fx, [], "x")
    digits, p = expand(digits, p, fy, ["x"], "y")
    joint = np.zeros((3, 2))
    joint[digits["x"], digits["y"]] = p
    assert np.allclose(joint, px[:, None] * py_x)
