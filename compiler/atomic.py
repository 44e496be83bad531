"""Atomic output: write to a temporary file beside the target, then rename it into place.

An interrupted or failed write never leaves a half-written file behind, and an existing file
is replaced in one step (``os.replace`` is atomic on POSIX within one file system).

The temporary file is ``.NAME.PID.XXXXXXXX.tmp`` beside ``NAME``. While it exists its path is
registered, so that a signal handler (the CLI's, :mod:`compiler.cli.interrupts`) can remove it
with :func:`remove_temporaries` before the process ends; a process killed outright (SIGKILL, a
power cut) leaves it behind, and the next write of the same target sweeps it
(:func:`sweep_stale`): a temporary whose writer process is gone, never one a live process is
still writing.

Examples
--------
>>> import tempfile, pathlib
>>> target = pathlib.Path(tempfile.mkdtemp()) / "model.txt"
>>> with atomic_path(target) as tmp:
...     _ = pathlib.Path(tmp).write_text("discount: 0.95\\n")
>>> target.read_text()
'discount: 0.95\\n'
>>> sorted(p.name for p in target.parent.iterdir())  # no temporary file left
['model.txt']
"""

from __future__ import annotations

import contextlib
import os
import re
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO

#: The temporary files this process is writing now (absolute paths), for the signal handlers.
LIVE_TEMPORARIES: set[str] = set()
#: Suffix of every temporary file.
TEMPORARY_SUFFIX = ".tmp"
#: Attempts at a fresh temporary name before giving up (a clash needs 2**32 bad luck).
NAME_ATTEMPTS = 100


def _process_started() -> float:
    """When this process started (Linux: its ``/proc`` entry), else when this module loaded."""
    with contextlib.suppress(OSError):
        return os.stat(f"/proc/{os.getpid()}").st_ctime
    return time.time()


PROCESS_STARTED = _process_started()


def temporary_name(target: Path, pid: int | None = None) -> Path:
    """A fresh temporary path beside ``target`` naming the writing process.

    Parameters
    ----------
    target : Path
        The final file.
    pid : int, optional
        The writer's process id (default: this process).

    Returns
    -------
    Path
        ``.NAME.PID.XXXXXXXX.tmp`` in ``target``'s folder (8 random hex digits).

    Examples
    --------
    >>> temporary_name(Path("out/model.npz"), pid=42).name[:14]
    '.model.npz.42.'
    """
    pid = os.getpid() if pid is None else pid
    return target.with_name(f".{target.name}.{pid}.{os.urandom(4).hex()}{TEMPORARY_SUFFIX}")


def _temporary_pattern(target: Path) -> re.Pattern[str]:
    # .NAME.PID.RANDOM.tmp (ours) or .NAME.RANDOM.tmp (tempfile.mkstemp's, of earlier versions)
    return re.compile(rf"\.{re.escape(target.name)}\.(?:(\d+)\.)?[A-Za-z0-9_]+\.tmp")


def _process_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive
        return True
    except OverflowError:  # not a pid at all
        return False
    return True


def _is_stale(entry: os.DirEntry[str], pid: str | None) -> bool:
    if pid is not None:  # this pid, not in LIVE_TEMPORARIES: a recycled pid's leftover
        return int(pid) == os.getpid() or not _process_alive(int(pid))
    try:
        return entry.stat(follow_symlinks=False).st_mtime < PROCESS_STARTED
    except OSError:
        return False


def sweep_stale(target: str | os.PathLike[str]) -> list[Path]:
    """Remove the temporary files earlier, killed writes of ``target`` left behind.

    A temporary is stale when the process its name carries is gone, or when it is this
    process's pid (a recycled one) but this process is not writing it; a temporary without
    a pid (written by an earlier version) when it was last modified before this process
    started. Files of live writers are never touched.

    Parameters
    ----------
    target : path-like
        The final file whose temporaries to sweep.

    Returns
    -------
    list of Path
        The files removed.

    Examples
    --------
    >>> import tempfile
    >>> target = Path(tempfile.mkdtemp()) / "model.pomdp"
    >>> stale = temporary_name(target, pid=2**22 + 1)  # above Linux's pid_max: no such process
    >>> _ = stale.write_text("half a model")
    >>> [p.name == stale.name for p in sweep_stale(target)]
    [True]
    """
    target = Path(target)
    pattern = _temporary_pattern(target)
    removed = []
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return removed
    for entry in entries:
        match = pattern.fullmatch(entry.name)
        if match is None or os.path.abspath(entry.path) in LIVE_TEMPORARIES:
            continue
        if _is_stale(entry, match.group(1)):
            with contextlib.suppress(FileNotFoundError):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def remove_temporaries() -> list[str]:
    """Remove every temporary file this process is writing (for signal handlers).

    Returns
    -------
    list of str
        The paths removed (a write that has just renamed its file is not among them).

    Examples
    --------
    >>> remove_temporaries()
    []
    """
    removed = []
    for tmp in list(LIVE_TEMPORARIES):
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
            removed.append(tmp)
    return removed


def _create_temporary(target: Path) -> str:
    for _ in range(NAME_ATTEMPTS):
        tmp = os.path.abspath(temporary_name(target))
        # Registered before it exists: a signal between the two finds nothing to remove, never
        # a file it does not know about.
        LIVE_TEMPORARIES.add(tmp)
        try:
            # 0o666 minus the umask: the permissions an ordinary open() would give the result.
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            LIVE_TEMPORARIES.discard(tmp)
            continue
        except BaseException:
            LIVE_TEMPORARIES.discard(tmp)
            raise
        return tmp
    raise FileExistsError(f"no free temporary name beside {target}")


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[str]:
    """Yield a temporary path in the target's folder; rename it to ``path`` on success.

    Parameters
    ----------
    path : path-like
        The final file. Its folder is created if missing; stale temporaries of earlier killed
        writes of the same file are swept (:func:`sweep_stale`).

    Yields
    ------
    str
        Where to write. On an exception the temporary file is removed and ``path`` is untouched.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    sweep_stale(target)
    tmp = _create_temporary(target)
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    finally:
        LIVE_TEMPORARIES.discard(tmp)


@contextlib.contextmanager
def atomic_text(path: str | os.PathLike[str], encoding: str = "utf-8") -> Iterator[IO[str]]:
    """Open a text handle whose content replaces ``path`` atomically when the block ends."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding=encoding, newline="\n") as handle:
        yield handle
