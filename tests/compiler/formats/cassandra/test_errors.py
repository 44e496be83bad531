"""Malformed ``.pomdp`` files: ``FILE:LINE:COL: error: MESSAGE``, exit 2, no traceback."""

import subprocess
import sys

import pytest

from compiler.cli import main
from compiler.errors import ModelFileError
from compiler.formats.cassandra.file import read
from compiler.io import load_model

HEADER = "discount: 0.9\nstates: a b\nactions: go stay\nobservations: x y\n"
BODY = "T: * identity\nO: * uniform\n"

# (id, text, the text at the error position (its first occurrence), message fragment)
CASES = [
    ("leading-point", HEADER + "T: go : a : b .5\n", ".5", "expected a probability for T"),
    ("unknown-state", HEADER + "T: go : a : bb 1.0\n", "bb 1.0", "unknown state 'bb'"),
    ("unknown-action", HEADER + "O: og : a : x 1\n", "og", "unknown action 'og'"),
    ("index-range", HEADER + "T: go : 2 : a 1.0\n", "2 : a", "state index 2 is out of range"),
    ("row-sum", HEADER + BODY + "T: go : a 0.5 0.4\n", "T: go : a 0.5", "sums to 0.9"),
    ("negative", HEADER + "T: go : a : a -1\n", "-1", "has a sign"),
    ("short-matrix", HEADER + BODY + "O: go 1 0 0\n", "\n", "found 3 before the end of the file"),
    ("long-row", HEADER + BODY + "T: go : a 1 0 0\n", "0\n", "unexpected number 0"),
    ("duplicate-name", "discount: 0.9 states: a b a", "a\u0000", "'a' is declared twice"),
    ("o-identity", HEADER + "O: go identity\n", "identity", "'identity' is not allowed"),
    ("bad-keyword", HEADER + "TT: go : a : a 1\n", "TT:", "did you mean 'T:'?"),
    ("missing-colon", HEADER + "T go : a : a 1\n", "go :", "expected ':' after 'T'"),
    ("start-sum", HEADER + "start: 0.5 0.4\n", "0.5 0.4", "start belief sums to 0.9"),
    (
        "spec-before-states",
        "discount: 0.9 actions: go T: go identity",
        "T: go",
        "missing 'states:'",
    ),
    ("states-after-spec", HEADER + BODY + "states: c d\n", "states: c", "must come before"),
    ("values", HEADER + "values: profit\n", "profit", "expected 'reward' or 'cost'"),
    ("discount-range", "discount: 1.5\n", "1.5", "outside [0, 1]"),
    ("discount-twice", "discount: 0.9\ndiscount: 0.8\n", "discount: 0.8", "given twice"),
    ("illegal-name", "discount: 0.9 states: a.1 b\n", "a.1", "illegal name 'a.1'"),
    (
        "no-discount",
        "states: a actions: go observations: x T: go identity O: go uniform",
        "s",
        "missing",
    ),
]


def position(text: str, marker: str) -> tuple[int, int]:
    """1-based line and column of the first occurrence of ``marker`` (``\\0`` = last 'a')."""
    if marker == "a\u0000":
        offset = text.rindex("a")
    elif marker == "\n":
        offset = len(text)
    else:
        offset = text.index(marker)
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


@pytest.mark.parametrize(
    ("text", "marker", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_malformed_file_is_located(tmp_path, text, marker, fragment):
    path = tmp_path / "bad.pomdp"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ModelFileError) as caught:
        read(path)
    line, column = position(text, marker)
    rendered = str(caught.value)
    assert rendered.startswith(f"{path}:{line}:{column}: error: "), rendered
    assert fragment in rendered


def test_leading_point_gets_a_hint(tmp_path):
    path = tmp_path / "bad.pomdp"
    path.write_text(HEADER + "T: go : a : b .5\n")
    with pytest.raises(ModelFileError, match="write 0.5, not .5"):
        read(path)


def test_missing_file_and_binary_file(tmp_path):
    with pytest.raises(ModelFileError, match="no such file"):
        read(tmp_path / "absent.pomdp")
    path = tmp_path / "binary.pomdp"
    path.write_bytes(b"discount: 0.9\nstates: \xff\xfe\n")
    with pytest.raises(ModelFileError) as caught:
        load_model(path)
    assert str(caught.value).startswith(f"{path}:2:9: error: byte 0xff is not UTF-8")


def test_cli_reports_error_without_traceback_in_process(tmp_path, capsys):
    path = tmp_path / "bad.pomdp"
    path.write_text(HEADER + "T: go : a : bb 1.0\n")
    assert main(["info", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:5:13: error: unknown state 'bb'")
    assert "Traceback" not in err


@pytest.mark.parametrize("case", ["unknown-state", "row-sum", "short-matrix"])
def test_cli_exits_2_without_traceback(tmp_path, case):
    _, text, marker, fragment = next(c for c in CASES if c[0] == case)
    path = tmp_path / "bad.pomdp"
    path.write_text(text, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "compiler", "info", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    line, column = position(text, marker)
    assert done.returncode == 2
    assert done.stderr.startswith(f"{path}:{line}:{column}: error: ")
    assert fragment in done.stderr
    assert "Traceback" not in done.stderr
