"""The readers check declared sizes against compiler.ir.limits before allocating."""

from __future__ import annotations

import warnings

import pytest

from compiler.errors import PomdpcError, PomdpcWarning
from compiler.formats.cassandra.file import read as read_pomdp
from compiler.formats.cassandra.parser import CassandraParser
from compiler.formats.pomdpx.file import read as read_pomdpx
from compiler.ir.limits import Limits, using
from tests.conftest import BENCHMARK_MODELS, needs_shared

DECLARED = (
    "discount: 0.95\nvalues: reward\nstates: {n}\nactions: a\nobservations: 2\nstart: uniform\n"
)


def _parse(text: str):  # noqa: ANN202 - the parser's raw model
    return CassandraParser(text, "m.pomdp").parse()


def test_a_declared_count_over_the_limit_is_refused_at_its_line():
    with pytest.raises(PomdpcError) as caught:
        _parse(DECLARED.format(n=100_000_000) + "T: a uniform\nO: a uniform\n")
    assert str(caught.value.location) == "m.pomdp:3:1"
    assert "100,000,000 states" in caught.value.message


def test_raising_the_limit_lets_the_same_count_through_to_the_next_check():
    text = DECLARED.format(n=2_000) + "T: a uniform\nO: a uniform\n"
    with using(Limits(max_states=1_000)), pytest.raises(PomdpcError, match="2,000 states"):
        _parse(text)
    with using(Limits(max_nonzeros=1_000_000)), pytest.raises(PomdpcError) as caught:
        _parse(text)  # T: a uniform writes 2,000 x 2,000 entries
    assert "would write 4,00" in caught.value.message
    assert _parse(text).T[0].nnz == 4_000_000


def test_wildcard_statements_count_together():
    text = DECLARED.format(n=1_000) + "T: a : * uniform\n" * 3 + "O: a uniform\n"
    with using(Limits(max_nonzeros=2_500_000)), pytest.raises(PomdpcError) as caught:
        _parse(text)
    assert str(caught.value.location) == "m.pomdp:9:1"  # the third, which passes the limit


def test_pomdpx_state_variables_are_counted_at_the_one_that_passes_the_limit(tmp_path):
    values = " ".join(f"v{i}" for i in range(10))
    state_vars = "".join(
        f'<StateVar vnamePrev="x{k}" vnameCurr="y{k}"><ValueEnum>{values}</ValueEnum></StateVar>\n'
        for k in range(4)
    )
    path = tmp_path / "m.pomdpx"
    path.write_text(
        '<pomdpx version="0.1">\n<Discount>0.9</Discount>\n<Variable>\n'
        f'{state_vars}<ActionVar vname="a"><ValueEnum>go</ValueEnum></ActionVar>\n'
        "</Variable>\n</pomdpx>\n"
    )
    with using(Limits(max_states=999)), pytest.raises(PomdpcError) as caught:
        read_pomdpx(path)
    assert caught.value.location.line == 6  # the third StateVar: 1,000 states
    assert "1,000 states (3 variables); the limit is 999" in caught.value.message


@needs_shared
def test_every_benchmark_fits_the_default_limits():
    for path in sorted(BENCHMARK_MODELS.glob("*.[pP][oO][mM][dD][pP]")):
        if path.stat().st_size > 5_000_000:
            continue  # the big RockSamples are loaded by test_benchmarks.py (slow tests)
        with warnings.catch_warnings():
            # Their documented quirks warn; pomdpx/test_benchmarks.py checks those warnings.
            warnings.simplefilter("ignore", PomdpcWarning)
            assert read_pomdp(path).num_states <= 1_000_000
