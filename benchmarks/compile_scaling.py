"""How compile time and peak memory grow with the model: a table for 10^2 ... 10^5 states.

Each row compiles one scenario YAML file with :func:`compiler.pipeline.compile_file` in a
fresh subprocess (so peak memory is that compile's alone, not the largest so far) and
reports the wall time of loading + checking the YAML and of compiling the ops, the peak
resident memory (``ru_maxrss``, which includes the ~50 MB of the interpreter, numpy and
scipy themselves; "above imports" subtracts what the process held before loading the
scenario) and the non-zeros of T and O. Memory per non-zero staying flat while |S| grows
a thousandfold is the evidence that nothing |S| x |S| is ever built.

Rows come from *row sources*: functions in :data:`ROW_SOURCES` returning ``(label, path)``
pairs. The built-in source generates factored scenarios of ``n`` ordered variables of 10
values (10^n states) with local dynamics: ``inc-k`` / ``dec-k`` move variable ``k`` one step
with probability 0.8, every action lets the next variable drift by one with probability
0.05 (a superimposed effect), two variables are sensed with a banded metric and the others
exactly. The bundled source compiles every file in ``scenarios/`` (the tiger, the delivery
robot, the waiter, ...); more sources (a scaled waiter) are added as further functions.

Run::

    python benchmarks/compile_scaling.py            # every source
    python benchmarks/compile_scaling.py --max-exponent 4
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from pathlib import Path

import yaml

PROJECT = Path(__file__).resolve().parents[1]
VALUES_PER_VARIABLE = 10
MOVE_PROBABILITY = 0.8
DRIFT_PROBABILITY = 0.05
NOISY_VARIABLES = 2

Row = tuple[str, Path]


def factored_scenario(n_variables: int) -> dict:
    """A scenario of ``n_variables`` ordered variables of 10 values with local dynamics."""
    names = [f"x{k}" for k in range(n_variables)]
    values = [str(v) for v in range(VALUES_PER_VARIABLE)]
    actions = ["idle"] + [f"{d}-{n}" for n in names for d in ("inc", "dec")]
    ops: list[dict] = []
    for k, name in enumerate(names):
        for direction, shift in (("inc", 1), ("dec", -1)):
            ops.append(
                {
                    "function": "effect",
                    "table": "T",
                    "actions": f"{direction}-{name}",
                    "params": {"effect": {name: {"shift": shift}}, "probability": MOVE_PROBABILITY},
                }
            )
        drifting = names[(k + 1) % n_variables]
        ops.append(
            {
                "function": "effect",
                "table": "T",
                "actions": f"inc-{name},dec-{name}",
                "params": {"effect": {drifting: {"shift": 1}}, "probability": DRIFT_PROBABILITY},
            }
        )
    band = [
        [0.8 if i == j else 0.1 if abs(i - j) == 1 else 0.0 for j in range(10)] for i in range(10)
    ]
    metrics = {name: (band if k < NOISY_VARIABLES else "identity") for k, name in enumerate(names)}
    ops.append({"function": "similarity", "table": "O", "params": {"metrics": metrics}})
    goal = "|".join(values[-1] for _ in names)
    return {
        "name": f"local{n_variables}",
        "discount": 0.95,
        "variables": {name: values for name in names},
        "actions": actions,
        "initial": {names[0]: "0"},
        "ops": ops,
        "rewards": [
            {"actions": ",".join(actions[1:]) if len(actions) > 1 else "*", "value": -1},
            {"states": goal, "value": 10},
        ],
    }


def factored_rows(max_exponent: int, folder: Path) -> list[Row]:
    """The generated local-dynamics scenarios of 10^2 ... 10^max_exponent states."""
    rows = []
    for n in range(2, max_exponent + 1):
        path = folder / f"local{n}.yaml"
        path.write_text(yaml.safe_dump(factored_scenario(n), sort_keys=False))
        rows.append((f"local, {n} vars x 10 values", path))
    return rows


def bundled_rows(max_exponent: int, folder: Path) -> list[Row]:
    """Every scenario shipped in scenarios/ (lower-tier ops and knowledge-base rules alike)."""
    return [
        (f"scenarios/{path.name}", path) for path in sorted((PROJECT / "scenarios").glob("*.yaml"))
    ]


#: Each source returns (label, scenario path) rows; add a function here for new rows.
ROW_SOURCES: dict[str, Callable[[int, Path], list[Row]]] = {
    "bundled": bundled_rows,
    "factored": factored_rows,
}


def measure_one(path: str) -> dict:
    """Compile one scenario in this process; return times, peak memory and sizes."""
    from compiler.pipeline import compile_scenario, expand_scenario, load_scenario

    baseline_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    scenario = expand_scenario(load_scenario(path))  # rules expanded while loading, as before
    loaded = time.perf_counter()
    model = compile_scenario(scenario)
    done = time.perf_counter()
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {
        "states": model.num_states,
        "actions": model.num_actions,
        "observations": model.num_observations,
        "nnz_T": model.nnz_T,
        "nnz_O": model.nnz_O,
        "load_s": loaded - start,
        "compile_s": done - loaded,
        "peak_mb": peak_kb / 1024,
        "baseline_mb": baseline_kb / 1024,
    }


def measure_in_subprocess(path: Path) -> dict:
    """Run :func:`measure_one` in a fresh interpreter (its peak memory is its own)."""
    result = subprocess.run(
        [sys.executable, __file__, "--one", str(path)],
        capture_output=True,
        text=True,
        check=False,
        cwd=PROJECT,
    )
    if result.returncode != 0:
        return {"error": (result.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(result.stdout)


def table(rows: Iterable[tuple[str, dict]]) -> str:
    """A markdown table of the measurements."""
    head = (
        "| scenario | states | actions | nnz T | nnz O | load s | compile s | peak MB "
        "| above imports MB | bytes / nnz |\n"
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    )
    lines = [head]
    for label, m in rows:
        if "error" in m:
            lines.append(f"| {label} | error: {m['error']} |||||||||")
            continue
        above = m["peak_mb"] - m["baseline_mb"]
        per_nnz = above * 2**20 / max(m["nnz_T"] + m["nnz_O"], 1)
        lines.append(
            f"| {label} | {m['states']} | {m['actions']} | {m['nnz_T']} | {m['nnz_O']} | "
            f"{m['load_s']:.2f} | {m['compile_s']:.2f} | {m['peak_mb']:.0f} | {above:.0f} | "
            f"{per_nnz:.0f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--max-exponent",
        type=int,
        default=5,
        help="largest generated model has 10^N states (default 5)",
    )
    parser.add_argument(
        "--sources",
        default=",".join(ROW_SOURCES),
        help=f"comma-separated row sources (default: {','.join(ROW_SOURCES)})",
    )
    parser.add_argument("--one", metavar="SCENARIO", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.one:
        print(json.dumps(measure_one(args.one)))
        return 0
    measured = []
    with tempfile.TemporaryDirectory(prefix="compile-scaling-") as tmp:
        for source in args.sources.split(","):
            for label, path in ROW_SOURCES[source](args.max_exponent, Path(tmp)):
                measured.append((label, measure_in_subprocess(path)))
                print(f"measured {label}", file=sys.stderr)
    print(table(measured))
    return 0


if __name__ == "__main__":
    sys.exit(main())
