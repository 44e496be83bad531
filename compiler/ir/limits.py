"""The size limits every reader and the compiler check before allocating a space or a matrix.

A bad input (a scenario of 10^20 states, a ``.pomdp`` declaring ``states: 100000000``, a ``frame``
op over a huge space) must be refused in milliseconds with a located error saying how large the
request is and what the limit is, not by numpy's ``MemoryError`` minutes later. The limits are
one frozen :class:`Limits`, read once from the environment (``POMDPC_MAX_STATES``,
``POMDPC_MAX_NONZEROS``) and replaced for one command by the CLI's ``--max-states`` /
``--max-nonzeros`` (:func:`using`). ``docs/limits.md`` documents them.

Examples
--------
>>> try:
...     with using(Limits(max_states=10)):
...         check_space_size(12, 2, "state")
... except LimitError as exc:
...     print(exc.message)
the state space has 12 states (2 variables); the limit is 10
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass

from compiler.errors import Location, PomdpcError

#: Default largest space: above RockSample_11_11 (249,856 states), the largest valid input known.
DEFAULT_MAX_STATES = 1_000_000
#: Default largest count of stored non-zeros (T, O and R together; one op's writes included).
#: 20 million non-zeros take about 0.5 GB while built (16 bytes each, plus the CSR copy).
DEFAULT_MAX_NONZEROS = 20_000_000

#: The largest space pomdpc can index at all, whatever the limit says: a T or O entry is the
#: 64-bit key ``row * n_cols + col`` (:class:`compiler.lower.table.SparseTable`), so ``n * n``
#: must stay below 2^63.
INDEX_CEILING = math.isqrt(2**63 - 1)

#: Environment variables that override the defaults (read once, at import).
ENVIRONMENT = {"max_states": "POMDPC_MAX_STATES", "max_nonzeros": "POMDPC_MAX_NONZEROS"}
#: The CLI options that override them for one command.
OPTIONS = {"max_states": "--max-states", "max_nonzeros": "--max-nonzeros"}

#: What each space counts, for messages: ``the state space has N states``.
ELEMENT_NAMES = {"state": "states", "action": "actions", "observation": "observations"}


class LimitError(PomdpcError, ValueError):
    """A request larger than a limit; ``hint`` says how to raise the limit.

    Readers catch it and re-raise it located at the section that made the request
    (:meth:`located`); unlocated, the CLI still prints it as one ``error:`` line.

    Parameters
    ----------
    message : str
        What was requested and the limit, e.g. ``the state space has 10^20 states ...``.
    hint : str
        How to raise the limit.
    """

    def __init__(self, message: str, hint: str, location: Location | None = None):
        super().__init__(message, location, hint)

    def located(self, location: Location | None) -> LimitError:
        """The same error placed at ``location`` (raise it ``from None``)."""
        return LimitError(self.message, self.hint or "", location)


@dataclass(frozen=True)
class Limits:
    """The size limits in force.

    Parameters
    ----------
    max_states : int
        The largest state (and action, and observation) space, in elements.
    max_nonzeros : int
        The largest number of non-zeros a model may store (T, O and R together), and one op
        or one reader's table may write.

    Examples
    --------
    >>> Limits.from_environment({"POMDPC_MAX_STATES": "5000"}).max_states
    5000
    """

    max_states: int = DEFAULT_MAX_STATES
    max_nonzeros: int = DEFAULT_MAX_NONZEROS

    @classmethod
    def from_environment(cls, environ: Mapping[str, str] | None = None) -> Limits:
        """The defaults, overridden by ``POMDPC_MAX_STATES`` / ``POMDPC_MAX_NONZEROS``.

        A value that is not a positive integer is ignored with the default kept, since this
        runs at import, where an error could not be located; the CLI options are checked.
        """
        environ = os.environ if environ is None else environ
        values = {}
        for field_name, variable in ENVIRONMENT.items():
            number = parse_limit(environ.get(variable, ""))
            if number is not None:
                values[field_name] = number
        return cls(**values)

    def replace(self, **changes: int | None) -> Limits:
        """These limits with the given non-None fields changed."""
        fields = {"max_states": self.max_states, "max_nonzeros": self.max_nonzeros}
        fields.update({k: v for k, v in changes.items() if v is not None})
        return Limits(**fields)


def parse_limit(text: str) -> int | None:
    """A positive integer limit written as ``1000000``, ``1_000_000`` or ``1e6``; else None.

    Examples
    --------
    >>> parse_limit("1e6"), parse_limit("2_000"), parse_limit("-3"), parse_limit("x")
    (1000000, 2000, None, None)
    """
    text = text.strip().replace("_", "").replace(",", "")
    try:
        number = float(text) if any(c in text for c in ".eE") else int(text)
    except ValueError:
        return None
    if not math.isfinite(number) or number < 1 or number != int(number):
        return None
    return int(number)


_current = Limits.from_environment()


def current() -> Limits:
    """The limits in force (the environment's, or those of the enclosing :func:`using`)."""
    return _current


@contextmanager
def using(limits: Limits) -> Iterator[Limits]:
    """Put ``limits`` in force for the ``with`` block (the CLI wraps one command in it).

    Examples
    --------
    >>> with using(current().replace(max_states=7)):
    ...     current().max_states
    7
    """
    global _current
    previous, _current = _current, limits
    try:
        yield limits
    finally:
        _current = previous


def _raise_hint(field_name: str) -> str:
    return f"raise it with {OPTIONS[field_name]} N or {ENVIRONMENT[field_name]}"


def space_size(sizes: Iterable[int]) -> int:
    """The product of the variables' sizes, exact (Python integers never overflow).

    Examples
    --------
    >>> space_size([10] * 20) == 10**20
    True
    """
    return math.prod(int(s) for s in sizes)


def check_space_size(size: int, variables: int, what: str = "state") -> None:
    """Refuse a space of ``size`` elements larger than ``max_states``.

    Parameters
    ----------
    size : int
        The number of elements (the product of the variables' sizes).
    variables : int
        How many variables the space has (for the message).
    what : str
        ``"state"``, ``"action"`` or ``"observation"``.

    Raises
    ------
    LimitError

    Examples
    --------
    >>> check_space_size(249_856, 1)
    """
    limit = min(current().max_states, INDEX_CEILING)
    if size > limit:
        plural = "variable" if variables == 1 else "variables"
        elements = ELEMENT_NAMES.get(what, "elements")
        raise LimitError(
            f"the {what} space has {size:,} {elements} ({variables} {plural}); "
            f"the limit is {limit:,}",
            _raise_hint("max_states")
            if limit < INDEX_CEILING
            else "the largest space 64-bit indices can address",
        )


def check_nonzeros(count: int, what: str) -> None:
    """Refuse to store ``count`` non-zeros when that is more than ``max_nonzeros``.

    Parameters
    ----------
    count : int
        The non-zeros requested.
    what : str
        What requests them, e.g. ``"this op would write"`` (the message goes on with
        ``N non-zeros``).

    Raises
    ------
    LimitError

    Examples
    --------
    >>> try:
    ...     with using(Limits(max_nonzeros=100)):
    ...         check_nonzeros(10**4, "the model would store")
    ... except LimitError as exc:
    ...     print(exc.message)
    the model would store 10,000 non-zeros; the limit is 100
    """
    limit = current().max_nonzeros
    if count > limit:
        raise LimitError(
            f"{what} {count:,} non-zeros; the limit is {limit:,}", _raise_hint("max_nonzeros")
        )
