"""What ``pomdpc --help`` and ``pomdpc info`` load: never the solvers' numba, pybullet or owlready2.

Each command runs through :func:`compiler.cli.main` in a fresh interpreter, which then reports
its ``sys.modules``.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from compiler.io import save_model
from compiler.ir.examples import random_model, tiger
from tests.conftest import PROJECT

#: Third-party packages no quick command may load: numba (the solver kernels), pybullet (the
#: simulated robot), owlready2 (the ontology's OWL file).
HEAVY_PACKAGES = ("numba", "pybullet", "owlready2")
#: ``--help`` registers every command and runs none: it needs none of these.
NOT_FOR_HELP = (
    *HEAVY_PACKAGES,
    "solver",
    "ontology",
    "compiler.scenario",
    "compiler.upper",
    "compiler.lower",
    "compiler.pipeline",
    "compiler.formats",
    "compiler.io",
    "matplotlib",
)

RUN_AND_LIST_MODULES = """
import contextlib, io, json, sys
from compiler.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    try:
        code = main(sys.argv[1:])
    except SystemExit as exit:  # --help
        code = exit.code
print(json.dumps({"code": code, "modules": sorted(sys.modules)}))
"""


def loaded_by(*argv: str) -> list[str]:
    """The modules a fresh interpreter holds after ``pomdpc ARGV`` (which must succeed)."""
    done = subprocess.run(
        [sys.executable, "-c", RUN_AND_LIST_MODULES, *argv],
        cwd=PROJECT,
        capture_output=True,
        text=True,
        check=True,
    )
    report = json.loads(done.stdout)
    assert report["code"] == 0, done.stderr
    return report["modules"]


def below(modules: list[str], parts: tuple[str, ...]) -> list[str]:
    return [m for m in modules if any(m == p or m.startswith(p + ".") for p in parts)]


@pytest.mark.parametrize("argv", [["--help"], ["solve", "--help"], ["ontology", "--help"]])
def test_help_loads_no_command(argv: list[str]) -> None:
    assert below(loaded_by(*argv), NOT_FOR_HELP) == []


@pytest.mark.parametrize("suffix", [".pomdp", ".npz"])
def test_info_loads_neither_numba_nor_pybullet_nor_owlready2(tmp_path: Path, suffix: str) -> None:
    model = tmp_path / f"tiger{suffix}"
    save_model(tiger(), model)
    modules = loaded_by("info", str(model))
    assert below(modules, HEAVY_PACKAGES) == []
    assert below(modules, ("solver",)) == []  # info solves nothing


def test_a_solve_shorter_than_the_kernel_switch_never_loads_numba(tmp_path: Path) -> None:
    # 30 states: above solver.kernels.jit.COMPILED_FROM, so the kernels would be loaded after
    # solver.search.engine.KERNEL_SWITCH_CPU_SECONDS of search, or SLOW_NUMPY_PROBE_SECONDS
    # (0.2 s) where numpy runs slowly, as on this dense model; this one stops before
    model = tmp_path / "random30.pomdp"
    save_model(random_model(30, 3, 3, seed=1, discount=0.95), model)
    modules = loaded_by("solve", str(model), "--timeout", "0.15", "--quiet")
    assert below(modules, HEAVY_PACKAGES) == []
