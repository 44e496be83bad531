"""``pomdpc ltl``: LTL formulas to deterministic Rabin automata.

``pomdpc ltl FORMULA`` translates one formula; ``pomdpc ltl --model FILE`` translates the
specifications a scenario names (``specifications:``), each checked against the model's state
labels, their errors at the YAML line and column.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="pomdpc")
>>> register(parser.add_subparsers())
>>> args = parser.parse_args(["ltl", "F b & G !c", "--json"])
>>> args.formula, args.json, args.hoa, args.model
('F b & G !c', True, None, None)
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

from compiler.cli.outputs import check_output_file
from compiler.errors import PomdpcError, did_you_mean

if TYPE_CHECKING:
    from solver.ltl.automaton import RabinAutomaton


class LtlUsageError(PomdpcError, ValueError):
    """Options of ``pomdpc ltl`` that do not go together."""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``ltl`` subcommand."""
    parser = subparsers.add_parser(
        "ltl",
        help="translate LTL formulas to deterministic Rabin automata",
        description="Print the DRA of FORMULA, or of each specification of a model's "
        "scenario (--model), with its states, Rabin pairs and the construction used; "
        "optionally write it as HOA v1 or Graphviz DOT.",
    )
    parser.add_argument(
        "formula", metavar="FORMULA", nargs="?", help='LTL text, e.g. "G F a & G !c"'
    )
    parser.add_argument(
        "--model",
        metavar="FILE",
        help="translate the specifications of this scenario .yaml (or compiled .npz)",
    )
    parser.add_argument("--spec", metavar="NAME", help="with --model: only this specification")
    parser.add_argument("--hoa", metavar="OUT.hoa", help="write the automaton in HOA v1")
    parser.add_argument("--dot", metavar="OUT.dot", help="write the automaton as DOT")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=run_ltl)


def _report(dra: RabinAutomaton) -> dict[str, object]:
    return {
        "formula": dra.formula,
        "propositions": list(dra.propositions),
        "states": dra.num_states,
        "initial": dra.initial,
        "pairs": [{"fin": sorted(p.fin), "inf": sorted(p.inf)} for p in dra.pairs],
        "deterministic": True,
        "complete": dra.is_complete(),
        "construction": dra.construction,
    }


def _formulas(args: argparse.Namespace) -> dict[str, object]:
    """The formulas to translate, by name (``""`` for FORMULA), checked before any work."""
    from compiler.io import load_model
    from solver.ltl.parser import parse_ltl
    from solver.ltl.specifications import SPECIFICATIONS_KEY, parse_specification

    if (args.formula is None) == (args.model is None):
        raise LtlUsageError("give either FORMULA or --model FILE", None, "pomdpc ltl --help")
    if args.spec is not None and args.model is None:
        raise LtlUsageError("--spec goes with --model", None, None)
    if args.formula is not None:
        return {"": parse_ltl(args.formula)}
    model = load_model(Path(args.model))
    stored = model.metadata.get(SPECIFICATIONS_KEY) or {}
    if not stored:
        raise LtlUsageError(
            "the model names no specifications",
            None,
            'add to the scenario: specifications: {reach: "F goal"}',
        )
    if args.spec is not None and args.spec not in stored:
        raise LtlUsageError(
            f"no specification '{args.spec}' in {args.model}",
            None,
            did_you_mean(args.spec, sorted(stored)),
        )
    names = [args.spec] if args.spec is not None else list(stored)
    formulas = {name: parse_specification(stored[name], model.labels) for name in names}
    if len(formulas) > 1 and (args.hoa or args.dot):
        raise LtlUsageError(
            "--hoa and --dot write one automaton", None, "choose one with --spec NAME"
        )
    return formulas


def run_ltl(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc ltl``."""
    from compiler.atomic import atomic_text
    from solver.ltl.hoa import to_dot, to_hoa
    from solver.ltl.translate import translate

    for path in (args.hoa, args.dot):
        if path:
            check_output_file(path, "the automaton file")
    formulas = _formulas(args)
    reports = {}
    for name, formula in formulas.items():
        dra = translate(formula)
        for path, text in ((args.hoa, to_hoa), (args.dot, to_dot)):
            if path:
                with atomic_text(path) as out:
                    out.write(text(dra))
        reports[name] = _report(dra)
    if args.json:
        only = reports.get("")
        print(json.dumps(only if only is not None else {"model": args.model,
                                                         "specifications": reports}))  # fmt: skip
        return 0
    for name, report in reports.items():
        prefix = f"{name}: " if name else ""
        print(f"{prefix}formula: {report['formula']}")
        print(f"  construction: {report['construction']}")
        complete = "complete" if report["complete"] else "NOT complete"
        print(
            f"  states: {report['states']} (initial {report['initial']}), deterministic, {complete}"
        )
        for i, pair in enumerate(report["pairs"]):
            print(f"  pair {i}: Fin {pair['fin']} Inf {pair['inf']}")
    return 0
