"""``pomdpc ltl`` through its own argparse parser (the lead registers it in the main CLI)."""

from __future__ import annotations

import argparse
import json

import pytest

from compiler.cli import ltl_commands
from compiler.errors import PomdpcError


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
