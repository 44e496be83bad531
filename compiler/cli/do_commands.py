"""``pomdpc do``: one manipulation command, planned and executed on the simulated arm.

The command goes through the system of seed 003 Figure 2: the fuzzy language translator
(:mod:`runtime.language`) turns the sentence into a semantic structure or a question, the
planner expands the skeleton plans (``building_blocks/plans/``) into a procedural net printed
level by level, and the execution controller runs its primitive actions as TOTE loops on the
pybullet arm of :mod:`runtime.sim` (headless unless ``--gui``).

Exit codes: 0 when the task is done, 1 when it failed (the failure is traced from the failed
node to the root), 3 when the command needs an answer (an ambiguous reference: the question is
printed), 2 for an input error (``command:1:COL: error: ...``, a bad world or plan file).

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="pomdpc")
>>> register(parser.add_subparsers())
>>> args = parser.parse_args(["do", "Put Rock #12 on the shelf", "--seed", "3"])
>>> args.seed, args.drop_at_step, args.plan_only, args.gui, args.json
(3, None, False, False, False)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from compiler.cli import options

if TYPE_CHECKING:
    from runtime.system import Outcome

#: Exit code of a command that needs the user's answer (the question is printed).
EXIT_CLARIFY = 3
#: Exit code of a task that was planned but failed while executing.
EXIT_FAILED = 1

PROJECT = Path(__file__).resolve().parents[2]
DEFAULT_WORLD = PROJECT / "scenarios" / "worlds" / "rocks.yaml"
DEFAULT_PLANS = PROJECT / "building_blocks" / "plans"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``do`` subcommand."""
    parser = subparsers.add_parser(
        "do",
        help="plan and execute a manipulation command on the simulated arm",
        description="Understand COMMAND (e.g. 'Put Rock #12 on the shelf'), expand it into a "
        "procedural net, print the net level by level, execute it with sensor-controlled "
        "primitive actions on the pybullet arm, and print the outcome (and the failure "
        "traced to the root, if any).",
    )
    parser.add_argument("command", metavar="COMMAND", help="the command, in quotes")
    parser.add_argument(
        "--world",
        default=str(DEFAULT_WORLD),
        metavar="FILE",
        help="world file (default: scenarios/worlds/rocks.yaml)",
    )
    parser.add_argument(
        "--plans",
        action="append",
        default=None,
        metavar="FILE",
        help="skeleton plan file or folder (repeatable; default: building_blocks/plans/)",
    )
    parser.add_argument("--gui", action="store_true", help="open the pybullet window")
    parser.add_argument(
        "--seed",
        type=options.seed,
        default=None,
        metavar="K",
        help="place the world's objects at random, from seed K (default: as the file says)",
    )
    parser.add_argument(
        "--drop-at-step",
        type=options.at_least_one,
        default=None,
        metavar="K",
        help="knock the held object out of the gripper during the K-th primitive action "
        "that starts with it held (fault injection)",
    )
    parser.add_argument(
        "--plan-only", action="store_true", help="stop after planning and print the net"
    )
    parser.add_argument(
        "--max-seconds",
        type=options.seconds,
        default=120.0,
        metavar="S",
        help="give up after S seconds of robot time (120)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=run_do)


def run_do(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc do``."""
    import numpy as np

    from runtime.executive import load_plans
    from runtime.sim import Scene, SimRobot
    from runtime.system import DropAtStep, run_command
    from runtime.world import WorldModel, load_world

    description = load_world(Path(args.world))
    if args.seed is not None:
        description = description.randomized(np.random.default_rng(args.seed))
    plans = load_plans([Path(p) for p in args.plans or [DEFAULT_PLANS]])
    world = WorldModel(description)
    scene = Scene(description, gui=args.gui)
    try:
        robot = SimRobot(scene)
        events, faulty = None, None
        if args.drop_at_step is not None:
            # the knock's direction: from --seed, so a run is repeatable without one too
            rng = np.random.default_rng(0 if args.seed is None else args.seed)
            faulty = DropAtStep(robot, lambda: scene.knock_held_object(rng), args.drop_at_step)
            robot, events = faulty, faulty.on_event

        def show_net(planned: Outcome) -> None:
            if not args.json:
                _print_planned(planned)

        outcome = run_command(
            args.command,
            world,
            plans,
            robot,
            plan_only=args.plan_only,
            max_seconds=args.max_seconds,
            events=events,
            on_planned=show_net,
        )
    finally:
        scene.close()
    if args.json:
        report = outcome.as_dict()
        report.update(
            world=str(args.world),
            seed=args.seed,
            drop_at_step=args.drop_at_step,
            dropped_during_step=None if faulty is None else faulty.fired_at,
        )
        _print_json(report)
    else:
        _print_outcome(outcome)
    return {"done": 0, "planned": 0, "failed": EXIT_FAILED, "clarify": EXIT_CLARIFY}[outcome.status]


def _print_planned(outcome: Outcome) -> None:
    print(f"command: {outcome.understood}")
    for note in outcome.notes:
        print(note)
    if outcome.inferred:
        print(f"inferred: {', '.join(outcome.inferred)}")
    print("procedural net, level by level:")
    for depth, level in enumerate(outcome.levels):
        print(f"  {depth}: {'  '.join(level)}")
    print(f"plan: {outcome.plan}")
    sys.stdout.flush()


def _print_outcome(outcome: Outcome) -> None:
    if outcome.status == "clarify":
        print(f"question: {outcome.question}")
        return
    counts = f"{outcome.steps} primitive actions, {outcome.replans} re-plans"
    if outcome.status == "planned":
        print(f"planned ({counts} during planning)")
    elif outcome.status == "done":
        print(
            f"done: {counts}, {outcome.robot_seconds:.1f} s of robot time "
            f"({outcome.wall_seconds:.1f} s wall)"
        )
    else:
        print(f"failed: {outcome.failure}")
        print(f"  after {counts}, {outcome.robot_seconds:.1f} s of robot time")


def _print_json(report: dict[str, object]) -> None:
    json.dump(report, sys.stdout)
    sys.stdout.write("\n")
