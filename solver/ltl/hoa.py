"""HOA v1 (Hanoi Omega-Automata) writer for DRAs; the reader is still to come.

State-based Rabin acceptance: pair ``i`` is ``Fin(2i) & Inf(2i+1)``; a state lists the sets it
belongs to. Edges carry explicit labels, one conjunction of literals per letter (``[0&!1]``).

Example
-------
>>> from solver.ltl.translate import translate
>>> print(to_hoa(translate("F a")).splitlines()[4])
acc-name: Rabin 1
"""

from __future__ import annotations

from solver.ltl.automaton import RabinAutomaton


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_hoa(dra: RabinAutomaton) -> str:
    """The automaton as HOA v1 text.

    Parameters
    ----------
    dra : RabinAutomaton

    Returns
    -------
    str
    """
    n_props = len(dra.propositions)
    pairs = len(dra.pairs)
    condition = " | ".join(f"(Fin({2 * i})&Inf({2 * i + 1}))" for i in range(pairs)) or "f"
    lines = [
        "HOA: v1",
        f"name: {_quote(dra.formula or 'pomdpc DRA')}",
        f"States: {dra.num_states}",
        f"Start: {dra.initial}",
        f"acc-name: Rabin {pairs}",
        f"Acceptance: {2 * pairs} {condition}",
        f"AP: {n_props}" + "".join(" " + _quote(p) for p in dra.propositions),
        "properties: trans-labels explicit-labels state-acc deterministic complete",
        f"tool: {_quote('pomdpc')} {_quote(dra.construction)}",
        "--BODY--",
    ]
    for q, row in enumerate(dra.transitions):
        sets = [2 * i for i, p in enumerate(dra.pairs) if q in p.fin]
        sets += [2 * i + 1 for i, p in enumerate(dra.pairs) if q in p.inf]
        marks = " {" + " ".join(map(str, sorted(sets))) + "}" if sets else ""
        lines.append(f"State: {q}{marks}")
        for letter, target in enumerate(row):
            literals = [f"{'' if letter >> i & 1 else '!'}{i}" for i in range(n_props)]
            lines.append(f"[{'&'.join(literals) or 't'}] {target}")
    lines.append("--END--")
    return "\n".join(lines) + "\n"


def to_dot(dra: RabinAutomaton) -> str:
    """Graphviz text: one node per state (its pair memberships), edges grouped by target.

    Example
    -------
    >>> from solver.ltl.translate import translate
    >>> to_dot(translate("G a")).startswith("digraph dra {")
    True
    """
    lines = ["digraph dra {", "  rankdir=LR;", '  start [shape=point, label=""];']
    for q in range(dra.num_states):
        tags = [f"Fin{i}" for i, p in enumerate(dra.pairs) if q in p.fin]
        tags += [f"Inf{i}" for i, p in enumerate(dra.pairs) if q in p.inf]
        label = f"{q}\\n{' '.join(tags)}" if tags else str(q)
        lines.append(f'  q{q} [shape=circle, label="{label}"];')
    lines.append(f"  start -> q{dra.initial};")
    for q, row in enumerate(dra.transitions):
        for target in sorted(set(row)):
            letters = [x for x, t in enumerate(row) if t == target]
            words = [
                "{" + ",".join(p for i, p in enumerate(dra.propositions) if x >> i & 1) + "}"
                for x in letters
            ]
            text = "any" if len(letters) == dra.num_letters else " ".join(words)
            lines.append(f'  q{q} -> q{target} [label="{text}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"
