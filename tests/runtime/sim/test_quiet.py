"""runtime.sim.quiet: what pybullet's C code prints on descriptor 1 (the Husky's URDF warnings)
stays out of standard output inside quiet(), and standard output works again after it; the
scene builds without printing anything."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("pybullet")

PROJECT = Path(__file__).resolve().parents[3]

LOAD_HUSKY = """
import pybullet as p, pybullet_data
c = p.connect(p.DIRECT)
p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=c)
p.loadURDF("husky/husky.urdf", physicsClientId=c)
"""


def run_python(code: str) -> str:
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=PROJECT, capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_pybullet_warnings_reach_stdout_without_quiet():
    # the control: this load does print on descriptor 1
    assert "b3Warning" in run_python(LOAD_HUSKY + "print('{}')")


def test_quiet_keeps_stdout_clean_and_restores_it():
    code = (
        "from runtime.sim.quiet import quiet\nprint('before')\nwith quiet():\n"
        + "".join(f"    {line}\n" for line in LOAD_HUSKY.strip().splitlines())
        + "    print('inside')\nprint('{\"status\": \"done\"}')\n"
    )
    assert run_python(code) == 'before\n{"status": "done"}\n'


def test_building_the_default_scene_prints_nothing():
    code = (
        "from runtime.sim.scene import Scene\nfrom runtime.world import load_world\n"
        "Scene(load_world('scenarios/worlds/rocks.yaml')).close()\n"
    )
    assert run_python(code) == ""
