"""One family of user-facing errors and warnings, each with a source location.

Every mistake a user can make in a file they wrote (a scenario, a ``.pomdp`` model, an
ontology) is raised as a :class:`PomdpcError` subclass that knows the file, line and column.
The CLI prints it as ``FILE:LINE:COL: error: MESSAGE`` followed by an optional hint and exits
with code 2, without a traceback, the way mypy and Lark report errors.

Example
-------
>>> err = ScenarioError("unknown value 'Kitchn' for variable 'navigation'",
...                     Location("scenario.yaml", 12, 5), hint="did you mean 'Kitchen'?")
>>> print(err)
scenario.yaml:12:5: error: unknown value 'Kitchn' for variable 'navigation' (did you mean 'Kitchen'?)
"""  # noqa: E501

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Location:
    """A position in a user's file; ``line`` and ``column`` are 1-based (0 means unknown)."""

    file: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        if self.column <= 0:
            return f"{self.file}:{self.line}"
        return f"{self.file}:{self.line}:{self.column}"


class _Located:
    """A message with an optional location and hint, rendered the mypy way."""

    severity = "error"

    def __init__(self, message: str, location: Location | None = None, hint: str | None = None):
        self.message = message
        self.location = location
        self.hint = hint
        super().__init__(self.format())

    def format(self) -> str:
        """Return the one-line ``FILE:LINE:COL: SEVERITY: MESSAGE (HINT)`` rendering."""
        prefix = f"{self.location}: " if self.location is not None else ""
        text = f"{prefix}{self.severity}: {self.message}"
        if self.hint:
            text += f" ({self.hint})"
        return text

    def __str__(self) -> str:
        return self.format()


class PomdpcError(_Located, Exception):
    """Base of every error pomdpc reports to a user (CLI exit code 2).

    Parameters
    ----------
    message : str
        What is wrong, naming the offending thing.
    location : Location, optional
        Where it is; omitted for errors that belong to no file position.
    hint : str, optional
        How to fix it, e.g. ``"did you mean 'Kitchen'?"``.
    """


class ScenarioError(PomdpcError, ValueError):
    """A mistake in a scenario YAML file (or in the matrices it compiles to)."""


class ModelFileError(PomdpcError, ValueError):
    """A malformed model or policy file (``.pomdp``, ``.pomdpx``, ``.npz``, ``.policy``)."""


class OntologyError(PomdpcError, ValueError):
    """A mistake in the ontology or knowledge base (unknown instance, inheritance cycle, ...)."""


class ValidationError(PomdpcError, ValueError):
    """A compiled model breaks an invariant (non-stochastic row, negative entry, ...)."""


class PomdpcWarning(_Located, UserWarning):
    """A located warning (a quirk a reader accepted, an unreachable state, ...).

    Raised through :func:`warnings.warn`; the CLI prints it as ``FILE:LINE:COL: warning: ...``.
    """

    severity = "warning"


def did_you_mean(word: str, choices: Iterable[str], *, limit: int = 8) -> str:
    """Return a hint naming the closest choice, or listing the legal choices.

    Parameters
    ----------
    word : str
        What the user wrote.
    choices : iterable of str
        The legal names.
    limit : int
        At most this many choices are listed when nothing is close.

    Returns
    -------
    str
        ``"did you mean 'Kitchen'?"`` or ``"expected one of 'a', 'b', ..."``.

    Examples
    --------
    >>> did_you_mean("Kitchn", ["Kitchen", "Hall"])
    "did you mean 'Kitchen'?"
    """
    options = list(dict.fromkeys(choices))
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6)
    if close:
        return f"did you mean '{close[0]}'?"
    shown = ", ".join(f"'{c}'" for c in options[:limit])
    more = ", ..." if len(options) > limit else ""
    return f"expected one of {shown}{more}" if options else "nothing is defined here"
