"""Numbers on the command line are checked by argparse; output paths before the work starts."""

from __future__ import annotations

import argparse
import sys

import pytest

import ontology
import ontology.build
import solver.solve  # noqa: F401 - loaded for sys.modules["solver.solve"]
from compiler import io
from compiler.cli import build_parser, main, options
from tests.conftest import PROJECT

TIGER = PROJECT / "scenarios" / "tiger.yaml"
VALVE = PROJECT / "tests" / "data" / "bad_inputs" / "policy" / "valve.pomdp"


def _every_action(parser: argparse.ArgumentParser):
    for action in parser._actions:
        yield parser.prog, action
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _every_action(sub)


def test_no_option_takes_an_unchecked_number():
    unchecked = [
        f"{prog} {'/'.join(action.option_strings) or action.dest}"
        for prog, action in _every_action(build_parser())
        if action.type in (int, float)
    ]
    assert unchecked == [], "use a type of compiler.cli.options"


@pytest.mark.parametrize(
    ("kind", "word", "message"),
    [
        (options.seconds, "-inf", "must be a finite number of seconds > 0, not '-inf'"),
        (options.seconds, "-2", "must be a finite number of seconds > 0, not '-2'"),
        (options.gap, "inf", "must be a finite number >= 0, not 'inf'"),
        (options.seed, "1e3", "must be a whole number from 0 to 4294967295, not '1e3'"),
        (options.count(0), "-1", "must be a whole number >= 0, not '-1'"),
    ],
)
def test_each_kind_says_its_range(kind, word, message):
    with pytest.raises(argparse.ArgumentTypeError, match=f"^{message}$"):
        kind(word)


def test_the_largest_seed_and_a_zero_gap_are_accepted():
    args = build_parser().parse_args(["solve", "m.pomdp", "--seed", "4294967295", "--gap", "0"])
    assert (args.seed, args.gap) == (4294967295, 0.0)


@pytest.fixture
def no_work(monkeypatch):
    """Loading, compiling or solving anything fails the test: the checks must come first."""

    def forbidden(*args, **kwargs):
        raise AssertionError("the work started before the output path was checked")

    # solver/__init__ re-exports the function solve under the module's name: patch the module
    monkeypatch.setattr(sys.modules["solver.solve"], "solve", forbidden)
    monkeypatch.setattr(io, "load_model", forbidden)
    monkeypatch.setattr(ontology.build, "main", forbidden)


def _error(capsys) -> str:
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    return captured.err.strip()


@pytest.mark.parametrize("option", ["-o", "--plot"])
def test_solve_outputs_under_a_file_are_refused_before_solving(tmp_path, capsys, no_work, option):
    blocker = tmp_path / "afile"
    blocker.write_text("")
    target = blocker / "sub" / ("x.policy" if option == "-o" else "bounds.png")
    assert main(["solve", str(VALVE), option, str(target)]) == 2
    what = "policy" if option == "-o" else "plot"
    assert (
        _error(capsys)
        == f"{target}: error: cannot write the {what}: {blocker} is a file, not a folder"
    )


def test_convert_checks_out_before_reading_in(tmp_path, capsys, no_work):
    assert main(["convert", str(tmp_path / "missing.pomdp"), str(tmp_path)]) == 2
    assert _error(capsys) == f"{tmp_path}: error: cannot write the model: it is an existing folder"


def test_compile_checks_the_folder_before_compiling(tmp_path, capsys):
    blocker = tmp_path / "afile"
    blocker.write_text("")
    broken = tmp_path / "broken.yaml"
    broken.write_text("this: [is not a scenario\n")
    outdir = blocker / "build"
    assert main(["compile", str(broken), "-o", str(outdir)]) == 2
    assert _error(capsys) == (
        f"{outdir}: error: cannot write the models: {blocker} is a file, not a folder"
    )


def test_ontology_build_checks_the_owl_file_first(tmp_path, capsys, no_work, monkeypatch):
    blocker = tmp_path / "afile"
    blocker.write_text("")
    monkeypatch.setattr(ontology, "OWL_FILE", blocker / "pomdpc.owl")
    assert main(["ontology", "build"]) == 2
    assert "cannot write the ontology" in _error(capsys)


def test_valid_outputs_still_work(tmp_path, capsys):
    out = tmp_path / "new" / "deeper" / "tiger.pomdpx"
    assert main(["convert", str(VALVE), str(out)]) == 0
    assert out.exists()
    assert main(["compile", str(TIGER), "-o", str(tmp_path / "made" / "here")]) == 0
    assert (tmp_path / "made" / "here" / "tiger.npz").exists()
