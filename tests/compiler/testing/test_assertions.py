"""compiler.testing and its pytest plugin, including docs/example_test.py run as users run it."""

import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

import numpy as np
import pytest

from compiler.errors import Location
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import Op, compile_ops
from compiler.testing import assert_entry, assert_stochastic, assert_valid, entry_value

PROJECT = Path(__file__).resolve().parents[3]
EXAMPLE = PROJECT / "docs" / "example_test.py"
TIGER = PROJECT / "scenarios" / "tiger.yaml"
needs_tiger = pytest.mark.skipif(not TIGER.is_file(), reason=f"{TIGER} not in this checkout")


def greeting_model():
    S = FactoredSpace([Variable("nav", ("R1", "R2")), Variable("human", ("Facing", "Greeted"))])
    A = FactoredSpace.flat(["idle", "greet"], "action")
    ops = [
        Op(
            "set",
            "T",
            "greet",
            {"human": "Facing"},
            params={"effect": {"human": "Greeted"}, "value": 0.8},
            source=Location("waiter.yaml", 14, 5),
            origin={"instance": "Introduction0"},
        ),
        Op(
            "set",
            "T",
            "greet",
            {"human": "Facing"},
            params={"effect": {}, "value": 0.2},
            source=Location("waiter.yaml", 18, 5),
        ),
        Op("set", "O", params={"value": 1.0}, source=Location("waiter.yaml", 22, 5)),
        Op("set", "R", "greet", params={"value": -1.0}, source=Location("waiter.yaml", 25, 5)),
    ]
    return compile_ops(
        S,
        A,
        FactoredSpace.flat(["o"], "z"),
        ops,
        b0="*",
        discount=0.95,
        metadata={"scenario": "waiter.yaml"},
    )


def test_assert_entry_passes_on_the_right_value_for_every_table():
    m = greeting_model()
    assert_entry(m, "T", "greet", "R2|Facing", "R2|Greeted", 0.8)
    assert_entry(m, "T", "idle", "R2|Facing", "R2|Facing", 1.0)
    assert_entry(m, "O", "greet", "R1|Greeted", "o", 1.0)
    assert_entry(m, "R", "R1|Facing", "greet", -1.0)
    assert_entry(m, "T", "greet", "R2|Facing", "R2|Greeted", 0.81, atol=0.02)
    assert entry_value(m, "R", "R1|Facing", "idle") == 0.0


def test_a_wrong_assert_entry_names_the_entry_and_the_ops_that_wrote_it():
    m = greeting_model()
    with pytest.raises(AssertionError) as info:
        assert_entry(m, "T", "greet", "R2|Facing", "R2|Greeted", 0.7)
    lines = str(info.value).splitlines()
    assert lines[0] == (
        "T[greet] from 'R2|Facing' to 'R2|Greeted' is 0.8, expected 0.7 "
        "(atol 1e-09) [scenario waiter.yaml]"
    )
    assert lines[1] == (
        "  waiter.yaml:14:5: op #0 (set T) on greet: 0 -> 0.8 [instance=Introduction0]"
    )
    with pytest.raises(AssertionError, match=r"R\[greet\] at state 'R1\|Facing' is -1"):
        assert_entry(m, "R", "R1|Facing", "greet", 3.0)


def test_assert_entry_rejects_unknown_names_and_bad_arity():
    m = greeting_model()
    with pytest.raises(ValueError, match="did you mean 'greet'"):
        assert_entry(m, "T", "gret", "R2|Facing", "R2|Greeted", 0.8)
    with pytest.raises(ValueError, match="takes 3 names and a value"):
        assert_entry(m, "T", "greet", "R2|Facing", 0.8)


