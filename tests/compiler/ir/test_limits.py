"""The size limits (compiler.ir.limits): where a space is built, and read from the environment."""

from __future__ import annotations

import pytest

from compiler.ir import limits
from compiler.ir.limits import INDEX_CEILING, LimitError, Limits, using
from compiler.ir.space import FactoredSpace, Variable


def _space(n_variables: int, n_values: int = 10) -> FactoredSpace:
    return FactoredSpace(
        Variable(f"x{k}", tuple(f"v{i}" for i in range(n_values))) for k in range(n_variables)
    )


def test_a_space_over_the_limit_is_refused_with_exact_counts_before_any_allocation():
    with pytest.raises(LimitError) as caught:
        _space(20)  # 10^20 overflows int64: the product is taken in Python integers
    assert caught.value.message == (
        "the state space has 100,000,000,000,000,000,000 states (20 variables); "
        "the limit is 1,000,000"
    )
    assert caught.value.hint == "raise it with --max-states N or POMDPC_MAX_STATES"


def test_the_largest_valid_benchmark_fits_the_default():
    assert limits.DEFAULT_MAX_STATES >= 249_856  # RockSample_11_11.pomdpx
    assert FactoredSpace([Variable("robot", [f"r{i}" for i in range(122)])] * 1).size == 122


def test_flat_spaces_name_what_they_count():
    with using(Limits(max_states=2)):
        with pytest.raises(LimitError, match="the action space has 3 actions"):
            FactoredSpace.flat(["a", "b", "c"], "action")
        with pytest.raises(LimitError, match="the observation space has 5 observations"):
            FactoredSpace.numbered(5, "o", "observation")


def test_using_restores_the_previous_limits():
    before = limits.current()
    with using(before.replace(max_states=3)):
        assert limits.current().max_states == 3
    assert limits.current() == before


def test_the_environment_overrides_the_defaults_and_bad_values_are_ignored():
    read = Limits.from_environment({"POMDPC_MAX_STATES": "2e6", "POMDPC_MAX_NONZEROS": "-1"})
    assert read.max_states == 2_000_000
    assert read.max_nonzeros == limits.DEFAULT_MAX_NONZEROS


def test_no_limit_lets_a_space_past_64_bit_indexing():
    with using(Limits(max_states=10**30)), pytest.raises(LimitError) as caught:
        limits.check_space_size(INDEX_CEILING + 1, 1)
    assert "64-bit" in caught.value.hint
