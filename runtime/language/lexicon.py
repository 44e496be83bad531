"""The words of the command language (seed 003, section 6): categories and synonyms.

Every known word has a *category* (the terminal the grammar sees: ``VERB``, ``NOUN``, ``SIZE``,
``LEFT``, ...) and a *value* (its canonical meaning: the verb ``PUT``, the class ``rock``, the
size ``BIG``). Synonyms share a value: ``stone`` is a ``NOUN`` with value ``rock``, ``large`` a
``SIZE`` with value ``BIG``. Politeness and filler words (``please``, ``could``, ``you``,
``now``) are not tokens at all: :mod:`runtime.language.words` drops them.

Examples
--------
>>> WORDS["stone"], WORDS["large"], WORDS["onto"]
(('NOUN', 'rock'), ('SIZE', 'BIG'), ('ON', 'ON'))
>>> "please" in FILLER, "please" in WORDS
(True, False)
"""

from __future__ import annotations

#: Verbs: word -> canonical verb. Particles (``up``, ``down``) refine them in the grammar.
VERBS = {
    "put": "PUT",
    "place": "PUT",
    "set": "PUT",
    "lay": "PUT",
    "stand": "PUT",
    "move": "MOVE",
    "bring": "MOVE",
    "carry": "MOVE",
    "transfer": "MOVE",
    "take": "TAKE",
    "pick": "PICK",
    "lift": "PICKUP",
    "grab": "PICKUP",
    "grasp": "PICKUP",
    "get": "PICKUP",
    "fetch": "PICKUP",
    "drop": "PUTDOWN",
    "release": "PUTDOWN",
    "push": "PUSH",
    "slide": "PUSH",
    "shove": "PUSH",
    "nudge": "PUSH",
}

#: Nouns: word -> the fuzzy class it names (``*`` names any object).
NOUNS = {
    "rock": "rock",
    "stone": "rock",
    "pebble": "rock",
    "bar": "bar",
    "rod": "bar",
    "stick": "bar",
    "beam": "bar",
    "cup": "cup",
    "mug": "cup",
    "block": "block",
    "box": "block",
    "cube": "block",
    "brick": "block",
    "shelf": "shelf",
    "ledge": "shelf",
    "table": "table",
    "desk": "table",
    "vehicle": "vehicle",
    "cart": "vehicle",
    "tray": "vehicle",
    "truck": "vehicle",
    # Things a user may name that a world may lack: "the lamp" is then "no lamp here".
    "lamp": "lamp",
    "ball": "ball",
    "bottle": "bottle",
    "bowl": "bowl",
    "plate": "plate",
    "book": "book",
    "pen": "pen",
    "tool": "tool",
    "hammer": "hammer",
    "sphere": "ball",
    "cylinder": "cylinder",
    "pyramid": "pyramid",
    "wedge": "wedge",
    "object": "*",
    "thing": "*",
    "one": "*",
    "item": "*",
}

#: Plural nouns are understood as their singular (``the rocks`` is still a reference to one).
PLURALS = {f"{word}s": cls for word, cls in NOUNS.items() if not word.endswith("x")} | {
    "boxes": "block"
}

#: Size adjectives: word -> canonical size.
SIZES = {
    "big": "BIG",
    "bigger": "BIG",
    "biggest": "BIG",
    "large": "BIG",
    "larger": "BIG",
    "largest": "BIG",
    "huge": "BIG",
    "small": "SMALL",
    "smaller": "SMALL",
    "smallest": "SMALL",
    "little": "SMALL",
    "tiny": "SMALL",
    "long": "LONG",
    "longer": "LONG",
    "longest": "LONG",
    "short": "SHORT",
    "shorter": "SHORT",
    "shortest": "SHORT",
}

#: Weight adjectives.
WEIGHTS = {
    "heavy": "HEAVY",
    "heavier": "HEAVY",
    "heaviest": "HEAVY",
    "light": "LIGHT",
    "lighter": "LIGHT",
    "lightest": "LIGHT",
}

