"""``pomdpc do`` end to end: one clean JSON object, exit codes, the net printed level by level."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from compiler.cli import main
from compiler.cli.do_commands import EXIT_CLARIFY
from tests.conftest import PROJECT

pytest.importorskip("pybullet")


def _do(*words: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "compiler", "do", *words],
        cwd=PROJECT,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_json_is_one_object_on_a_clean_stdout_even_with_the_fault() -> None:
    done = _do("Put Rock #12 on the shelf", "--drop-at-step", "3", "--json")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)  # nothing but the object: pybullet's C output is kept off
    assert done.stdout.count("\n") == 1
    assert report["status"] == "done"
    assert report["replans"] >= 1 and report["steps"] > 11
    assert report["dropped_during_step"] is not None
    assert report["question"] is None and report["failure"] is None
    assert report["levels"][0] == ["1 PUT"]


def test_an_ambiguous_command_asks_and_exits_3() -> None:
    done = _do("put the rock on the shelf", "--json")
    assert done.returncode == EXIT_CLARIFY, done.stderr
    report = json.loads(done.stdout)
    assert report["status"] == "clarify" and report["steps"] == 0
    assert "Rock #3" in report["question"] and "Rock #12" in report["question"]


def test_plan_only_prints_the_net_level_by_level(capsys) -> None:
    assert main(["do", "Put Rock #12 on the shelf", "--plan-only"]) == 0
    out = capsys.readouterr().out
    assert "command: PUT Rock #12 ON shelf" in out
    assert "inferred: PICKUP Rock #12" in out
    lines = out.splitlines()
    levels = lines.index("procedural net, level by level:")
    assert lines[levels + 1] == "  0: 1 PUT"
    assert lines[levels + 2] == "  1: 2 TRANSFER"
    assert lines[levels + 3].startswith("  2: 3 PICKUP  4 CARRY  5 PUTDOWN")
    assert any(line.startswith("plan: START -> ") and line.endswith(" -> END") for line in lines)
    assert "planned (0 primitive actions" in out
