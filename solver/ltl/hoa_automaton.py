"""What an HOA v1 automaton is once read: labels, acceptance conditions, edges, the automaton.

The general structure :func:`solver.ltl.hoa_reader.read_hoa` returns (any automaton the format
can write: nondeterministic, alternating, any acceptance condition), which
:func:`solver.ltl.hoa.to_rabin` turns into a deterministic Rabin automaton where it is one.

Example
-------
>>> letter_label(2, 2).holds(2), letter_label(2, 2).holds(3)
(True, False)
"""

from __future__ import annotations

from dataclasses import dataclass, field

from compiler.errors import Location, PomdpcError


class HoaError(PomdpcError, ValueError):
    """An HOA text that does not parse, is inconsistent, or is not the automaton asked for."""


# --- labels: Boolean expressions over AP indices ---------------------------------------


@dataclass(frozen=True)
class Label:
    """A Boolean expression over atomic propositions (``t``, ``f``, an index, ``! & |``)."""

    op: str  # "t", "f", "ap", "!", "&", "|"
    args: tuple[Label, ...] = ()
    index: int = -1

    def holds(self, letter: int) -> bool:
        """Whether the letter (bit ``i`` set when AP ``i`` holds) satisfies the label.

        Example
        -------
        >>> Label("&", (Label("ap", index=0), Label("!", (Label("ap", index=1),)))).holds(1)
        True
        """
        if self.op == "ap":
            return bool(letter >> self.index & 1)
        if self.op == "!":
            return not self.args[0].holds(letter)
        if self.op == "&":
            return all(a.holds(letter) for a in self.args)
        if self.op == "|":
            return any(a.holds(letter) for a in self.args)
        return self.op == "t"


TRUE_LABEL = Label("t")


def letter_label(letter: int, n_props: int) -> Label:
    """The conjunction of literals that exactly one letter satisfies (implicit labels)."""
    literals = []
    for i in range(n_props):
        atom = Label("ap", index=i)
        literals.append(atom if letter >> i & 1 else Label("!", (atom,)))
    return Label("&", tuple(literals)) if literals else TRUE_LABEL


# --- acceptance conditions ---------------------------------------------------------------


@dataclass(frozen=True)
class Acceptance:
    """A positive Boolean combination of ``Fin(x)``, ``Fin(!x)``, ``Inf(x)``, ``Inf(!x)``.

    ``op`` is ``"t"``, ``"f"``, ``"Fin"``, ``"Inf"``, ``"&"`` or ``"|"``; a ``Fin``/``Inf``
    atom names ``index`` and whether the set is ``complemented``.
    """

    op: str
    args: tuple[Acceptance, ...] = ()
    index: int = -1
    complemented: bool = False


# --- the automaton ----------------------------------------------------------------------


@dataclass(frozen=True)
class HoaEdge:
    """One transition: ``label`` read in ``source`` leads to the conjunction ``targets``.

    ``marks`` are its acceptance sets, the state's signature included.
    """

    source: int
    label: Label
    targets: tuple[int, ...]
    marks: frozenset[int]
    location: Location = field(compare=False, default=Location("hoa"))


@dataclass(frozen=True)
class HoaAutomaton:
    """An automaton as HOA v1 describes it (nondeterministic, alternating, any acceptance).

    Parameters
    ----------
    propositions : tuple of str
        AP names; bit ``i`` of a letter is AP ``i``.
    num_states : int
        States are ``0 .. num_states - 1``.
    start : tuple of tuple of int
        Initial conjunctions of states (one element each unless alternating).
    acceptance_sets : int
        The ``m`` of ``Acceptance: m ...``.
    acceptance : Acceptance
        The condition over sets ``0 .. m-1``.
    edges : tuple of HoaEdge
        Every transition, in the order written.
    state_marks : tuple of frozenset of int
        The acceptance signature written on each ``State:`` line.
    acc_name, tool : tuple of str
        ``acc-name:`` and its parameters; ``tool:`` name and version.
    name : str
        ``name:`` (empty when absent).
    properties : frozenset of str
        The ``properties:`` listed.
    state_names : tuple of str
        The optional names of ``State:`` lines (empty when none).
    source : str
        The file the automaton was read from, for later errors.
    """

    propositions: tuple[str, ...]
    num_states: int
    start: tuple[tuple[int, ...], ...]
    acceptance_sets: int
    acceptance: Acceptance
    edges: tuple[HoaEdge, ...]
    state_marks: tuple[frozenset[int], ...]
    acc_name: tuple[str, ...] = ()
    tool: tuple[str, ...] = ()
    name: str = ""
    properties: frozenset[str] = frozenset()
    state_names: tuple[str, ...] = ()
    source: str = "hoa"
    location: Location = field(compare=False, default=Location("hoa"))

    def edges_of(self, state: int) -> list[HoaEdge]:
        """The transitions leaving ``state``."""
        return [e for e in self.edges if e.source == state]
