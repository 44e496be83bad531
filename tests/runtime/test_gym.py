"""runtime.gym: any Model as a Gymnasium env, registered by Gymnasium 1.x's convention (module
prefix or register_envs, nothing at interpreter start), truncated at the model's horizon,
sampling T, O and R as the model says (chi-square), passing gymnasium's own checker."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import runtime.gym  # noqa: E402
from compiler.ir import examples  # noqa: E402
from compiler.ir.model import Model  # noqa: E402
from compiler.ir.space import FactoredSpace  # noqa: E402
from runtime.gym import ENTRY_POINT, ENV_ID, PomdpEnv, make_env  # noqa: E402
from solver.simulation import default_horizon  # noqa: E402
from tests.compiler.formats.export_cases import scenario_files, tiger, valve2  # noqa: E402
from tests.conftest import BENCHMARK_MODELS, PROJECT, needs_shared  # noqa: E402

MODULE_ID = f"runtime.gym:{ENV_ID}"
#: the top-level packages of pomdpc (and the removed start-up hook)
OUR_PACKAGES = ("compiler", "solver", "runtime", "ontology", "building_blocks", "pomdpc_gym_hook")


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


def run_fresh(code: str, cwd: Path) -> subprocess.CompletedProcess:
    """``code`` in a new interpreter of this environment."""
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True)


MODULE_ID_SCRIPT = """
import json, sys, warnings
import gymnasium as gym
from gymnasium.utils.env_checker import check_env
env = gym.make({env_id!r}, model={model!r})
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    check_env(env)
    check_env(env.unwrapped)
observation, info = env.reset(seed=0)
steps = [(int(observation), None, info)]
for action in (0, 0, 1):  # listen, listen, open-left
    observation, reward, terminated, truncated, info = env.step(action)
    steps.append((int(observation), reward, info))
print(json.dumps({{"steps": steps, "warnings": [str(w.message) for w in caught],
                  "max_episode_steps": env.spec.max_episode_steps}}))
"""


@pytest.mark.parametrize("cwd", ["project", "elsewhere"])
def test_module_prefixed_id_in_a_fresh_interpreter(tiger_npz, tmp_path, cwd):
    """A fresh interpreter that imports only gymnasium makes the env through the module prefix
    (in the checkout and, through the installed package, outside it): check_env passes, reset
    and step work and info carries the true state (tiger: listening keeps the state and costs
    1; opening a door pays -100 or +10 by where the tiger is)."""
    script = MODULE_ID_SCRIPT.format(env_id=MODULE_ID, model=str(tiger_npz))
    result = run_fresh(script, PROJECT if cwd == "project" else tmp_path)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    # check_env of the made env only advises checking the unwrapped one; no other warning
    assert [w for w in report["warnings"] if "different from the unwrapped" not in w] == []
    assert report["max_episode_steps"] == default_horizon(tiger())
    (start, _, first), (o1, r1, after1), (o2, r2, after2), (_, r3, after3) = report["steps"]
    model = tiger()
    assert start == model.num_observations  # the "no observation yet" index
    assert first["state_name"] == model.states.name(first["state"])
    assert after1["state"] == after2["state"] == first["state"] and r1 == r2 == -1.0
    assert {o1, o2} <= {0, 1}
    assert r3 == model.R[first["state"], 1]
    assert after3["state_name"] == model.states.name(after3["state"])


def test_register_envs_then_the_plain_id(tiger_npz, tmp_path):
    """``import runtime.gym; gym.register_envs(runtime.gym)``: importing registers the id."""
    code = (
        "import gymnasium as gym\n"
        "import runtime.gym\n"
        "gym.register_envs(runtime.gym)\n"
        f"env = gym.make({ENV_ID!r}, model={str(tiger_npz)!r})\n"
        f"print(type(env.unwrapped).__name__, gym.spec({ENV_ID!r}).entry_point)\n"
    )
    result = run_fresh(code, tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["PomdpEnv", ENTRY_POINT]
    gymnasium.register_envs(runtime.gym)
    assert gymnasium.spec(ENV_ID).entry_point == ENTRY_POINT == "runtime.gym:make_env"


def test_importing_gymnasium_alone_loads_nothing_of_pomdpc(tmp_path):
    """No start-up hook: interpreter start loads neither numpy nor any pomdpc module, and
    ``import gymnasium`` loads no pomdpc module, prints nothing and leaves the id unknown."""
    code = (
        "import sys\n"
        f"ours = {OUR_PACKAGES!r}\n"
        "at_start = sorted(m for m in sys.modules if m.split('.')[0] in (*ours, 'numpy'))\n"
        "import gymnasium\n"
        "after = sorted(m for m in sys.modules if m.split('.')[0] in ours)\n"
        f"print(at_start, after, {ENV_ID!r} in gymnasium.registry)\n"
    )
    for cwd in (PROJECT, tmp_path):
        result = run_fresh(code, cwd)
        assert result.returncode == 0, result.stderr
        assert (result.stdout, result.stderr) == ("[] [] False\n", "")


def episode_lengths(env, episodes: int = 3) -> list[tuple[int, bool, bool]]:
    """(steps, terminated, truncated) of ``episodes`` runs that always listen."""
    lengths = []
    for episode in range(episodes):
        env.reset(seed=episode)
        steps, terminated, truncated = 0, False, False
        while not (terminated or truncated):
            _, _, terminated, truncated, _ = env.step(0)
            steps += 1
        lengths.append((steps, terminated, truncated))
    return lengths


def test_episodes_truncate_at_the_models_horizon(tiger_npz):
    """Listening never ends a tiger episode: TimeLimit truncates it at the horizon simulate
    uses for the model's discount, computed from the model given to make."""
    horizon = default_horizon(tiger())
    env = gymnasium.make(MODULE_ID, model=str(tiger_npz))
    assert env.spec.max_episode_steps == horizon == 283
    assert episode_lengths(env) == [(horizon, False, True)] * 3
    faster = examples.tiger(discount=0.5)
    shorter = gymnasium.make(ENV_ID, model=faster)
    assert shorter.spec.max_episode_steps == default_horizon(faster) < horizon
    assert episode_lengths(shorter, 1) == [(default_horizon(faster), False, True)]


