"""Ctrl-C and SIGTERM for the command line: remove the temporary files, then stop.

:func:`install` replaces the handlers of SIGINT and SIGTERM. Either removes the temporary
files of the writes under way (:func:`compiler.atomic.remove_temporaries`) at once, then
raises: SIGINT the usual :class:`KeyboardInterrupt` (which the solvers catch to return the
best policy so far), SIGTERM :class:`Terminated`. :func:`compiler.cli.main` turns both into
one line on stderr and exit code 130 or 143.

Examples
--------
>>> previous = install()
>>> signal.getsignal(signal.SIGTERM).__name__
'_on_terminate'
>>> restore(previous)
"""

from __future__ import annotations

import signal
import threading
from types import FrameType

from compiler.atomic import remove_temporaries

#: Exit codes of a process stopped by a signal, as a shell reports them (128 + the number).
EXIT_INTERRUPTED = 128 + signal.SIGINT
EXIT_TERMINATED = 128 + signal.SIGTERM
HANDLED = (signal.SIGINT, signal.SIGTERM)


class Terminated(BaseException):
    """The process received SIGTERM (a ``BaseException``, as ``KeyboardInterrupt`` is)."""


#: The interrupt the handlers raised since :func:`install`: an extension module may turn it
#: into an error of its own (numpy's C import, interrupted, raises ``ImportError:
#: PyCapsule_Import could not import module "datetime"`` with no trace of it).
_received: BaseException | None = None


def _on_interrupt(signum: int, frame: FrameType | None) -> None:
    global _received
    remove_temporaries()
    _received = KeyboardInterrupt()
    raise _received


def _on_terminate(signum: int, frame: FrameType | None) -> None:
    global _received
    remove_temporaries()
    _received = Terminated(signum)
    raise _received


def interruption(error: BaseException) -> BaseException | None:
    """The ``KeyboardInterrupt`` or :class:`Terminated` that ``error`` was raised while handling.

    Clean-up code may raise its own error while an interrupt unwinds through it (zipfile,
    closing the archive numpy.savez was writing, raises ``ValueError``); the interrupt is
    still why the command stops, so the CLI reports it, not a traceback.

    Parameters
    ----------
    error : BaseException
        What reached the CLI.

    Returns
    -------
    BaseException or None
        The interrupt in ``error``'s chain of contexts; else the one the handlers raised
        since :func:`install`, which code in between replaced by its own error; else None.

    Examples
    --------
    >>> try:
    ...     try:
    ...         raise Terminated(15)
    ...     finally:
    ...         raise ValueError("can't close the ZIP file")
    ... except ValueError as error:
    ...     type(interruption(error)).__name__
    'Terminated'
    """
    seen: set[int] = set()
    current: BaseException | None = error
    while current is not None and id(current) not in seen:
        if isinstance(current, (KeyboardInterrupt, Terminated)):
            return current
        seen.add(id(current))
        current = current.__context__
    return _received


def install() -> dict[int, object]:
    """Handle SIGINT and SIGTERM as the module docstring says.

    Returns
    -------
    dict
        Signal number -> the handler it replaced, for :func:`restore`.
    """
    global _received
    if threading.current_thread() is not threading.main_thread():
        return {}  # only the main thread may set handlers (and only it receives signals)
    _received = None
    previous = {signum: signal.getsignal(signum) for signum in HANDLED}
    signal.signal(signal.SIGINT, _on_interrupt)
    signal.signal(signal.SIGTERM, _on_terminate)
    return previous


def ignore() -> None:
    """Ignore further SIGINT and SIGTERM: the process is already on its way out."""
    if threading.current_thread() is threading.main_thread():
        for signum in HANDLED:
            signal.signal(signum, signal.SIG_IGN)


def restore(previous: dict[int, object]) -> None:
    """Put back the handlers :func:`install` replaced.

    Parameters
    ----------
    previous : dict
        What :func:`install` returned.
    """
    for signum, handler in previous.items():
        signal.signal(signum, handler)
