"""``pomdpc solve`` end to end through compiler.cli.main."""

from __future__ import annotations

import json

import pytest

from compiler.cli import main
from compiler.cli.solve_commands import METHOD_NAMES
from compiler.ir.examples import TIGER_VALUE, tiger
from solver import METHODS, AlphaVectorPolicy


@pytest.fixture
def tiger_file(tmp_path):  # noqa: ANN001, ANN201
    path = tmp_path / "tiger.npz"
    tiger().save(path)
    return path


def test_json_report_has_the_bounds_and_sizes(tiger_file, tmp_path, capsys) -> None:  # noqa: ANN001
    out = tmp_path / "policy.npz"
    code = main(["solve", str(tiger_file), "--timeout", "20", "--json", "-o", str(out)])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["method"] == "sarsop"
    assert report["lower"] == pytest.approx(TIGER_VALUE, abs=2e-3)
    assert report["upper"] - report["lower"] <= 1e-3
    assert report["alphas"] >= 1 and report["seconds"] >= 0
    policy = AlphaVectorPolicy.load(out)
    assert policy.lower == report["lower"] and policy.num_vectors == report["alphas"]


def test_plain_output_is_one_readable_line(tiger_file, capsys) -> None:  # noqa: ANN001
    assert main(["solve", str(tiger_file), "--method", "hsvi", "--timeout", "20", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert captured.out.startswith("tiger: hsvi lower 19.37")
    assert "upper" in captured.out and captured.err == ""


def test_bad_policy_suffix_is_a_located_error(tiger_file, tmp_path, capsys) -> None:  # noqa: ANN001
    bad = tmp_path / "policy.txt"
    assert main(["solve", str(tiger_file), "--timeout", "5", "-o", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: error: cannot tell the policy format of 'policy.txt'" in err


def test_missing_model_is_an_error_not_a_traceback(tmp_path, capsys) -> None:  # noqa: ANN001
    assert main(["solve", str(tmp_path / "nope.pomdp")]) == 2
    assert "error: no such file" in capsys.readouterr().err


def test_sarsop_policy_xml_output_reads_back(tiger_file, tmp_path, capsys) -> None:  # noqa: ANN001
    from solver.policy.sarsop_xml import read_policy

    out = tmp_path / "tiger.policy"
    assert main(["solve", str(tiger_file), "--timeout", "20", "--quiet", "-o", str(out)]) == 0
    assert out.read_text().startswith("<?xml")
    policy = read_policy(out)
    assert policy.value(tiger().b0) == pytest.approx(TIGER_VALUE, abs=2e-3)


def test_plot_option_writes_a_png(tiger_file, tmp_path) -> None:  # noqa: ANN001
    png = tmp_path / "bounds.png"
    assert main(["solve", str(tiger_file), "--timeout", "20", "--quiet", "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_cli_names_every_solver_method() -> None:
    """``--method``'s choices are spelled in the CLI so that registering imports no solver."""
    assert sorted(METHOD_NAMES) == sorted(METHODS)
