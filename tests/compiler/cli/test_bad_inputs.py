"""The bad-input catalogue: every file in tests/data/bad_inputs/ breaks one thing.

Each case states on its first line (or, for a binary file ``NAME.EXT``, on the first line of
``NAME.EXT.expect`` beside it) the one error it must produce::

    # error: LINE:COL: MESSAGE        (YAML, .pomdp and .args files)
    <!-- error: LINE:COL: MESSAGE --> (POMDPX and .policy XML files)

``LINE:COL:`` may be ``LINE:`` or absent when the error has no line (then the CLI prints
``FILE: error: MESSAGE``). ``{file}`` in MESSAGE stands for the case's path, ``{data}`` for
``tests/data``. The folder names the command that reads the case:

=========  ==============================================================================
folder     command (``FILE`` is the case)
=========  ==============================================================================
scenario   ``pomdpc compile FILE -o TMP``
model      ``pomdpc info FILE`` (``.pomdp``, ``.pomdpx``, ``.npz``)
policy     ``pomdpc simulate {data}/bad_inputs/policy/valve.pomdp FILE --episodes 1``
world      ``pomdpc do "Put Rock #12 on the shelf" --world FILE --plan-only``
plans      ``pomdpc do "Put Rock #12 on the shelf" --plans FILE --plan-only``
cli        ``pomdpc ARGS`` with ARGS the file's second line (shell words; ``{data}``,
           ``{tmp}`` replaced); the message is matched against the last line of stderr,
           which must end with ``error: MESSAGE``
=========  ==============================================================================

Every case must exit with code 2, print the expected line as the last line of stderr, print
no traceback and write no output file.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from compiler.cli import main
from tests.conftest import PROJECT

DATA = PROJECT / "tests" / "data"
BAD_INPUTS = DATA / "bad_inputs"
EXPECTATION = re.compile(r"^(?:#|<!--)\s*error:\s*(?:(\d+)(?::(\d+))?:\s+)?(.*?)\s*(?:-->)?$")
POLICY_MODEL = BAD_INPUTS / "policy" / "valve.pomdp"
FOLDERS = ("scenario", "model", "policy", "world", "plans", "cli")
#: The command ``pomdpc do`` plans (world and plan files are read before any simulation).
DO_COMMAND = "Put Rock #12 on the shelf"


def _cases() -> list[Path]:
    found = []
    for folder in FOLDERS:
        for path in sorted((BAD_INPUTS / folder).glob("*")):
            if path.suffix == ".expect" or path == POLICY_MODEL or path.name.startswith("."):
                continue
            found.append(path)
    return found


CASES = _cases()


def _expectation_line(case: Path) -> str:
    sidecar = case.with_name(case.name + ".expect")
    source = sidecar if sidecar.exists() else case
    return source.read_bytes().split(b"\n", 1)[0].decode("utf-8").strip()


def expected_error(case: Path) -> tuple[str, str | None, str | None]:
    """``(message, line, column)`` the case declares (line and column may be None)."""
    match = EXPECTATION.match(_expectation_line(case))
    assert match, f"{case}: the first line must be '# error: LINE:COL: MESSAGE'"
    line, column, message = match.groups()
    message = message.replace("{file}", str(case)).replace("{data}", str(DATA))
    return message, line, column


def _argv(case: Path, tmp_path: Path) -> list[str]:
    folder = case.parent.name
    if folder == "scenario":
        return ["compile", str(case), "-o", str(tmp_path / "out")]
    if folder == "model":
        return ["info", str(case)]
    if folder == "policy":
        return ["simulate", str(POLICY_MODEL), str(case), "--episodes", "1"]
    if folder == "world":
        return ["do", DO_COMMAND, "--world", str(case), "--plan-only"]
    if folder == "plans":
        return ["do", DO_COMMAND, "--plans", str(case), "--plan-only"]
    words = case.read_text(encoding="utf-8").splitlines()[1]
    words = words.replace("{data}", str(DATA)).replace("{tmp}", str(tmp_path))
    return shlex.split(words)


def test_catalogue_covers_every_reader():
    counts = {folder: sum(p.parent.name == folder for p in CASES) for folder in FOLDERS}
    assert all(counts.values()), counts


@pytest.mark.parametrize("case", CASES, ids=[f"{p.parent.name}/{p.name}" for p in CASES])
def test_bad_input_is_a_located_error(case, tmp_path, capsys):
    message, line, column = expected_error(case)
    try:
        code = main(_argv(case, tmp_path))
    except SystemExit as exit_:  # argparse's own usage errors exit 2
        code = exit_.code
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err + captured.out
    assert code == 2, captured.err
    last = captured.err.strip().splitlines()[-1] if captured.err.strip() else ""
    if case.parent.name == "cli":
        assert last.endswith(f"error: {message}"), last
    else:
        where = ":".join(part for part in (str(case), line, column) if part)
        assert last == f"{where}: error: {message}"
    out = tmp_path / "out"
    assert not out.exists() or not any(out.iterdir()), "a failed command must write nothing"
