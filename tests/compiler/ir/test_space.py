import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from compiler.ir.space import FactoredSpace, PatternError, Variable


def small_space(sizes):
    return FactoredSpace(
        Variable(f"v{i}", tuple(f"x{i}_{j}" for j in range(n))) for i, n in enumerate(sizes)
    )


def test_mixed_radix_last_variable_fastest():
    space = small_space([2, 3, 4])
    assert space.size == 24
    for flat, digits in enumerate(itertools.product(range(2), range(3), range(4))):
        assert space.decode(flat).tolist() == list(digits)
        assert space.encode(list(digits)) == flat
    assert flat == int(np.ravel_multi_index(digits, (2, 3, 4)))


def test_names_round_trip():
    space = small_space([2, 3])
    for i, name in enumerate(space.names()):
        assert space.index(name) == i
    assert space.name(5) == "x0_1|x1_2"


def test_unknown_value_hints():
    space = FactoredSpace([Variable("navigation", ("Kitchen", "Hall"))])
    with pytest.raises(PatternError) as info:
        space.select({"navigation": "Kitchn"})
    assert "did you mean 'Kitchen'?" in str(info.value)
    with pytest.raises(PatternError, match="unknown variable 'nav'"):
        space.select({"nav": "Hall"})


@given(
    sizes=st.lists(st.integers(1, 4), min_size=1, max_size=4),
    data=st.data(),
)
def test_select_matches_brute_force(sizes, data):
    space = small_space(sizes)
    chosen = []
    for i, n in enumerate(sizes):
        kind = data.draw(st.sampled_from(["*", "one", "many"]))
        if kind == "*":
            chosen.append("*")
        elif kind == "one":
            chosen.append(f"x{i}_{data.draw(st.integers(0, n - 1))}")
        else:
            picks = data.draw(st.lists(st.integers(0, n - 1), min_size=1, unique=True))
            chosen.append([f"x{i}_{j}" for j in picks])
    pattern = {f"v{i}": c for i, c in enumerate(chosen)}
    expected = [
        flat
        for flat in range(space.size)
        if all(
            c == "*" or (space.name(flat).split("|")[i] in (c if isinstance(c, list) else [c]))
            for i, c in enumerate(chosen)
        )
    ]
    assert space.select(pattern).tolist() == expected
    as_string = "|".join(c if isinstance(c, str) else ",".join(c) for c in chosen)
    if len(sizes) > 1:
        assert space.select(as_string).tolist() == expected


def test_select_large_space_without_enumeration():
    space = small_space([10] * 6)  # 10^6 elements
    rows = space.select({"v0": "x0_3", "v5": "x5_7"})
    assert len(rows) == 10**4
    assert all(space.name(int(r)).startswith("x0_3|") for r in rows[:50])