def test_max_episode_steps_and_horizon_override_the_models_horizon(tiger_npz):
    env = gymnasium.make(MODULE_ID, model=str(tiger_npz), max_episode_steps=7)
    assert env.spec.max_episode_steps == 7
    assert episode_lengths(env) == [(7, False, True)] * 3
    longer = gymnasium.make(MODULE_ID, model=str(tiger_npz), horizon=400)
    assert longer.spec.max_episode_steps == 400
    assert episode_lengths(longer, 1) == [(400, False, True)]
    # make's max_episode_steps is an outer TimeLimit: past the horizon, the inner one ends first
    capped = gymnasium.make(MODULE_ID, model=str(tiger_npz), max_episode_steps=400)
    assert episode_lengths(capped, 1) == [(default_horizon(tiger()), False, True)]
    unlimited = gymnasium.make(MODULE_ID, model=str(tiger_npz), horizon=-1)
    assert unlimited.spec.max_episode_steps is None
    assert isinstance(make_env(tiger(), horizon=-1), PomdpEnv)


def test_the_made_env_spec_round_trips(tiger_npz):
    """env.spec names the entry point and the model file, serialises, and remakes the env."""
    env = gymnasium.make(MODULE_ID, model=str(tiger_npz))
    spec = gymnasium.envs.registration.EnvSpec.from_json(env.spec.to_json())
    assert (spec.id, spec.entry_point, spec.kwargs) == (
        ENV_ID,
        ENTRY_POINT,
        {"model": str(tiger_npz)},
    )
    again = gymnasium.make(spec)
    assert again.spec.max_episode_steps == default_horizon(tiger())
    assert episode_lengths(again, 1) == [(default_horizon(tiger()), False, True)]


def test_an_undiscounted_model_runs_untruncated_unless_asked():
    undiscounted = examples.tiger(discount=1.0)
    assert isinstance(make_env(undiscounted), PomdpEnv)
    env = gymnasium.make(ENV_ID, model=undiscounted, max_episode_steps=4)
    assert env.spec.max_episode_steps == 4
    assert episode_lengths(env, 1) == [(4, False, True)]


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
