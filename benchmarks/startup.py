"""How long the ``pomdpc`` process takes from start to exit, and where the time goes.

Issue 16 item 1: the whole ``pomdpc solve RockSample_4_4.pomdp --timeout 10 -o x.policy``
process should take under 1 s (SARSOP's ``pomdpsol``: 0.3-0.7 s). This runs each command
``--repeat`` times in fresh processes and prints the median wall time, then one run of the
solve command with ``python -X importtime`` split by the project's floors (what importing
``compiler.ir`` with numpy and scipy costs, ``compiler.io`` with every format, ``solver``) and
the phases of the command (loading, the solver's call, writing the policy), and whether numba,
pybullet or owlready2 were imported at all. The load average is printed beside the figures:
on a busy 2-core machine every figure grows.

Usage::

    python benchmarks/startup.py                      # RockSample_4_4, 5 runs of each command
    python benchmarks/startup.py --model ../shared/benchmarks/pomdp/Tiger.pomdp --repeat 9
    python benchmarks/startup.py --sarsop-binary /tmp/sarsop_build/sarsop/src/pomdpsol
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parents[1]
MODEL = PROJECT.parent / "shared" / "benchmarks" / "pomdp" / "RockSample_4_4.pomdp"
#: Modules whose import (with what they import) the report gives, outermost first.
FLOORS = ("compiler.ir", "compiler.io", "solver", "solver.policy.files")
#: Packages that ``pomdpc info`` and a short ``pomdpc solve`` should never load.
HEAVY = ("numba", "pybullet", "owlready2")
#: Times the command prints ("... after 0.63 s ..."): the solver's own clock.
PHASES_SCRIPT = """
import sys, time
started = time.perf_counter()
from compiler.io import load_model
from solver.solve import solve
imported = time.perf_counter()
model = load_model(sys.argv[1])
loaded = time.perf_counter()
policy = solve(model, "sarsop", timeout=10.0)
solved = time.perf_counter()
from solver.policy.files import save_policy
from solver.policy.momdp import policy_layout
save_policy(policy, sys.argv[2], model=model, layout=policy_layout(model, sys.argv[1]))
saved = time.perf_counter()
print(imported - started, loaded - imported, solved - loaded, saved - solved,
      policy.info["seconds"], policy.info["seconds_before_clock"], policy.info["backups"])
"""


def load_average() -> str:
    """The 1-minute load average, as ``uptime`` prints it ("" where unknown)."""
    try:
        return f"{os.getloadavg()[0]:.2f}"
    except OSError:
        return ""


def median_seconds(command: list[str], repeat: int) -> tuple[float, float]:
    """Median and minimum wall seconds of ``command`` over ``repeat`` fresh processes."""
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        subprocess.run(command, capture_output=True, check=True, cwd=PROJECT)
        times.append(time.perf_counter() - started)
    return statistics.median(times), min(times)


def import_times(command: list[str]) -> tuple[dict[str, float], set[str]]:
    """Cumulative import seconds of :data:`FLOORS` and the top-level packages imported.

    Parameters
    ----------
    command : list of str
        Arguments after ``python -X importtime``.

    Returns
    -------
    (dict, set)
        Seconds per floor (those imported), and the first component of every module name.
    """
    done = subprocess.run(
        [sys.executable, "-X", "importtime", *command],
        capture_output=True,
        text=True,
        check=True,
        cwd=PROJECT,
    )
    floors: dict[str, float] = {}
    packages: set[str] = set()
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cumulative, name = line.split("|")
        module = name.strip()
        packages.add(module.split(".")[0])
        if module in FLOORS and module not in floors:
            floors[module] = int(cumulative) / 1e6
    return floors, packages


def main(argv: list[str] | None = None) -> int:
    """Run the measurements and print them."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", type=Path, default=MODEL)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--sarsop-binary", metavar="POMDPSOL", help="time pomdpsol too")
    args = parser.parse_args(argv)
    model = str(args.model.resolve())
    with tempfile.TemporaryDirectory() as scratch:
        policy = str(Path(scratch) / "x.policy")
        solve = ["-m", "compiler", "solve", model, "--timeout", "10", "-o", policy]
        commands = {
            "python -c pass": [sys.executable, "-c", "pass"],
            "pomdpc --help": [sys.executable, "-m", "compiler", "--help"],
            "pomdpc info": [sys.executable, "-m", "compiler", "info", model],
            "pomdpc solve": [sys.executable, *solve],
        }
        if args.sarsop_binary:
            commands["pomdpsol"] = [args.sarsop_binary, "--timeout", "10", model, "-o", policy]
        print(f"{args.model.name}, {args.repeat} runs each (load average {load_average()})")
        for label, command in commands.items():
            median, best = median_seconds(command, args.repeat)
            print(f"  {label:<16} median {median:.3f} s  min {best:.3f} s")
        floors, packages = import_times(solve)
        print(
            "imports of pomdpc solve (cumulative): "
            + ", ".join(f"{name} {seconds:.3f} s" for name, seconds in floors.items())
        )
        for label, command in (("info", ["-m", "compiler", "info", model]), ("solve", solve)):
            loaded = sorted(set(HEAVY) & import_times(command)[1])
            print(f"pomdpc {label} imports {', '.join(loaded) or 'none'} of {', '.join(HEAVY)}")
        done = subprocess.run(
            [sys.executable, "-c", PHASES_SCRIPT, model, policy],
            capture_output=True,
            text=True,
            check=True,
            cwd=PROJECT,
        )
        fields = [float(x) for x in done.stdout.split()]
        imported, loaded, solved, saved, on_clock, before, backups = fields
        print(
            f"phases: imports {imported:.3f} s, reading {loaded:.3f} s, solve() {solved:.3f} s "
            f"({before:.3f} s before the clock, {on_clock:.3f} s on it, {backups:.0f} backups), "
            f"writing the policy {saved:.3f} s (load average {load_average()})"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
