"""Compile time and peak memory of the waiter and of scaled waiters (10^3 ... >= 10^4 states).

Adds a ``waiter`` row source to ``benchmarks/compile_scaling.py`` (whose table, subprocess
per row and memory accounting it reuses) and runs it. The scaled waiters are generated as
scenario YAML written *only* as rules over knowledge-base instances, like
``scenarios/waiter.yaml``: ``K`` delivery tables (dialog values ``DestT1..DestTK``, one
``deliver_tK`` action each, answered by speech and a left/right pointing gesture) and extra
regions of the flat, with scenario-local instances that inherit from the waiter's blocks
(a ``DestinationRequest`` with ``K`` answers, ``Deliver`` per table, a phonetic speech model
over the ``K + 3`` utterances with a similarity cutoff so the observation model stays sparse).

Run::

    python benchmarks/compile_waiter.py             # waiter + scaled waiters
    python benchmarks/compile_waiter.py --sources waiter,bundled
"""

from __future__ import annotations

import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))

import compile_scaling  # noqa: E402  (the sibling benchmark, not an installed package)

PROJECT = compile_scaling.PROJECT
NUMBERS = (
    "one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
    "fifteen sixteen seventeen eighteen nineteen twenty"
).split()
#: (tables K, extra regions M): 8 + K + M regions x (3 + K) dialog x 5 activity states.
SIZES = ((2, 0), (8, 4), (20, 15), (30, 31))
BASE_REGIONS = ["Base", "LabRegA", "LabRegB", "LabRegC", "Kitchen", "Corridor"]
ACTIVITIES = ["Absent", "Passing", "Facing", "PointLeft", "PointRight"]


def _number(i: int) -> str:
    """Spoken table number: 'one' ... 'twenty', 'twenty one', ..."""
    if i <= len(NUMBERS):
        return NUMBERS[i - 1]
    return f"{NUMBERS[19]} {NUMBERS[i - 21]}" if i < 40 else f"number {i}"


def scaled_waiter(tables: int, extra_regions: int) -> dict:
    """A waiter with ``tables`` destinations and ``extra_regions`` more regions (rules only)."""
    table_regions = [f"Table{i}" for i in range(1, tables + 1)]
    fillers = [f"Hall{i}" for i in range(1, extra_regions + 1)]
    destinations = [f"DestT{i}" for i in range(1, tables + 1)]
    delivers = [f"deliver_t{i}" for i in range(1, tables + 1)]
    dialog_actions = ["greet", "call_out", "ask_wish", "farewell"]
    point = {d: ("PointLeft" if i % 2 else "PointRight") for i, d in enumerate(destinations, 1)}
    instances: dict[str, dict] = {
        region: {"class": "Region", "comment": "generated region"}
        for region in table_regions + fillers
    }
    instances["DestinationRequestK"] = {
        "inherits": "DestinationRequest0",
        "parameters": {
            "answers": {
                d: {"effect": {"dialog": d, "activity": point[d]}, "share": 1.0 / tables}
                for d in destinations
            }
        },
    }
    instances["ReassuranceK"] = {
        "inherits": "Reassurance0",
        "parameters": {"repeats": {d: {"activity": point[d]} for d in destinations}},
    }
    for i, (d, action) in enumerate(zip(destinations, delivers, strict=True), 1):
        instances[f"DeliverT{i}"] = {
            "inherits": "Deliver0",
            "parameters": {
                "action": action,
                "goal": d,
                "wrong": [o for o in destinations if o != d],
            },
        }
    utterances = {"NoDialog": "", "Greeted": "hello robot", "WishCup": "bring me a cup please"}
    utterances.update({d: f"to table {_number(i)}" for i, d in enumerate(destinations, 1)})
    instances["SpeechK"] = {
        "inherits": "SpeechRecognition1",
        "parameters": {"utterances": utterances, "actions": dialog_actions, "cutoff": 0.2},
    }
    instances["SpeechK2"] = {
        "inherits": "SpeechK",
        "parameters": {"actions": ["ask_destination", "ask_again"]},
    }
    rules: list[list] = [
        ["Idle0"],
        ["Introduction1", "LabRegC", "*", "UnknownOperator0"],
        ["Introduction0", "LabRegC", "*", "UnknownOperator0"],
        ["WishRequest0", "LabRegC", "*", "UnknownOperator0"],
        ["Fetch0", "LabRegC", "Cup0", "*", "*", "LabRegB"],
        ["Fetch0", "Kitchen", "Cup0", "*", "*", "LabRegB"],
        ["Fetch0", "Corridor", "Cup0", "*", "*", "LabRegB"],
        ["DestinationRequestK", "LabRegB", "*", "UnknownOperator0"],
        ["ReassuranceK", "LabRegB"],
        *[[f"DeliverT{i}", "LabRegB", "Cup0", "*", "*", t] for i, t in enumerate(table_regions, 1)],
        ["Drive0", "*", "*", "*", "*", "LabRegC"],
        ["Farewell0", "LabRegC"],
        ["Arrival0"],
        ["Attention0"],
        ["Leaving0"],
        ["Leaving1"],
        ["Localisation0"],
        ["SpeechSilence0"],
        ["SpeechK", "LabRegC"],
        ["SpeechK2", "LabRegB"],
        ["OutOfView0"],
        ["ActivityRecognition0", "LabRegC"],
        ["ActivityRecognition0", "LabRegB"],
    ]
    return {
        "name": f"waiter_t{tables}_h{extra_regions}",
        "discount": 0.9,
        "variables": {
            "navigation": BASE_REGIONS + table_regions + fillers,
            "dialog": ["NoDialog", "Greeted", "WishCup", *destinations],
            "activity": ACTIVITIES,
        },
        "initial": {
            "navigation": "Base",
            "dialog": "NoDialog",
            "activity": {"Absent": 0.5, "Passing": 0.3, "Facing": 0.2},
        },
        "rules": {"instances": instances, "apply": rules},
    }


def waiter_rows(max_exponent: int, folder: Path) -> list[compile_scaling.Row]:
    """The waiter of scenarios/ and the scaled waiters of :data:`SIZES`."""
    rows = [("scenarios/waiter.yaml (seed 002 V)", PROJECT / "scenarios" / "waiter.yaml")]
    for tables, extra in SIZES:
        scenario = scaled_waiter(tables, extra)
        size = 1
        for values in scenario["variables"].values():
            size *= len(values)
        if size > 10 ** (max_exponent + 0.5):
            continue
        path = folder / f"{scenario['name']}.yaml"
        path.write_text(yaml.safe_dump(scenario, sort_keys=False))
        regions = len(scenario["variables"]["navigation"])
        rows.append((f"scaled waiter: {tables} tables, {regions} regions", path))
    return rows


compile_scaling.ROW_SOURCES["waiter"] = waiter_rows

if __name__ == "__main__":
    if not any(arg.startswith("--sources") for arg in sys.argv[1:]):
        sys.argv[1:1] = ["--sources", "waiter"]
    sys.exit(compile_scaling.main())
