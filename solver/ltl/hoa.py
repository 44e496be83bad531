"""HOA v1 (Hanoi Omega-Automata) for DRAs: the writer, and reading back into a DRA.

Written: state-based Rabin acceptance, pair ``i`` is ``Fin(2i) & Inf(2i+1)``; a state lists
the sets it belongs to. Edges carry explicit labels, one conjunction of literals per letter
(``[0&!1]``). Read: any HOA v1 text (:mod:`solver.ltl.hoa_reader`) whose automaton is
deterministic and whose acceptance is Rabin-like (a disjunction of clauses with at most one
``Inf``) becomes a :class:`RabinAutomaton` (:func:`to_rabin`); others are a located error.

Example
-------
>>> from solver.ltl.translate import translate
>>> print(to_hoa(translate("F a")).splitlines()[4])
acc-name: Rabin 1
>>> read_rabin(to_hoa(translate("F a"))) == translate("F a")
True
"""

from __future__ import annotations

from itertools import product

from solver.ltl.automaton import RabinAutomaton, RabinPair
from solver.ltl.hoa_reader import Acceptance, HoaAutomaton, HoaError, read_hoa

#: Above this many clauses in the acceptance's disjunctive normal form, reading gives up.
MAX_CLAUSES = 4096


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


def read_rabin(text: str, *, source: str = "hoa") -> RabinAutomaton:
    """Read one HOA v1 automaton as a complete DRA (see :func:`to_rabin`).

    Parameters
    ----------
    text : str
        HOA v1 text of one automaton.
    source : str
        The file name for error locations.

    Returns
    -------
    RabinAutomaton

    Raises
    ------
    HoaError
        A syntax error, or an automaton that is not deterministic or not Rabin.
    """
    return to_rabin(read_hoa(text, source=source))


