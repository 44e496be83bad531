"""Signals: Ctrl-C at any moment is one line and exit 130, SIGTERM exit 143, and a killed
compile leaves no temporary file behind."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from compiler.cli import interrupts, main
from tests.conftest import PROJECT

WAITER = PROJECT / "scenarios" / "waiter.yaml"
EVERY_FORMAT = "npz,pomdp,pomdpx,rddl,pddl,drn"
#: What the console script ``pomdpc = compiler.cli:main`` runs (pip's wrapper, spelled out: the
#: installed script may belong to another checkout).
CONSOLE_SCRIPT = "import sys; from compiler.cli import main; sys.exit(main())"


def start(*argv: str, script: str | None = None) -> subprocess.Popen[str]:
    command = ["-c", script] if script else ["-m", "compiler"]
    return subprocess.Popen(
        [sys.executable, *command, *argv],
        cwd=PROJECT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def bare_interpreter_start() -> float:
    """Seconds a bare interpreter takes here to start (``site`` and its ``.pth`` files included).

    A signal before the first line of the project runs is Python's own business: the tests
    signal after this much, while ``main`` imports numpy and the compiler.
    """
    began = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], cwd=PROJECT, check=True)
    return time.perf_counter() - began


@pytest.mark.parametrize("script", [None, CONSOLE_SCRIPT], ids=["python -m compiler", "script"])
@pytest.mark.parametrize("delay", [0.05, 0.15, 0.3])
def test_ctrl_c_while_importing_is_one_line_and_exit_130(script, delay):
    started = bare_interpreter_start()
    process = start("info", str(WAITER), script=script)
    time.sleep(1.5 * started + delay)
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=60)
    if process.returncode == 0:  # pragma: no cover - finished before the signal
        pytest.skip("the command finished before the signal")
    assert "Traceback" not in err
    assert process.returncode == 130, err
    assert err == "pomdpc: interrupted\n"


def test_sigterm_is_one_line_and_exit_143():
    process = start("info", str(WAITER))
    time.sleep(0.3)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    if process.returncode == 0:  # pragma: no cover
        pytest.skip("the command finished before the signal")
    assert process.returncode == 143, err
    assert err == "pomdpc: terminated\n"


def _wait_for_temporary(folder: Path, process: subprocess.Popen[str]) -> bool:
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and process.poll() is None:
        if any(p.name.endswith(".tmp") for p in folder.glob(".*")):
            return True
        time.sleep(0.001)
    return False


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT])
def test_a_compile_killed_mid_write_leaves_no_temporary(tmp_path, signum):
    out = tmp_path / "out"
    process = start("compile", str(WAITER), "-o", str(out), "--format", EVERY_FORMAT)
    if not _wait_for_temporary(out, process):  # pragma: no cover
        process.kill()
        pytest.skip("no temporary file seen before the compile ended")
    process.send_signal(signum)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 128 + signum, err
    assert "Traceback" not in err
    assert [p.name for p in out.iterdir() if p.name.endswith(".tmp")] == []


SLOW_WRITE = """
import sys, time
from compiler.atomic import atomic_text
from compiler.cli import interrupts, main
interrupts.install()
try:
    with atomic_text(sys.argv[1]) as handle:
        handle.write("half a model")
        print("writing", flush=True)
        time.sleep(60)
except interrupts.Terminated:
    sys.exit(143)
"""


def test_sigterm_during_a_slow_write_removes_its_temporary(tmp_path):
    target = tmp_path / "model.pomdp"
    process = start(str(target), script=SLOW_WRITE)
    assert process.stdout.readline() == "writing\n"
    assert [p.name for p in tmp_path.iterdir()][0].startswith(".model.pomdp.")
    process.send_signal(signal.SIGTERM)
    process.communicate(timeout=60)
    assert process.returncode == 143
    assert list(tmp_path.iterdir()) == []


def test_install_and_restore_give_back_the_previous_handlers():
    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    previous = interrupts.install()
    assert signal.getsignal(signal.SIGTERM) is not before[1]
    interrupts.restore(previous)
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before


def test_main_in_process_restores_the_handlers(capsys):
    before = signal.getsignal(signal.SIGINT)
    assert main(["info", "no/such/model.pomdp"]) == 2
    assert signal.getsignal(signal.SIGINT) is before


def test_an_interrupt_an_extension_turned_into_its_own_error_is_still_the_interrupt():
    # numpy's C import, interrupted by Ctrl-C, raises an ImportError with no trace of the
    # KeyboardInterrupt: the CLI must still say "interrupted", not print the ImportError
    previous = interrupts.install()
    try:
        assert interrupts.interruption(ImportError("unrelated")) is None
        with pytest.raises(KeyboardInterrupt):
            signal.getsignal(signal.SIGINT)(signal.SIGINT, None)
        replaced = ImportError('PyCapsule_Import could not import module "datetime"')
        assert isinstance(interrupts.interruption(replaced), KeyboardInterrupt)
    finally:
        interrupts.restore(previous)
    # a new command starts with no interrupt received
    previous = interrupts.install()
    interrupts.restore(previous)
    assert interrupts.interruption(ImportError("unrelated")) is None
