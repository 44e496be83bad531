import os
import subprocess
import sys

from tests.conftest import PROJECT


def run_into_closed_pipe(*args: str) -> subprocess.CompletedProcess:
    read_end, write_end = os.pipe()
    os.close(read_end)  # every write the command makes now fails with EPIPE
    try:
        return subprocess.run(
            [sys.executable, "-m", "compiler", *args],
            cwd=PROJECT,
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
        )
    finally:
        os.close(write_end)


def test_a_closed_pipe_ends_quietly():
    done = run_into_closed_pipe("ontology", "show", "Introduction0")
    assert done.returncode == 141
    assert "Traceback" not in done.stderr and "BrokenPipe" not in done.stderr


def test_unknown_command_is_a_usage_error():
    done = subprocess.run(
        [sys.executable, "-m", "compiler", "compil"], cwd=PROJECT, capture_output=True, text=True
    )
    assert done.returncode == 2 and "invalid choice" in done.stderr
