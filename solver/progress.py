"""Progress reports of a solver run and the terminal display of them.

A solver calls ``progress(event)`` with a :class:`ProgressEvent` after each improvement step
(a trial, a backup sweep); any callable works. :class:`TerminalProgress` prints SARSOP-style
lines (time, trials, backups, lower, upper, gap, #alpha, #beliefs) at most every
``interval`` seconds, and only when its stream is a terminal.

Examples
--------
>>> import io
>>> stream = io.StringIO()
>>> show = TerminalProgress(stream, force=True, interval=0.0)
>>> show(ProgressEvent(1.5, 10.0, 12.0, alphas=4, beliefs=9, trials=2, backups=7))
>>> print(stream.getvalue().splitlines()[-1])
     1.50        2        7     10.00000     12.00000      2.00000        4        9
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TextIO


@dataclass(frozen=True)
class ProgressEvent:
    """One report: bounds at the initial belief and the sizes of the solver's stores."""

    seconds: float
    lower: float
    upper: float
    alphas: int = 0
    beliefs: int = 0
    trials: int = 0
    backups: int = 0

    @property
    def gap(self) -> float:
        """``upper - lower``."""
        return self.upper - self.lower


ProgressCallback = Callable[[ProgressEvent], None]

_HEADER = (
    f"{'time':>9} {'#trial':>8} {'#backup':>8} {'lower':>12} {'upper':>12} {'gap':>12} "
    f"{'#alpha':>8} {'#belief':>8}"
)


class TerminalProgress:
    """Print progress lines on a terminal; silent on pipes and files.

    Parameters
    ----------
    stream : text stream, default ``sys.stderr``
    force : bool
        Print even when ``stream`` is not a terminal.
    interval : float
        Minimum seconds between lines (the last event is always printable with :meth:`final`).
    """

    def __init__(self, stream: TextIO | None = None, *, force: bool = False, interval: float = 1.0):
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = force or bool(getattr(self.stream, "isatty", lambda: False)())
        self.interval = interval
        self._last_print = -float("inf")
        self._header_done = False
        self._pending: ProgressEvent | None = None

    def __call__(self, event: ProgressEvent) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last_print < self.interval:
            self._pending = event
            return
        self._print(event)
        self._last_print = now

    def final(self) -> None:
        """Print the last event held back by the rate limit."""
        if self.enabled and self._pending is not None:
            self._print(self._pending)

    def _print(self, event: ProgressEvent) -> None:
        if not self._header_done:
            print(_HEADER, file=self.stream)
            self._header_done = True
        print(
            f"{event.seconds:9.2f} {event.trials:8d} {event.backups:8d} {event.lower:12.5f} "
            f"{event.upper:12.5f} {event.gap:12.5f} {event.alphas:8d} {event.beliefs:8d}",
            file=self.stream,
            flush=True,
        )
        self._pending = None
