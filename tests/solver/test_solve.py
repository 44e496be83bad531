"""Every method on tiger: near-optimal sound bounds with monotone histories; solve() errors."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

import solver.policy.alpha
import solver.policy.files
import solver.simulation
from compiler.errors import PomdpcError
from compiler.ir.examples import TIGER_VALUE, tiger
from solver import (
    METHODS,
    AlphaVectorPolicy,
    BoundsHistory,
    Policy,
    load_policy,
    save_policy,
    simulate,
    solve,
)

# hsvi and sarsop close the gap on tiger in about a second; pbvi/perseus run to convergence
TIMEOUTS = {"sarsop": 20.0, "hsvi": 20.0, "pbvi": 8.0, "perseus": 8.0}


@pytest.fixture(scope="module", params=sorted(METHODS))
def solved(request: pytest.FixtureRequest) -> AlphaVectorPolicy:
    return solve(tiger(), request.param, timeout=TIMEOUTS[request.param], seed=1)


def test_lower_bound_is_within_half_a_percent_of_the_optimum(solved: AlphaVectorPolicy) -> None:
    assert abs(solved.lower - TIGER_VALUE) <= 0.005 * TIGER_VALUE
    assert solved.lower == pytest.approx(solved.value(tiger().b0), abs=1e-9)


def test_lower_never_exceeds_upper_at_any_recorded_step(solved: AlphaVectorPolicy) -> None:
    history = solved.history.as_array()
    assert len(history) >= 2
    assert np.all(history[:, 1] <= history[:, 2] + 1e-9)
    # SARSOP's 19.3711 is its own lower bound at gap 1e-3: the optimum lies within 1e-3 above
    assert solved.lower <= TIGER_VALUE + 1e-3 and TIGER_VALUE <= solved.upper


def test_lower_history_never_decreases(solved: AlphaVectorPolicy) -> None:
    lower = solved.history.as_array()[:, 1]
    assert np.all(np.diff(lower) >= -1e-12)


def test_upper_history_never_increases(solved: AlphaVectorPolicy) -> None:
    upper = solved.history.as_array()[:, 2]
    assert np.all(np.diff(upper) <= 1e-12)


@pytest.mark.parametrize("method", ["sarsop", "hsvi"])
def test_search_methods_close_the_gap(method: str) -> None:
    policy = solve(tiger(), method, timeout=20.0, target_gap=1e-3)
    assert policy.upper - policy.lower <= 1e-3
    assert policy.upper >= TIGER_VALUE - 1e-4
    assert policy.info["trials"] > 0 and policy.info["backups"] > 0


def test_the_policy_acts_like_the_tiger_solution() -> None:
    policy = solve(tiger(), "sarsop", timeout=20.0)
    assert policy.action(np.array([0.5, 0.5])) == 0  # listen when unsure
    assert policy.action(np.array([0.99, 0.01])) == 2  # tiger left: open the right door
    assert policy.action(np.array([0.01, 0.99])) == 1


def test_info_reports_the_statistics_the_cli_prints() -> None:
    info = solve(tiger(), "sarsop", timeout=20.0).info
    for key in ("backups", "trials", "alphas", "pairs", "beliefs", "time_shares"):
        assert key in info
    assert set(info["time_shares"]) >= {"lower backup", "upper backup"}


def test_unknown_method_names_the_choices() -> None:
    with pytest.raises(PomdpcError, match="unknown solver method 'sarsopp'.*sarsop"):
        solve(tiger(), "sarsopp")


def test_undiscounted_models_are_refused_with_a_hint() -> None:
    with pytest.raises(PomdpcError, match=r"discount 1 is outside \(0, 1\)"):
        solve(tiger(discount=1.0), "hsvi")


def test_the_package_re_exports_its_public_face() -> None:
    assert (simulate, load_policy, save_policy) == (
        solver.simulation.simulate,
        solver.policy.files.load_policy,
        solver.policy.files.save_policy,
    )
    assert (Policy, AlphaVectorPolicy, BoundsHistory) == (
        solver.policy.alpha.Policy,
        solver.policy.alpha.AlphaVectorPolicy,
        solver.policy.alpha.BoundsHistory,
    )


@pytest.mark.parametrize("method", sorted(METHODS))
def test_every_method_takes_what_the_solver_protocol_says(method: str) -> None:
    cls = METHODS[method]
    inspect.signature(cls).bind(tiger(), seed=0, progress=None, face_grid=True)
    inspect.signature(cls.run).bind(None, timeout=1.0, target_gap=1e-3)
    assert cls.method == method


def test_every_method_reports_its_history_and_seconds(solved: AlphaVectorPolicy) -> None:
    """What the benchmarks read of every run."""
    assert isinstance(solved.history, BoundsHistory) and len(solved.history) >= 2
    assert isinstance(solved.info["seconds"], float) and solved.info["seconds"] >= 0.0
    assert solved.method in METHODS
