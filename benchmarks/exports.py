"""How long each export takes on a 10^4-state factored scenario (goal: under 10 s each), and
how long the external validators take on the benchmarks the test suite leaves out.

Part 1 compiles the 10^4-state scenario of ``benchmarks/compile_scaling.py`` (four ordered
variables of ten values, local dynamics, two noisy sensors) with the real compiler, then
times every writer in :data:`compiler.io.WRITERS` that is available, printing the wall and
CPU time (the CPU time is the fair figure on a busy machine) and the files' total size.

Part 2 (``--validators``) times pyRDDLGym's ``make`` on the classic benchmarks whose joint
RDDL grounding (|S|^2 |A| non-fluent entries) exceeds the test suite's limit, and stormpy's
DRN loading on the largest DRN products, so their acceptance is measured somewhere.

Run::

    python benchmarks/exports.py                 # the export table
    python benchmarks/exports.py --validators    # plus the slow validators (minutes)
"""

from __future__ import annotations

import argparse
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
from compiler.model import Model  # noqa: E402

BENCHMARKS = PROJECT.parent / "shared" / "benchmarks" / "pomdp"
#: classic benchmarks the test suite does not compile in pyRDDLGym (grounding > 10^6)
RDDL_HEAVY = ["TagAvoid.pomdp", "fourth.POMDP", "RockSample_5_5.pomdp", "RockSample_5_7.pomdp"]
#: the largest DRN products (dense observation models)
DRN_HEAVY = ["cit.POMDP", "sunysb.POMDP", "fourth.POMDP"]
#: pyRDDLGym grounds a dense table: beyond this many entries it runs out of time or memory
RDDL_GROUNDING_CAP = 2e7


def scenario_model(folder: Path, exponent: int) -> tuple[Model, float]:
    from compiler.scenario import compile_file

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


def time_rddl(path: Path, folder: Path) -> str:
    import pyRDDLGym

    from compiler.export import rddl

    model = io.load_model(path)
    grounding = model.num_states**2 * model.num_actions
    if grounding > RDDL_GROUNDING_CAP:
        return f"not run: {grounding:.2e} ground non-fluents"
    export = rddl.write(model, folder / f"{path.stem}_domain.rddl")
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        env = pyRDDLGym.make(
            str(folder / f"{path.stem}_domain.rddl"), str(folder / f"{path.stem}_instance.rddl")
        )
    made = time.perf_counter() - start
    env.reset(seed=0)
    for a in range(model.num_actions):
        env.step(export.action_dict(a))
    return f"make {made:.1f} s, is_pomdp={env.sampler.is_pomdp}, stepped every action"


def time_drn(path: Path, folder: Path) -> str:
    import stormpy
    import stormpy.pomdp
    from stormpy.io import DirectEncodingParserOptions

    from compiler.export import drn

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
    parser.add_argument("--validators", action="store_true", help="also time slow validators")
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
        if not args.validators:
            return
        print("\n| benchmark | validator | result |\n|---|---|---|")
        for name in RDDL_HEAVY:
            if (BENCHMARKS / name).exists():
                print(
                    f"| {name} | pyRDDLGym | {time_rddl(BENCHMARKS / name, folder)} |", flush=True
                )
        for name in DRN_HEAVY:
            if (BENCHMARKS / name).exists():
                print(f"| {name} | stormpy | {time_drn(BENCHMARKS / name, folder)} |", flush=True)


if __name__ == "__main__":
    main()