#: Colour words: word -> canonical colour (``gray`` is ``grey``).
COLORS = {
    "red": "red",
    "green": "green",
    "blue": "blue",
    "yellow": "yellow",
    "orange": "orange",
    "brown": "brown",
    "black": "black",
    "white": "white",
    "grey": "grey",
    "gray": "grey",
    "silver": "grey",
    "purple": "purple",
}

#: Words that are their own category (spatial words, parts of surfaces, function words).
#: Category -> the words spelling it.
FUNCTION_WORDS = {
    "DET": ("the", "a", "an", "this", "these", "those"),
    "PRONOUN": ("it", "him", "her", "them"),
    "REL": ("that", "which", "who"),  # also determiners: "that cup"
    "BE": ("is", "are", "sits", "lies", "stands"),
    "UP": ("up",),
    "DOWN": ("down",),
    "ON": ("on", "onto", "upon"),
    "IN": ("in", "into", "inside"),
    "AT": ("at",),
    "TO": ("to", "toward", "towards"),
    "OF": ("of",),
    "FROM": ("from",),
    "NEAR": ("near", "nearby", "close"),
    "NEXT": ("next",),
    "BESIDE": ("beside", "besides", "by", "alongside"),
    "FAR": ("far", "away"),
    "LEFT": ("left", "leftmost"),
    "RIGHT": ("right", "rightmost"),
    "FRONT": ("front",),
    "BACK": ("back", "rear"),
    "BEHIND": ("behind",),
    "TOP": ("top",),
    "CENTER": ("center", "centre", "middle"),
    "END": ("end", "side", "edge"),
    "NUMWORD": ("number", "no", "nr"),
    "HASH": ("#",),
}

#: Number words a proper name may use (``rock number twelve``).
NUMBER_WORDS = {
    word: str(n)
    for n, word in enumerate(
        "zero one two three four five six seven eight nine ten eleven twelve thirteen "
        "fourteen fifteen sixteen seventeen eighteen nineteen twenty".split()
    )
}

#: Politeness and filler words, ignored wherever they stand (section 6 b).
FILLER = frozenset(
    "please pls kindly could would can will you robot now then just carefully gently "
    "quickly slowly go ahead and thanks thank ok okay hey".split()
)


def _all_words() -> dict[str, tuple[str, str]]:
    words: dict[str, tuple[str, str]] = {}
    for category, spellings in FUNCTION_WORDS.items():
        for word in spellings:
            words[word] = (category, category)
    for table, category in (
        (VERBS, "VERB"),
        (NOUNS, "NOUN"),
        (PLURALS, "NOUN"),
        (SIZES, "SIZE"),
        (WEIGHTS, "WEIGHT"),
        (COLORS, "COLOR"),
    ):
        for word, value in table.items():
            words[word] = (category, value)
    # "one" is both a number word and the pronoun-like noun ("the big one"); a noun here.
    return words


#: Every known word: word -> (category, value).
WORDS: dict[str, tuple[str, str]] = _all_words()

#: Words a misspelling may be corrected to (filler and number words included, so that
#: "plese" becomes "please" and is then dropped).
VOCABULARY: tuple[str, ...] = tuple(
    sorted(set(WORDS) | FILLER | set(NUMBER_WORDS) - {"#"}, key=lambda w: (len(w), w))
)

#: Words an unknown word's hint may suggest (no filler, no plural, no number word).
HINT_WORDS: tuple[str, ...] = tuple(w for w in VOCABULARY if w in WORDS and w not in PLURALS)

#: How each category is named in messages ("expected a noun").
CATEGORY_NAMES = {
    "VERB": "a verb (put, pick up, move, push, ...)",
    "NOUN": "a noun (rock, bar, cup, block, shelf, table, vehicle, ...)",
    "NAME": "an object's name",
    "DET": "'the'",
    "PRONOUN": "'it'",
    "SIZE": "a size (big, small, long, short)",
    "WEIGHT": "a weight (heavy, light)",
    "COLOR": "a colour",
    "NUMBER": "a number",
}
