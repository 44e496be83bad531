"""``pomdpc simulate`` end to end: JSON keys, agreement with simulate(), located errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from compiler.cli import main
from compiler.ir.examples import tiger
from solver.policy.alpha import AlphaVectorPolicy
from solver.policy.files import save_policy
from solver.simulation import simulate
from tests.conftest import BENCHMARK_MODELS, PROJECT, needs_shared

# a converged tiger policy (SARSOP's five vectors, as pomdpsol prints them)
SARSOP_TIGER = AlphaVectorPolicy(
    np.array(
        [
            [-81.5975, 28.4025],
            [3.01448, 24.6954],
            [24.6954, 3.01452],
            [28.4025, -81.5975],
            [19.3711, 19.3711],
        ]
    ),
    [1, 0, 0, 2, 0],
)


@pytest.fixture
def files(tmp_path):
    model = tmp_path / "tiger.npz"
    tiger().save(model)
    policy = tmp_path / "tiger.policy"
    save_policy(SARSOP_TIGER, policy, tiger())
    return model, policy


def test_json_report_matches_a_direct_simulation(files, capsys):
    model, policy = files
    code = main(
        [
            "simulate",
            str(model),
            str(policy),
            "--episodes",
            "400",
            "--horizon",
            "120",
            "--seed",
            "7",
            "--json",
        ]
    )
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert {"mean", "ci95", "episodes", "horizon", "seed"} <= set(report)
    direct = simulate(tiger(), SARSOP_TIGER, episodes=400, horizon=120, seed=7)
    assert report["mean"] == pytest.approx(direct.mean, rel=1e-12)
    assert report["ci95"] == pytest.approx(direct.ci95, rel=1e-12)
    assert (report["episodes"], report["horizon"], report["seed"]) == (400, 120, 7)
    assert report["policy_value"] == pytest.approx(19.3711)


def test_text_report(files, capsys):
    model, policy = files
    assert main(["simulate", str(model), str(policy), "--episodes", "50", "--horizon", "20"]) == 0
    out = capsys.readouterr().out
    assert (
        out.startswith("tiger: mean discounted return ")
        and "(95% CI) over 50 episodes of 20 steps" in out
    )


@needs_shared
def test_runs_as_a_program_on_a_pomdp_file(tmp_path):
    policy = tmp_path / "tiger.npz"
    save_policy(SARSOP_TIGER, policy)
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "compiler",
            "simulate",
            str(BENCHMARK_MODELS / "Tiger.pomdp"),
            str(policy),
            "--episodes",
            "2000",
            "--seed",
            "1",
            "--json",
        ],
        capture_output=True,
        text=True,
        cwd=PROJECT,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert abs(report["mean"] - 19.3711) <= report["ci95"] + report["truncation"]


def test_user_mistakes_exit_2_with_a_located_message(files, tmp_path, capsys):
    model, policy = files
    assert main(["simulate", str(model), str(tmp_path / "missing.policy")]) == 2
    assert capsys.readouterr().err.strip() == f"{tmp_path / 'missing.policy'}: error: no such file"
    wrong = tmp_path / "three.npz"
    save_policy(AlphaVectorPolicy(np.zeros((1, 3)), [0]), wrong)
    assert main(["simulate", str(model), str(wrong)]) == 2
    assert "3 entries but the model has 2 states" in capsys.readouterr().err
    undiscounted = tmp_path / "undiscounted.npz"
    tiger(discount=1.0).save(undiscounted)
    assert main(["simulate", str(undiscounted), str(policy)]) == 2
    assert "give --horizon H" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exit_info:
        main(["simulate", str(model), str(policy), "--episodes", "0"])
    assert exit_info.value.code == 2
    assert "must be a whole number >= 1" in capsys.readouterr().err


def test_the_sarsop_fixture_layout_runs(tmp_path, capsys):
    model = tmp_path / "tiger.npz"
    tiger().save(model)
    fixture = Path(__file__).resolve().parents[2] / "data" / "policies" / "valve.policy"
    assert main(["simulate", str(model), str(fixture), "--episodes", "20", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["episodes"] == 20


def test_help_names_the_outputs(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "half-width of its 95% confidence interval" in text and "--episodes N" in text
