"""The grammar of commands: ``VERB OBJECT [PREPOSITION LOCATION]`` (seed 003, section 6).

The grammar is a lark Earley grammar over the word categories of
:mod:`runtime.language.lexicon` (the words are read by :mod:`runtime.language.words`, so the
grammar sees ``VERB DET SIZE NOUN AT DET CENTER OF DET NOUN`` for ``PUT THE BIG BAR AT THE
CENTER OF THE VEHICLE``). Earley keeps every reading of an ambiguous sentence: in ``put the
rock near the cup on the shelf`` the clause ``near the cup`` may describe the rock or be the
destination. :func:`parse_all` returns all readings the verb allows, best first (a verb that
takes a destination prefers one; relative clauses attach to the object before the
landmark); :func:`runtime.language.understand` keeps the first reading whose references the
world resolves, the way Winograd's SHRDLU chose among parses.

Examples
--------
>>> print(parse("PUT THE BIG BAR AT THE CENTER OF THE VEHICLE"))
PUT [the big bar] AT [the center of [the vehicle]]
>>> print(parse("Could you please pick up the small rock now?"))
PICKUP [the small rock]
>>> print(parse("move the rock left of the cup onto the shelf"))
PUT [the rock left of [the cup]] ON [the shelf]
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from lark import Lark, Token, Transformer
from lark.common import LexerConf
from lark.exceptions import UnexpectedEOF, UnexpectedInput, UnexpectedToken
from lark.lexer import Lexer
from lark.visitors import CollapseAmbiguities

from runtime.language.lexicon import CATEGORY_NAMES
from runtime.language.structure import Command, Destination, NounGroup, Part, Relation
from runtime.language.words import CommandError, at, read_words, split_words

GRAMMAR = r"""
start: VERB particle? np particle? destination?

particle: UP | DOWN

np: determiner? modifier* NOUN number? clause*
  | determiner? NAME+ clause*
  | PRONOUN
?determiner: DET | REL
number: HASH? NUMBER | NUMWORD HASH? NUMBER
modifier: SIZE | WEIGHT | COLOR | LEFT | RIGHT | NEAR | FAR | FRONT | BACK

clause: (REL BE?)? relation np

?relation: on | in | at | to | near | far | left_of | right_of | front_of | behind
on: ON | ON TOP OF | ON DET TOP OF | ON TO
in: IN | IN TO
at: AT
to: TO
near: NEAR | NEAR TO | NEXT TO | BESIDE
far: FAR FROM | FAR FAR FROM
left_of: LEFT OF | TO DET LEFT OF | ON DET LEFT OF | AT DET LEFT OF
right_of: RIGHT OF | TO DET RIGHT OF | ON DET RIGHT OF | AT DET RIGHT OF
front_of: IN FRONT OF
behind: BEHIND | IN BACK OF

destination: relation np
           | place part_of
           | direction
?place: AT | ON | IN | TO
part_of: DET? part OF np
part: CENTER | LEFT END | RIGHT END | FRONT END | BACK END
direction: TO DET? LEFT | TO DET? RIGHT | TO DET? FRONT | TO DET? BACK
         | LEFT | RIGHT | BACK

