"""Checks of the command line's output paths, made before the work starts.

A solve of an hour must not end in a traceback because ``-o out/x.policy`` names a folder
``out`` that is a file. Every command checks every path it will write first, and refuses a
path it could not write as a located error naming the path and what is wrong: an ancestor
that is a file, a folder it may not write in, an output that is an existing folder, an
extension it cannot tell the format from.

Examples
--------
>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> check_output_file(folder / "new" / "x.policy", "the policy", (".npz", ".policy"))
>>> _ = (folder / "afile").write_text("")
>>> try:
...     check_output_file(folder / "afile" / "x.policy", "the policy")
... except ModelFileError as err:
...     print(err.message.replace(str(folder), "TMP"))
cannot write the policy: TMP/afile is a file, not a folder
"""

from __future__ import annotations

import os
from pathlib import Path

from compiler.errors import Location, ModelFileError


def _existing_ancestor(path: Path) -> Path:
    """The nearest ancestor of ``path`` that exists (``path`` itself excluded)."""
    ancestor = path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    return ancestor


def _check_folders_above(path: Path, what: str) -> None:
    ancestor = _existing_ancestor(path)
    if not ancestor.is_dir():
        raise ModelFileError(
            f"cannot write {what}: {ancestor} is a file, not a folder", Location(str(path))
        )
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ModelFileError(
            f"cannot write {what}: the folder {ancestor} is not writable", Location(str(path))
        )


def check_output_file(
    path: str | os.PathLike[str], what: str, suffixes: tuple[str, ...] | None = None
) -> None:
    """Refuse an output file that could not be written, before any work is done.

    Parameters
    ----------
    path : path-like
        The file the command will write (its missing folders will be created).
    what : str
        What it is, for the message: ``"the policy"``, ``"the plot"``, ...
    suffixes : tuple of str, optional
        The extensions that say the file's format (lower case, with the dot); any if omitted.

    Raises
    ------
    ModelFileError
        At ``path``: it is an existing folder, an ancestor is a file, the nearest existing
        folder is not writable, or its extension is not one of ``suffixes``.

    Examples
    --------
    >>> check_output_file("build/tiger.png", "the plot", (".png",))
    >>> try:
    ...     check_output_file("build/tiger.svg", "the plot", (".png",))
    ... except ModelFileError as err:
    ...     print(err.format())
    build/tiger.svg: error: cannot write the plot: unknown extension '.svg' (use .png)
    """
    target = Path(path)
    if target.is_dir():
        raise ModelFileError(
            f"cannot write {what}: it is an existing folder", Location(str(target))
        )
    _check_folders_above(target, what)
    if suffixes is not None and target.suffix.lower() not in suffixes:
        extension = f"unknown extension '{target.suffix}'" if target.suffix else "no extension"
        raise ModelFileError(
            f"cannot write {what}: {extension}",
            Location(str(target)),
            f"use {' or '.join(suffixes)}",
        )


def check_output_folder(path: str | os.PathLike[str], what: str) -> None:
    """Refuse an output folder that could not be created or written in.

    Parameters
    ----------
    path : path-like
        The folder the command will write into (created if missing).
    what : str
        What goes there, for the message: ``"the models"``.

    Raises
    ------
    ModelFileError
        At ``path``: it is a file, an ancestor is a file, or the nearest existing folder is
        not writable.

    Examples
    --------
    >>> check_output_folder("build", "the models")
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise ModelFileError(
            "the output folder is a file",
            Location(str(folder)),
            "choose another -o OUTDIR",
        )
    if folder.is_dir():
        if not os.access(folder, os.W_OK | os.X_OK):
            raise ModelFileError(
                f"cannot write {what}: the folder is not writable", Location(str(folder))
            )
        return
    _check_folders_above(folder, what)
