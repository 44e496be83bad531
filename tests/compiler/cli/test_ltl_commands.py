"""``pomdpc ltl``: one formula, or the specifications of a scenario (``--model``)."""

from __future__ import annotations

import argparse
import json

import pytest

from compiler.cli import ltl_commands, main
from compiler.errors import PomdpcError
from tests.conftest import PROJECT


def run(argv):
    parser = argparse.ArgumentParser(prog="pomdpc")
    ltl_commands.register(parser.add_subparsers())
    args = parser.parse_args(argv)
    return args.handler(args)


def test_json_report(capsys):
    assert run(["ltl", "G F a & G F b & G !c", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["construction"] == "direct" and report["deterministic"] is True
    assert report["states"] <= 6 and len(report["pairs"]) == 1


def test_outputs_written(tmp_path, capsys):
    hoa, dot = tmp_path / "a.hoa", tmp_path / "a.dot"
    assert run(["ltl", "G (a -> X b)", "--hoa", str(hoa), "--dot", str(dot)]) == 0
    assert "construction: safra" in capsys.readouterr().out
    assert hoa.read_text().startswith("HOA: v1\n") and "--END--" in hoa.read_text()
    assert dot.read_text().startswith("digraph dra {")


def test_parse_error_is_located():
    with pytest.raises(PomdpcError, match=r'^ltl:1:9: error: expected "\)"'):
        run(["ltl", "G (a U b"])


def test_the_main_command_line_translates_a_scenarios_specifications(capsys):
    delivery = str(PROJECT / "scenarios" / "delivery.yaml")
    assert main(["ltl", "--model", delivery, "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    specs = report["specifications"]
    assert list(specs) == ["deliver_safely", "keep_delivering"]
    assert specs["deliver_safely"]["construction"] == "direct"
    assert specs["keep_delivering"]["states"] <= 3


def test_one_specification_by_name_and_its_automaton_file(tmp_path, capsys):
    delivery = str(PROJECT / "scenarios" / "delivery.yaml")
    hoa = tmp_path / "live.hoa"
    assert main(["ltl", "--model", delivery, "--spec", "keep_delivering", "--hoa", str(hoa)]) == 0
    assert capsys.readouterr().out.startswith("keep_delivering: formula: (G (F delivered))")
    assert hoa.read_text().startswith("HOA: v1\n")


def test_a_specification_error_is_reported_at_its_yaml_place(tmp_path, capsys):
    tiger = (PROJECT / "scenarios" / "tiger.yaml").read_text(encoding="utf-8")
    path = tmp_path / "tiger.yaml"
    path.write_text(tiger + 'specifications:\n  reach: "F tiger_lef"\n', encoding="utf-8")
    assert main(["ltl", "--model", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    line = tiger.count("\n") + 2
    assert err == (
        f"{path}:{line}:13: error: unknown proposition 'tiger_lef' (did you mean 'tiger_left'?)"
    )
