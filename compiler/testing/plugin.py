"""The pomdpc pytest plugin: a session-scoped ``pomdpc_compile`` fixture.

Installed with pomdpc (entry point ``pytest11: pomdpc``), so any project's tests can write::

    def test_listening_is_reliable(pomdpc_compile):
        tiger = pomdpc_compile("scenarios/tiger.yaml")
        assert_entry(tiger, "O", "listen", "tiger-left", "obs-left", 0.85)

``pomdpc_compile(path)`` compiles a scenario ``.yaml`` (or loads a ``.pomdp`` / ``.npz``
model) the first time a path is asked for and returns the same :class:`~compiler.ir.model.Model`
for the rest of the session: treat it as read-only. A relative path is looked up from the
current directory, then from pytest's root directory. A scenario error fails the test that
asked for the model with the ``FILE:LINE:COL: error: ...`` message, not a traceback.

pytest loads this plugin in every session of the environment, so at start-up it imports only
the light :mod:`compiler` package (the IR and the errors); the readers and the pipeline
(:mod:`compiler.io`) are imported when a test first asks for a model.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import pytest

from compiler.errors import PomdpcError

if TYPE_CHECKING:  # pragma: no cover
    from compiler.ir.model import Model

Compile = Callable[[str | os.PathLike[str]], "Model"]


def resolve_model_path(path: str | os.PathLike[str], rootdir: Path) -> Path:
    """Where ``pomdpc_compile(path)`` reads from: absolute, else cwd, else ``rootdir``.

    Examples
    --------
    >>> resolve_model_path("/tmp/m.pomdp", Path("/project")).as_posix()
    '/tmp/m.pomdp'
    >>> resolve_model_path("no/such.yaml", Path("/project")).as_posix()
    '/project/no/such.yaml'
    """
    candidate = Path(path)
    if candidate.is_absolute() or candidate.exists():
        return candidate.resolve()
    return (rootdir / candidate).resolve()


@pytest.fixture(scope="session")
def pomdpc_compile(request: pytest.FixtureRequest) -> Compile:
    """Factory compiling (or loading) a model once per session: ``pomdpc_compile(path)``."""
    from compiler.io import load_model  # on first use: see the module docstring

    cache: dict[Path, Model] = {}
    rootdir = Path(request.config.rootpath)

    def compile_once(path: str | os.PathLike[str]) -> Model:
        resolved = resolve_model_path(path, rootdir)
        if resolved not in cache:
            try:
                cache[resolved] = load_model(resolved)
            except PomdpcError as err:
                problem = err.format()
            else:
                return cache[resolved]
            pytest.fail(problem, pytrace=False)  # outside the except: no chained traceback
        return cache[resolved]

    return compile_once
