"""The bad-scenario catalogue: each file in tests/data/bad_scenarios/ breaks one thing.

The first line of each file states the exact error it must produce:
``# error: LINE:COL: MESSAGE`` (``{file}`` stands for the file's path). The CLI must print
``FILE:LINE:COL: error: MESSAGE`` on stderr, exit with code 2, and never show a traceback.
"""

import re
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler.cli import main
from compiler.errors import PomdpcError, ScenarioError
from compiler.pipeline import compile_text, load_scenario

BAD = Path(__file__).resolve().parents[2] / "data" / "bad_scenarios"
CASES = sorted(BAD.glob("*.yaml"))
EXPECTATION = re.compile(r"^# error: (\d+):(\d+): (.*)$")


def expected_error(path: Path) -> str:
    """The ``FILE:LINE:COL: error: MESSAGE`` line a bad scenario declares on its first line."""
    first = path.read_text(encoding="utf-8").splitlines()[0]
    match = EXPECTATION.match(first)
    assert match, f"{path.name}: first line must be '# error: LINE:COL: MESSAGE'"
    line, column, message = match.groups()
    return f"{path}:{line}:{column}: error: {message.replace('{file}', str(path))}"


def test_catalogue_is_not_empty():
    assert len(CASES) >= 20


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_compile_reports_exact_error(path, tmp_path, capsys):
    code = main(["compile", str(path), "-o", str(tmp_path)])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.err.strip() == expected_error(path)
    assert "Traceback" not in captured.err + captured.out
    assert not list(tmp_path.iterdir()), "a failed compile must not write any file"


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_library_raises_located_scenario_error(path):
    from compiler.pipeline import compile_scenario

    with pytest.raises(ScenarioError) as info:
        compile_scenario(load_scenario(path))
    assert str(info.value) == expected_error(path)
    assert info.value.location.file == str(path)


def test_missing_file(tmp_path, capsys):
    missing = tmp_path / "nowhere.yaml"
    assert main(["compile", str(missing), "-o", str(tmp_path)]) == 2
    assert capsys.readouterr().err.strip() == f"{missing}: error: no such file"


def test_real_process_prints_no_traceback(tmp_path):
    path = BAD / "unknown_value.yaml"
    result = subprocess.run(
        [sys.executable, "-m", "compiler", "compile", str(path), "-o", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 2
    assert result.stderr.strip() == expected_error(path)
    assert "Traceback" not in result.stderr


TIGER_TEXT = (BAD.parents[2] / "scenarios" / "tiger.yaml").read_text(encoding="utf-8")
FRAGMENTS = [
    "*",
    "|",
    ",",
    "{",
    "}",
    "[",
    "]",
    ":",
    " ",
    "-",
    "1.5",
    "-1",
    ".nan",
    "x",
    "\n",
    "~",
    "[]",
    "{}",
    "!!str",
    "&a",
    "*a",
    "'",
    "T",
    "O",
    "values",
    "effect",
]


@settings(max_examples=100, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(0, len(TIGER_TEXT)), st.integers(0, 6), st.sampled_from(FRAGMENTS)),
        min_size=1,
        max_size=3,
    )
)
def test_a_mangled_scenario_fails_only_with_a_located_error(edits):
    """Random edits of tiger.yaml compile or raise PomdpcError with a location, never else."""
    text = TIGER_TEXT
    for position, deleted, inserted in edits:
        position = min(position, len(text))
        text = text[:position] + inserted + text[position + deleted :]
    try:
        compile_text(text, "tiger.yaml")
    except PomdpcError as err:
        assert err.location is not None and err.location.file == "tiger.yaml"
