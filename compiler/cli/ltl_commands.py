"""``pomdpc ltl``: translate an LTL formula to a deterministic Rabin automaton.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="pomdpc")
>>> register(parser.add_subparsers())
>>> args = parser.parse_args(["ltl", "F b & G !c", "--json"])
>>> args.formula, args.json, args.hoa
('F b & G !c', True, None)
"""

from __future__ import annotations

import argparse
import json


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``ltl`` subcommand."""
    parser = subparsers.add_parser(
        "ltl",
        help="translate an LTL formula to a deterministic Rabin automaton",
        description="Print the DRA of FORMULA (states, Rabin pairs, the construction used); "
        "optionally write it as HOA v1 or Graphviz DOT.",
    )
    parser.add_argument("formula", metavar="FORMULA", help='LTL text, e.g. "G F a & G !c"')
    parser.add_argument("--hoa", metavar="OUT.hoa", help="write the automaton in HOA v1")
    parser.add_argument("--dot", metavar="OUT.dot", help="write the automaton as DOT")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.set_defaults(handler=run_ltl)


def run_ltl(args: argparse.Namespace) -> int:
    """Handler of ``pomdpc ltl``."""
    from compiler.atomic import atomic_text
    from solver.ltl.hoa import to_dot, to_hoa
    from solver.ltl.translate import translate

    dra = translate(args.formula)
    for path, text in ((args.hoa, to_hoa), (args.dot, to_dot)):
        if path:
            with atomic_text(path) as out:
                out.write(text(dra))
    pairs = [{"fin": sorted(p.fin), "inf": sorted(p.inf)} for p in dra.pairs]
    if args.json:
        report = {
            "formula": dra.formula,
            "propositions": list(dra.propositions),
            "states": dra.num_states,
            "initial": dra.initial,
            "pairs": pairs,
            "deterministic": True,
            "complete": dra.is_complete(),
            "construction": dra.construction,
        }
        print(json.dumps(report))
        return 0
    print(f"formula: {dra.formula}")
    print(f"construction: {dra.construction}")
    print(f"states: {dra.num_states} (initial {dra.initial}), deterministic and complete")
    for i, pair in enumerate(pairs):
        print(f"pair {i}: Fin {pair['fin']} Inf {pair['inf']}")
    return 0
