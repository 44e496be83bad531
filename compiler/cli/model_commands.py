"""``pomdpc compile | info | validate | convert | explain``: commands that make and read models.

Every mistake a user can make (a bad scenario, a missing file, an unknown format or name) is a
:class:`~compiler.errors.PomdpcError`, which :func:`compiler.cli.main` prints as
``FILE:LINE:COL: error: ...`` with exit code 2. ``validate`` exits with 1 when the model it
read has errors. Outputs are written atomically by the writers (:mod:`compiler.atomic`).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import time
import warnings
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from compiler.cli import outputs
from compiler.cli.limit_options import add_limit_options
from compiler.errors import Location, ModelFileError, PomdpcWarning, ScenarioError

if TYPE_CHECKING:
    from compiler.ir.model import Model

DEFAULT_FORMATS = "npz,pomdp"
DEFAULT_OUTDIR = "build"
SCENARIO_SUFFIXES = (".yaml", ".yml")
#: Hand-written formats whose rows are printed with few digits: checked at the ``typed``
#: tolerance of :data:`compiler.ir.check.TOLERANCES` instead of the ``exact`` one.
FOREIGN_SUFFIXES = (".pomdp", ".pomdpx")
EXIT_MODEL_ERRORS = 1


def _command(
    subparsers: argparse._SubParsersAction,
    name: str,
    handler: Callable[[argparse.Namespace], int],
    summary: str,
    details: str,
) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        name, help=summary, description=f"{summary[0].upper()}{summary[1:]}. {details}"
    )
    add_limit_options(parser, handler)  # every model command reads or compiles a model
    return parser


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the model commands to the ``pomdpc`` parser."""
    p = _command(
        subparsers,
        "compile",
        run_compile,
        "compile a scenario YAML file to model files",
        "Writes OUTDIR/NAME.<suffix> for every format (NAME is the scenario's 'name:') and "
        "prints one summary line.",
    )
    p.add_argument("scenario", metavar="SCENARIO.yaml", help="the scenario file")
    p.add_argument(
        "-o",
        "--output-dir",
        default=DEFAULT_OUTDIR,
        metavar="OUTDIR",
        help=f"where to write the models (default: {DEFAULT_OUTDIR}/)",
    )
    p.add_argument(
        "--format",
        default=DEFAULT_FORMATS,
        metavar="FORMATS",
        help=f"comma-separated output formats (default: {DEFAULT_FORMATS}); any of "
        "npz, pomdp, pomdpx, rddl, pddl, drn",
    )
    p = _command(
        subparsers,
        "info",
        run_info,
        "print the sizes and settings of a model",
        "MODEL is a scenario (.yaml) or any model file pomdpc reads (.npz, .pomdp, .pomdpx).",
    )
    p.add_argument("model", metavar="MODEL", help="scenario or model file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p = _command(
        subparsers,
        "validate",
        run_validate,
        "check a model: stochastic rows, ranges, reachability",
        "Prints every error and warning, reader warnings included. Exit code 0: no errors; "
        "1: the model has errors; 2: the file could not be read.",
    )
    p.add_argument("model", metavar="MODEL", help="scenario or model file")
    p = _command(
        subparsers,
        "convert",
        run_convert,
        "convert a model between formats",
        "Reads IN and writes OUT, each format chosen by its extension "
        "(.yaml, .npz, .pomdp, .pomdpx in; .npz, .pomdp, .pomdpx, .drn, ... out).",
    )
    p.add_argument("source", metavar="IN", help="the model to read")
    p.add_argument("target", metavar="OUT", help="the file to write")
    p = _command(
        subparsers,
        "explain",
        run_explain,
        "show which scenario ops wrote an entry of T, O or R",
        "Prints the final value(s) and every op that contributed, with its scenario "
        "FILE:LINE:COL (and, for ops from rules, the rule, instance and ancestor that "
        "supplied it). Forms: T ACTION FROM_STATE [TO_STATE] | O ACTION END_STATE "
        "[OBSERVATION] | R STATE ACTION. Without the last name, the whole row is shown.",
    )
    p.add_argument("scenario", metavar="SCENARIO.yaml", help="the scenario file")
    p.add_argument("table", choices=("T", "O", "R"), help="which table")
    p.add_argument("names", nargs="+", metavar="NAME", help="action and state names")


# -- compile -------------------------------------------------------------------------------


@contextlib.contextmanager
def _writing(target: Path) -> Iterator[None]:
    """Turn a failed write (no such folder, a file in the way, no space) into a located error."""
    try:
        yield
    except OSError as exc:
        reason = exc.strerror or str(exc)
        raise ModelFileError(f"cannot write the model: {reason}", Location(str(target))) from None


