"""Planning time for procedural nets of 10, 100 and 1000 nodes (issue 12's benchmark).

The plans are generated: plan ``Pk`` has the sons ``P(3k-1)``, ``P(3k)``, ``P(3k+1)`` (those
up to N), so breadth-first numbering gives node k to plan Pk. Every plan with sons decides
one of them by a condition on the world model (``if HEAVY(OBJ)``, context dependency, 3.4) and
makes a hypothetical change (``SETLOC``), so each expansion asks the world model as seen
before the node (5.4), as the manipulation plans do.

Run ``python -m tests.runtime.executive.net_sizes`` to print the times.

Example
-------
>>> print(generated_plans(4).splitlines()[2])
  P1: {args: [OBJ], subplans: [{if: HEAVY(OBJ), then: [P2(OBJ)], else: [P2(OBJ)]}, P3(OBJ), P4(OBJ)], changes: ["SETLOC(OBJ, [0.5, 0.1, 0.6475])"]}
"""  # noqa: E501

from __future__ import annotations

import time

from runtime.executive import ProceduralNet, load_plans, parse_plans
from runtime.executive.planner import Planner
from runtime.world import WorldModel
from tests.conftest import PROJECT
from tests.runtime.executive.fake_robot import small_world


def generated_plans(nodes: int) -> str:
    """The plan file of a ternary net of ``nodes`` nodes."""
    lines = ["plans:", "  # generated"]
    for k in range(1, nodes + 1):
        sons = [s for s in (3 * k - 1, 3 * k, 3 * k + 1) if s <= nodes]
        if not sons:
            lines.append(f"  P{k}: {{args: [OBJ]}}")
            continue
        first = f"{{if: HEAVY(OBJ), then: [P{sons[0]}(OBJ)], else: [P{sons[0]}(OBJ)]}}"
        entries = ", ".join([first, *(f"P{s}(OBJ)" for s in sons[1:])])
        change = '"SETLOC(OBJ, [0.5, 0.1, 0.6475])"'
        lines.append(f"  P{k}: {{args: [OBJ], subplans: [{entries}], changes: [{change}]}}")
    return "\n".join(lines) + "\n"


def plan(nodes: int) -> tuple[ProceduralNet, float]:
    """Plan the generated net fully; return it and the seconds the expansions took."""
    planner = Planner(parse_plans(generated_plans(nodes)), WorldModel(small_world()))
    net = planner.command("P1", {"OBJ": "Rock #12"})
    started = time.perf_counter()
    while not net.complete:
        planner.expand_one(net, None)
    return net, time.perf_counter() - started


def plan_put() -> tuple[ProceduralNet, float]:
    """Plan "PUT Rock #12 ON shelf" with the shipped plans (no motion: the net only)."""
    planner = Planner(load_plans(PROJECT / "building_blocks" / "plans"), WorldModel(small_world()))
    started = time.perf_counter()
    net = planner.command("PUT", {"OBJ": "Rock #12", "DEST": "shelf"})
    while not net.complete:
        planner.expand_one(net, None)
    return net, time.perf_counter() - started


def main() -> None:
    for nodes in (10, 100, 1000):
        best = min(plan(nodes)[1] for _ in range(3))
        print(f"{nodes:5d} nodes: {best * 1000:8.1f} ms  ({best / nodes * 1e6:6.1f} us per node)")
    net, seconds = min((plan_put() for _ in range(3)), key=lambda r: r[1])
    print(f"PUT Rock #12 ON shelf: {net.count} nodes in {seconds * 1000:.1f} ms")


if __name__ == "__main__":
    main()
