"""Scenario loading and compiling: the schema's sections, the bundled scenarios, the tiger."""

import re

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler import pipeline
from compiler.errors import ScenarioError
from compiler.ir.check import check_model, errors
from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import Op
from compiler.pipeline import compile_file, compile_text, load_scenario, scenario_from_node
from compiler.scenario.ops import parse_pattern
from compiler.yaml_lines import parse_yaml
from tests.conftest import BENCHMARK_MODELS, PROJECT, needs_shared

TIGER = PROJECT / "scenarios" / "tiger.yaml"
DELIVERY = PROJECT / "scenarios" / "delivery.yaml"

HEADER = "name: s\ndiscount: 0.9\n"
ONE_VARIABLE = HEADER + "variables: {v: [a, b]}\nactions: [go]\n"
O_EVERYWHERE = "ops: [{function: set, table: O, params: {value: 0.5}}]\n"


def scenario(text: str):
    return scenario_from_node(parse_yaml(text, "s.yaml"), "s.yaml")


def located_error(text: str) -> str:
    with pytest.raises(ScenarioError) as info:
        compile_text(text, "s.yaml")
    return str(info.value)


# -- the tiger equals the classic benchmark file ----------------------------------------------
@needs_shared
def test_tiger_equals_benchmark_entry_by_entry():
    from compiler.io import load_model

    mine = compile_file(TIGER)
    theirs = load_model(BENCHMARK_MODELS / "Tiger.pomdp")
    assert mine.states.names() == theirs.states.names()
    assert mine.actions.names() == theirs.actions.names()
    assert mine.observations.names() == theirs.observations.names()
    assert mine.discount == theirs.discount == 0.95
    assert mine.sense == theirs.sense
    np.testing.assert_array_equal(mine.b0, theirs.b0)
    np.testing.assert_array_equal(mine.R, theirs.R)
    for a, action in enumerate(mine.actions.names()):
        for mine_table, theirs_table in ((mine.T, theirs.T), (mine.O, theirs.O)):
            np.testing.assert_array_equal(
                mine_table[a].toarray(), theirs_table[a].toarray(), err_msg=action
            )


def test_tiger_compiles_to_the_classic_numbers():
    m = compile_file(TIGER)
    listen, open_left = m.actions.index("listen"), m.actions.index("open-left")
    assert m.T[listen].toarray().tolist() == [[1.0, 0.0], [0.0, 1.0]]
    assert m.T[open_left].toarray().tolist() == [[0.5, 0.5], [0.5, 0.5]]
    assert m.O[listen].toarray().tolist() == [[0.85, 0.15], [0.15, 0.85]]
    assert m.R[:, open_left].tolist() == [-100.0, 10.0]
    assert m.metadata["scenario"] == str(TIGER)
    assert m.labels["tiger_left"].tolist() == [True, False]


# -- the factored delivery robot ---------------------------------------------------------------
def test_delivery_is_a_valid_factored_model():
    m = compile_file(DELIVERY)
    assert [v.name for v in m.states.variables] == ["place", "door", "battery", "parcel"]
    assert (m.num_states, m.num_actions, m.num_observations) == (48, 6, 48)
    assert m.observed_variables == ["battery"]
    assert errors(check_model(m)) == []
    assert m.b0[m.states.index("dock|open|full|carried")] == pytest.approx(0.5)


def test_delivery_effects_superimpose_in_file_order():
    m = compile_file(DELIVERY)
    S, forward = m.states, m.actions.index("forward")
    row = m.T[forward][S.index("dock|closed|full|carried")].toarray().ravel()
    # move 0.9, then drain 0.2 of every entry; the door is closed so nobody closes it
    assert row[S.index("corridor|closed|full|carried")] == pytest.approx(0.9 * 0.8)
    assert row[S.index("corridor|closed|low|carried")] == pytest.approx(0.9 * 0.2)
    assert row[S.index("dock|closed|low|carried")] == pytest.approx(0.1 * 0.2)
    blocked = m.T[forward][S.index("door|closed|full|carried")].toarray().ravel()
    assert blocked[S.index("office|closed|full|carried")] == 0.0


