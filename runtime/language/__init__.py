"""The robust command language of seed 003 (section 6): fuzzy commands for the manipulator.

``understand(text, world)`` turns a command such as ``PUT THE BIG BAR AT THE CENTER OF THE
VEHICLE`` or ``Put Rock #12 on the shelf`` into what the executive starts (an
:class:`Understood`: the plan name, its arguments and the steps the user did not say), or into
a question when the command is ambiguous (a :class:`Clarify`); what cannot be read or names
nothing in the scene is a :class:`~compiler.errors.PomdpcError` located at ``command:1:COL``.
``parse(text)`` gives the semantic structure alone. The language, its words and its
membership functions: docs/command-language.md.

* :mod:`~runtime.language.lexicon`, :mod:`~runtime.language.words`: words, synonyms, filler,
  spelling correction;
* :mod:`~runtime.language.grammar`, :mod:`~runtime.language.structure`: the lark grammar and
  the semantic structure;
* :mod:`~runtime.language.fuzzy`, :mod:`~runtime.language.memberships`: fuzzy sets;
* :mod:`~runtime.language.scene`, :mod:`~runtime.language.reference`,
  :mod:`~runtime.language.destination`, :mod:`~runtime.language.understand`: resolution in
  the world model.

Examples
--------
>>> print(parse("PUT THE BIG BAR AT THE CENTER OF THE VEHICLE"))
PUT [the big bar] AT [the center of [the vehicle]]
"""

from runtime.language.grammar import parse, parse_all
from runtime.language.structure import (
    Clarify,
    Command,
    Destination,
    NounGroup,
    Part,
    Relation,
    Understood,
)
from runtime.language.understand import understand
from runtime.language.words import CommandError

__all__ = [
    "Clarify",
    "Command",
    "CommandError",
    "Destination",
    "NounGroup",
    "Part",
    "Relation",
    "Understood",
    "parse",
    "parse_all",
    "understand",
]
