"""Reading and writing models by file extension.

Each format lives in its own module with ``read(path) -> Model`` and/or
``write(model, path)`` (:mod:`compiler.formats`); this module only maps extensions to them. A
scenario ``.yaml`` is read by compiling it (:func:`compiler.pipeline.compile_file`).

Examples
--------
>>> sorted(READERS)[:3]
['.npz', '.pomdp', '.pomdpx']
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from compiler import formats
from compiler.errors import Location, ModelFileError, did_you_mean
from compiler.ir.check import load_npz
from compiler.ir.model import Model

Reader = Callable[[Path], Model]
#: Writers may return what they wrote (the RDDL and PDDL ones do); callers ignore it.
Writer = Callable[[Model, Path], object]


def compile_scenario_file(path: Path) -> Model:
    """Compile a scenario ``.yaml`` (:func:`compiler.pipeline.compile_file`).

    Parameters
    ----------
    path : Path

    Returns
    -------
    Model
    """
    # Imported here, not at the top: the pipeline brings the scenario, upper and lower tiers
    # and the ontology (~0.15 s), which only a .yaml needs; `pomdpc info m.pomdp` skips them.
    from compiler.pipeline import compile_file

    return compile_file(path)


# Each format module is loaded on first use (compiler.formats.__getattr__), so these go
# through the package's attributes at call time: reading a .pomdp loads no XML.
def _read_pomdp(path: Path) -> Model:
    return formats.cassandra.read(path)


def _read_pomdpx(path: Path) -> Model:
    return formats.pomdpx.read(path)


#: extension -> the function reading a Model from such a file
READERS: dict[str, Reader] = {
    ".npz": load_npz,  # Model.load, then the checker (exact for our own files)
    ".pomdp": _read_pomdp,
    ".pomdpx": _read_pomdpx,
    ".yaml": compile_scenario_file,
    ".yml": compile_scenario_file,
}

#: format name -> (the function writing a model to a path, file suffix)
WRITERS: dict[str, tuple[Writer, str]] = {
    "npz": (Model.save, ".npz"),
    "pomdp": (lambda model, path: formats.cassandra.write(model, path), ".pomdp"),
    "pomdpx": (lambda model, path: formats.pomdpx.write(model, path), ".pomdpx"),
    "rddl": (lambda model, path: formats.rddl.write(model, path), "_domain.rddl"),
    "pddl": (lambda model, path: formats.pddl.write(model, path), "_domain.pddl"),
    "drn": (lambda model, path: formats.drn.write(model, path), ".drn"),
    "prism": (lambda model, path: formats.prism.write(model, path), ".prism"),
}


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
    return READERS[suffix](file)


def writer_for(format_name: str) -> tuple[Writer, str]:
    """Return ``(write, suffix)`` for a format name such as ``"pomdp"``.

    Examples
    --------
    >>> writer_for("POMDP")[1]
    '.pomdp'
    >>> writer_for("pomdq")
    Traceback (most recent call last):
    ...
    compiler.errors.ModelFileError: error: unknown output format 'pomdq' (did you mean 'pomdp'?)
    """
    key = format_name.lower().lstrip(".")
    if key not in WRITERS:
        raise ModelFileError(
            f"unknown output format '{format_name}'", None, did_you_mean(key, WRITERS)
        )
    return WRITERS[key]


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
