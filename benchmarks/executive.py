"""The executive of seed 003 (issue 12): planning time, TOTE loop rate, success over placements.

Three tables, each printed as soon as it is measured (no figure here is asserted anywhere):

1. **Planning.** Procedural nets of 10, 100 and 1000 nodes, planned fully (breadth-first, one
   expansion at a time, :meth:`Planner.expand_one`), and the net of the shipped plans for
   "PUT Rock #12 ON shelf" (no motion: the net only). The generated plans form a ternary tree:
   plan ``Pk`` has the sons ``P(3k-1)``, ``P(3k)``, ``P(3k+1)`` (those up to N), so the
   breadth-first numbering gives node k to plan Pk. Every plan with sons decides its first son
   by a condition on the world model (``if HEAVY(OBJ)``, context dependency, 3.4) and makes a
   hypothetical change (``SETLOC``), so each expansion asks the world model as seen before the
   node (5.4), as the manipulation plans do. Best and median wall time of ``--repeats`` runs,
   and microseconds per node.
2. **TOTE loop rate.** "Put Rock #12 on the shelf" in the shipped world on the pybullet arm
   (:class:`~runtime.sim.SimRobot`, headless), with one physics step (1/240 s) per executive
   tick, then four. The command is understood and planned, then ticked until done (the loop of
   :func:`runtime.system.run_command`, without its robot-clock check). The robot is wrapped to
   time its calls: per tick, the time in ``robot.act`` (the increment: IK and motor targets, then
   the physics steps, shown apart) and in ``robot.readings`` (link states, contacts, four ray
   tests), and the executive's own work (the rest of the tick: TOTE tests, monitors,
   world-model changes). ``ticks/s / 240`` >= 1 means the monitor loop keeps up with 240 Hz
   physics; ``real time x`` is robot seconds per wall second (the same figure for one step a
   tick). ``late`` counts ticks longer than 1/240 s.
3. **Placements.** The same command from ``--placements N`` random initial placements
   (``WorldDescription.randomized(numpy.random.default_rng(seed))``, seeds 0 .. N-1), without
   and with the fault of ``pomdpc do --drop-at-step 3`` (the rock knocked out of the gripper
   during the third primitive that starts with it held, i.e. while carrying:
   :class:`~runtime.system.DropAtStep`). Success is judged by pybullet's truth, not by the
   executive's belief: Rock #12's box centre above the shelf top and its bottom on it.

Run from the project root::

    python benchmarks/executive.py                      # every table, 10 placements
    python benchmarks/executive.py --only planning --repeats 9
    python benchmarks/executive.py --placements 3 --json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from compiler.errors import PomdpcError
from runtime.executive import (
    Executive,
    PlanLibrary,
    Primitive,
    ProceduralNet,
    Readings,
    Robot,
    Status,
    load_plans,
    parse_plans,
)
from runtime.executive.planner import Planner
from runtime.executive.synthetic import ternary_plans
from runtime.language import Clarify, understand
from runtime.sim import Scene, SimRobot
from runtime.system import DropAtStep, run_command
from runtime.world import WorldDescription, WorldModel, load_world

PROJECT = Path(__file__).resolve().parents[1]
WORLD = PROJECT / "scenarios" / "worlds" / "rocks.yaml"
PLANS = PROJECT / "building_blocks" / "plans"
COMMAND = "Put Rock #12 on the shelf"
OBJECT, SURFACE = "Rock #12", "shelf"
STEP_HZ = 240.0
NET_SIZES = (10, 100, 1000)
RATE_SUBSTEPS = (1, 4)
#: The fault of ``--drop-at-step``: K = 3 falls inside CARRY in the shipped world.
DROP_AT_STEP = 3
#: How far (m) the box's bottom may be from the top it rests on and still count as resting.
REST_TOLERANCE = 0.01
#: How the executive's trace shows a failed WHILE HOLDING monitor.
MONITOR = "exit monitor: HOLDING"

Table = list[dict[str, object]]


# ----- 1. planning -------------------------------------------------------------------------


def plan_fully(
    plans: PlanLibrary, world: WorldDescription, action: str, args: dict[str, object]
) -> tuple[ProceduralNet, float]:
    """Plan ``action(args)`` to the bottom; return the net and the seconds planning took.

    The clock covers making the command node and every expansion, not loading the plans or
    building the world model.
    """
    planner = Planner(plans, WorldModel(world))
    started = time.perf_counter()
    net = planner.command(action, args)
    while not net.complete:
        planner.expand_one(net, None)
    return net, time.perf_counter() - started


def planning_table(
    world: WorldDescription, sizes: Sequence[int] = NET_SIZES, repeats: int = 5
) -> Table:
    """Best and median planning time of the generated nets and of the shipped PUT net.

    Parameters
    ----------
    world : WorldDescription
        The world whose model the conditions ask (it must have ``Rock #12``).
    sizes : sequence of int
        Node counts of the generated nets.
    repeats : int
        Runs per net (each on a fresh world model).

    Returns
    -------
    list of dict
        One row per net: ``net``, ``nodes`` (counted in the planned net), ``best_ms``,
        ``median_ms``, ``best_us_per_node``, ``median_us_per_node``.
    """
    cases: list[tuple[str, PlanLibrary, str, dict[str, object]]] = [
        (f"generated, {n} nodes", parse_plans(ternary_plans(n)), "P1", {"OBJ": OBJECT})
        for n in sizes
    ]
    cases.append(
        (f"PUT {OBJECT} ON {SURFACE}", load_plans(PLANS), "PUT", {"OBJ": OBJECT, "DEST": SURFACE})
    )
    rows: Table = []
    for label, plans, action, args in cases:
        runs = [plan_fully(plans, world, action, args) for _ in range(max(repeats, 1))]
        seconds = [s for _, s in runs]
        nodes = runs[0][0].count
        best, median = min(seconds), statistics.median(seconds)
        rows.append(
            {
                "net": label,
                "nodes": nodes,
                "best_ms": best * 1e3,
                "median_ms": median * 1e3,
                "best_us_per_node": best / nodes * 1e6,
                "median_us_per_node": median / nodes * 1e6,
            }
        )
    return rows


# ----- 2. the TOTE loop rate ---------------------------------------------------------------


class Stopwatch:
    """A callable that runs ``function`` and adds its wall time to :attr:`seconds`."""

    def __init__(self, function: Callable[..., object]):
        self.function, self.seconds, self.calls = function, 0.0, 0

    def __call__(self, *args: object) -> object:
        started = time.perf_counter()
        try:
            return self.function(*args)
        finally:
            self.seconds += time.perf_counter() - started
            self.calls += 1

    def reset(self) -> None:
        """Forget the time and calls so far."""
        self.seconds, self.calls = 0.0, 0


class TimedRobot:
    """A :class:`~runtime.executive.robot.Robot` that times the calls to the robot it wraps.

    Parameters
    ----------
    robot : Robot

    Example
    -------
    >>> class Still:
    ...     period = 0.01
    ...     def readings(self): return None
    ...     def act(self, primitive): pass
    >>> robot = TimedRobot(Still())
    >>> robot.act(Primitive("WAIT")); robot.act(Primitive("WAIT")); robot.readings()
    >>> robot.acts.calls, robot.reads.calls, robot.period
    (2, 1, 0.01)
    """

    def __init__(self, robot: Robot):
        self.robot = robot
        self.period = robot.period
        self.acts = Stopwatch(robot.act)
        self.reads = Stopwatch(robot.readings)

    def readings(self) -> Readings:
        """The wrapped robot's readings, timed."""
        return self.reads()

    def act(self, primitive: Primitive) -> None:
        """One increment on the wrapped robot, timed."""
        self.acts(primitive)


def rate_row(world: WorldDescription, plans: PlanLibrary, substeps: int) -> dict[str, object]:
    """Run the command once on the pybullet arm, ``substeps`` physics steps a tick; time it.

    Returns
    -------
    dict
        ``substeps``, ``status``, ``on_shelf``, ``ticks`` (execution ticks, after planning),
        ``robot_s``, ``wall_s``, ``ticks_per_s``, ``ticks_per_s_over_240``, ``real_time``,
        the per-tick means ``act_ms`` (of which ``physics_ms``), ``readings_ms``,
        ``executive_ms``, the tick durations ``median_tick_ms``, ``worst_tick_ms``, and
        ``late`` (ticks longer than 1/240 s), ``planning_ms``.
    """
    scene = Scene(world)
    try:
        sim = SimRobot(scene, substeps=substeps)
        # the physics steps inside act, timed apart: SimRobot.act calls scene.step once
        physics = Stopwatch(scene.step)
        scene.step = physics
        robot = TimedRobot(sim)
        model = WorldModel(world)
        meaning = understand(COMMAND, model)
        if isinstance(meaning, Clarify):
            raise RuntimeError(f"{COMMAND!r} asks back: {meaning.question}")
        executive = Executive(plans, model, robot)
        planning_started = time.perf_counter()
        executive.start(meaning.action, **meaning.args)
        report = executive.plan()
        planning = time.perf_counter() - planning_started
        for watch in (robot.acts, robot.reads, physics):
            watch.reset()
        robot_started = sim.readings().time
        durations = []
        loop_started = time.perf_counter()
        while report.status is Status.RUNNING:
            tick_started = time.perf_counter()
            report = executive.tick()
            durations.append(time.perf_counter() - tick_started)
        wall = time.perf_counter() - loop_started
        robot_seconds = sim.readings().time - robot_started
        ticks = len(durations)
        per_tick = 1e3 / max(ticks, 1)
        return {
            "substeps": substeps,
            "status": report.status.value,
            "on_shelf": scene.rests_on(OBJECT, SURFACE, REST_TOLERANCE),
            "ticks": ticks,
            "acts": robot.acts.calls,
            "robot_s": robot_seconds,
            "wall_s": wall,
            "ticks_per_s": ticks / wall,
            "ticks_per_s_over_240": ticks / wall / STEP_HZ,
            "real_time": robot_seconds / wall,
            "act_ms": robot.acts.seconds * per_tick,
            "physics_ms": physics.seconds * per_tick,
            "readings_ms": robot.reads.seconds * per_tick,
            "executive_ms": (wall - robot.acts.seconds - robot.reads.seconds) * per_tick,
            "median_tick_ms": statistics.median(durations) * 1e3 if durations else 0.0,
            "worst_tick_ms": max(durations, default=0.0) * 1e3,
            "late": sum(d > 1 / STEP_HZ for d in durations),
            "planning_ms": planning * 1e3,
        }
    finally:
        scene.close()


def rate_table(world: WorldDescription, plans: PlanLibrary) -> Table:
    """:func:`rate_row` for one and for four physics steps a tick."""
    return [rate_row(world, plans, substeps) for substeps in RATE_SUBSTEPS]


# ----- 3. placements -----------------------------------------------------------------------


def placement_row(
    base: WorldDescription, plans: PlanLibrary, seed: int, fault: bool
) -> dict[str, object]:
    """The command from placement ``seed``, with or without the knock; judged by the truth."""
    world = base.randomized(np.random.default_rng(seed))
    scene = Scene(world)
    try:
        robot: SimRobot | DropAtStep = SimRobot(scene)
        events = None
        if fault:
            knock_rng = np.random.default_rng(seed)
            robot = DropAtStep(robot, lambda: scene.knock_held_object(knock_rng), DROP_AT_STEP)
            events = robot.on_event
        try:
            outcome = run_command(COMMAND, WorldModel(world), plans, robot, events=events)
        except PomdpcError as exc:  # a located input error: a row, not the end of the table
            return {"seed": seed, "fault": fault, "status": "error", "failure": str(exc),
                    "on_shelf": False}  # fmt: skip
        return {
            "seed": seed,
            "fault": fault,
            "status": outcome.status,
            "knocked": robot.fired_at is not None if isinstance(robot, DropAtStep) else None,
            # the trace line of a WHILE HOLDING monitor that failed, e.g. "13 TRAVEL exit
            # monitor: HOLDING if-fail ...": where the fault was noticed
            "monitor": next(
                (line.strip().split(" exit ")[0] for line in outcome.trace if MONITOR in line),
                None,
            ),
            "steps": outcome.steps,
            "replans": outcome.replans,
            "robot_s": outcome.robot_seconds,
            "wall_s": outcome.wall_seconds,
            "on_shelf": scene.rests_on(OBJECT, SURFACE, REST_TOLERANCE),
            "failure": outcome.failure,
        }
    finally:
        scene.close()


def placement_table(
    base: WorldDescription, plans: PlanLibrary, placements: int, progress: Callable[[str], None]
) -> Table:
    """:func:`placement_row` for seeds 0 .. placements-1, without then with the fault."""
    rows: Table = []
    for fault in (False, True):
        for seed in range(placements):
            rows.append(placement_row(base, plans, seed, fault))
            progress(f"placement {seed} {'with' if fault else 'without'} the fault")
    return rows


def placement_counts(rows: Table) -> dict[str, str]:
    """Per fault setting, how many runs ended done with the rock truly on the shelf.

    A run the executive believes done but whose rock is not there does not count:

    >>> placement_counts([
    ...     {"fault": False, "status": "done", "on_shelf": True},
    ...     {"fault": False, "status": "done", "on_shelf": False},
    ...     {"fault": True, "status": "done", "on_shelf": True, "knocked": True},
    ...     {"fault": True, "status": "failed", "on_shelf": False, "knocked": False}])
    {'without_fault': '1/2', 'with_fault': '1/2', 'fault_injected': '1/2'}
    """
    counts = {}
    for fault, key in ((False, "without_fault"), (True, "with_fault")):
        mine = [row for row in rows if row["fault"] is fault]
        good = sum(row["status"] == "done" and row["on_shelf"] for row in mine)
        counts[key] = f"{good}/{len(mine)}"
        if fault:
            knocked = sum(bool(row.get("knocked")) for row in mine)
            counts["fault_injected"] = f"{knocked}/{len(mine)}"
    return counts


# ----- printing ----------------------------------------------------------------------------


def markdown(columns: Sequence[tuple[str, str, str]], rows: Table) -> str:
    """A markdown table: ``columns`` are (heading, key, format spec) triples."""
    lines = [
        "| " + " | ".join(head for head, _, _ in columns) + " |",
        "| " + " | ".join("---" if not spec else "---:" for _, _, spec in columns) + " |",
    ]
    for row in rows:
        cells = []
        for _, key, spec in columns:
            value = row.get(key)
            cells.append("-" if value is None else format(value, spec) if spec else str(value))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


PLANNING_COLUMNS = (
    ("net", "net", ""),
    ("nodes", "nodes", "d"),
    ("best ms", "best_ms", ".2f"),
    ("median ms", "median_ms", ".2f"),
    ("best us/node", "best_us_per_node", ".1f"),
    ("median us/node", "median_us_per_node", ".1f"),
)
RATE_COLUMNS = (
    ("steps/tick", "substeps", "d"),
    ("status", "status", ""),
    ("on shelf", "on_shelf", ""),
    ("ticks", "ticks", "d"),
    ("robot s", "robot_s", ".2f"),
    ("wall s", "wall_s", ".2f"),
    ("ticks/s", "ticks_per_s", ".0f"),
    ("ticks/s / 240", "ticks_per_s_over_240", ".2f"),
    ("real time x", "real_time", ".2f"),
    ("act ms/tick", "act_ms", ".3f"),
    ("of which physics", "physics_ms", ".3f"),
    ("readings ms/tick", "readings_ms", ".3f"),
    ("executive ms/tick", "executive_ms", ".3f"),
    ("median tick ms", "median_tick_ms", ".3f"),
    ("worst tick ms", "worst_tick_ms", ".1f"),
    ("late (> 4.17 ms)", "late", "d"),
)
PLACEMENT_COLUMNS = (
    ("seed", "seed", "d"),
    ("fault", "fault", ""),
    ("knocked", "knocked", ""),
    ("status", "status", ""),
    ("HOLDING monitor at", "monitor", ""),
    ("steps", "steps", "d"),
    ("replans", "replans", "d"),
    ("robot s", "robot_s", ".2f"),
    ("wall s", "wall_s", ".2f"),
    ("on shelf", "on_shelf", ""),
)


def header() -> str:
    """The machine the figures were measured on: load averages and CPUs."""
    one, five, fifteen = os.getloadavg()
    return (
        f"# benchmarks/executive.py: load average {one:.2f} {five:.2f} {fifteen:.2f} "
        f"(1, 5, 15 min) on {os.cpu_count()} CPUs; python {sys.version.split()[0]}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--placements", type=int, default=10, help="random placements, seeds 0..N-1 (default 10)"
    )
    parser.add_argument(
        "--repeats", type=int, default=5, help="planning runs per net, best and median (default 5)"
    )
    parser.add_argument(
        "--sizes",
        default=",".join(map(str, NET_SIZES)),
        help="node counts of the generated nets (default 10,100,1000)",
    )
    parser.add_argument("--only", choices=("planning", "rate", "placements"), help="one table")
    parser.add_argument("--json", action="store_true", help="one JSON object with every table")
    args = parser.parse_args(argv)
    sizes = [int(size) for size in args.sizes.split(",")]
    wanted = (args.only,) if args.only else ("planning", "rate", "placements")
    world, plans = load_world(WORLD), load_plans(PLANS)

    result: dict[str, object] = {"load_average": list(os.getloadavg()), "cpus": os.cpu_count()}
    if not args.json:
        print(header(), flush=True)

    def progress(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    def show(title: str, text: str) -> None:
        if not args.json:
            print(f"\n## {title}\n\n{text}", flush=True)

    if "planning" in wanted:
        rows = planning_table(world, sizes, args.repeats)
        result["planning"] = rows
        show(f"Planning ({args.repeats} runs per net, wall time)", markdown(PLANNING_COLUMNS, rows))
    if "rate" in wanted:
        rows = rate_table(world, plans)
        result["rate"] = rows
        show(f"TOTE loop rate against pybullet: {COMMAND!r}", markdown(RATE_COLUMNS, rows))
    if "placements" in wanted:
        rows = placement_table(world, plans, args.placements, progress)
        counts = placement_counts(rows)
        result["placements"] = {"rows": rows, "counts": counts}
        failures = [
            f"seed {row['seed']}{' with the fault' if row['fault'] else ''}: {row['failure']}"
            for row in rows
            if row.get("failure")
        ]
        summary = (
            f"done with {OBJECT} on the {SURFACE} (pybullet's truth): "
            f"{counts['without_fault']} without the fault, {counts['with_fault']} with it "
            f"(the rock knocked out in {counts['fault_injected']})"
        )
        show(
            f"{COMMAND!r} from {args.placements} random placements",
            "\n\n".join([markdown(PLACEMENT_COLUMNS, rows), summary, *failures]),
        )
    result["load_average_after"] = list(os.getloadavg())
    if not args.json:
        print("\n# load average at the end: " + " ".join(f"{v:.2f}" for v in os.getloadavg()))
    if args.json:
        print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
