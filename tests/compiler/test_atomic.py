"""Atomic writes: temporaries name their writer, are registered while they exist, and the
next write of the same target sweeps those of dead writers (never a live writer's)."""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from compiler import atomic
from compiler.atomic import atomic_path, atomic_text, remove_temporaries, sweep_stale

#: Above Linux's largest pid_max (2**22): no process has it.
DEAD_PID = 2**22 + 7


def temporaries(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def test_the_temporary_names_this_process_and_is_registered_while_it_exists(tmp_path):
    target = tmp_path / "model.pomdp"
    with atomic_text(target) as handle:
        (name,) = temporaries(tmp_path)
        assert name.startswith(f".model.pomdp.{os.getpid()}.")
        assert str(tmp_path / name) in atomic.LIVE_TEMPORARIES
        handle.write("discount: 0.95\n")
    assert temporaries(tmp_path) == []
    assert not atomic.LIVE_TEMPORARIES
    assert target.read_text() == "discount: 0.95\n"


def test_a_failed_write_leaves_nothing(tmp_path):
    with pytest.raises(RuntimeError), atomic_text(tmp_path / "m.pomdp") as handle:
        handle.write("half")
        raise RuntimeError("the writer failed")
    assert list(tmp_path.iterdir()) == []
    assert not atomic.LIVE_TEMPORARIES


def test_remove_temporaries_removes_the_writes_under_way(tmp_path):
    with pytest.raises(FileNotFoundError), atomic_path(tmp_path / "m.npz") as tmp:
        open(tmp, "w").write("half")  # noqa: SIM115
        assert remove_temporaries() == [tmp]  # what a signal handler does
    assert list(tmp_path.iterdir()) == []


def test_a_stale_temporary_is_swept_by_the_next_write(tmp_path):
    target = tmp_path / "waiter.pomdp"
    stale = atomic.temporary_name(target, pid=DEAD_PID)
    stale.write_bytes(b"x" * 1000)
    other_target = atomic.temporary_name(tmp_path / "other.pomdp", pid=DEAD_PID)
    other_target.write_text("not ours to sweep")
    with atomic_text(target) as handle:
        handle.write("ok\n")
    assert not stale.exists()
    assert other_target.exists()  # only the temporaries of the same output
    assert target.read_text() == "ok\n"


def test_a_live_writers_temporary_is_kept(tmp_path):
    target = tmp_path / "model.npz"
    writer = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        live = atomic.temporary_name(target, pid=writer.pid)
        live.write_text("being written")
        assert sweep_stale(target) == []
        assert live.exists()
    finally:
        writer.kill()
        writer.wait()
    assert sweep_stale(target) == [live]  # its writer is gone now


def test_a_recycled_own_pid_is_swept_but_not_a_write_under_way(tmp_path):
    target = tmp_path / "model.npz"
    leftover = atomic.temporary_name(target)  # this pid, but nobody writes it
    leftover.write_text("from a killed process that had our pid")
    with atomic_path(target) as tmp:
        assert not leftover.exists()
        assert sweep_stale(target) == []  # the write under way is kept
        open(tmp, "w").write("new")  # noqa: SIM115
    assert target.read_text() == "new"


def test_a_pidless_temporary_of_earlier_versions_is_swept_when_older_than_the_process(tmp_path):
    target = tmp_path / "model.pomdp"
    old = tmp_path / ".model.pomdp.k3j_9x2a.tmp"  # tempfile.mkstemp's name
    old.write_text("half")
    before = atomic.PROCESS_STARTED - 10
    os.utime(old, (before, before))
    fresh = tmp_path / ".model.pomdp.a8b7c6d5.tmp"
    fresh.write_text("maybe another process writes it now")
    assert fresh.stat().st_mtime > atomic.PROCESS_STARTED or time.time() < atomic.PROCESS_STARTED
    assert sweep_stale(target) == [old]
    assert fresh.exists()
