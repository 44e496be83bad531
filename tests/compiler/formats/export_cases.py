"""Models the export tests share: small hand-made ones, the bundled scenarios and the classic
benchmarks under 5,000 states (loaded once per session)."""

from __future__ import annotations

import functools
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from compiler.errors import ValidationError
from compiler.io import load_model
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from tests.conftest import BENCHMARK_MODELS, PROJECT, shared_models

#: the acceptance criterion: every classic benchmark under this many states is exported
MAX_STATES = 5000


def tiger() -> Model:
    """The classic tiger, built directly (names with '-' that every format must mangle)."""
    states = FactoredSpace.flat(["tiger-left", "tiger-right"])
    actions = FactoredSpace.flat(["listen", "open-left", "open-right"], "action")
    observations = FactoredSpace.flat(["tiger-left", "tiger-right"], "observation")
    half = np.full((2, 2), 0.5)
    return Model(
        states,
        actions,
        observations,
        [np.eye(2), half, half],
        [np.array([[0.85, 0.15], [0.15, 0.85]]), half, half],
        np.array([[-1.0, -100.0, 10.0], [-1.0, 10.0, -100.0]]),
        b0=[0.5, 0.5],
        discount=0.95,
        name="tiger",
    )


def valve2() -> Model:
    """formats.md's valve2: factored (power x valve), repair works only with power off."""
    states = FactoredSpace(
        [Variable("power", ("off", "on"), observed=True), Variable("valve", ("ok", "leaking"))]
    )
    actions = FactoredSpace.flat(["inspect", "repair", "toggle"], "act")
    observations = FactoredSpace.flat(["dry", "wet"], "sensor")
    T = []
    for a in range(3):
        t = np.zeros((4, 4))
        for s in range(4):
            power, valve = divmod(s, 2)
            next_power = 1 - power if a == 2 else power
            if a == 1 and power == 0:
                valve_next = [1.0, 0.0]
            else:
                valve_next = [0.9, 0.1] if valve == 0 else [0.0, 1.0]
            for v in range(2):
                t[s, next_power * 2 + v] += valve_next[v]
        T.append(t)
    inspect = np.array([[0.9, 0.1], [0.2, 0.8]] * 2)
    O = [inspect, np.full((4, 2), 0.5), np.full((4, 2), 0.5)]
    R = np.array([[-1.0, -5.0, 0.0]] * 4)
    R[[1, 3]] -= 10.0
    labels = {"goal": np.array([False, False, True, False])}  # power on, valve ok
    return Model(
        states,
        actions,
        observations,
        T,
        O,
        R,
        [0.0, 0.0, 0.8, 0.2],
        0.95,
        labels=labels,
        name="valve2",
    )


def scenario_files() -> list[Path]:
    """The bundled scenarios (empty while none is committed)."""
    return sorted((PROJECT / "scenarios").glob("*.yaml"))


def _listed_states() -> dict[str, int]:
    text = (BENCHMARK_MODELS / "SOURCES.md").read_text()
    return {m[1]: int(m[2]) for m in re.finditer(r"^\| `([^`]+)` \| (\d+) \|", text, re.M)}


def benchmark_files(patterns: tuple[str, ...] = ("*.pomdp", "*.POMDP")) -> list[Path]:
    """Classic benchmarks under :data:`MAX_STATES` states (SOURCES.md sizes), Cassandra-format
    unless other ``patterns`` are given (``("*.pomdpx",)``)."""
    files = [p for pattern in patterns for p in shared_models(pattern)]
    if not files:
        return []
    sizes = _listed_states()
    return sorted(p for p in files if sizes.get(p.name, MAX_STATES) < MAX_STATES)


@functools.cache
def load(path: Path) -> Model:
    """A model file, loaded once per test session (reader quirk warnings silenced)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_model(path)


def exportable(model: Model) -> bool:
    """False for a model the exporters must refuse (an empty T or O row, e.g. mini-hall2)."""
    return all(np.all(np.diff(m.indptr) > 0) for m in model.T + model.O)


def refused(model: Model, write, path) -> bool:
    """True (after checking ``write`` refuses it) for a model no exporter may write."""
    if exportable(model):
        return False
    with pytest.raises(ValidationError, match="sums to 0, not 1"):
        write(model, path)
    return True


# -- fixed policies: Storm's induced DTMC and an independent numpy solve ------------------


def storm_policy_dtmc(pomdp, choose):
    """The DRN of the DTMC that picks, in each state, the action ``choose(state, observation)``
    among the choice labels of a Storm POMDP ``pomdp``."""
    matrix = pomdp.transition_matrix
    rewards = pomdp.reward_models["cost"].state_action_rewards
    lines = [
        "@type: DTMC",
        "@parameters",
        "",
        "@reward_models",
        "cost",
        "@nr_states",
        str(pomdp.nr_states),
        "@nr_choices",
        str(pomdp.nr_states),
        "@model",
    ]
    for state in range(pomdp.nr_states):
        first = matrix.get_row_group_start(state)
        labels = [
            pomdp.choice_labeling.get_labels_of_choice(row).pop()
            for row in range(first, matrix.get_row_group_end(state))
        ]
        row = first + labels.index(choose(state, pomdp.observations[state]))
        init = " init" if state in pomdp.initial_states else ""
        lines += [f"state {state} [{float(rewards[row])!r}]{init}", "\taction 0"]
        lines += [f"\t\t{e.column} : {float(e.value)!r}" for e in matrix.get_row(row)]
    return "\n".join(lines) + "\n"


def numpy_policy_cost(model: Model, policy: np.ndarray) -> float:
    """Discounted cost of acting ``policy[last observation]`` (``policy[-1]`` before any).

    Independent of the DRN writer: the chain is over (s, last observation) built from T, O.
    """
    n_s, n_o = model.num_states, model.num_observations
    size = n_s * (n_o + 1)  # last observation n_o = none yet
    chain, cost = np.zeros((size, size)), np.zeros(size)
    for s in range(n_s):
        for last in range(n_o + 1):
            a = policy[last]
            i = s * (n_o + 1) + last
            cost[i] = -model.R[s, a]
            joint = model.T[a][s].toarray().T * model.O[a].toarray()  # (s', o)
            chain[i, (np.arange(n_s)[:, None] * (n_o + 1) + np.arange(n_o)).ravel()] = joint.ravel()
    values = np.linalg.solve(np.eye(size) - model.discount * chain, cost)
    start = np.arange(n_s) * (n_o + 1) + n_o
    return float(model.discount * model.b0 @ values[start])  # the start step is free
