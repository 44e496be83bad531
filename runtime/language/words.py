"""Reading a command's words: columns, filler, misspellings, unknown words (seed 003, 6 b).

A command is one line. :func:`read_words` cuts it into words, each with its 1-based column,
and gives every word its category and value from :mod:`runtime.language.lexicon`:

* punctuation (``. , ! ? ;``) and politeness or filler words (``please``, ``could you``,
  ``now``) are dropped: the language is "semantically oriented" and does not balk at them;
* a word the lexicon does not know is *corrected* when exactly one known word is close to it
  (Damerau-Levenshtein distance 1 for words of up to 5 letters, 2 for longer ones, and no
  other known word as close, or, in a tie, the only one spelt with the same letters); the
  correction is reported as a note;
* a word that cannot be corrected is an error located at its column, with a hint naming the
  similar known words: ``command:1:10: error: unknown word 'zorp' (did you mean ...?)``;
* numbers (``12``, ``#12``, ``twelve``) become ``NUMBER`` tokens, for proper names such as
  ``Rock #12``; the words of the world's object names are known too, so that a name the
  lexicon does not contain (``Fred``) is not taken for a misspelling.

Examples
--------
>>> tokens, notes = read_words("Please put Rock #12 on the shlef.")
>>> [(t.type, t.value, t.column) for t in tokens]  # doctest: +NORMALIZE_WHITESPACE
[('VERB', 'PUT', 8), ('NOUN', 'rock', 12), ('HASH', 'HASH', 17), ('NUMBER', '12', 18),
 ('ON', 'ON', 21), ('DET', 'DET', 24), ('NOUN', 'shelf', 28)]
>>> notes
("command:1:28: note: 'shlef' read as 'shelf'",)
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable
from dataclasses import dataclass

import jellyfish
from lark import Token

from compiler.errors import Location, PomdpcError
from runtime.language.lexicon import FILLER, HINT_WORDS, NUMBER_WORDS, VOCABULARY, WORDS

#: The file name located errors and notes carry.
SOURCE = "command"

#: One word, a number, a '#', or one character of anything else.
_WORD = re.compile(r"[A-Za-z]+(?:'[A-Za-z]+)?|\d+|#|\S")
_PUNCTUATION = frozenset(".,!?;:\"'()")

#: The largest edit distance a correction may span, by word length (up to 5 letters: 1).
SHORT_WORD = 5


class CommandError(PomdpcError, ValueError):
    """A command the language cannot read: an unknown word, a sentence it cannot parse, a
    reference to nothing in the scene. Located at ``command:1:COL``."""


@dataclass(frozen=True)
class Word:
    """One word as written: its lower-case text and its 1-based column."""

    text: str
    column: int


def at(column: int) -> Location:
    """The location of ``column`` in the command's one line.

    Examples
    --------
    >>> str(at(7))
    'command:1:7'
    """
    return Location(SOURCE, 1, column)


def split_words(text: str) -> list[Word]:
    """Cut ``text`` into words with their columns (lower case, punctuation kept apart).

    Examples
    --------
    >>> split_words("Put Rock#12 here!")
    [Word(text='put', column=1), Word(text='rock', column=5), Word(text='#', column=9), \
Word(text='12', column=10), Word(text='here', column=13), Word(text='!', column=17)]
    """
    return [Word(m.group().lower(), m.start() + 1) for m in _WORD.finditer(text)]


def correction(word: str, vocabulary: Iterable[str] = VOCABULARY) -> str | None:
    """The one known word close to ``word``, or None when none or several are as close.

    Parameters
    ----------
    word : str
        A word the lexicon does not know (lower case).
    vocabulary : iterable of str
        The known words.

    Returns
    -------
    str or None

    Examples
    --------
    >>> correction("shlef"), correction("teh"), correction("zorp"), correction("ot")
    ('shelf', 'the', None, None)
    """
    if len(word) < 3:
        return None  # two letters are too few to tell a slip from another word
    limit = 1 if len(word) <= SHORT_WORD else 2
    distances: dict[int, list[str]] = {}
    for known in vocabulary:
        if abs(len(known) - len(word)) > limit:
            continue
        distance = jellyfish.damerau_levenshtein_distance(word, known)
        if distance <= limit:
            distances.setdefault(distance, []).append(known)
    if not distances:
        return None
    best = distances[min(distances)]
    if len(best) > 1:  # a tie: the same letters in another order is the likeliest slip
        best = [known for known in best if sorted(known) == sorted(word)]
    return best[0] if len(best) == 1 else None


def similar_words(word: str, vocabulary: Iterable[str] = HINT_WORDS) -> list[str]:
    """Known words that look like ``word`` (for the hint of an unknown word).

    Examples
    --------
    >>> similar_words("rok")
    ['rock', 'rod', 'from']
    """
    return difflib.get_close_matches(word, list(vocabulary), n=3, cutoff=0.5)


def _unknown(word: Word, vocabulary: tuple[str, ...]) -> CommandError:
    similar = similar_words(word.text, HINT_WORDS + vocabulary[len(VOCABULARY) :])
    if similar:
        hint = "did you mean " + " or ".join(f"'{w}'" for w in similar) + "?"
    else:
        hint = "say what to do with which object, e.g. 'put the big bar on the shelf'"
    return CommandError(f"unknown word '{word.text}'", at(word.column), hint=hint)


def _token(category: str, value: str, word: Word) -> Token:
    return Token(
        category, value, line=1, column=word.column, end_column=word.column + len(word.text)
    )


def read_words(text: str, names: Iterable[str] = ()) -> tuple[list[Token], tuple[str, ...]]:
    """The tokens of a command and the notes about corrected words.

    Parameters
    ----------
    text : str
        The command, one line.
    names : iterable of str
        Words of the world's object names (``Fred``): known, read as ``NAME`` tokens.

    Returns
    -------
    (list of lark.Token, tuple of str)
        Tokens typed by category, valued by meaning, with ``column`` set; the notes
        ``"command:1:COL: note: 'shlef' read as 'shelf'"``.

    Raises
    ------
    CommandError
        For an unknown word that cannot be corrected, at its column.
    """
    name_words = {w.text for name in names for w in split_words(name)} - set(WORDS) - FILLER
    vocabulary = VOCABULARY + tuple(sorted(name_words))
    tokens: list[Token] = []
    notes: list[str] = []
    for word in split_words(text):
        spelled = word.text
        if spelled in _PUNCTUATION:
            continue
        if spelled.isdigit():
            tokens.append(_token("NUMBER", spelled, word))
            continue
        if not spelled[0].isalpha() and spelled != "#":
            raise CommandError(f"unexpected character '{spelled}'", at(word.column))
        if spelled not in WORDS and spelled not in FILLER and spelled not in NUMBER_WORDS:
            if spelled in name_words:
                tokens.append(_token("NAME", spelled, word))
                continue
            corrected = correction(spelled, vocabulary)
            if corrected is None:
                raise _unknown(word, vocabulary)
            notes.append(f"{at(word.column)}: note: '{spelled}' read as '{corrected}'")
            spelled = corrected
            if spelled in name_words:
                tokens.append(_token("NAME", spelled, word))
                continue
        if spelled in FILLER:
            continue
        after_number_sign = bool(tokens) and tokens[-1].type in ("HASH", "NUMWORD")
        if spelled in NUMBER_WORDS and (after_number_sign or spelled not in WORDS):
            tokens.append(_token("NUMBER", NUMBER_WORDS[spelled], word))
            continue
        category, value = WORDS[spelled]
        tokens.append(_token(category, value, word))
    return tokens, tuple(notes)
