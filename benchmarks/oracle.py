"""Benchmark the exact value-iteration oracle and the Monte Carlo simulator.

Part 1 runs ``solver.exact.exact_value_iteration`` on the tiny shared models and prints its
bounds at b0 next to SARSOP's from ``../shared/benchmarks/REFERENCE.md`` (both pairs bound
the same optimal value, so they must overlap). Part 2 times ``solver.simulation.simulate`` with
a policy from ``solver.solve`` and prints episode-steps per second, the estimate and its CI.

Usage::

    python benchmarks/oracle.py
    python benchmarks/oracle.py --epsilon 1e-4 --models tiger.95.POMDP term3.pomdp
    python benchmarks/oracle.py --simulate TagAvoid.pomdpx --episodes 2000
"""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from compiler.ir.model import Model

PROJECT = Path(__file__).resolve().parents[1]
MODELS = PROJECT.parent / "shared" / "benchmarks" / "pomdp"
REFERENCE = MODELS.parent / "REFERENCE.md"
TINY = ["tiger.95.POMDP", "1d.POMDP", "three_state.pomdp", "term3.pomdp", "paint.95.POMDP"]


def sarsop_bounds(model_file: str) -> tuple[str, str]:
    """SARSOP's LB and UB cells for a model, or empty strings."""
    if not REFERENCE.is_file():
        return "", ""
    for line in REFERENCE.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 5 and cells[0] == model_file:
            return cells[4], cells[5]
    return "", ""


def load(model_file: str) -> Model:
    """A shared benchmark model."""
    from compiler.io import load_model

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # reader quirks (renormalised beliefs) are not news here
        return load_model(MODELS / model_file)


def exact_table(models: list[str], epsilon: float) -> None:
    from solver.exact import ExactSolverLimit, exact_value_iteration

    print(f"exact value iteration, epsilon={epsilon:g}")
    header = (
        "| model | S | A | O | seconds | iterations | vectors | lower | upper | SARSOP LB | UB |"
    )
    print(header)
    print("|---" * 11 + "|")
    for name in models:
        model = load(name)
        start = time.perf_counter()
        try:
            policy = exact_value_iteration(model, epsilon=epsilon)
        except ExactSolverLimit as err:
            print(f"| {name} | {model.num_states} | | | | | | {err.message} | | | |")
            continue
        seconds = time.perf_counter() - start
        lb, ub = sarsop_bounds(name)
        print(
            f"| {name} | {model.num_states} | {model.num_actions} | {model.num_observations} "
            f"| {seconds:.2f} | {policy.info['iterations']} | {policy.num_vectors} "
            f"| {policy.lower:.6f} | {policy.upper:.6f} | {lb} | {ub} |",
            flush=True,
        )


def simulation_row(name: str, episodes: int, horizon: int, solve_seconds: float) -> None:
    from solver.simulation import initial_value, simulate
    from solver.solve import solve

    model = load(name)
    policy = solve(model, "sarsop", timeout=solve_seconds, seed=0)
    start = time.perf_counter()
    result = simulate(model, policy, episodes=episodes, horizon=horizon, seed=0)
    seconds = time.perf_counter() - start
    rate = episodes * result.horizon / seconds
    print(
        f"| {name} | {model.num_states} | {episodes} | {result.horizon} | {seconds:.2f} "
        f"| {rate:,.0f} | {result.mean:.4f} ± {result.ci95:.4f} "
        f"| {initial_value(model, policy):.4f} |",
        flush=True,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="+", default=TINY, help="tiny models for the oracle")
    parser.add_argument("--epsilon", type=float, default=1e-3)
    parser.add_argument(
        "--simulate", nargs="+", default=["Tiger.pomdp", "TagAvoid.pomdpx"], metavar="MODEL"
    )
    parser.add_argument("--episodes", type=int, default=2000)
    parser.add_argument("--horizon", type=int, default=100)
    parser.add_argument("--solve-seconds", type=float, default=10.0)
    args = parser.parse_args()
    if not MODELS.is_dir():
        raise SystemExit(f"benchmark models not found at {MODELS}")
    exact_table(args.models, args.epsilon)
    print()
    print(f"simulation of a sarsop policy ({args.solve_seconds:g} s of solving)")
    print(
        "| model | S | episodes | horizon | seconds | episode-steps/s | mean ± ci95 | own value |"
    )
    print("|---" * 8 + "|")
    for name in args.simulate:
        simulation_row(name, args.episodes, args.horizon, args.solve_seconds)


if __name__ == "__main__":
    main()
