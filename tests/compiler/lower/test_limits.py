"""The lower tier's non-zero limit: one op's writes, |S| x |A|, and growth across ops."""

from __future__ import annotations

import subprocess
import sys

import pytest

from compiler.errors import ScenarioError
from compiler.ir.limits import LimitError, Limits, using
from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import apply_ops
from compiler.lower.op import Op
from tests.conftest import PROJECT

S = FactoredSpace([Variable("x", tuple(f"v{i}" for i in range(100)))])
A = FactoredSpace.flat(["a", "b"], "action")


def test_a_dense_set_over_the_limit_is_refused_before_it_is_written():
    op = Op("set", "T", rows="*", cols="*", params={"value": 0.01})
    with using(Limits(max_nonzeros=5_000)), pytest.raises(ScenarioError) as caught:
        apply_ops(S, [op], actions=A)
    assert "this op would write 10,000 entries; the limit is 5,000" in caught.value.message


def test_states_times_actions_over_the_limit_is_refused_before_any_table():
    with using(Limits(max_nonzeros=150)), pytest.raises(LimitError, match="200 non-zeros"):
        apply_ops(S, [], actions=A)


def test_growth_across_ops_is_refused_at_the_op_that_passes_the_limit():
    # each effect moves half of every entry: the stored entries double per op
    ops = [
        Op("effect", "T", params={"effect": {"x": {"shift": 1}}, "probability": 0.5})
        for _ in range(4)
    ]
    with using(Limits(max_nonzeros=500)), pytest.raises(ScenarioError) as caught:
        apply_ops(S, ops, actions=A)
    assert caught.value.message.startswith("op #")
    assert "the model would store" in caught.value.message


def test_within_the_limits_nothing_changes():
    op = Op("set", "T", rows="*", cols="*", params={"value": 0.01})
    assert apply_ops(S, [op], actions=A).T[0].nnz == 10_000


#: Runs the compile as its only child, then prints its exit code, seconds and peak KiB: the
#: test process's own RUSAGE_CHILDREN would also count every earlier test's children.
MEASURE = """
import resource, subprocess, sys, time
started = time.monotonic()
done = subprocess.run([sys.executable, "-m", "compiler", *sys.argv[1:]], capture_output=True)
elapsed = time.monotonic() - started
sys.stderr.buffer.write(done.stderr)
print(done.returncode, elapsed, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
"""


def test_a_10_to_the_20_state_scenario_exits_2_fast_and_small(tmp_path):
    """The issue's example, in a process of its own: exit 2 within 5 s and under 500 MB."""
    case = PROJECT / "tests" / "data" / "bad_inputs" / "scenario" / "size_states_1e20.yaml"
    argv = ["compile", str(case), "-o", str(tmp_path / "out")]
    done = subprocess.run(
        [sys.executable, "-c", MEASURE, *argv],
        capture_output=True,
        text=True,
        cwd=PROJECT,
        timeout=60,
    )
    code, elapsed, peak_kib = done.stdout.split()
    assert int(code) == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert "100,000,000,000,000,000,000 states" in done.stderr
    assert float(elapsed) < 5, f"took {float(elapsed):.1f} s"
    assert int(peak_kib) < 500 * 1024, f"peak {int(peak_kib) / 1024:.0f} MB"  # KiB on Linux


def test_a_dense_variable_matrix_over_the_limit_is_refused_before_it_is_built():
    big = FactoredSpace([Variable("x", tuple(f"v{i}" for i in range(1_500)))])
    op = Op("product", "T", params={"factors": {"x": "uniform"}})
    with using(Limits(max_nonzeros=1_000_000)), pytest.raises(ScenarioError) as caught:
        apply_ops(big, [op])  # 2,250,000 dense entries
    assert "a 1,500 x 1,500 matrix would be built dense" in caught.value.message
