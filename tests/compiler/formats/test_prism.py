"""PRISM export: Storm's PRISM front end builds the POMDP, ``make_canonic`` passes, the
reachable product is the DRN's, and a fixed policy's discounted cost equals numpy's."""

from __future__ import annotations

import json

import numpy as np
import pytest

from compiler.formats import drn, prism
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

#: Storm's explicit builder evaluates every command's guard in every reachable state, so a
#: flat program costs about (|S| |A| commands) x (product states); above this the build
#: takes many seconds (Hallway2: 0.7 M, 20 s; RockSample 5x7: 2.5 min, on a busy machine)
#: and the DRN route (test_drn.py) covers the model
BUILD_WORK_LIMIT = 200_000


def build(model: Model, tmp_path):
    path = tmp_path / f"{model.name}.prism"
    prism.write(model, path)
    program = stormpy.parse_prism_program(str(path))
    options = stormpy.BuilderOptions()
    options.set_build_choice_labels()
    options.set_build_all_reward_models()
    options.set_build_state_valuations()
    options.set_build_all_labels()
    built = stormpy.build_model(program, options=options)
    assert built.is_partially_observable
    storm_pomdp.make_canonic(built)
    return built


def build_work(model: Model) -> int:
    return model.num_states * model.num_actions * drn.product_layout(model).num_states


SMALL = [
    p
    for p in scenario_files() + benchmark_files()
    if not exportable(load(p)) or build_work(load(p)) <= BUILD_WORK_LIMIT
]


@pytest.mark.parametrize("model", [tiger(), valve2()], ids=["tiger", "valve2"])
def test_same_product_as_the_drn_and_same_policy_value(model, tmp_path):
    built = build(model, tmp_path)
    layout = drn.product_layout(model)  # every DRN state is reachable in these two
    assert (built.nr_states, built.nr_choices) == (layout.num_states, layout.num_choices)
    assert built.nr_observations == layout.num_observations
    rng = np.random.default_rng(11)
    policy = rng.integers(model.num_actions, size=model.num_observations + 1)
    actions = prism.PRISM_NAMES.unique(model.actions.names())
    n_o = model.num_observations

    def choose(state, observation):  # Storm numbers observations itself: read o back
        o = valuation(built, state)["o"]
        if o == n_o + 1:
            return prism.START_ACTION
        return actions[policy[-1] if o == n_o else policy[o]]

    path = tmp_path / "policy.drn"
    path.write_text(storm_policy_dtmc(built, choose))
    dtmc = stormpy.build_model_from_drn(str(path))
    prop = stormpy.parse_properties(f'R{{"cost"}}=? [Cdiscount={model.discount!r}]')[0]
    value = stormpy.model_checking(dtmc, prop, only_initial_states=False)
    initial = next(iter(built.initial_states))
    assert value.get_value(initial) == pytest.approx(
        numpy_policy_cost(model, policy), rel=1e-5, abs=1e-6
    )


def valuation(built, state: int) -> dict:
    """The PRISM variables of one built state, e.g. ``{"s": 2, "o": 0, "started": True}``."""
    return json.loads(str(built.state_valuations.to_json(state)))


@pytest.mark.parametrize("path", SMALL, ids=[p.name for p in SMALL])
def test_scenarios_and_benchmarks_build_in_storm(path, tmp_path):
    model = load(path)
    if refused(model, prism.write, tmp_path / "refused.prism"):
        return
    built = build(model, tmp_path)
    layout = drn.product_layout(model)
    assert built.nr_states <= layout.num_states  # Storm keeps the reachable part
    assert built.nr_observations <= layout.num_observations


def test_labels_become_prism_labels(tmp_path):
    model = valve2()
    assert 'label "goal" = started & (s=2);' in prism.to_prism(model)
    built = build(model, tmp_path)
    goal = set(built.labeling.get_states("goal"))
    assert goal == {i for i in range(built.nr_states) if valuation(built, i)["s"] == 2} - set(
        built.initial_states
    )
