"""LTL to DRA: translation time and automaton size for the Dwyer patterns and the thesis formulas.

The Dwyer, Avrunin and Corbett specification patterns (ICSE 1999; the ``--dac-patterns`` family
of Spot's ``genltl``) are the usual benchmark of LTL translators. Five patterns (absence,
existence, universality, precedence ``s`` before ``p``, response ``s`` after ``p``) in four
scopes (globally, before ``r``, after ``q``, between ``q`` and ``r``) use 1-4 propositions.
Each formula is translated by :func:`solver.ltl.translate.translate` (the direct construction
when the formula is in its class, else tableau + Safra), ``--repeat`` times; the table gives
the construction, the states (a rejecting sink included), the Rabin pairs and the best and
median wall time in milliseconds. With ``--general`` every formula the direct construction
takes is translated a second time through tableau + Safra, for comparison.

Run::

    python benchmarks/ltl.py                 # 5 repetitions
    python benchmarks/ltl.py --repeat 20 --general
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from solver.ltl.parser import parse_ltl
from solver.ltl.syntax import propositions
from solver.ltl.translate import translate

#: (pattern, scope) -> formula, as in Dwyer et al.'s catalogue (p, s: events; q, r: scope).
DWYER = {
    ("absence", "globally"): "G !p",
    ("absence", "before r"): "F r -> (!p U r)",
    ("absence", "after q"): "G (q -> G !p)",
    ("absence", "between q and r"): "G ((q & !r & F r) -> (!p U r))",
    ("existence", "globally"): "F p",
    ("existence", "before r"): "!r W (p & !r)",
    ("existence", "after q"): "G !q | F (q & F p)",
    ("existence", "between q and r"): "G ((q & !r) -> (!r W (p & !r)))",
    ("universality", "globally"): "G p",
    ("universality", "before r"): "F r -> (p U r)",
    ("universality", "after q"): "G (q -> G p)",
    ("universality", "between q and r"): "G ((q & !r & F r) -> (p U r))",
    ("precedence", "globally"): "!p W s",
    ("precedence", "before r"): "F r -> (!p U (s | r))",
    ("precedence", "after q"): "G !q | F (q & (!p W s))",
    ("precedence", "between q and r"): "G ((q & !r & F r) -> (!p U (s | r)))",
    ("response", "globally"): "G (p -> F s)",
    ("response", "before r"): "F r -> ((p -> (!r U (s & !r))) U r)",
    ("response", "after q"): "G (q -> G (p -> F s))",
    ("response", "between q and r"): "G ((q & !r & F r) -> ((p -> (!r U (s & !r))) U r))",
}

#: The formulas of the thesis (seed 000) and the sizes Storm's log reports for them.
THESIS = {"G F a & G F b & G !c": 5, "F G b & G !c": 3, "F b & G !c": 3}


def measure(text: str, repeat: int, general: bool) -> dict:
    """Translate ``text`` ``repeat`` times; sizes of the last automaton and the times in ms."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        dra = translate(text, general=general)
        times.append((time.perf_counter() - start) * 1000)
    return {
        "construction": dra.construction,
        "states": dra.num_states,
        "pairs": len(dra.pairs),
        "best": min(times),
        "median": statistics.median(times),
    }


def rows(repeat: int, general: bool) -> list[tuple[str, str, dict]]:
    """(label, formula, measurement) for every Dwyer pattern and thesis formula."""
    cases = [(f"{p}, {s}", f) for (p, s), f in DWYER.items()]
    cases += [(f"thesis (Spot {n})", f) for f, n in THESIS.items()]
    out = []
    for label, text in cases:
        first = measure(text, repeat, general=False)
        out.append((label, text, first))
        if general and first["construction"] == "direct":
            out.append((label, text, measure(text, repeat, general=True)))
        print(f"measured {text}", file=sys.stderr)
    return out


def table(measured: list[tuple[str, str, dict]], repeat: int) -> str:
    """A markdown table of the measurements."""
    lines = [
        f"| pattern, scope | formula | props | construction | states | pairs "
        f"| ms best | ms median (of {repeat}) |",
        "| --- | --- | ---: | --- | ---: | ---: | ---: | ---: |",
    ]
    for label, text, m in measured:
        n_props = len(propositions(parse_ltl(text)))
        lines.append(
            f"| {label} | `{text}` | {n_props} | {m['construction']} | {m['states']} | "
            f"{m['pairs']} | {m['best']:.2f} | {m['median']:.2f} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="translations per formula")
    parser.add_argument(
        "--general",
        action="store_true",
        help="also translate the direct construction's formulas through tableau + Safra",
    )
    args = parser.parse_args(argv)
    print(table(rows(args.repeat, args.general), args.repeat))
    return 0


if __name__ == "__main__":
    sys.exit(main())
