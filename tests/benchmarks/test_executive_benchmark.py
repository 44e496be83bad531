"""Smoke test of benchmarks/executive.py, run as the script it is (``python benchmarks/...``).

The pybullet tables take a minute and are run by hand (``python benchmarks/executive.py``);
here only what is quick: the planning table of small nets, its JSON form, and the script's own
examples. No figure is asserted.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import PROJECT

pytest.importorskip("pybullet")  # the script imports runtime.sim

SCRIPT = PROJECT / "benchmarks" / "executive.py"


def _run(*arguments: str) -> str:
    done = subprocess.run(
        [sys.executable, *arguments], cwd=PROJECT, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_planning_table_prints_a_row_per_net() -> None:
    out = _run(str(SCRIPT), "--only", "planning", "--sizes", "10", "--repeats", "1")
    assert out.startswith("# benchmarks/executive.py: load average ")
    assert "| generated, 10 nodes | 10 |" in out
    assert "| PUT Rock #12 ON shelf |" in out
    assert "TOTE loop rate" not in out and "random placements" not in out


def test_json_holds_the_planned_node_counts() -> None:
    out = _run(str(SCRIPT), "--only", "planning", "--sizes", "10,40", "--repeats", "2", "--json")
    result = json.loads(out)
    rows = result["planning"]
    assert [row["nodes"] for row in rows[:2]] == [10, 40]
    assert rows[2]["net"] == "PUT Rock #12 ON shelf" and rows[2]["nodes"] > 1
    assert all(row["best_ms"] <= row["median_ms"] for row in rows)
    assert "rate" not in result and "placements" not in result


def test_examples_in_the_script() -> None:
    _run("-m", "doctest", str(SCRIPT))
