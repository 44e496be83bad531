"""Where the bytes of a SARSOP solve go, per model (issue 16, item 5).

Each model is solved in a fresh subprocess (``solver.solve(model, "sarsop", timeout=T)``) so
that its peak resident size is that solve's. The table has one column per model and one row
per part of ``policy.info["memory_bytes"]`` (:mod:`solver.search.memory`: the numpy buffers
of the belief tree, its successor cache, the alpha set, the belief-value pairs, the face
grid, the solver's model view), then the interpreter's baseline measured in the same child
before the model is read (numpy, scipy and numba imported; then the compiled kernels
loaded, which the search does after 0.75 CPU s), the resident size after reading the model,
and the peak. ``uncounted`` is the peak minus the baseline with kernels and the counted
parts: Python objects, allocator slack, temporaries of the peak moment. The machine's load
(``os.getloadavg``) is printed with the table: the benchmarks share 2 cores.

Usage::

    python benchmarks/memory.py --timeout 60 --models Hallway.pomdp TagAvoid.pomdp \\
        /tmp/waiter/waiter.pomdp

Model names are file names in ``../shared/benchmarks/pomdp`` or paths. The child runs in the
caller's directory with its ``PYTHONPATH``, so a copy of the tree elsewhere can be measured
against this one (``cd /tmp && PYTHONPATH=/tmp/before python /work/main/benchmarks/memory.py``).

Examples
--------
>>> rows = {"a.pomdp": {"alpha set": 2**20, "peak resident": 3 * 2**20}}
>>> print(format_table(rows, ["alpha set", "peak resident"]))  # doctest: +NORMALIZE_WHITESPACE
part           a.pomdp
alpha set          1.0
peak resident      3.0
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

PROJECT = Path(__file__).resolve().parents[1]
SHARED = PROJECT.parent / "shared" / "benchmarks" / "pomdp"
DEFAULT_MODELS = [
    "Hallway.pomdp",
    "Hallway2.pomdp",
    "TagAvoid.pomdp",
    "RockSample_7_8.pomdp",
]
#: Parts of ``memory_bytes`` in table order (then the measured rows).
PARTS = [
    "belief tree",
    "successor cache",
    "recent successors",
    "belief keys",
    "alpha set",
    "belief-value pairs",
    "face grid",
    "model",
    "initial bounds",
    "counted",
]
MEASURED = [
    "baseline numpy+scipy+numba",
    "baseline + kernels",
    "after reading",
    "uncounted",
    "peak resident",
]

#: Run in the child: baselines, then the solve; prints one JSON line.
CHILD = """
import json, resource, sys
def peak():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
import numpy, scipy.sparse, numba
row = {"baseline numpy+scipy+numba": peak()}
from solver.kernels.sawtooth import compiled_superfluous
from solver.kernels.successors import compiled_successors
from solver.kernels.upper import compiled_upper_backup
for kernel in (compiled_superfluous, compiled_successors, compiled_upper_backup):
    kernel()
row["baseline + kernels"] = peak()
from compiler.io import load_model
from solver import solve
model = load_model(sys.argv[1])
row["after reading"] = peak()
policy = solve(model, "sarsop", timeout=float(sys.argv[2]))
row.update(policy.info["memory_bytes"])
row["peak resident"] = peak()
row["uncounted"] = row["peak resident"] - row["baseline + kernels"] - row["counted"]
row["lower"], row["upper"] = policy.lower, policy.upper
row["backups"] = policy.info["backups"]
print("ROW", json.dumps(row))
"""


def resolve(name: str) -> Path:
    """A model path for a name (a path, or a file name in the shared benchmark folder)."""
    path = Path(name)
    return path if path.exists() else SHARED / name


def measure(path: Path, timeout: float) -> dict[str, float]:
    """The memory row of one model, solved in a fresh interpreter."""
    done = subprocess.run(
        [sys.executable, "-c", CHILD, str(path), str(timeout)],
        capture_output=True,
        text=True,
        check=True,
    )
    line = next(line for line in done.stdout.splitlines() if line.startswith("ROW "))
    return json.loads(line[4:])


def format_table(rows: dict[str, dict[str, float]], parts: list[str]) -> str:
    """Rows of parts, one column of megabytes per model."""
    names = list(rows)
    width = max(len(part) for part in parts) + 2
    lines = ["part".ljust(width) + "".join(f"{name:>16}" for name in names)]
    for part in parts:
        cells = "".join(f"{rows[name].get(part, 0) / 2**20:16.1f}" for name in names)
        lines.append(part.ljust(width) + cells)
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Measure the models and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--models", nargs="+", default=DEFAULT_MODELS)
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args(argv)
    load_before = os.getloadavg()
    rows = {resolve(name).name: measure(resolve(name), args.timeout) for name in args.models}
    load_after = os.getloadavg()
    print(f"MB after solve(model, 'sarsop', timeout={args.timeout:g})")
    print(format_table(rows, PARTS + MEASURED))
    for name, row in rows.items():
        print(f"{name}: L {row['lower']:.6g} U {row['upper']:.6g}, {row['backups']} backups")
    print(f"load average before {load_before[0]:.2f}, after {load_after[0]:.2f} (1 min)")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
