"""compiler.gym: any Model as a Gymnasium env, registered as pomdpc/Model-v0, sampling T, O
and R as the model says (chi-square), passing gymnasium's own checker."""

from __future__ import annotations

import subprocess
import sys
import warnings
from collections import Counter
from importlib import metadata

import numpy as np
import pytest
from scipy import stats

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.envs.registration import namespace  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402

from compiler.gym import ENV_ID, PomdpEnv, register_envs  # noqa: E402
from compiler.model import Model  # noqa: E402
from compiler.space import FactoredSpace  # noqa: E402
from tests.compiler.export.export_cases import scenario_files, tiger, valve2  # noqa: E402
from tests.conftest import BENCHMARK_MODELS, PROJECT, needs_shared  # noqa: E402

MODULE_ID = f"compiler.gym:{ENV_ID}"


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


def test_entry_point_registers_the_plain_id(tiger_npz):
    """The gymnasium.envs entry point (loaded by Gymnasium 0.26-0.29 on import) registers
    pomdpc/Model-v0 under its namespace; here it is loaded the way those versions do."""
    (entry,) = [e for e in metadata.entry_points(group="gymnasium.envs") if e.name == "pomdpc"]
    assert entry.value == "compiler.gym:register_envs"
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
