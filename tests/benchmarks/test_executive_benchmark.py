"""Smoke test of benchmarks/executive.py: its planning table runs and prints its rows.

The pybullet tables take a minute and are run by hand (``python benchmarks/executive.py``);
here only what is quick: the planning table for a 10-node net, the JSON form, the counts of
the placement table and the script's own examples. No figure is asserted.
"""

import doctest
import importlib.util
import json

import pytest

from tests.conftest import PROJECT

pytest.importorskip("pybullet")  # the script imports runtime.sim


def load_benchmark():
    spec = importlib.util.spec_from_file_location(
        "executive_benchmark", PROJECT / "benchmarks" / "executive.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


BENCH = load_benchmark()


def test_planning_table_for_10_nodes_prints_a_row_per_net(capsys):
    assert BENCH.main(["--only", "planning", "--sizes", "10", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# benchmarks/executive.py: load average ")
    assert "| generated, 10 nodes | 10 |" in out
    assert "| PUT Rock #12 ON shelf |" in out
    assert "TOTE loop rate" not in out and "random placements" not in out


def test_json_holds_the_planned_node_counts(capsys):
    BENCH.main(["--only", "planning", "--sizes", "10,40", "--repeats", "2", "--json"])
    result = json.loads(capsys.readouterr().out)
    rows = result["planning"]
    assert [row["nodes"] for row in rows[:2]] == [10, 40]
    assert rows[2]["net"] == "PUT Rock #12 ON shelf" and rows[2]["nodes"] > 1
    assert all(row["best_ms"] <= row["median_ms"] for row in rows)
    assert "rate" not in result and "placements" not in result


def test_counts_need_done_and_the_truth():
    rows = [
        {"fault": False, "status": "done", "on_shelf": True},
        {"fault": False, "status": "done", "on_shelf": False},  # believed done, not there
        {"fault": True, "status": "done", "on_shelf": True, "knocked": True},
        {"fault": True, "status": "failed", "on_shelf": False, "knocked": False},
    ]
    assert BENCH.placement_counts(rows) == {
        "without_fault": "1/2",
        "with_fault": "1/2",
        "fault_injected": "1/2",
    }


def test_examples_in_the_script():
    failed, attempted = doctest.testmod(BENCH, optionflags=doctest.ELLIPSIS)
    assert attempted > 0 and failed == 0
