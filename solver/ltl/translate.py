"""LTL to a DRA: the direct construction when the formula is in its class, else Safra.

Example
-------
>>> dra = translate("G F a & G F b & G !c")
>>> dra.construction, dra.num_states, len(dra.pairs)
('direct', 4, 1)
>>> translate("G (a -> X b)").construction
'safra'
"""

from __future__ import annotations

from compiler.errors import Location
from solver.ltl.automaton import RabinAutomaton, minimise
from solver.ltl.direct import direct_dra
from solver.ltl.parser import LtlError, parse_ltl
from solver.ltl.safra import determinise
from solver.ltl.simplify import simplify
from solver.ltl.syntax import Formula, to_text
from solver.ltl.tableau import to_nba

#: Default limit on the states of any intermediate automaton (NBA, Safra trees, products).
MAX_STATES = 20_000


def translate(
    formula: Formula | str, *, max_states: int = MAX_STATES, general: bool = False
) -> RabinAutomaton:
    """A complete deterministic Rabin automaton for ``formula``.

    Parameters
    ----------
    formula : Formula or str
        The specification (text is parsed with :func:`solver.ltl.parser.parse_ltl`).
    max_states : int
        Limit on the states of every intermediate automaton.
    general : bool
        Always use the tableau and Safra's construction (for tests and benchmarks).

    Returns
    -------
    RabinAutomaton
        ``construction`` is ``"direct"`` or ``"safra"``.

    Raises
    ------
    LtlError
        When the formula does not parse, or its automaton exceeds ``max_states``.
    """
    tree = parse_ltl(formula) if isinstance(formula, str) else formula
    text = to_text(tree)
    if not general:
        for candidate in (tree, simplify(tree)):
            dra = direct_dra(candidate, max_states)
            if dra is not None:
                return _named(dra, text)
    try:
        nba = to_nba(tree, max_states)
        dra = determinise(nba, max_states)
    except OverflowError as err:
        raise LtlError(
            f"the automaton of {text} is too large ({err})",
            Location("ltl"),
            hint=f"raise the state limit ({max_states}) or split the specification",
        ) from None
    return _named(minimise(dra), text)


def _named(dra: RabinAutomaton, text: str) -> RabinAutomaton:
    return RabinAutomaton(
        dra.propositions, dra.transitions, dra.initial, dra.pairs, dra.construction, text
    )
