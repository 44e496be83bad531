"""Keep what pybullet's C code prints out of our standard output.

pybullet writes warnings (``b3Warning[...]``, "No inertial data for link ...") with C ``printf``
straight to file descriptor 1, past ``sys.stdout``; a ``pomdpc do --json`` run must print one
JSON object and nothing else. :func:`quiet` points descriptor 1 at ``/dev/null`` for the span
of a ``with`` block (connecting, loading bodies) and restores it afterwards, also on error.

Example
-------
>>> import os
>>> with quiet():
...     _ = os.write(1, b"this never reaches the terminal")
>>> print("visible")
visible
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["pybullet", "pybullet_data", "quiet"]


@contextmanager
def quiet(fd: int = 1) -> Iterator[None]:
    """Send what is written to descriptor ``fd`` to ``/dev/null`` inside the block.

    Parameters
    ----------
    fd : int
        The descriptor to silence, 1 (standard output) by default.

    Yields
    ------
    None
        Inside the block, writes to ``fd`` (from Python or C) are discarded.

    Example
    -------
    >>> import os
    >>> with quiet():
    ...     written = os.write(1, b"dropped")
    >>> written
    7
    """
    # Python's buffers must be flushed first, or text printed before the block would be
    # written later into /dev/null (or text printed inside it would surface afterwards).
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "wb") as sink:
            os.dup2(sink.fileno(), fd)
            try:
                yield
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os.dup2(saved, fd)
    finally:
        os.close(saved)


# pybullet's module initialisation prints "pybullet build time: ..." to descriptor 2: every
# module of the sim imports pybullet from here, so a command's stderr carries only its own
# messages.
with quiet(2):
    import pybullet
    import pybullet_data