def test_assert_valid_and_assert_stochastic_list_the_problems():
    m = greeting_model()
    assert_valid(m)
    assert_stochastic(m)
    S = FactoredSpace.flat(["a", "b"])
    A = FactoredSpace.flat(["go"], "action")
    bad = compile_ops(
        S,
        A,
        S,
        [Op("add", "T", rows="a", params={"value": 0.5}, source=Location("m.yaml", 3, 3))],
        b0="*",
        discount=0.9,
    )
    with pytest.raises(AssertionError) as info:
        assert_stochastic(bad)
    message = str(info.value)
    assert "the T row of action 'go' from state 'a' sums to 2, not 1" in message
    assert "written by 'add' at m.yaml:3:3" in message
    with pytest.raises(AssertionError, match="the O row of action 'go' at end state 'a'"):
        assert_valid(bad)


def test_models_without_provenance_say_so():
    S = FactoredSpace.flat(["s"])
    A = FactoredSpace.flat(["a"], "action")
    m = Model(S, A, S, [np.eye(1)], [np.eye(1)], [[0.0]], [1.0], 0.9)
    with pytest.raises(AssertionError, match="carries no lower-tier provenance"):
        assert_entry(m, "T", "a", "s", "s", 0.5)


def test_the_plugin_is_registered_as_a_pytest11_entry_point():
    plugins = {ep.name: ep.value for ep in entry_points(group="pytest11")}
    assert plugins.get("pomdpc") == "compiler.testing.plugin", (
        "the pomdpc pytest plugin is not installed; run pip install -e '.[test]'"
    )


@pytest.fixture(scope="module")
def user_run(tmp_path_factory):
    """Run pytest once, as a user would, on the docs example and two files of our own."""
    folder = tmp_path_factory.mktemp("user_tests")
    wrong = folder / "test_wrong_tiger.py"
    wrong.write_text(
        "from compiler.testing import assert_entry\n\n"
        "def test_wrong(pomdpc_compile):\n"
        "    tiger = pomdpc_compile('scenarios/tiger.yaml')\n"
        "    assert_entry(tiger, 'O', 'listen', 'tiger-left', 'obs-left', 0.9)\n"
    )
    broken = folder / "broken.yaml"
    broken.write_text("name: broken\nvariables: {}\n")
    (folder / "test_broken.py").write_text(
        f"def test_broken(pomdpc_compile):\n    pomdpc_compile({str(broken)!r})\n"
    )
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-rA",
            "-p",
            "no:cacheprovider",
            "--rootdir",
            str(PROJECT),
            str(EXAMPLE),
            str(wrong),
            str(folder / "test_broken.py"),
        ],
        cwd=PROJECT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    return result, broken


def summary_lines(result, node):
    """Outcome lines of the ``-rA`` summary whose node id contains ``node``."""
    return [
        line
        for line in result.stdout.splitlines()
        if node in line and line.split(" ")[0] in ("PASSED", "FAILED", "ERROR")
    ]


@needs_tiger
def test_the_docs_example_test_file_passes_against_tiger(user_run):
    result, _ = user_run
    lines = summary_lines(result, "example_test.py::")
    assert len(lines) >= 5, result.stdout + result.stderr
    assert all(line.startswith("PASSED") for line in lines), result.stdout


@needs_tiger
def test_a_deliberately_wrong_assert_entry_fails_naming_states_and_actions(user_run):
    result, _ = user_run
    assert [line.split(" ")[0] for line in summary_lines(result, "::test_wrong ")] == ["FAILED"]
    assert (
        "O[listen] at end state 'tiger-left', observation 'obs-left' is 0.85, expected 0.9"
    ) in result.stdout
    assert "scenarios/tiger.yaml:" in result.stdout  # the op that wrote it, with its line
    assert "(set O) on listen: 0 -> 0.85" in result.stdout
    assert "compiler/testing/__init__.py" not in result.stdout  # failure points at the test


def test_the_fixture_reports_scenario_errors_without_a_traceback(user_run):
    result, broken = user_run
    (line,) = summary_lines(result, "::test_broken ")
    assert line.startswith("FAILED")
    assert f"{broken}:1:1: error: the scenario needs a 'discount'" in result.stdout
    assert "compiler/scenario" not in result.stdout
    assert "During handling" not in result.stdout
