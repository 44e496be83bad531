"""Benchmark the point-based solvers on the shared models and the bundled scenarios.

For every (model, method) it runs ``solver.solve`` in a fresh subprocess (so that the peak
memory is that run's) with a time limit and prints one table row: |S|, |A|, |O|, method,
seconds, lower and upper bound at b0, alpha vectors, peak memory, SARSOP's reference lower
bound from ``../shared/benchmarks/REFERENCE.md`` and the first time our lower bound came
within 1% of it, the seconds of the initial bounds (before the solver's clock; the face grid
of ``solver.bounds.face_grid`` is built there on models of at most 10 states, on the clock
after 2.5 CPU seconds of search on larger ones), the final gap in percent of ``|lower|`` and the
first time the gap fell below 1%. Both times count what ran before the solver's clock, as
SARSOP's table counts its initialisation. With ``--sarsop-binary`` the C++ solver's final
bounds, time to 1% and peak memory follow. The JSON rows hold the bytes of each part of the
search (``info.memory_bytes``, :mod:`solver.search.memory`).

Usage::

    python benchmarks/solvers.py                       # default models, sarsop and hsvi, 60 s
    python benchmarks/solvers.py --methods sarsop --timeout 30 --models Hallway.pomdp TagAvoid
    python benchmarks/solvers.py --models all --markdown

Run with ``OPENBLAS_NUM_THREADS=1`` on small machines (see solvers.md §7).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROJECT = Path(__file__).resolve().parents[1]
SHARED = PROJECT.parent / "shared" / "benchmarks"
DEFAULT_MODELS = [
    "Tiger.pomdp",
    "Hallway.pomdp",
    "Hallway2.pomdp",
    "TagAvoid.pomdp",
    "RockSample_4_4.pomdp",
    "RockSample_5_5.pomdp",
    "RockSample_7_8.pomdp",
]
#: (key, width, number format); left-aligned when the width is negative
COLUMNS = [
    ("model", -22, ""),
    ("S", 6, "d"),
    ("A", 3, "d"),
    ("O", 4, "d"),
    ("method", -8, ""),
    ("seconds", 8, ".2f"),
    ("lower", 10, ".5g"),
    ("upper", 10, ".5g"),
    ("alphas", 7, "d"),
    ("peak_mb", 8, ".0f"),
    ("reference", 10, ".6g"),
    ("s_to_1pct", 9, ".2f"),
    ("init_s", 6, ".2f"),
    ("gap_pct", 7, ".2f"),
    ("s_to_gap_1pct", 9, ".2f"),
    ("sarsop_s_to_1pct", 9, ""),
    ("cpp_s_to_1pct", 9, ".2f"),
    ("ratio", 6, ".2f"),
    ("lower_at_limit", 10, ".6g"),
    ("cpp_lower", 10, ".6g"),
    ("cpp_upper", 10, ".6g"),
    ("cpp_peak_mb", 8, ".0f"),
]


def reference_table(path: Path = SHARED / "REFERENCE.md") -> dict[str, dict[str, str]]:
    """Rows of the "SARSOP measured here" table, keyed by model file name."""
    rows: dict[str, dict[str, str]] = {}
    if not path.exists():
        return rows
    header: list[str] | None = None
    for line in path.read_text().splitlines():
        if not line.startswith("|"):
            header = None if rows else header
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if header is None:
            header = [c.lower() for c in cells]
            continue
        if set(cells[0]) <= {"-", " "}:
            continue
        rows[cells[0]] = dict(zip(header, cells, strict=False))
    return rows


def _number(text: str | None) -> float | None:
    try:
        return float(text) if text not in (None, "") else None
    except ValueError:
        return None


def resolve_models(names: list[str]) -> list[Path]:
    """Model paths for names (file names in the shared folder, paths, or 'all')."""
    if names == ["all"]:
        found = sorted(p for p in (SHARED / "pomdp").glob("*") if p.suffix.lower() == ".pomdp")
        return found + sorted((PROJECT / "scenarios").glob("*.yaml"))
    paths = []
    for name in names:
        candidate = Path(name)
        if not candidate.exists():
            matches = sorted((SHARED / "pomdp").glob(f"{name}*"))
            candidate = matches[0] if matches else candidate
        paths.append(candidate)
    return paths


def exported_scenario(path: Path, observe: list[str], folder: Path) -> Path:
    """Compile a scenario ``.yaml`` into ``folder`` as the file both solvers read.

    ``observe`` names state variables to mark fully observed (their values must be revealed
    by the observations, as the waiter's navigation is): the model is then written as a
    POMDPX with ``fullyObs`` variables, which SARSOP reads as a MOMDP and our search splits
    the same way; without observed variables, as a ``.pomdp``.
    """
    from dataclasses import replace

    from compiler.io import load_model, save_model
    from compiler.ir.check import unrevealed_observed
    from compiler.ir.model import Model
    from compiler.ir.space import FactoredSpace

    model = load_model(path)
    if observe:
        variables = [
            replace(v, observed=v.observed or v.name in observe) for v in model.states.variables
        ]
        model = Model(
            FactoredSpace(variables), model.actions, model.observations, model.T, model.O,
            model.R, b0=model.b0, discount=model.discount, name=model.name,
        )  # fmt: skip
        found = unrevealed_observed(model)
        if found is not None:
            raise SystemExit(f"{path}: the observations do not reveal '{found[0]}'")
    suffix = ".pomdpx" if model.observed_variables else ".pomdp"
    out = folder / (path.stem + ("-observed" if observe else "") + suffix)
    save_model(model, out)
    return out


def run_one(model_path: str, method: str, timeout: float, reference: float | None) -> dict:
    """Solve one model with one method in this process; returns the row as a dict."""
    import numpy as np

    from compiler.io import load_model
    from solver import solve

    started = time.perf_counter()
    model = load_model(model_path)
    load_seconds = time.perf_counter() - started
    policy = solve(model, method, timeout=timeout)
    history = policy.history.as_array()
    # SARSOP's times include its initialisation, so ours include what ran before our clock
    # (initial bounds, face grid; the kernels load on the clock, see solver.search.engine)
    before_clock = float(policy.info.get("seconds_before_clock", 0.0))
    reached = None
    if reference is not None:
        ok = history[:, 1] >= reference - 0.01 * abs(reference)
        reached = before_clock + float(history[ok, 0][0]) if ok.any() else None
    gap = history[:, 2] - history[:, 1]
    within = gap <= 0.01 * np.abs(history[:, 1])
    scale = max(abs(policy.lower), 1e-12)
    return {
        "model": Path(model_path).name,
        "S": model.num_states,
        "A": model.num_actions,
        "O": model.num_observations,
        "method": method,
        "load_seconds": load_seconds,
        "seconds": float(policy.info.get("seconds", 0.0)),
        "lower": policy.lower,
        "upper": policy.upper,
        "alphas": policy.num_vectors,
        "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "s_to_1pct": reached,
        "init_s": before_clock,
        "gap_pct": 100.0 * (policy.upper - policy.lower) / scale,
        "s_to_gap_1pct": before_clock + float(history[within, 0][0]) if within.any() else None,
        "info": policy.info,
        # (seconds counting the time before the clock, lower bound): to time the 1% mark
        # against a reference known only later (the C++ run's own final bound)
        "trace": [[before_clock + float(t), float(lo)] for t, lo, _ in history.tolist()],
    }


def first_within(trace: list[list[float]], reference: float | None) -> float | None:
    """The first time of ``(time, lower)`` rows whose lower bound is within 1% of ``reference``.

    Examples
    --------
    >>> first_within([[0.5, 9.0], [1.5, 9.95]], 10.0)
    1.5
    """
    if reference is None:
        return None
    return next((t for t, lower in trace if lower >= reference - 0.01 * abs(reference)), None)


#: Runs its arguments as a command and prints the child's peak resident size (KB).
PEAK_OF_CHILD = (
    "import resource, subprocess, sys; subprocess.run(sys.argv[1:]); "
    "print('PEAK_KB', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)"
)


def sarsop_time_to(binary: str, model: Path, timeout: float, reference: float | None) -> dict:
    """Run the C++ ``pomdpsol`` on ``model``; its final bounds and first time within 1%.

    Parses its progress table (time, #trial, #backup, LB, UB, ...). For the side-by-side
    ratio only: the binary is built outside the project (see REFERENCE.md).
    """
    with tempfile.TemporaryDirectory() as scratch:
        # through a small Python parent whose only child is pomdpsol: its RUSAGE_CHILDREN
        # peak is then pomdpsol's own (ours would include our earlier solver subprocesses)
        done = subprocess.run(
            [
                sys.executable,
                "-c",
                PEAK_OF_CHILD,
                binary,
                "--timeout",
                str(timeout),
                str(model),
                "-o",
                f"{scratch}/out.policy",
            ],
            capture_output=True,
            text=True,
            cwd=scratch,
        )
    peak_mb = None
    for line in done.stdout.splitlines():
        if line.startswith("PEAK_KB "):
            peak_mb = int(line.split()[1]) / 1024
    rows = []
    for line in done.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 5:
            try:
                rows.append([float(x) for x in parts[:5]])
            except ValueError:
                continue
    if not rows:
        return {"cpp_status": f"no progress table (exit {done.returncode})"}
    trace = [[seconds, lower] for seconds, _, _, lower, _ in rows]
    return {
        "cpp_lower": rows[-1][3],
        "cpp_upper": rows[-1][4],
        "cpp_s_to_1pct": first_within(trace, rows[-1][3] if reference is None else reference),
        "cpp_peak_mb": peak_mb,
    }


def _cell(row: dict, key: str, width: int, spec: str) -> str:
    value = row.get(key)
    text = "-" if value is None else str(value)
    if value is not None and spec and isinstance(value, int | float):
        text = format(value, spec)
    return text.ljust(-width) if width < 0 else text.rjust(width)


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", nargs="+", default=None, help="names, paths, or 'all'")
    parser.add_argument("--methods", nargs="+", default=["sarsop", "hsvi"])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--markdown", action="store_true", help="print a markdown table")
    parser.add_argument("--json", metavar="FILE", help="also write the rows as JSON")
    parser.add_argument(
        "--sarsop-binary",
        metavar="POMDPSOL",
        help="also run this C++ pomdpsol right after ours on each model (same time limit) and "
        "report the ratio of the times to reach 1%% of the reference lower bound",
    )
    parser.add_argument(
        "--observe",
        nargs="+",
        default=[],
        metavar="VARIABLE",
        help="mark these state variables of the .yaml scenarios fully observed (e.g. the "
        "waiter's navigation); scenarios are compiled to a .pomdp, or to a POMDPX with "
        "observed variables, which both solvers read",
    )
    parser.add_argument(
        "--one", nargs=4, metavar=("MODEL", "METHOD", "TIMEOUT", "REF"), help=argparse.SUPPRESS
    )
    args = parser.parse_args(argv)
    if args.one:
        model, method, timeout, ref = args.one
        print(json.dumps(run_one(model, method, float(timeout), _number(ref))))
        return 0
    references = reference_table()
    names = args.models or DEFAULT_MODELS + [
        str(p) for p in sorted((PROJECT / "scenarios").glob("*.yaml"))
    ]
    rows = []
    header = [name for name, _, _ in COLUMNS]
    if args.markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
    else:
        print(" ".join(_cell({k: k}, k, w, "") for k, w, _ in COLUMNS))
    scratch = Path(tempfile.mkdtemp(prefix="pomdpc-bench-"))
    paths = [
        exported_scenario(p, args.observe, scratch) if p.suffix.lower() in (".yaml", ".yml") else p
        for p in resolve_models(names)
    ]
    for path in paths:
        ref_row = references.get(path.name, {})
        reference = _number(ref_row.get("lb at b0"))
        for method in args.methods:
            command = [
                sys.executable,
                __file__,
                "--one",
                str(path),
                method,
                str(args.timeout),
                "" if reference is None else repr(reference),
            ]
            done = subprocess.run(command, capture_output=True, text=True, env=os.environ.copy())
            if done.returncode != 0:
                last = (done.stderr.strip().splitlines() or ["failed"])[-1]
                print(f"{path.name:<22} {method:<8} failed: {last}")
                continue
            row = json.loads(done.stdout.strip().splitlines()[-1])
            row["reference"] = reference
            row["sarsop_s_to_1pct"] = ref_row.get("s to 1%") or "-"
            if args.sarsop_binary and path.suffix.lower() in (".pomdp", ".pomdpx"):
                row.update(sarsop_time_to(args.sarsop_binary, path, args.timeout, reference))
                if reference is None and row.get("cpp_lower") is not None:
                    # no measured reference (a compiled scenario): the C++ run's own bound
                    row["reference"] = row["cpp_lower"]
                    row["s_to_1pct"] = first_within(row["trace"], row["cpp_lower"])
                ours, theirs = row.get("s_to_1pct"), row.get("cpp_s_to_1pct")
                if ours is not None and theirs:
                    row["ratio"] = ours / theirs
            # the lower bound when the time limit is reached counting what ran before our
            # clock, as SARSOP's limit counts its initialisation
            row["lower_at_limit"] = max(
                (lower for seconds, lower in row["trace"] if seconds <= args.timeout), default=None
            )
            del row["trace"]
            rows.append(row)
            cells = [_cell(row, key, width, spec) for key, width, spec in COLUMNS]
            if args.markdown:
                print("| " + " | ".join(c.strip() for c in cells) + " |", flush=True)
            else:
                print(" ".join(cells), flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
