"""pomdpc_gym_hook and its .pth: the one-shot post-import finder on a throw-away package, the
guarded .pth line, registration into Gymnasium's registry, and the wheels setup.py builds
(regular, PEP 660 editable, sdist) carrying the .pth at their root."""

from __future__ import annotations

import base64
import hashlib
import importlib
import shutil
import subprocess
import sys
import tarfile
import warnings
import zipfile
from pathlib import Path

import pytest

import pomdpc_gym_hook
from pomdpc_gym_hook import DISABLE_VARIABLE, ENTRY_POINT, ENV_ID, register, run_after_import
from tests.conftest import PROJECT

HOOK_PTH = PROJECT / "pomdpc_gym_hook.pth"


@pytest.fixture
def fake_package(tmp_path, monkeypatch):
    """A package ``fakegym`` whose ``__init__`` imports its ``fakegym.registration``, as
    gymnasium does; removed from sys.modules and sys.meta_path afterwards."""
    root = tmp_path / "fakegym"
    root.mkdir()
    (root / "__init__.py").write_text("from fakegym import registration\n")
    (root / "registration.py").write_text(
        "registry = {}\ndef register(id, entry_point):\n    registry[id] = entry_point\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(sys, "meta_path", list(sys.meta_path))
    yield "fakegym.registration"
    for name in ("fakegym", "fakegym.registration"):
        sys.modules.pop(name, None)


def test_callback_runs_once_after_the_module_executed(fake_package):
    seen = []
    run_after_import(fake_package, lambda module: seen.append(dict(module.registry)))
    finders = list(sys.meta_path)
    import fakegym

    assert seen == [{}]  # called with the executed module (registry exists), exactly once
    module = fakegym.registration
    assert type(module.__loader__).__name__ == "SourceFileLoader"
    assert module.__spec__.loader is module.__loader__
    assert sys.meta_path == finders[1:]  # the one-shot finder is gone
    importlib.reload(module)
    assert seen == [{}]


def test_registration_into_the_fake_registry(fake_package):
    run_after_import(fake_package, register)
    import fakegym

    assert fakegym.registration.registry == {ENV_ID: ENTRY_POINT}


def test_a_failing_callback_warns_and_the_import_succeeds(fake_package):
    def broken(module):
        raise KeyError("boom")

    run_after_import(fake_package, broken)
    with pytest.warns(RuntimeWarning, match=r"broken\(\) after importing fakegym.registration"):
        import fakegym
    assert fakegym.registration.registry == {}


def test_a_missing_module_fails_as_usual_and_leaves_meta_path(fake_package, monkeypatch):
    before = list(sys.meta_path)
    run_after_import("fakegym.nonexistent", pytest.fail)
    with pytest.raises(ModuleNotFoundError, match="fakegym.nonexistent"):
        importlib.import_module("fakegym.nonexistent")
    assert sys.meta_path == before


def test_a_repeated_request_adds_no_second_finder(fake_package):
    seen = []
    for _ in range(2):  # site runs a venv's .pth lines twice (CPython 3.11-3.13)
        run_after_import(fake_package, seen.append)
    assert sum(isinstance(f, pomdpc_gym_hook._RunAfterImport) for f in sys.meta_path) == 1
    import fakegym

    assert seen == [fakegym.registration]


def test_other_imports_pass_through(fake_package):
    run_after_import("fakegym.never", pytest.fail)
    import fakegym

    assert fakegym.registration.registry == {}
    assert isinstance(sys.meta_path[0], pomdpc_gym_hook._RunAfterImport)


def test_install_respects_the_switch(monkeypatch):
    monkeypatch.setattr(sys, "meta_path", list(sys.meta_path))
    calls = []
    monkeypatch.setattr(pomdpc_gym_hook, "run_after_import", lambda *args: calls.append(args))
    monkeypatch.setenv(DISABLE_VARIABLE, "1")
    pomdpc_gym_hook.install()
    assert calls == []
    monkeypatch.setenv(DISABLE_VARIABLE, "")
    pomdpc_gym_hook.install()
    assert calls == [(pomdpc_gym_hook.REGISTRY_MODULE, register)]


def test_register_into_gymnasium_is_idempotent_and_quiet():
    gymnasium = pytest.importorskip("gymnasium")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # gymnasium warns when an id is overridden
        register()
        register(importlib.import_module("gymnasium.envs.registration"))
    assert gymnasium.spec(ENV_ID).entry_point == ENTRY_POINT


def pth_code() -> str:
    """The line of the .pth that site executes (it runs only lines starting with 'import')."""
    lines = [line for line in HOOK_PTH.read_text().splitlines() if line.strip()]
    assert all(line.startswith(("#", "import ")) for line in lines)
    (code,) = [line for line in lines if line.startswith("import ")]
    return code


def test_pth_line_installs_the_hook(monkeypatch):
    calls = []
    monkeypatch.setattr(pomdpc_gym_hook, "install", lambda: calls.append("install"))
    exec(pth_code(), {})
    assert calls == ["install"]


def test_pth_line_is_silent_when_the_hook_cannot_be_imported(monkeypatch):
    monkeypatch.setitem(sys.modules, "pomdpc_gym_hook", None)  # makes the import fail
    exec(pth_code(), {})


def record_hash(content: bytes) -> str:
    return (
        "sha256=" + base64.urlsafe_b64encode(hashlib.sha256(content).digest()).rstrip(b"=").decode()
    )


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """Wheel, editable wheel and sdist of a copy of the project's build files, built by
    setuptools' PEP 517 backend in this environment (no network, no build isolation)."""
    pytest.importorskip("setuptools")
    source = tmp_path_factory.mktemp("project")
    for name in ("pyproject.toml", "setup.py", "README.md", HOOK_PTH.name, "pomdpc_gym_hook.py"):
        shutil.copy(PROJECT / name, source / name)
    (source / "compiler").mkdir()
    (source / "compiler" / "__init__.py").write_text("")
    # One process per PEP 517 hook, as build frontends call them (setuptools keeps state
    # between hooks called in one process).
    code = (
        "import sys; from setuptools import build_meta as b; print(getattr(b, sys.argv[1])('dist'))"
    )
    built = {}
    for kind, hook in (
        ("wheel", "build_wheel"),
        ("editable", "build_editable"),
        ("sdist", "build_sdist"),
    ):
        result = subprocess.run(
            [sys.executable, "-c", code, hook], cwd=source, capture_output=True, text=True
        )
        if result.returncode and "invalid command 'bdist_wheel'" in result.stderr:
            pytest.skip("setuptools < 70.1 without the wheel package cannot build wheels")
        assert result.returncode == 0, result.stderr[-3000:]
        built[kind] = source / "dist" / result.stdout.splitlines()[-1]
    return built


@pytest.mark.parametrize("kind", ["wheel", "editable"])
def test_wheels_install_the_pth_into_site_packages(built, kind):
    with zipfile.ZipFile(built[kind]) as wheel:
        assert wheel.read(HOOK_PTH.name) == HOOK_PTH.read_bytes()  # at the root: site-packages
        (record,) = [n for n in wheel.namelist() if n.endswith(".dist-info/RECORD")]
        rows = [line.split(",") for line in wheel.read(record).decode().splitlines()]
        listed = {path: (digest, size) for path, digest, size in rows}
        content = HOOK_PTH.read_bytes()
        assert listed[HOOK_PTH.name] == (record_hash(content), str(len(content)))
        for path, (digest, _) in listed.items():  # the rewritten archive is intact
            if digest:
                assert record_hash(wheel.read(path)) == digest, path
        entry_points = next(n for n in wheel.namelist() if n.endswith("entry_points.txt"))
        assert "pomdpc = pomdpc_gym_hook:register" in wheel.read(entry_points).decode()
        if kind == "wheel":
            assert "pomdpc_gym_hook.py" in wheel.namelist()


def test_sdist_carries_the_pth(built):
    with tarfile.open(built["sdist"]) as sdist:
        names = {Path(n).name for n in sdist.getnames()}
    assert {HOOK_PTH.name, "pomdpc_gym_hook.py", "setup.py"} <= names
