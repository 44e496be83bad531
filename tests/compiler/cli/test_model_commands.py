"""``pomdpc compile | info | validate | convert | explain`` through ``compiler.cli.main``."""

import json
import re

import numpy as np
import pytest

from compiler.cli import main
from compiler.io import load_model
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace
from tests.conftest import PROJECT

TIGER = PROJECT / "scenarios" / "tiger.yaml"
DELIVERY = PROJECT / "scenarios" / "delivery.yaml"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


@pytest.fixture
def compiled(tmp_path, capsys):
    code, out, _ = run(capsys, "compile", TIGER, "-o", tmp_path)
    assert code == 0
    return tmp_path, out


def test_compile_writes_npz_and_pomdp_and_prints_one_summary_line(compiled):
    outdir, out = compiled
    assert sorted(p.name for p in outdir.iterdir()) == ["tiger.npz", "tiger.pomdp"]
    (line,) = out.splitlines()
    assert re.fullmatch(
        r"tiger: \|S\|=2 \|A\|=3 \|O\|=2 nnz\(T\)=10 nnz\(O\)=12 compiled in [0-9.]+ s; "
        r"wrote .*tiger\.npz, .*tiger\.pomdp in [0-9.]+ s",
        line,
    )


def test_compile_then_info_json(compiled, capsys):
    outdir, _ = compiled
    code, out, _ = run(capsys, "info", outdir / "tiger.pomdp", "--json")
    assert code == 0
    info = json.loads(out)
    assert {k: info[k] for k in ("states", "actions", "observations", "discount")} == {
        "states": 2,
        "actions": 3,
        "observations": 2,
        "discount": 0.95,
    }
    assert (info["nnz_T"], info["nnz_O"]) == (10, 12)


def test_compiled_files_hold_the_scenario(compiled):
    outdir, _ = compiled
    from compiler.pipeline import compile_file

    reference = compile_file(TIGER)
    assert load_model(outdir / "tiger.npz").allclose(reference)
    assert np.allclose(load_model(outdir / "tiger.pomdp").R, reference.R)


def test_compile_only_the_formats_asked_for(tmp_path, capsys):
    code, _, _ = run(capsys, "compile", DELIVERY, "-o", tmp_path, "--format", "npz")
    assert code == 0
    assert [p.name for p in tmp_path.iterdir()] == ["delivery.npz"]


def test_compile_unknown_format_is_refused_before_compiling(tmp_path, capsys):
    code, _, err = run(capsys, "compile", TIGER, "-o", tmp_path, "--format", "npz,pomdb")
    assert code == 2
    assert err.strip() == "error: unknown output format 'pomdb' (did you mean 'pomdp'?)"
    assert not tmp_path.exists() or not list(tmp_path.iterdir())


def test_compile_refuses_a_model_file(tmp_path, capsys, compiled):
    outdir, _ = compiled
    code, _, err = run(capsys, "compile", outdir / "tiger.npz", "-o", tmp_path)
    assert code == 2
    assert "not a scenario file" in err and "pomdpc convert" in err


def test_info_reads_a_scenario_and_names_its_variables(capsys):
    code, out, _ = run(capsys, "info", DELIVERY)
    assert code == 0
    assert "48" in out and "battery[3] (observed)" in out and "discount     0.95" in out


def test_convert_round_trips_between_formats(compiled, tmp_path, capsys):
    outdir, _ = compiled
    target = tmp_path / "again" / "tiger.npz"
    code, out, _ = run(capsys, "convert", outdir / "tiger.pomdp", target)
    assert code == 0 and "|S|=2" in out
    assert load_model(target).allclose(load_model(outdir / "tiger.pomdp"))


def test_convert_missing_input(tmp_path, capsys):
    code, _, err = run(capsys, "convert", tmp_path / "none.pomdp", tmp_path / "x.npz")
    assert code == 2 and err.strip() == f"{tmp_path / 'none.pomdp'}: error: no such file"


