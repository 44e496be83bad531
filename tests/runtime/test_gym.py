"""runtime.gym: any Model as a Gymnasium env, registered as pomdpc/Model-v0, sampling T, O
and R as the model says (chi-square), passing gymnasium's own checker."""

from __future__ import annotations

import json
import os
import site
import subprocess
import sys
import warnings
from collections import Counter
from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.envs.registration import namespace  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

from compiler.ir.model import Model  # noqa: E402
from compiler.ir.space import FactoredSpace  # noqa: E402
from pomdpc_gym_hook import DISABLE_VARIABLE  # noqa: E402
from runtime.gym import ENV_ID, PomdpEnv, register_envs  # noqa: E402
from tests.compiler.formats.export_cases import scenario_files, tiger, valve2  # noqa: E402
from tests.conftest import BENCHMARK_MODELS, PROJECT, needs_shared  # noqa: E402

MODULE_ID = f"runtime.gym:{ENV_ID}"
HOOK_PTH = "pomdpc_gym_hook.pth"


@pytest.fixture
def tiger_npz(tmp_path):
    path = tmp_path / "tiger.npz"
    tiger().save(path)
    return path


def test_gymnasium_checker_passes_without_warnings(tiger_npz):
    for render_mode in (None, "ansi"):
        env = gymnasium.make(MODULE_ID, model=str(tiger_npz), render_mode=render_mode)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env.unwrapped)


def test_spaces_reset_and_info():
    env = PomdpEnv(valve2())
    assert env.action_space == gymnasium.spaces.Discrete(3)
    assert env.observation_space == gymnasium.spaces.Discrete(3)  # dry, wet, none-yet
    observation, info = env.reset(seed=3)
    assert observation == env.no_observation == 2
    assert info["state"] in (2, 3) and info["state_name"] in ("on|ok", "on|leaking")


def test_make_after_importing_gymnasium_alone(tiger_npz):
    """A fresh interpreter that imports only gymnasium can make the env from a model file."""
    code = (
        "import gymnasium as gym\n"
        f"env = gym.make({MODULE_ID!r}, model={str(tiger_npz)!r})\n"
        "obs, info = env.reset(seed=0)\n"
        "print(env.action_space.n, env.observation_space.n, int(obs), info['state_name'] != '')\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=PROJECT, capture_output=True, text=True, check=True
    )
    assert result.stdout.split() == ["3", "3", "2", "True"]


def installed_hook() -> Path | None:
    """The pomdpc_gym_hook.pth that ``pip install [-e] .`` put in a site directory, if any."""
    directories = [*site.getsitepackages(), site.getusersitepackages()]
    return next((p for d in directories if (p := Path(d) / HOOK_PTH).is_file()), None)


def hook_missing_reason() -> str:
    try:
        metadata.distribution("pomdpc")
    except metadata.PackageNotFoundError:
        return f"pomdpc is not installed in {sys.prefix}, so no {HOOK_PTH} runs at start-up"
    return (
        f"pomdpc is installed in {sys.prefix} without {HOOK_PTH} (installed before the hook"
        " existed?); run pip install -e '.[test]' again"
    )


needs_installed_hook = pytest.mark.skipif(installed_hook() is None, reason=hook_missing_reason())

PLAIN_ID_SCRIPT = """
import json, sys
numpy_at_start = "numpy" in sys.modules
import gymnasium as gym
env = gym.make({env_id!r}, model={model!r})
observation, info = env.reset(seed=0)
steps = [(int(observation), None, info)]
for action in (0, 0, 1):  # listen, listen, open-left
    observation, reward, terminated, truncated, info = env.step(action)
    steps.append((int(observation), reward, info))
print(json.dumps({{"steps": steps, "numpy_at_start": numpy_at_start}}))
"""


