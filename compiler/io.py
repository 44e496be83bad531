"""Reading and writing models by file extension.

Each format lives in its own module with ``read(path) -> Model`` and/or
``write(model, path)``; this module only maps extensions to them, importing lazily so that a
format's optional dependencies are needed only when that format is used.

Examples
--------
>>> sorted(READERS)[:3]
['.npz', '.pomdp', '.pomdpx']
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from compiler.errors import Location, ModelFileError, did_you_mean
from compiler.ir.model import Model

#: extension -> "module:function" returning a Model
READERS: dict[str, str] = {
    ".npz": "compiler.ir.model:Model.load",
    ".pomdp": "compiler.formats.cassandra.file:read",
    ".pomdpx": "compiler.formats.pomdpx.file:read",
    ".yaml": "compiler.scenario.document:compile_file",
    ".yml": "compiler.scenario.document:compile_file",
}

#: format name -> ("module:function" taking (model, path), file suffix)
WRITERS: dict[str, tuple[str, str]] = {
    "npz": ("compiler.ir.model:Model.save", ".npz"),
    "pomdp": ("compiler.formats.cassandra.file:write", ".pomdp"),
    "pomdpx": ("compiler.formats.pomdpx.file:write", ".pomdpx"),
    "rddl": ("compiler.formats.rddl.writer:write", "_domain.rddl"),
    "pddl": ("compiler.formats.pddl:write", "_domain.pddl"),
    "drn": ("compiler.formats.drn:write", ".drn"),
    "prism": ("compiler.formats.prism:write", ".prism"),
}


def _resolve(target: str) -> Callable[..., Any]:
    module_name, _, attr_path = target.partition(":")
    obj: Any = importlib.import_module(module_name)
    for attr in attr_path.split("."):
        obj = getattr(obj, attr)
    return obj


def _suffix(path: Path) -> str:
    return path.suffix.lower()


def load_model(path: str | os.PathLike[str]) -> Model:
    """Load a model from any readable format (chosen by the file extension).

    Parameters
    ----------
    path : path-like
        A ``.npz``, ``.pomdp``, ``.pomdpx`` or scenario ``.yaml`` file.

    Returns
    -------
    Model

    Raises
    ------
    ModelFileError
        If the file is missing or the extension has no reader.
    """
    file = Path(path)
    if not file.exists():
        raise ModelFileError("no such file", Location(str(file)))
    suffix = _suffix(file)
    if suffix not in READERS:
        raise ModelFileError(
            f"cannot read '{suffix or file.name}' files",
            Location(str(file)),
            did_you_mean(suffix, READERS),
        )
    try:
        reader = _resolve(READERS[suffix])
    except (ImportError, AttributeError):
        raise ModelFileError(
            f"reading '{suffix}' files is not available in this installation",
            Location(str(file)),
        ) from None
    return reader(file)


def writer_for(format_name: str) -> tuple[Callable[[Model, Path], None], str]:
    """Return ``(write, suffix)`` for a format name such as ``"pomdp"``."""
    key = format_name.lower().lstrip(".")
    if key not in WRITERS:
        raise ModelFileError(
            f"unknown output format '{format_name}'", None, did_you_mean(key, WRITERS)
        )
    target, suffix = WRITERS[key]
    try:
        return _resolve(target), suffix
    except (ImportError, AttributeError):
        raise ModelFileError(
            f"writing '{key}' files is not available in this installation"
        ) from None


def format_of(path: str | os.PathLike[str]) -> str:
    """The writer format name for an output path (``out/m.pomdp`` -> ``"pomdp"``)."""
    name = Path(path).name.lower()
    for key, (_, suffix) in sorted(WRITERS.items(), key=lambda kv: -len(kv[1][1])):
        if name.endswith(suffix) or name.endswith("." + key):
            return key
    raise ModelFileError(
        f"cannot tell the output format of '{Path(path).name}'",
        None,
        "use one of " + ", ".join(sorted(s for _, s in WRITERS.values())),
    )


def save_model(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` to ``path`` in the format its extension names (atomically)."""
    write, _ = writer_for(format_of(path))
    write(model, Path(path))
