"""How long each export takes on a 10^4-state factored scenario (goal: under 10 s each), and
how long the external validators take to read the biggest exports.

Part 1 compiles the 10^4-state scenario of ``benchmarks/compile_scaling.py`` (four ordered
variables of ten values, local dynamics, two noisy sensors) with the real compiler, then
times every writer in :data:`compiler.io.WRITERS` that is available, printing the wall and
CPU time (the CPU time is the fair figure on a busy machine) and the files' total size.

Part 2 (``--validators``) times pyRDDLGym's ``make`` on the RDDL of the 10^4-state scenario
and of every classic benchmark under 5,000 states with at least :data:`RDDL_MIN_STATES`
states, printing per model the encoding of each CPF (factored, dense or sparse joint table,
see :mod:`compiler.formats.rddl.sparse`), the ground entries pyRDDLGym builds (and what the
dense joint encoding would need), the entries it parses, the files' size and the ``make``
wall and CPU seconds, then steps every action once; then stormpy's DRN loading on the
largest DRN products, and unified-planning's reader on the PDDL problems the test suite
leaves to it (over :data:`UP_LINE_LIMIT` lines).

Part 3 (``--calibrate``) fits the RDDL cost model: it forces the dense and the sparse joint
encoding on a few benchmarks, times ``make`` and fits CPU seconds = a ground + b written + c
by least squares; ``b / a`` is :data:`compiler.formats.rddl.sparse.PARSE_WEIGHT`.

Run::

    python benchmarks/exports.py                 # the export table
    python benchmarks/exports.py --validators    # plus the validators (a few minutes)
    python benchmarks/exports.py --calibrate     # plus the RDDL cost-model fit
"""

from __future__ import annotations

import argparse
import gc
import sys
import tempfile
import time
import warnings
from pathlib import Path

import yaml

PROJECT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(PROJECT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from compile_scaling import factored_scenario  # noqa: E402

from compiler import io  # noqa: E402
from compiler.ir.model import Model  # noqa: E402

BENCHMARKS = PROJECT.parent / "shared" / "benchmarks" / "pomdp"
#: the RDDL table covers the classic benchmarks (under 5,000 states) from this size up
RDDL_MIN_STATES = 200
RDDL_MAX_STATES = 5000
#: benchmarks whose dense and sparse RDDL make() times calibrate the cost model
RDDL_CALIBRATION = [
    "RockSample_4_4.pomdp",
    "Hallway.pomdp",
    "tiger-grid.POMDP",
    "machine.POMDP",
    "sunysb.POMDP",
]
#: the largest DRN products (dense observation models)
DRN_HEAVY = ["cit.POMDP", "sunysb.POMDP", "fourth.POMDP"]
#: PDDL problems longer than this are read by unified-planning here, not in the test suite
UP_LINE_LIMIT = 5000


def scenario_model(folder: Path, exponent: int) -> tuple[Model, float]:
    from compiler.pipeline import compile_file

    path = folder / f"local{exponent}.yaml"
    path.write_text(yaml.safe_dump(factored_scenario(exponent), sort_keys=False))
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = compile_file(path)
    return model, time.perf_counter() - start


def files_written(folder: Path, stem: str) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.name.startswith(stem))


def export_table(model: Model, folder: Path) -> list[tuple[str, float, float, int, int]]:
    rows = []
    for name in io.WRITERS:
        try:
            write, suffix = io.writer_for(name)
        except Exception as exc:  # a writer another module has not landed yet
            print(f"  {name}: not available ({exc})")
            continue
        out = folder / name
        out.mkdir()
        start, cpu = time.perf_counter(), time.process_time()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            write(model, out / f"{model.name}{suffix}")
        elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
        written = files_written(out, model.name)
        size = sum(p.stat().st_size for p in written)
        rows.append((name, elapsed, cpu, size, len(written)))
    return rows


def make_rddl(model: Model, folder: Path, encoding: str = "auto"):
    """Write ``model`` as RDDL and build it in pyRDDLGym: (export, env, files' bytes, wall s,
    CPU s of ``make``)."""
    import pyRDDLGym

    from compiler.formats.rddl import writer as rddl

    domain = folder / f"{model.name}_domain.rddl"
    export = rddl.write(model, domain, encoding=encoding)
    size = domain.stat().st_size + rddl.instance_path(domain).stat().st_size
    gc.collect()  # the previous model's garbage is not this make()'s cost
    start, cpu = time.perf_counter(), time.process_time()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = pyRDDLGym.make(str(domain), str(rddl.instance_path(domain)))
    return export, env, size, time.perf_counter() - start, time.process_time() - cpu


def rddl_row(name: str, model: Model, folder: Path) -> str:
    """One row of the RDDL validator table (see the module docstring)."""
    export, env, size, wall, cpu = make_rddl(model, folder)
    env.reset(seed=0)
    if export.started:
        env.step(export.action_dict(0))
    for a in range(model.num_actions):
        before = export.state_index(env.state)
        _, reward, *_ = env.step(export.action_dict(a))
        if abs(reward - model.R[before, a]) > 1e-9:
            raise AssertionError(f"{name}: pyRDDLGym paid {reward}, the model {model.R[before, a]}")
    encodings = ", ".join(f"{k}: {v}" for k, v in export.encodings.items())
    dense = model.num_states**2 * model.num_actions
    return (
        f"| {name} | {model.num_states} | {encodings} | {export.ground_entries:,} | {dense:,} "
        f"| {export.written_entries:,} | {size / 1e6:.1f} | {wall:.2f} | {cpu:.2f} "
        f"| {env.sampler.is_pomdp} |"
    )