def run_fresh(code: str, cwd: Path, **environment: str) -> subprocess.CompletedProcess:
    """``code`` in a new interpreter of this environment, outside the project directory (so
    only what is installed can be imported) and with the hook switch as given."""
    env = {k: v for k, v in os.environ.items() if k != DISABLE_VARIABLE} | environment
    return subprocess.run(
        [sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True
    )


@needs_installed_hook
def test_plain_id_after_importing_gymnasium_alone(tiger_npz, tmp_path):
    """The start-up hook registers pomdpc/Model-v0 in a fresh interpreter that only imports
    gymnasium: reset and step work and info carries the true state (tiger: listening keeps
    the state and costs 1; opening a door pays -100 or +10 by where the tiger is)."""
    result = run_fresh(PLAIN_ID_SCRIPT.format(env_id=ENV_ID, model=str(tiger_npz)), tmp_path)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["numpy_at_start"] is False
    (start, _, first), (o1, r1, after1), (o2, r2, after2), (_, r3, after3) = report["steps"]
    model = tiger()
    assert start == model.num_observations  # the "no observation yet" index
    assert first["state_name"] == model.states.name(first["state"])
    assert after1["state"] == after2["state"] == first["state"] and r1 == r2 == -1.0
    assert {o1, o2} <= {0, 1}
    assert r3 == model.R[first["state"], 1]
    assert after3["state_name"] == model.states.name(after3["state"])


@needs_installed_hook
@pytest.mark.skipif(
    int(gymnasium.__version__.split(".")[0]) < 1,
    reason="Gymnasium < 1.0 also registers the id through the gymnasium.envs entry point",
)
def test_without_the_hook_gymnasium_1_does_not_know_the_plain_id(tiger_npz, tmp_path):
    """With the hook switched off, the same script fails: the plain id is there only
    because of the hook (Gymnasium 1.x no longer loads gymnasium.envs entry points)."""
    code = PLAIN_ID_SCRIPT.format(env_id=ENV_ID, model=str(tiger_npz))
    result = run_fresh(code, tmp_path, **{DISABLE_VARIABLE: "1"})
    assert result.returncode != 0
    assert "NamespaceNotFound" in result.stderr and "pomdpc" in result.stderr


@needs_installed_hook
def test_start_up_imports_only_the_hook(tmp_path):
    """Interpreter start imports the hook module and nothing heavy; importing gymnasium
    registers the id without importing the compiler."""
    code = (
        "import sys\n"
        "heavy = ('numpy', 'scipy', 'compiler', 'gymnasium', 'pomdpc_gym_hook')\n"
        "print(sorted(m for m in heavy if m in sys.modules))\n"
        "print(sum(type(f).__name__ == '_RunAfterImport' for f in sys.meta_path))\n"
        "import gymnasium\n"
        "print(gymnasium.spec('pomdpc/Model-v0').entry_point, 'compiler' in sys.modules)\n"
    )
    result = run_fresh(code, tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == [
        "['pomdpc_gym_hook']",
        "1",  # one pending finder, although site runs a venv's .pth lines twice
        "runtime.gym:PomdpEnv False",
    ]


def test_entry_point_registers_the_plain_id(tiger_npz):
    """The gymnasium.envs entry point (loaded by Gymnasium 0.26-0.29 on import) registers
    pomdpc/Model-v0 under its namespace; here it is loaded the way those versions do. It
    names the start-up hook, not runtime.gym: those versions call it while gymnasium is
    still half imported, when runtime.gym (a gymnasium.Env subclass) cannot load."""
    (entry,) = [e for e in metadata.entry_points(group="gymnasium.envs") if e.name == "pomdpc"]
    assert entry.value == "pomdpc_gym_hook:register"
    with namespace(entry.name):
        entry.load()()
    register_envs()  # idempotent
    env = gymnasium.make(ENV_ID, model=str(tiger_npz))
    assert isinstance(env.unwrapped, PomdpEnv)


@needs_shared
def test_any_readable_format_as_model():
    env = gymnasium.make(MODULE_ID, model=str(BENCHMARK_MODELS / "Tiger.pomdp"))
    assert env.unwrapped.model.num_states == 2
    check_env(env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize("path", scenario_files(), ids=[p.name for p in scenario_files()])
def test_bundled_scenarios_pass_the_checker(path):
    env = gymnasium.make(MODULE_ID, model=str(path))
    check_env(env.unwrapped, skip_render_check=True)


def test_step_before_reset_and_bad_actions_are_refused():
    env = PomdpEnv(tiger())
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="outside Discrete"):
        env.step(3)


def test_absorbing_zero_reward_state_terminates():
    states = FactoredSpace.flat(["running", "done"])
    model = Model(
        states,
        FactoredSpace.flat(["go"], "action"),
        FactoredSpace.flat(["beep"], "observation"),
        [np.array([[0.0, 1.0], [0.0, 1.0]])],
        [np.ones((2, 1))],
        np.array([[1.0], [0.0]]),
        [1.0, 0.0],
        0.9,
    )
    env = PomdpEnv(model, render_mode="ansi")
    env.reset(seed=0)
    _, reward, terminated, truncated, info = env.step(0)
    assert (reward, terminated, truncated, info["state_name"]) == (1.0, True, False, "done")
    assert env.render() == "model: state done (go -> beep)\n"


def transition_counts(env, actions, episodes):
    """Counts of (s, a, s', o) over ``episodes`` runs of the fixed ``actions`` sequence."""
    counts: Counter = Counter()
    for episode in range(episodes):
        _, info = env.reset(seed=episode)
        for a in actions:
            before = info["state"]
            observation, _, _, _, info = env.step(a)
            counts[before, a, info["state"], int(observation)] += 1
    return counts


def test_sampling_matches_the_model_chi_square():
    model = valve2()
    env = PomdpEnv(model)
    counts = transition_counts(env, [0, 2, 0, 1, 0, 2, 1, 0], episodes=400)
    for s, a in {(s, a) for s, a, _, _ in counts}:
        expected = (model.T[a][s].toarray().T * model.O[a].toarray()).ravel()
        observed = np.zeros_like(expected)
        for (s0, a0, s1, o), n in counts.items():
            if (s0, a0) == (s, a):
                observed[s1 * model.num_observations + o] = n
        support = expected > 0
        assert observed[~support].sum() == 0
        if support.sum() > 1:
            p = stats.chisquare(observed[support], expected[support] * observed.sum()).pvalue
            assert p > 1e-3, (s, a, observed, expected)