def _require_scenario(path: str, hint: str) -> None:
    if Path(path).suffix.lower() not in SCENARIO_SUFFIXES:
        raise ScenarioError("not a scenario file (expected .yaml or .yml)", Location(path), hint)


def _compile_scenario(path: str) -> Model:
    _require_scenario(path, "to change the format of an existing model use 'pomdpc convert'")
    from compiler.pipeline import compile_file

    return compile_file(path)


def run_compile(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc compile``."""
    from compiler.io import writer_for

    writers = [writer_for(name.strip()) for name in args.format.split(",") if name.strip()]
    if not writers:
        raise ModelFileError("no output format given", None, f"e.g. --format {DEFAULT_FORMATS}")
    outdir = Path(args.output_dir)
    outputs.check_output_folder(outdir, "the models")  # before spending the compile time
    start = time.perf_counter()
    model = _compile_scenario(args.scenario)
    seconds = time.perf_counter() - start
    written = []
    for write, suffix in writers:
        target = outdir / f"{model.name}{suffix}"
        with _writing(target):
            write(model, target)
        written.append(str(target))
    writing = time.perf_counter() - start - seconds
    print(
        f"{model.name}: |S|={model.num_states} |A|={model.num_actions} "
        f"|O|={model.num_observations} nnz(T)={model.nnz_T} nnz(O)={model.nnz_O} "
        f"compiled in {seconds:.3f} s; wrote {', '.join(written)} in {writing:.3f} s"
    )
    return 0


# -- info ----------------------------------------------------------------------------------


def run_info(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc info``."""
    from compiler.io import load_model

    model = load_model(args.model)
    summary = model.summary()
    if args.json:
        print(json.dumps(summary, sort_keys=True))
        return 0
    print(f"model        {summary['name']}  ({args.model})")
    for role, space in (
        ("states", model.states),
        ("actions", model.actions),
        ("observations", model.observations),
    ):
        factors = " x ".join(
            f"{v.name}[{v.size}]{' (observed)' if v.observed else ''}" for v in space.variables
        )
        print(f"{role:<12} {space.size:<8} {factors}")
    print(f"discount     {model.discount:g}")
    print(f"sense        {model.sense}")
    print(f"nnz          T {model.nnz_T}, O {model.nnz_O}")
    if model.labels:
        print(f"labels       {', '.join(sorted(model.labels))}")
    if model.reward_categories:  # R per category (Model.reward_parts), summing to R
        print(f"rewards      {', '.join(model.reward_categories)}")
    return 0


# -- validate ------------------------------------------------------------------------------


def run_validate(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc validate``."""
    from compiler.io import load_model
    from compiler.ir import check
    from compiler.scenario.check import explain_rows

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", PomdpcWarning)
        model = load_model(args.model)
    for warning in caught:
        message = warning.message
        print(message.format() if isinstance(message, PomdpcWarning) else f"warning: {message}")
    foreign = Path(args.model).suffix.lower() in FOREIGN_SUFFIXES
    atol = check.TOLERANCES.typed if foreign else check.TOLERANCES.exact
    diagnostics = explain_rows(model, check.check_model(model, atol))
    if diagnostics:
        print(check.format_diagnostics(diagnostics, args.model))
    errors = check.errors(diagnostics)
    warning_count = len(diagnostics) - len(errors) + len(caught)
    print(f"{args.model}: {len(errors)} error(s), {warning_count} warning(s)")
    return EXIT_MODEL_ERRORS if errors else 0


# -- convert -------------------------------------------------------------------------------


def run_convert(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc convert``."""
    from compiler.io import format_of, load_model, save_model

    outputs.check_output_file(args.target, "the model")  # before reading a large IN
    try:
        format_of(args.target)
    except ModelFileError as err:  # located at the path it is about
        raise ModelFileError(err.message, Location(args.target), err.hint) from None
    model = load_model(args.source)
    with _writing(Path(args.target)):
        save_model(model, args.target)
    print(
        f"{args.source} -> {args.target}: |S|={model.num_states} |A|={model.num_actions} "
        f"|O|={model.num_observations}"
    )
    return 0


# -- explain -------------------------------------------------------------------------------


def run_explain(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc explain``."""
    from compiler.explain import explain_entry

    _require_scenario(args.scenario, "explain traces the ops of a scenario")
    print(explain_entry(args.scenario, args.table, args.names))
    return 0