def rddl_benchmarks(min_states: int = RDDL_MIN_STATES) -> list[Path]:
    """Benchmarks of ``../shared`` with ``min_states <= |S| < 5,000``, smallest first."""
    sizes = {}
    for line in (BENCHMARKS / "SOURCES.md").read_text().splitlines():
        cells = [c.strip(" `") for c in line.split("|")]
        if len(cells) > 2 and cells[2].isdigit():
            sizes[cells[1]] = int(cells[2])
    return sorted(
        (BENCHMARKS / name for name, n in sizes.items() if min_states <= n < RDDL_MAX_STATES),
        key=lambda p: sizes[p.name],
    )


def calibrate(folder: Path) -> None:
    """Fit make() CPU seconds to ground and written entries (forced dense and sparse)."""
    import numpy as np

    rows = []
    print("\n| benchmark | encoding | ground | written | make CPU s |\n|---|---|---|---|---|")
    for name in RDDL_CALIBRATION:
        if not (BENCHMARKS / name).exists():
            continue
        model = io.load_model(BENCHMARKS / name)
        for encoding in ("dense", "sparse"):
            export, _, _, _, cpu = make_rddl(model, folder, encoding)
            rows.append((export.ground_entries, export.written_entries, cpu))
            print(f"| {name} | {encoding} | {rows[-1][0]:,} | {rows[-1][1]:,} | {cpu:.2f} |")
    if len(rows) < 3:
        print("too few calibration benchmarks found")
        return
    data = np.array(rows, dtype=float)
    design = np.column_stack([data[:, 0], data[:, 1], np.ones(len(data))])
    (ground, written, constant), *_ = np.linalg.lstsq(design, data[:, 2], rcond=None)
    print(
        f"\nfit: {ground * 1e6:.2f} us per ground entry, {written * 1e6:.1f} us per written "
        f"entry, {constant:.3f} s constant; weight {written / ground:.0f}"
    )


def time_drn(path: Path, folder: Path) -> str:
    import stormpy
    import stormpy.pomdp
    from stormpy.io import DirectEncodingParserOptions

    from compiler.formats import drn

    model = io.load_model(path)
    target = folder / f"{path.stem}.drn"
    drn.write(model, target)
    options = DirectEncodingParserOptions()
    options.build_choice_labeling = True
    start = time.perf_counter()
    pomdp = stormpy.build_model_from_drn(str(target), options=options)
    stormpy.pomdp.make_canonic(pomdp)
    return (
        f"load {time.perf_counter() - start:.1f} s, {pomdp.nr_states} states, "
        f"{pomdp.nr_transitions} transitions, {target.stat().st_size / 1e6:.0f} MB"
    )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--exponent", type=int, default=4, help="10^N states (default 4)")
    parser.add_argument("--validators", action="store_true", help="also time the validators")
    parser.add_argument("--calibrate", action="store_true", help="also fit the RDDL cost model")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        model, compile_seconds = scenario_model(folder, args.exponent)
        print(
            f"model: {model.num_states} states, {model.num_actions} actions, "
            f"{model.num_observations} observations, nnz T {model.nnz_T}, nnz O {model.nnz_O} "
            f"(compiled in {compile_seconds:.1f} s)\n"
        )
        print("| format | wall s | CPU s | MB written | files |\n|---|---|---|---|---|")
        for name, seconds, cpu, size, count in export_table(model, folder):
            print(f"| {name} | {seconds:.2f} | {cpu:.2f} | {size / 1e6:.1f} | {count} |")
        if args.validators:
            validators(model, f"local{args.exponent}.yaml", folder)
        if args.calibrate:
            calibrate(folder)


def time_unified_planning(folder: Path) -> list[str]:
    """unified-planning's PDDL reader on every benchmark problem over UP_LINE_LIMIT lines."""
    import warnings

    import unified_planning.io as up_io

    from compiler.errors import PomdpcError
    from compiler.formats import pddl

    rows = []
    for path in rddl_benchmarks(min_states=0):
        try:
            model = io.load_model(path)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # no 'goal' label: the documented fallback
                pddl.write(model, folder / f"{model.name}_domain.pddl")
        except PomdpcError:
            continue  # refused (mini-hall2); the tests check the refusal
        paths = pddl.companion_paths(folder / f"{model.name}_domain.pddl")
        lines = len(paths["problem"].read_text().splitlines())
        if lines <= UP_LINE_LIMIT:
            continue
        start = time.perf_counter()
        problem = up_io.PDDLReader().parse_problem(str(paths["domain"]), str(paths["problem"]))
        rows.append(
            f"| {path.name} | unified-planning | {lines} lines read in "
            f"{time.perf_counter() - start:.1f} s, {len(problem.actions)} actions |"
        )
    return rows


def validators(scenario: Model, label: str, folder: Path) -> None:
    print(
        "\npyRDDLGym make() of the RDDL export\n\n| model | states | encoding | ground entries "
        "| dense joint | written entries | MB | make wall s | make CPU s | POMDP |\n"
        "|---|---|---|---|---|---|---|---|---|---|"
    )
    print(rddl_row(label, scenario, folder), flush=True)
    for path in rddl_benchmarks():
        print(rddl_row(path.name, io.load_model(path), folder), flush=True)
    print("\n| benchmark | validator | result |\n|---|---|---|")
    for name in DRN_HEAVY:
        if (BENCHMARKS / name).exists():
            print(f"| {name} | stormpy | {time_drn(BENCHMARKS / name, folder)} |", flush=True)
    for row in time_unified_planning(folder):
        print(row, flush=True)


if __name__ == "__main__":
    main()
