"""``pomdpc solve``: load (or compile) a model, run a point-based solver, report the bounds.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="pomdpc")
>>> register(parser.add_subparsers())
>>> args = parser.parse_args(["solve", "m.pomdp", "--method", "hsvi", "--timeout", "5"])
>>> args.method, args.timeout, args.gap
('hsvi', 5.0, 0.001)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from compiler.cli import options, outputs
from compiler.cli.limit_options import add_limit_options
from compiler.errors import Location, ModelFileError

#: The keys of :data:`solver.solve.METHODS`, in help order. Spelled out so that registering the
#: command does not import the solvers; ``tests/compiler/cli/test_solve_commands.py`` checks
#: that the two agree.
METHOD_NAMES = ("sarsop", "hsvi", "pbvi", "perseus")
#: What ``-o`` may end with: our ``.npz`` or SARSOP's XML ``.policy``.
POLICY_SUFFIXES = (".npz", ".policy")
#: What ``--plot`` may end with (:func:`solver.plot.plot_history` writes PNG).
PLOT_SUFFIXES = (".png",)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``solve`` subcommand."""
    parser = subparsers.add_parser(
        "solve",
        help=f"solve a model with a point-based solver ({', '.join(METHOD_NAMES)})",
        description="Solve MODEL (.pomdp, .pomdpx, .npz, or a scenario .yaml compiled on the "
        "way) and print the lower and upper bounds on the value of its initial belief.",
    )
    parser.add_argument("model", metavar="MODEL", help="model file")
    parser.add_argument("--method", default="sarsop", choices=sorted(METHOD_NAMES))
    parser.add_argument(
        "--timeout", type=options.seconds, default=60.0, metavar="S", help="seconds of solving (60)"
    )
    parser.add_argument(
        "--gap", type=options.gap, default=1e-3, metavar="G", help="target upper-lower gap (1e-3)"
    )
    parser.add_argument(
        "-o", "--output", metavar="POLICY", help="write the policy (.npz ours, .policy SARSOP XML)"
    )
    parser.add_argument(
        "--policy-layout",
        default="auto",
        choices=("auto", "flat", "momdp"),
        help="vectors of a .policy file: flat (one entry per state, what SARSOP reads for a "
        ".pomdp, and pomdp_py) or momdp (split by the fully observed variables, what SARSOP "
        "reads for a .pomdpx declaring them fullyObs); auto: what MODEL's file needs (momdp "
        "for a .pomdpx, flat otherwise)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--quiet", action="store_true", help="no progress display")
    parser.add_argument("--plot", metavar="FILE.png", help="write a convergence plot")
    parser.add_argument("--seed", type=options.seed, default=0, metavar="K", help="random seed (0)")
    add_limit_options(parser, run_solve)


def _finite(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _check_policy_path(path: Path) -> None:
    if path.suffix.lower() not in POLICY_SUFFIXES:
        raise ModelFileError(
            f"cannot tell the policy format of '{path.name}'",
            Location(str(path)),
            "use a .npz (pomdpc) or .policy (SARSOP XML) file name",
        )


def run_solve(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc solve``."""
    from compiler.io import load_model
    from solver.progress import TerminalProgress
    from solver.solve import solve

    if args.output:  # before spending the solving time
        _check_policy_path(Path(args.output))
        outputs.check_output_file(args.output, "the policy", POLICY_SUFFIXES)
    if args.plot:
        outputs.check_output_file(args.plot, "the plot", PLOT_SUFFIXES)
    model = load_model(args.model)
    display = None if args.quiet or args.json else TerminalProgress(sys.stderr)
    policy = solve(
        model,
        args.method,
        timeout=args.timeout,
        target_gap=args.gap,
        seed=args.seed,
        progress=display,
    )
    if display is not None:
        display.final()
    if args.output:
        from solver.policy.files import save_policy
        from solver.policy.momdp import policy_layout

        layout = args.policy_layout
        if layout == "auto":  # decided by the file the user gave, not by the model
            layout = policy_layout(model, args.model)
        save_policy(policy, Path(args.output), model=model, layout=layout)
    if args.plot:
        from solver.plot import plot_history

        plot_history(policy.history, Path(args.plot), title=f"{model.name}: {policy.method}")
    seconds = float(policy.info.get("seconds", 0.0))
    if args.json:
        report = {
            "model": str(args.model),
            "method": policy.method,
            "lower": _finite(policy.lower),
            "upper": _finite(policy.upper),
            "gap": _finite(policy.upper - policy.lower),
            "seconds": seconds,
            "alphas": policy.num_vectors,
            "states": model.num_states,
            "actions": model.num_actions,
            "observations": model.num_observations,
            "info": policy.info,
            "output": args.output,
        }
        print(json.dumps(report))
    else:
        stopped = " (interrupted)" if policy.info.get("interrupted") else ""
        print(
            f"{model.name}: {policy.method} lower {policy.lower:.6g} upper {policy.upper:.6g} "
            f"gap {policy.upper - policy.lower:.3g} after {seconds:.2f} s, "
            f"{policy.num_vectors} alpha vectors{stopped}"
        )
    return 0