def to_rabin(aut: HoaAutomaton) -> RabinAutomaton:
    """The automaton as a complete DRA with state-based acceptance, when it is one.

    Missing transitions go to a new rejecting sink. When every state's outgoing edges share
    their acceptance marks (state-based acceptance, as our writer writes), states are kept
    one to one; otherwise a state remembers the marks of the edge that entered it, so that
    ``Inf``/``Fin`` of transitions become ``Inf``/``Fin`` of states. The condition is put in
    disjunctive normal form; a clause ``Fin(A) & Fin(B) & Inf(C)`` is the pair
    ``(A u B, C)`` (complemented sets taken over the states), a clause without ``Inf`` has
    ``inf`` = all states. The result is not minimised (:func:`minimise`).
    ``construction`` and ``formula`` come from ``tool: "pomdpc" ...``
    and ``name:`` (else ``"hoa"`` and the name).

    Parameters
    ----------
    aut : HoaAutomaton

    Returns
    -------
    RabinAutomaton

    Raises
    ------
    HoaError
        Several initial states, universal branching, two edges on one letter (located at
        the second edge), or a clause with two ``Inf`` (generalised Rabin, Streett, ...).

    Example
    -------
    >>> from solver.ltl.hoa_reader import read_hoa
    >>> text = 'HOA: v1 Start: 0 AP: 1 "a" Acceptance: 1 Fin(0) --BODY-- State: 0 [0] 0 {0}'
    >>> dra = to_rabin(read_hoa(text + ' [!0] 0 --END--'))  # F G !a, transition-based
    >>> dra.transitions, dra.pairs
    (((0, 1), (0, 1)), (RabinPair(fin=frozenset({1}), inf=frozenset({0, 1})),))
    """
    if len(aut.start) != 1 or len(aut.start[0]) != 1:
        raise HoaError(
            f"not deterministic: the initial states are {list(aut.start)}",
            aut.location,
            "a DRA has exactly one initial state",
        )
    n_letters = 1 << len(aut.propositions)
    table: list[list[tuple[int, frozenset[int]] | None]] = []
    for q in range(aut.num_states):
        row: list[tuple[int, frozenset[int]] | None] = [None] * n_letters
        for edge in aut.edges_of(q):
            if len(edge.targets) != 1:
                raise HoaError(
                    f"universal branching to {'&'.join(map(str, edge.targets))}", edge.location
                )
            for letter in range(n_letters):
                if edge.label.holds(letter):
                    if row[letter] is not None:
                        raise HoaError(
                            f"not deterministic: state {q} has two edges on letter "
                            f"{_letter_text(letter, aut.propositions)}",
                            edge.location,
                        )
                    row[letter] = (edge.targets[0], edge.marks)
        table.append(row)
    # the marks every outgoing edge of a state carries, when they all carry the same
    common = []
    for q in range(aut.num_states):
        marks = {e.marks for e in aut.edges_of(q)} or {aut.state_marks[q]}
        common.append(marks.pop() if len(marks) == 1 else None)
    state_based = all(m is not None for m in common)
    if state_based:
        keys = [(q, common[q]) for q in range(aut.num_states)]
        initial = aut.start[0][0]
    else:
        keys = [(aut.start[0][0], frozenset())]
        initial = 0
    index = {key: i for i, key in enumerate(keys)}
    transitions: list[list[int]] = []
    sink = None
    position = 0
    while position < len(keys):
        q, _ = keys[position]
        targets = []
        for step in table[q] if q >= 0 else [None] * n_letters:
            if step is None:
                if sink is None:
                    sink = len(keys)
                    keys.append((-1, frozenset()))
                    index[keys[-1]] = sink
                targets.append(sink)
                continue
            key = (step[0], common[step[0]]) if state_based else step
            if key not in index:
                index[key] = len(keys)
                keys.append(key)
            targets.append(index[key])
        transitions.append(targets)
        position += 1
    members = [
        frozenset(i for i, (_, marks) in enumerate(keys) if s in marks)
        for s in range(aut.acceptance_sets)
    ]
    everything = frozenset(range(len(keys)))
    pairs: list[RabinPair] = []
    for clause in _dnf(aut.acceptance, aut):
        fin: set[int] = set()
        infs: set[frozenset[int]] = set()
        for atom in clause:
            states = members[atom.index]
            states = everything - states if atom.complemented else states
            if atom.op == "Fin":
                fin |= states
            else:
                infs.add(states)
        if len(infs) > 1:
            raise HoaError(
                "the acceptance is not Rabin: a clause of its disjunctive normal form needs "
                f"{len(infs)} Inf sets",
                aut.location,
                "generalised Rabin, Streett and generalised Büchi conditions need "
                "degeneralisation first",
            )
        inf = next(iter(infs)) if infs else everything
        if sink is not None:
            fin.add(sink)
        pair = RabinPair(frozenset(fin), inf - {sink})
        if pair.inf and pair not in pairs:
            pairs.append(pair)
    ours = len(aut.tool) == 2 and aut.tool[0] == "pomdpc"
    return RabinAutomaton(
        aut.propositions,
        tuple(map(tuple, transitions)),
        initial,
        tuple(pairs),
        aut.tool[1] if ours else "hoa",
        aut.name,
    )


def _dnf(cond: Acceptance, aut: HoaAutomaton) -> list[tuple[Acceptance, ...]]:
    """The condition as a list of clauses, each a tuple of ``Fin``/``Inf`` atoms."""
    if cond.op == "t":
        return [()]
    if cond.op == "f":
        return []
    if cond.op in ("Fin", "Inf"):
        return [(cond,)]
    parts = [_dnf(arg, aut) for arg in cond.args]
    if cond.op == "|":
        return [clause for part in parts for clause in part]
    clauses = [tuple(atom for c in combo for atom in c) for combo in product(*parts)]
    if len(clauses) > MAX_CLAUSES:
        raise HoaError("the acceptance condition is too large to convert", aut.location)
    return clauses


def _letter_text(letter: int, propositions: tuple[str, ...]) -> str:
    return "{" + ", ".join(p for i, p in enumerate(propositions) if letter >> i & 1) + "}"
