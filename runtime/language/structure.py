"""The semantic structure of a command (seed 003, 2.4): a tree of frozen dataclasses.

``PUT THE BIG BAR AT THE CENTER OF THE VEHICLE`` is a :class:`Command` with the verb ``PUT``,
the object reference ``[the big bar]`` (a :class:`NounGroup`: class ``bar``, adjective
``BIG``) and the destination ``AT [the center of [the vehicle]]`` (a :class:`Destination`:
relation ``AT``, landmark a :class:`Part` ``CENTER`` of the noun group ``[the vehicle]``).
Every node keeps the 1-based column where it starts, so that an error about it (no such
object) points at the words the user wrote. ``str`` gives the canonical form.

After resolution against the world model the answer is an :class:`Understood` (the plan name
and arguments the executive starts, and the steps the user did not say) or a
:class:`Clarify` (a question and the candidates it chooses among).

Examples
--------
>>> bar = NounGroup(noun="bar", adjectives=("BIG",), column=5)
>>> vehicle = NounGroup(noun="vehicle", column=34)
>>> print(Command("PUT", bar, Destination("AT", Part("CENTER", vehicle), column=21)))
PUT [the big bar] AT [the center of [the vehicle]]
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: Relations a noun group or a destination may name, with their canonical spelling.
RELATION_WORDS = {
    "ON": "on",
    "IN": "in",
    "AT": "at",
    "TO": "to",
    "NEAR": "near",
    "FAR_FROM": "far from",
    "LEFT_OF": "left of",
    "RIGHT_OF": "right of",
    "FRONT_OF": "in front of",
    "BEHIND": "behind",
}

#: Directions a destination may name without a landmark ("push the block to the left").
DIRECTIONS = ("LEFT", "RIGHT", "FRONT", "BACK")

#: Parts of a surface or object a destination may name ("the center of the vehicle").
PART_WORDS = {
    "CENTER": "center",
    "LEFT_END": "left end",
    "RIGHT_END": "right end",
    "FRONT_END": "front end",
    "BACK_END": "back end",
    "TOP": "top",
}


@dataclass(frozen=True)
class NounGroup:
    """A reference to one object: ``the big bar near the cup``, ``Rock #12``, ``it``.

    Parameters
    ----------
    noun : str or None
        The class named (``rock``, ``bar``, ...; ``*`` for ``thing``/``one``), None for ``it``.
    adjectives : tuple of str
        Canonical adjectives in the order written: sizes (``BIG``), weights (``HEAVY``),
        colours (``red``), positions (``LEFT``, ``NEAR``, ...).
    number : str or None
        The number of a proper name (``Rock #12`` -> ``12``).
    name : str or None
        A world object's name written as such (``Fred``).
    relations : tuple of Relation
        Relative clauses: ``near the cup``, ``on the table``.
    column : int
        Where the group starts in the command (1-based).
    """

    noun: str | None = None
    adjectives: tuple[str, ...] = ()
    number: str | None = None
    name: str | None = None
    relations: tuple[Relation, ...] = ()
    column: int = 0

    @property
    def is_pronoun(self) -> bool:
        """Whether this is ``it``: the object in the hand."""
        return self.noun is None and self.name is None

    @property
    def is_proper(self) -> bool:
        """Whether this names one object exactly (``Rock #12``, ``Fred``)."""
        return self.number is not None or self.name is not None

    def head(self) -> str:
        """The words without relative clauses: ``big bar``, ``rock #12``, ``it``.

        Examples
        --------
        >>> NounGroup(noun="rock", number="12").head(), NounGroup(noun="*").head()
        ('rock #12', 'thing')
        """
        if self.name is not None:
            return self.name
        if self.noun is None:
            return "it"
        noun = "thing" if self.noun == "*" else self.noun
        if self.number is not None:
            return f"{noun} #{self.number}"
        return " ".join([*(a.lower() for a in self.adjectives), noun])

    def __str__(self) -> str:
        words = self.head() if self.is_pronoun or self.is_proper else f"the {self.head()}"
        for relation in self.relations:
            words += f" {relation}"
        return f"[{words}]"


@dataclass(frozen=True)
class Relation:
    """A relative clause: ``near [the cup]``; ``relation`` is a key of :data:`RELATION_WORDS`."""

    relation: str
    landmark: NounGroup

    def __str__(self) -> str:
        return f"{RELATION_WORDS[self.relation]} {self.landmark}"


@dataclass(frozen=True)
class Part:
    """A named part of a landmark: ``the center of [the vehicle]`` (``part``: a key of
    :data:`PART_WORDS`)."""

    part: str
    of: NounGroup

    @property
    def column(self) -> int:
        """The column of the landmark the part belongs to."""
        return self.of.column

    def __str__(self) -> str:
        return f"[the {PART_WORDS[self.part]} of {self.of}]"


@dataclass(frozen=True)
class Destination:
    """Where to: a relation and a landmark (``AT [the center of [the vehicle]]``), or a
    direction alone (``LEFT``: "to the left"), then ``landmark`` is None."""

    relation: str
    landmark: NounGroup | Part | None = None
    column: int = 0

    def __str__(self) -> str:
        if self.landmark is None:
            return f"TO THE {self.relation}"
        return f"{self.relation} {self.landmark}"


@dataclass(frozen=True)
class Command:
    """A parsed command: verb, object reference, optional destination.

    ``verb`` is canonical: ``PUT`` (put, place, move, bring ... somewhere), ``PICKUP``
    (pick up, lift, grab, take), ``PUTDOWN`` (put down, drop), ``PUSH`` (push, slide).
    ``notes`` are the corrections made while reading the words.
    """

    verb: str
    obj: NounGroup
    destination: Destination | None = None
    notes: tuple[str, ...] = field(default=(), compare=False)

    def __str__(self) -> str:
        text = f"{self.verb} {self.obj}"
        return f"{text} {self.destination}" if self.destination is not None else text


@dataclass(frozen=True)
class Understood:
    """A command resolved in the world: what the executive starts.

    Parameters
    ----------
    action : str
        The plan name: ``PUT``, ``PICKUP``, ``PUTDOWN`` or ``PUSH``.
    args : dict
        ``OBJ`` (object name), ``DEST`` (surface name), ``TARGET`` (x, y, z of the box centre)
        as the action takes them.
    inferred : tuple of str
        Steps the user did not say that the action needs first, e.g. ``("PICKUP Rock #12",)``.
    text : str
        The canonical form, e.g. ``PUT Rock #12 ON shelf``.
    notes : tuple of str
        Corrections made while reading (``'shlef' read as 'shelf'``).
    """

    action: str
    args: dict[str, object]
    inferred: tuple[str, ...]
    text: str
    notes: tuple[str, ...] = ()

    def __hash__(self) -> int:
        return hash((self.action, self.text, self.inferred))


@dataclass(frozen=True)
class Clarify:
    """An ambiguous (or incomplete) command: the question to ask and the candidates.

    Examples
    --------
    >>> Clarify("Which rock do you mean: Rock #3 or Rock #7?", ("Rock #3", "Rock #7")).candidates
    ('Rock #3', 'Rock #7')
    """

    question: str
    candidates: tuple[str, ...]
    notes: tuple[str, ...] = ()
