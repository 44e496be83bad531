"""Generated skeleton plans of any size: how the planner scales (benchmarks and tests).

:func:`ternary_plans` writes the plan file of a net of ``nodes`` nodes in which plan ``Pk``
has the sons ``P(3k-1)``, ``P(3k)``, ``P(3k+1)`` (those up to ``nodes``), so breadth-first
numbering gives node k to plan Pk. Every plan with sons decides its first son by a condition
on the world model (``if HEAVY(OBJ)``, context dependency, seed 003 3.4) and makes a
hypothetical change (``SETLOC``, 5.4), so each expansion reads the world as seen before the
node, as the manipulation plans do.

Example
-------
>>> print(ternary_plans(4).splitlines()[1])  # doctest: +NORMALIZE_WHITESPACE
  P1: {args: [OBJ], subplans: [{if: HEAVY(OBJ), then: [P2(OBJ)], else: [P2(OBJ)]},
  P3(OBJ), P4(OBJ)], changes: ["SETLOC(OBJ, [0.5, 0.1, 0.6475])"]}
"""

from __future__ import annotations

__all__ = ["ternary_plans"]


def ternary_plans(nodes: int, location: str = "[0.5, 0.1, 0.6475]") -> str:
    """The plan file (YAML text) of a ternary net of ``nodes`` nodes, command ``P1(OBJ)``.

    Parameters
    ----------
    nodes : int
        How many nodes the fully expanded net has (at least 1).
    location : str
        The position every ``SETLOC(OBJ, ...)`` change writes (an expression).

    Returns
    -------
    str
        Text for :func:`runtime.executive.parse_plans`.
    """
    lines = ["plans:"]
    for k in range(1, nodes + 1):
        sons = [s for s in (3 * k - 1, 3 * k, 3 * k + 1) if s <= nodes]
        if not sons:
            lines.append(f"  P{k}: {{args: [OBJ]}}")
            continue
        first = f"{{if: HEAVY(OBJ), then: [P{sons[0]}(OBJ)], else: [P{sons[0]}(OBJ)]}}"
        entries = ", ".join([first, *(f"P{s}(OBJ)" for s in sons[1:])])
        change = f'"SETLOC(OBJ, {location})"'
        lines.append(f"  P{k}: {{args: [OBJ], subplans: [{entries}], changes: [{change}]}}")
    return "\n".join(lines) + "\n"
