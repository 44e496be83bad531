r"""Tokens of Cassandra ``.pomdp`` files, and where a token is in the text.

A ``.pomdp`` file is a token stream (newlines mean nothing): ``:``, ``*`` and runs of other
non-blank characters, with ``#`` comments to the end of the line. Names and numbers are
checked where the grammar uses them (:func:`is_number`, :func:`is_probability`, :data:`NAME`).
Positions are not kept while tokenizing (that would cost a match object per token on a
19 MB file): :func:`locate` finds a token's line and column by a second scan, only when an
error or warning needs it.

Examples
--------
>>> text = "discount: 0.9\nstates: a b"
>>> tokens = tokenize(text)
>>> tokens[5], str(locate(text, "m.pomdp", 5, len(tokens)))
('a', 'm.pomdp:2:9')
"""

from __future__ import annotations

import re

from compiler.errors import Location

#: the 16 reserved words (case-sensitive); no name may be one of them
KEYWORDS = frozenset(
    "discount values states actions observations start include exclude "
    "T O R uniform identity reset reward cost".split()
)

#: the token grammar, used to find a token's line and column (a second scan, on demand)
TOKEN = re.compile(r"#[^\n]*|([^\s:*#]+|[:*])")
COMMENT = re.compile(r"#[^\n]*")
PROBABILITY = re.compile(r"\d+(?:\.\d*)?(?:[eE][+-]?\d+)?\Z")
NUMBER = re.compile(r"[+-]?\d+(?:\.\d*)?(?:[eE][+-]?\d+)?\Z")
NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
END = ""  # sentinel token past the end of the file


def tokenize(text: str) -> list[str]:
    r"""Split a ``.pomdp`` text into tokens: ``:``, ``*`` and runs of other non-blanks.

    Comments (``#`` to the end of the line) are dropped. Splitting in C (``str.split``) is
    ten times faster than a regular expression on the 19 MB RockSample_7_8; tokens are
    checked (names, numbers) where the grammar uses them.

    Examples
    --------
    >>> tokenize("T:a : * 0.5 # comment\nR: x")
    ['T', ':', 'a', ':', '*', '0.5', 'R', ':', 'x']
    """
    if "#" in text:
        text = COMMENT.sub("", text)
    return text.replace(":", " : ").replace("*", " * ").split()


def is_number(token: str) -> bool:
    """True for a signed or unsigned integer or float (``-1``, ``0.5``, ``9e-1``, ``1.``).

    Examples
    --------
    >>> [is_number(t) for t in ("-1", "9e-1", "1.", ".5", "nan", "1_0")]
    [True, True, True, False, False, False]
    """
    return NUMBER.match(token) is not None


def is_probability(token: str) -> bool:
    """True for an unsigned number (probabilities take no sign in the grammar).

    Examples
    --------
    >>> is_probability("0.25"), is_probability("+0.25")
    (True, False)
    """
    return PROBABILITY.match(token) is not None


def locate(text: str, path: str, token_index: int, n_tokens: int) -> Location:
    r"""File, line and column of token number ``token_index`` of ``text``.

    Parameters
    ----------
    text : str
        The whole file.
    path : str
        The file name to put in the location.
    token_index : int
        Position in :func:`tokenize`'s list; ``n_tokens`` or more means the end of the file.
    n_tokens : int
        How many tokens the text has.

    Returns
    -------
    Location

    Examples
    --------
    >>> str(locate("T: a # note\nR: b", "m.pomdp", 4, 6))
    'm.pomdp:2:2'
    """
    position = len(text)
    if token_index < n_tokens:
        count = 0
        for match in TOKEN.finditer(text):
            if match.group(1) is None:
                continue
            if count == token_index:
                position = match.start(1)
                break
            count += 1
    line = text.count("\n", 0, position) + 1
    column = position - (text.rfind("\n", 0, position) + 1) + 1
    return Location(path, line, column)
