"""Smoke test of benchmarks/ltl.py, run as the script it is: the table prints, sizes hold.

No time is asserted; the sizes of the thesis formulas are (the issue's bound: Spot's count,
plus one for a rejecting sink).
"""

from __future__ import annotations

import subprocess
import sys

from tests.conftest import PROJECT

SCRIPT = PROJECT / "benchmarks" / "ltl.py"


def test_the_table_has_every_pattern_and_the_thesis_sizes() -> None:
    done = subprocess.run(
        [sys.executable, str(SCRIPT), "--repeat", "1"],
        cwd=PROJECT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    rows = [line.split("|") for line in done.stdout.splitlines() if line.startswith("| ")]
    patterns = {row[1].strip().split(",")[0] for row in rows[1:]}
    assert {"absence", "existence", "universality", "precedence", "response"} <= patterns
    sizes = {row[2].strip(" `"): int(row[5]) for row in rows[1:] if "thesis" in row[1]}
    assert sizes["G F a & G F b & G !c"] <= 5 + 1
    assert sizes["F G b & G !c"] <= 3 + 1 and sizes["F b & G !c"] <= 3 + 1