# -- sections ----------------------------------------------------------------------------------
def test_observations_mirror_the_state_variables_by_default():
    s = scenario(
        HEADER + "variables: {d: [x, y], e: {values: [u, v], observed: true}}\nactions: [go]\n"
    )
    obs = s.spaces.observations
    assert [(v.name, v.values, v.observed) for v in obs.variables] == [
        ("d", ("x", "y"), False),
        ("e", ("u", "v"), False),
    ]
    assert s.spaces.states.variables[1].observed


def test_variables_as_a_list_and_the_modalities_alias():
    listed = scenario(HEADER + "modalities:\n  - {name: d, values: [x, y]}\nactions: [go]\n")
    assert listed.spaces.states.names() == ["x", "y"]
    both = HEADER + "variables: {d: [x]}\nmodalities: {d: [x]}\nactions: [go]\n"
    assert "give either 'variables' or 'modalities'" in located_error(both + O_EVERYWHERE)


def test_yaml_booleans_and_numbers_stay_names():
    s = scenario(HEADER + "variables: {switch: [on, off], level: [0, 1]}\nactions: [go]\n")
    assert s.spaces.states.names() == ["on|0", "on|1", "off|0", "off|1"]


@pytest.mark.parametrize(
    ("initial", "expected"),
    [
        ("uniform", [0.25, 0.25, 0.25, 0.25]),
        ("x|*", [0.5, 0.5, 0.0, 0.0]),
        ("{d: y}", [0.0, 0.0, 0.5, 0.5]),
        ("{d: [x, y], e: v}", [0.0, 0.5, 0.0, 0.5]),
        ('{d: "x,y", e: v}', [0.0, 0.5, 0.0, 0.5]),
        ("{d: {x: 0.25, y: 0.75}, e: {u: 1.0}}", [0.25, 0.0, 0.75, 0.0]),
    ],
)
def test_initial_belief_forms(initial, expected):
    s = scenario(
        HEADER + f"variables: {{d: [x, y], e: [u, v]}}\nactions: [go]\ninitial: {initial}\n"
    )
    assert s.b0.tolist() == expected


def test_ops_map_one_to_one_onto_op_fields():
    s = scenario(
        ONE_VARIABLE + "ops:\n  - {function: scale, table: T, actions: go, rows: a,"
        " cols: b, params: {factor: 2}}\n"
    )
    (op,) = s.ops
    assert op == Op("scale", "T", "go", "a", "b", {"factor": 2}, op.source, {})
    assert (op.source.file, op.source.line, op.source.column) == ("s.yaml", 6, 5)


def test_list_patterns_are_unions_of_flat_indices():
    s = scenario(
        HEADER + "variables: {d: [x, y], e: [u, v]}\nactions: [go]\n"
        "labels: {corner: [x|u, {d: y, e: v}]}\n"
    )
    assert s.labels == {"corner": [0, 3]}


def test_rewards_superimpose_as_add_ops_after_the_ops():
    m = compile_text(
        ONE_VARIABLE
        + O_EVERYWHERE
        + "rewards:\n  - {value: -1}\n  - {states: b, actions: go, value: 5}\n"
    )
    assert m.R[:, 0].tolist() == [-1.0, 4.0]
    assert [r["function"] for r in m.provenance] == ["set", "add", "add"]


def test_cost_sense_stores_negated_costs():
    m = compile_text(
        ONE_VARIABLE.replace("discount: 0.9", "discount: 0.9\nsense: cost")
        + O_EVERYWHERE
        + "rewards: [{value: 3}]\n"
    )
    assert m.sense == "cost"
    assert m.R[:, 0].tolist() == [-3.0, -3.0]


def test_explicit_observation_variables():
    s = scenario(ONE_VARIABLE + "observations:\n  - {name: beep, values: [none, beep]}\n")
    assert s.spaces.observations.names() == ["none", "beep"]


# -- the rules hook ----------------------------------------------------------------------------
RULES = ONE_VARIABLE + O_EVERYWHERE + "rules:\n  - [Greet0, a]\n"


