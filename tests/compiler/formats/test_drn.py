"""Storm DRN export: stormpy builds the POMDP, ``make_canonic`` passes, the sizes match the
product layout, and a fixed policy's discounted cost computed by Storm equals numpy's."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.errors import ValidationError
from compiler.formats import drn
from compiler.ir.model import Model
from tests.compiler.formats.export_cases import (
    benchmark_files,
    exportable,
    load,
    numpy_policy_cost,
    refused,
    scenario_files,
    storm_policy_dtmc,
    tiger,
    valve2,
)

stormpy = pytest.importorskip("stormpy", reason="stormpy (Storm's Python API) is not installed")
storm_pomdp = pytest.importorskip("stormpy.pomdp")
storm_io = pytest.importorskip("stormpy.io")

#: the product grows with the (s', o) pairs times their successors; fourth.POMDP, the
#: largest benchmark under 5,000 states (6.8 M transitions, a 190 MB file), takes ~6 s to
#: write and build, so every benchmark under 5,000 states is in
TRANSITION_LIMIT = 10_000_000


def product_transitions(model: Model) -> int:
    """Transitions of the DRN: every (s, .) state repeats row s of each action."""
    layout = drn.product_layout(model)
    copies = np.bincount(layout.model_state()[1:], minlength=model.num_states)
    rows = [np.diff(drn.successors(model, layout, a).indptr) for a in range(model.num_actions)]
    return int(sum(r @ copies for r in rows))


MODEL_FILES = [
    p
    for p in scenario_files() + benchmark_files()
    if not exportable(load(p)) or product_transitions(load(p)) <= TRANSITION_LIMIT
]


def build_storm(path):
    options = storm_io.DirectEncodingParserOptions()
    options.build_choice_labeling = True
    return stormpy.build_model_from_drn(str(path), options=options)


def check_accepted(model: Model, tmp_path):
    path = tmp_path / f"{model.name}.drn"
    drn.write(model, path)
    pomdp = build_storm(path)
    layout = drn.product_layout(model)
    assert pomdp.is_partially_observable and pomdp.model_type.name == "POMDP"
    assert pomdp.nr_states == layout.num_states
    assert pomdp.nr_choices == layout.num_choices
    assert pomdp.nr_observations == layout.num_observations
    storm_pomdp.make_canonic(pomdp)
    return pomdp


def test_tiger_layout_and_names(tmp_path):
    pomdp = check_accepted(tiger(), tmp_path)
    assert (pomdp.nr_states, pomdp.nr_choices, pomdp.nr_observations) == (7, 19, 4)
    labels = {pomdp.choice_labeling.get_labels_of_choice(c).pop() for c in range(19)}
    assert labels == {"start", "listen", "open_left", "open_right"}
    assert list(pomdp.labeling.get_states("init")) == [0]


def test_model_labels_become_state_labels(tmp_path):
    model = valve2()
    pomdp = check_accepted(model, tmp_path)
    layout = drn.product_layout(model)
    goal_states = [
        i for i, s in enumerate(layout.model_state()) if s >= 0 and model.labels["goal"][s]
    ]
    assert list(pomdp.labeling.get_states("goal")) == goal_states


@pytest.mark.parametrize("path", MODEL_FILES, ids=[p.name for p in MODEL_FILES])
def test_every_scenario_and_benchmark_is_accepted_by_storm(path, tmp_path):
    model = load(path)
    if refused(model, drn.write, tmp_path / "refused.drn"):
        return
    check_accepted(model, tmp_path)


def test_malformed_model_is_refused_before_writing(tmp_path):
    model = tiger()
    model.T[0] = model.T[0] * 0.5
    with pytest.raises(
        ValidationError, match=r"the T row of action 'listen' from state 'tiger-left' sums to 0.5"
    ):
        drn.write(model, tmp_path / "bad.drn")
    assert not (tmp_path / "bad.drn").exists()


# -- value check: a fixed observation-based policy, Storm's DTMC vs a numpy solve -----------


@pytest.mark.parametrize("model", [tiger(), valve2()], ids=["tiger", "valve2"])
def test_discounted_cost_of_a_policy_matches_numpy(model, tmp_path):
    rng = np.random.default_rng(7)
    policy = rng.integers(model.num_actions, size=model.num_observations + 1)
    actions = drn.DRN_NAMES.unique(model.actions.names(), {drn.START_ACTION})
    pomdp = check_accepted(model, tmp_path)

    used = drn.product_layout(model).used_observations

    def choose(state, observation):
        if observation == 0:
            return drn.START_ACTION
        return actions[policy[-1] if observation == 1 else policy[used[observation - 2]]]

    path = tmp_path / "policy.drn"
    path.write_text(storm_policy_dtmc(pomdp, choose))
    dtmc = stormpy.build_model_from_drn(str(path))
    prop = stormpy.parse_properties(f'R{{"cost"}}=? [Cdiscount={model.discount!r}]')[0]
    result = stormpy.model_checking(dtmc, prop, only_initial_states=False)
    storm = result.get_value(0)  # DRN state 0 is init
    assert storm == pytest.approx(numpy_policy_cost(model, policy), rel=1e-5, abs=1e-6)