def test_validate_exit_codes(tmp_path, capsys):
    code, out, _ = run(capsys, "validate", TIGER)
    assert code == 0 and out.strip().endswith("0 error(s), 0 warning(s)")
    S, A = FactoredSpace.flat(["a", "b"]), FactoredSpace.flat(["go"], "action")
    broken = Model(
        S,
        A,
        S,
        [np.array([[0.5, 0.2], [0, 1]])],
        [np.eye(2)],
        np.zeros((2, 1)),
        [1.0, 0.0],
        0.9,
        name="broken",
    )
    broken.save(tmp_path / "broken.npz")
    # issue 11: the .npz reader applies the checker, so a broken model is refused (exit 2)
    code, _, err = run(capsys, "validate", tmp_path / "broken.npz")
    assert code == 2
    assert "error: the T row of action 'go' from state 'a' sums to 0.7" in err
    code, _, err = run(capsys, "validate", tmp_path / "absent.npz")
    assert code == 2 and "no such file" in err


def test_explain_names_the_scenario_line_of_each_op(capsys):
    code, out, _ = run(capsys, "explain", TIGER, "O", "listen", "tiger-left", "obs-left")
    assert code == 0
    lines = out.splitlines()
    assert lines[0] == "O[listen] tiger-left observes obs-left = 0.85"
    assert re.fullmatch(
        rf"  {re.escape(str(TIGER))}:\d+:5: op #1 set O\[listen\]: 0 -> 0.85", lines[2]
    )


def test_explain_a_reward_and_a_whole_row(capsys):
    code, out, _ = run(capsys, "explain", TIGER, "R", "tiger-right", "open-left")
    assert code == 0 and out.splitlines()[0] == "R[open-left] at tiger-right = 10"
    code, out, _ = run(capsys, "explain", DELIVERY, "T", "open-door", "door|closed|full|carried")
    assert code == 0
    assert "-> door|open|full|carried: 0.7\n" in out
    # the door closing by itself applies to rows whose from-state has it open: not this one
    assert "changed by 1 op (values are row sums)" in out


def test_explain_upper_tier_origin_is_shown(monkeypatch, tmp_path, capsys):
    from compiler import pipeline
    from compiler.lower.build import Op

    def fake_expansion(rules, spaces, path):
        return [
            Op(
                "set",
                "R",
                "*",
                "*",
                params={"value": 2.0},
                source=rules.location,
                origin={"rule": 0, "instance": "Greet0", "parameters": {"value": "Introduction"}},
            )
        ]

    monkeypatch.setattr(pipeline, "expand_rules", fake_expansion)
    monkeypatch.setattr(pipeline, "rule_actions", lambda rules, path: [])
    scenario = tmp_path / "r.yaml"
    scenario.write_text(
        "name: r\ndiscount: 0.9\nvariables: {v: [a]}\nactions: [go]\n"
        "ops: [{function: set, table: O, params: {value: 1}}]\n"
        "rules: [[Greet0]]\n"
    )
    code, out, _ = run(capsys, "explain", scenario, "R", "a", "go")
    assert code == 0
    assert f"{scenario}:6:8: op #0 set R[go]: 0 -> 2" in out
    assert "instance: Greet0" in out and "parameters: value=Introduction" in out


@pytest.mark.parametrize(
    ("names", "message"),
    [
        (["T", "listen"], "error: explain T takes ACTION FROM_STATE [TO_STATE], got 1 name(s)"),
        (["T", "lisen", "tiger-left"], "error: ACTION: unknown value 'lisen' for variable"),
        (["R", "tiger-lft", "listen"], "error: STATE: unknown value 'tiger-lft'"),
    ],
)
def test_explain_bad_names(capsys, names, message):
    code, _, err = run(capsys, "explain", TIGER, *names)
    assert code == 2 and err.startswith(message)


def test_every_command_has_help(capsys):
    for command in ("compile", "info", "validate", "convert", "explain"):
        with pytest.raises(SystemExit) as info:
            main([command, "--help"])
        assert info.value.code == 0
        assert "usage: pomdpc " + command in capsys.readouterr().out


def test_unwritable_outputs_are_located_errors(tmp_path, capsys):
    in_the_way = tmp_path / "afile"
    in_the_way.write_text("")
    code, _, err = run(capsys, "compile", TIGER, "-o", in_the_way)
    assert code == 2
    assert (
        err.strip()
        == f"{in_the_way}: error: the output folder is a file (choose another -o OUTDIR)"
    )
    blocked = in_the_way / "sub" / "tiger.npz"
    code, _, err = run(capsys, "convert", TIGER, blocked)
    assert code == 2 and err.startswith(f"{blocked}: error: cannot write the model: ")
