"""Reward categories: R kept per category by the lower tier (and the scenario), summing to R."""

import numpy as np
import pytest

from compiler.errors import ScenarioError
from compiler.ir.model import sum_reward_parts
from compiler.ir.space import FactoredSpace
from compiler.lower.build import Op, apply_ops, compile_ops
from compiler.pipeline import compile_text

S = FactoredSpace.flat(["a", "b"])
A = FactoredSpace.flat(["go", "stay"], "action")


def parts(ops):
    result = apply_ops(S, ops, actions=A)
    return result, {c: p.tolist() for c, p in result.R_parts.items()}


def test_without_categories_there_are_no_parts():
    result = apply_ops(S, [Op("add", "R", params={"value": -1.0})], actions=A)
    assert result.R_parts is None


def test_add_writes_its_category_and_uncategorised_ops_go_to_other():
    result, found = parts(
        [
            Op("add", "R", params={"value": -1.0}),
            Op("add", "R", "go", "b", params={"value": 10.0, "category": "goal"}),
        ]
    )
    assert found == {"goal": [[0.0, 0.0], [10.0, 0.0]], "other": [[-1.0, -1.0], [-1.0, -1.0]]}
    assert result.R.tolist() == [[-1.0, -1.0], [9.0, -1.0]]


def test_set_makes_the_entries_wholly_its_category():
    _, found = parts(
        [
            Op("add", "R", params={"value": -1.0, "category": "cost"}),
            Op("set", "R", "go", "a", params={"value": 5.0, "category": "goal"}),
        ]
    )
    assert found == {
        "cost": [[0.0, -1.0], [-1.0, -1.0]],
        "goal": [[5.0, 0.0], [0.0, 0.0]],
        "other": [[0.0, 0.0], [0.0, 0.0]],
    }


def test_scale_and_interpolate_transform_every_part():
    result, found = parts(
        [
            Op("add", "R", "go", params={"value": 2.0, "category": "x"}),
            Op("add", "R", "go", params={"value": 4.0}),
            Op("scale", "R", "go", params={"factor": 0.5}),
            Op("interpolate", "R", "stay", params={"toward": "go", "weight": 0.5}),
        ]
    )
    assert found == {"other": [[2.0, 1.0], [2.0, 1.0]], "x": [[1.0, 0.5], [1.0, 0.5]]}
    assert np.array_equal(sum_reward_parts(result.R_parts), result.R)


def test_costs_negate_every_part():
    ops = [
        Op("add", "R", params={"value": 1.0, "category": "time"}),
        Op("set", "O", params={"value": 1.0}),
    ]
    Z = FactoredSpace.flat(["z"], "observation")
    model = compile_ops(S, A, Z, ops, b0="*", discount=0.9, sense="cost")
    assert model.R.tolist() == [[-1.0, -1.0], [-1.0, -1.0]]
    assert model.reward_parts["time"].tolist() == model.R.tolist()


@pytest.mark.parametrize(
    ("op", "message"),
    [
        (Op("add", "T", params={"value": 0.0, "category": "x"}), "applies to R only"),
        (Op("add", "R", params={"value": 1.0, "category": ""}), "must be a name"),
        (Op("scale", "R", params={"factor": 2.0, "category": "x"}), "unknown parameter"),
    ],
)
def test_a_category_is_a_name_on_a_set_or_add_of_R(op, message):
    with pytest.raises(ScenarioError, match=message):
        apply_ops(S, [op], actions=A)


def test_a_scenario_reward_names_its_category():
    model = compile_text(
        "name: n\ndiscount: 0.9\nvariables: {v: [a, b]}\nactions: [go]\nobservations: [z]\n"
        "ops: [{function: set, table: O, params: {value: 1}}]\n"
        "rewards:\n  - {value: -1}\n  - {states: b, value: 5, category: goal}\n"
    )
    assert model.reward_categories == ["goal", "other"]
    assert model.reward_parts["goal"][:, 0].tolist() == [0.0, 5.0]
    assert model.R[:, 0].tolist() == [-1.0, 4.0]


def test_a_misplaced_category_is_located_in_the_yaml():
    with pytest.raises(ScenarioError, match=r"<string>:5:52: error: 'category' names"):
        compile_text(
            "name: n\ndiscount: 0.9\nvariables: {v: [a]}\nactions: [go]\n"
            "ops: [{function: set, table: O, params: {value: 1, category: c}}]\n"
        )