def test_rules_are_expanded_by_the_upper_tier_before_the_ops(monkeypatch):
    calls = []

    def expand_rules(rules, spaces, scenario_path):
        calls.append((rules.to_python(), spaces.actions.names(), scenario_path))
        origin = {"rule": 0, "instance": "Greet0"}
        return [
            Op(
                "set",
                "R",
                "greet",
                "a",
                params={"value": 7.0},
                source=rules.location,
                origin=origin,
            )
        ]

    monkeypatch.setattr(pipeline, "expand_rules", expand_rules)
    monkeypatch.setattr(pipeline, "rule_actions", lambda rules, path: ["greet"])
    m = compile_text(RULES, "s.yaml")
    assert calls == [([["Greet0", "a"]], ["go", "greet"], "s.yaml")]
    assert m.R[0, m.actions.index("greet")] == 7.0
    assert m.provenance[0]["origin"] == {"rule": 0, "instance": "Greet0"}


def test_load_scenario_builds_no_matrices():
    s = load_scenario(TIGER)
    assert s.name == "tiger" and len(s.ops) == 8


# -- patterns written in YAML select what brute force selects ---------------------------------
@st.composite
def space_and_pattern(draw):
    sizes = draw(st.lists(st.integers(1, 3), min_size=1, max_size=3))
    space = FactoredSpace(
        Variable(f"x{k}", tuple(f"v{k}{i}" for i in range(n))) for k, n in enumerate(sizes)
    )

    def one():
        chosen = {}
        for variable in space.variables:
            pick = draw(st.sampled_from(["skip", "*", "one", "some"]))
            if pick == "*":
                chosen[variable.name] = "*"
            elif pick == "one":
                chosen[variable.name] = draw(st.sampled_from(variable.values))
            elif pick == "some":
                values = draw(st.lists(st.sampled_from(variable.values), min_size=1, unique=True))
                chosen[variable.name] = values
        if draw(st.booleans()):
            return chosen  # mapping form
        parts = []
        for variable in space.variables:
            value = chosen.get(variable.name, "*")
            parts.append(",".join(value) if isinstance(value, list) else value)
        return "|".join(parts) if len(parts) > 1 else parts[0]

    patterns = draw(st.lists(st.builds(one), min_size=1, max_size=3))
    return space, (patterns if len(patterns) > 1 else patterns[0])


def brute_force(space, pattern):
    if isinstance(pattern, list):
        return sorted(set().union(*(brute_force(space, p) for p in pattern)))
    if isinstance(pattern, str):
        parts = pattern.split("|") if len(space.variables) > 1 else [pattern]
        pattern = dict(zip([v.name for v in space.variables], parts, strict=True))
    selected = []
    for index in range(space.size):
        values = space.values_of(index)
        ok = True
        for name, allowed in pattern.items():
            allowed = allowed if isinstance(allowed, list) else allowed.split(",")
            ok &= allowed == ["*"] or values[name] in allowed
        if ok:
            selected.append(index)
    return selected


@settings(max_examples=100, deadline=None)
@given(space_and_pattern())
def test_yaml_patterns_select_what_brute_force_selects(case):
    space, pattern = case
    node = parse_yaml(yaml.safe_dump(pattern))
    parsed = parse_pattern(node, space, "rows")
    assert space.select(parsed).tolist() == brute_force(space, pattern)


# -- the documentation's examples stay true ----------------------------------------------------
def doc_yaml_blocks():
    text = (PROJECT / "docs" / "scenario-format.md").read_text(encoding="utf-8")
    return re.findall(r"```yaml\n(.*?)```", text, flags=re.DOTALL)


def test_every_yaml_example_in_the_docs_parses():
    blocks = doc_yaml_blocks()
    assert len(blocks) >= 7
    for block in blocks:
        parse_yaml(block, "docs/scenario-format.md")


def test_the_docs_tiger_compiles_to_the_bundled_tiger():
    documented = compile_text(doc_yaml_blocks()[0], "docs/scenario-format.md")
    bundled = compile_file(TIGER)
    assert documented.allclose(bundled)