%declare VERB UP DOWN DET PRONOUN REL BE NOUN NAME NUMBER HASH NUMWORD SIZE WEIGHT COLOR
%declare ON IN AT TO OF FROM NEAR NEXT BESIDE FAR LEFT RIGHT FRONT BACK BEHIND TOP CENTER END
"""

#: Verb -> (whether a destination is expected, allowed) and the particles it takes.
#: PUT and MOVE want a destination (without one the answer is a question), PICK never has
#: one (``pick up the cup on the shelf`` is a relative clause), TAKE with one is a PUT.
VERB_FRAMES = {
    "PUT": ("expected", ("DOWN",)),
    "MOVE": ("expected", ()),
    "PUSH": ("expected", ()),
    "TAKE": ("allowed", ("UP",)),
    "PICK": ("never", ("UP",)),
    "PICKUP": ("never", ("UP",)),
    "PUTDOWN": ("allowed", ("DOWN",)),
}


class _TokenList(Lexer):
    """A lark lexer that hands on the tokens :func:`read_words` made."""

    def __init__(self, conf: LexerConf) -> None:
        self.conf = conf

    def lex(self, data: list[Token]) -> Iterator[Token]:  # type: ignore[override]
        yield from data


_PARSER = Lark(GRAMMAR, parser="earley", lexer=_TokenList, ambiguity="explicit")


class _RelationWord:
    """A relation as the grammar found it, with the column of its first word."""

    def __init__(self, relation: str, column: int) -> None:
        self.relation = relation
        self.column = column


def _first_column(children: Iterable[object]) -> int:
    for child in children:
        if isinstance(child, Token):
            return child.column
        column = getattr(child, "column", 0)
        if column:
            return column
    return 0


class _ToStructure(Transformer):
    """The parse tree -> the dataclasses of :mod:`runtime.language.structure`."""

    def __init__(self, original: dict[int, str]) -> None:
        super().__init__()
        self.original = original

    def number(self, children: list[Token]) -> Token:
        return next(c for c in children if c.type == "NUMBER")

    def modifier(self, children: list[Token]) -> Token:
        return children[0]

    def np(self, children: list[object]) -> NounGroup:
        tokens = [c for c in children if isinstance(c, Token)]
        relations = tuple(c for c in children if isinstance(c, Relation))
        column = _first_column(children)
        if tokens and tokens[0].type == "PRONOUN":
            return NounGroup(column=column)
        names = [self.original[t.column] for t in tokens if t.type == "NAME"]
        if names:
            return NounGroup(name=" ".join(names), relations=relations, column=column)
        noun = next(t for t in tokens if t.type == "NOUN")
        adjectives = tuple(
            t.value if t.type in ("SIZE", "WEIGHT", "COLOR") else t.type
            for t in tokens
            if t.type not in ("DET", "REL", "NOUN", "NUMBER")
        )
        number = next((t.value for t in tokens if t.type == "NUMBER"), None)
        return NounGroup(noun.value, adjectives, number, None, relations, column)

    def clause(self, children: list[object]) -> Relation:
        word = next(c for c in children if isinstance(c, _RelationWord))
        landmark = next(c for c in children if isinstance(c, NounGroup))
        return Relation(word.relation, landmark)

    def __default__(self, data, children, meta):  # noqa: ANN001, ANN204 - lark's signature
        relations = {
            "on": "ON",
            "in": "IN",
            "at": "AT",
            "to": "TO",
            "near": "NEAR",
            "far": "FAR_FROM",
            "left_of": "LEFT_OF",
            "right_of": "RIGHT_OF",
            "front_of": "FRONT_OF",
            "behind": "BEHIND",
        }
        if data in relations:
            return _RelationWord(relations[data], _first_column(children))
        return super().__default__(data, children, meta)

    def part(self, children: list[Token]) -> str:
        if children[0].type == "CENTER":
            return "CENTER"
        return f"{children[0].type}_END"

    def part_of(self, children: list[object]) -> Part:
        part = next(c for c in children if isinstance(c, str) and not isinstance(c, Token))
        return Part(part, next(c for c in children if isinstance(c, NounGroup)))

    def direction(self, children: list[Token]) -> Destination:
        side = next(c for c in children if c.type in ("LEFT", "RIGHT", "FRONT", "BACK"))
        return Destination(side.type, None, _first_column(children))

    def destination(self, children: list[object]) -> Destination:
        if isinstance(children[0], Destination):
            return children[0]
        first = children[0]
        landmark = children[-1]
        if isinstance(first, Token):  # a place word before a part: "at the center of X"
            return Destination("IN" if first.type == "IN" else "AT", landmark, first.column)
        return Destination(first.relation, landmark, first.column)

    def particle(self, children: list[Token]) -> Token:
        return children[0]

    def start(self, children: list[object]) -> tuple[Token, list[Token], NounGroup, object]:
        verb = children[0]
        particles = [c for c in children[1:] if isinstance(c, Token)]
        obj = next(c for c in children if isinstance(c, NounGroup))
        destination = next((c for c in children if isinstance(c, Destination)), None)
        return verb, particles, obj, destination


#: The order expected words are named in a hint (the likeliest first), at most five.
_HINT_ORDER = ("VERB", "NOUN", "DET", "PRONOUN", "ON", "AT", "NEAR", "TO", "IN", "UP", "DOWN")


def _expected(expected: Iterable[str]) -> str:
    ordered = sorted(
        set(expected),
        key=lambda e: (e not in _HINT_ORDER, _HINT_ORDER.index(e) if e in _HINT_ORDER else 0, e),
    )
    names = [CATEGORY_NAMES.get(e, f"'{e.lower()}'") for e in ordered]
    return "expected " + ", ".join(names[:5]) if names else ""


def _syntax_error(error: UnexpectedInput, text: str, original: dict[int, str]) -> CommandError:
    if isinstance(error, UnexpectedToken):
        column = error.token.column
        return CommandError(
            f"unexpected word '{original.get(column, error.token.value)}'",
            at(column),
            hint=_expected(error.expected),
        )
    if isinstance(error, UnexpectedEOF):
        return CommandError(
            "the command ends too early",
            at(len(text.rstrip()) + 1),
            hint=_expected(error.expected),
        )
    return CommandError("cannot read the command", at(1))


def _verb(verb: Token, particles: list[Token], destination: Destination | None) -> str | None:
    """The canonical verb of a reading, or None when the verb does not allow it."""
    wants, allowed_particles = VERB_FRAMES[verb.value]
    if any(p.type not in allowed_particles for p in particles) or len(particles) > 1:
        return None
    if wants == "never" and destination is not None:
        return None
    if particles and particles[0].type == "DOWN":
        return "PUTDOWN"
    if verb.value in ("PICK", "PICKUP"):
        return "PICKUP"
    if verb.value == "TAKE":
        return "PUT" if destination is not None else "PICKUP"
    if verb.value == "MOVE":
        return "PUT"
    return verb.value


def _depth(group: NounGroup | Part | None) -> int:
    if group is None:
        return 0
    if isinstance(group, Part):
        return _depth(group.of)
    return sum(1 + _depth(r.landmark) for r in group.relations)


def _rank(command: Command) -> tuple[int, int]:
    wants = VERB_FRAMES.get(command.verb, ("allowed", ()))[0]
    has_destination = command.destination is not None
    prefers_destination = command.verb in ("PUT", "PUSH", "PUTDOWN") or wants == "expected"
    landmark = command.destination.landmark if has_destination else None
    return (0 if has_destination == prefers_destination else 1, _depth(landmark))


def parse_all(text: str, names: Iterable[str] = ()) -> tuple[Command, ...]:
    """Every reading of ``text`` its verb allows, best first.

    Parameters
    ----------
    text : str
        The command.
    names : iterable of str
        The world's object names (their words are known words).

    Returns
    -------
    tuple of Command
        At least one.

    Raises
    ------
    CommandError
        Located at the offending word: unknown word, unexpected word, a particle the verb
        does not take, a missing object.

    Examples
    --------
    >>> [str(c) for c in parse_all("put the rock near the cup on the shelf")][:2]
    ['PUT [the rock near [the cup]] ON [the shelf]', 'PUT [the rock] NEAR [the cup on [the shelf]]']
    """
    tokens, notes = read_words(text, names)
    original = {w.column: w.text for w in split_words(text)}
    if not tokens:
        raise CommandError("empty command", at(1), hint="e.g. 'put Rock #12 on the shelf'")
    try:
        forest = _PARSER.parse(tokens)
    except UnexpectedInput as error:
        raise _syntax_error(error, text, original) from None
    readings: list[Command] = []
    rejected: Token | None = None
    for tree in CollapseAmbiguities().transform(forest):
        verb, particles, obj, destination = _ToStructure(original).transform(tree)
        canonical = _verb(verb, particles, destination)
        if canonical is None:
            rejected = particles[0] if particles and destination is None else verb
            continue
        command = Command(canonical, obj, destination, notes)
        if command not in readings:
            readings.append(command)
    if not readings:
        assert rejected is not None
        word = original.get(rejected.column, rejected.value)
        raise CommandError(
            f"'{word}' does not fit this sentence",
            at(rejected.column),
            hint="e.g. 'pick up the cup', 'put the cup down', 'put the cup on the shelf'",
        )
    return tuple(sorted(readings, key=_rank))


def parse(text: str, names: Iterable[str] = ()) -> Command:
    """The structure of a command, without the world: its best reading.

    Parameters
    ----------
    text : str
        The command, e.g. ``"Put Rock #12 on the shelf"``.
    names : iterable of str
        The world's object names, if any are not made of known words.

    Returns
    -------
    Command

    Raises
    ------
    CommandError
        A located error for what cannot be read.

    Examples
    --------
    >>> print(parse("Put Rock #12 on the shelf."))
    PUT [rock #12] ON [the shelf]
    >>> print(parse("push the heavy block to the left"))
    PUSH [the heavy block] TO THE LEFT
    """
    return parse_all(text, names)[0]
