"""Rule expansion: restriction by arguments, peer override, provenance that explains entries."""

import numpy as np
import pytest

from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import compile_ops, trace_entry
from compiler.pipeline import compile_text
from compiler.scenario.spaces import ScenarioSpaces
from compiler.upper import expand as upper
from compiler.yaml_lines import parse_yaml
from ontology import load_knowledge_base

REGIONS = ("LabRegA", "LabRegB", "LabRegC")
STATES = FactoredSpace(
    [
        Variable("navigation", REGIONS),
        Variable("dialog", ("NoDialog", "Greeted", "WishCup")),
        Variable("activity", ("Absent", "Passing", "Facing", "PointLeft", "PointRight")),
    ]
)
ACTIONS = FactoredSpace.flat(["idle", "greet", "ask_wish"], "action")
SPACES = ScenarioSpaces(STATES, ACTIONS, STATES)


def model_of(rules: str, kb=None):
    section = upper.parse_rules(parse_yaml(rules, "rules.yaml"))
    ops = upper.expand(section.rules, kb or load_knowledge_base(), SPACES)
    return compile_ops(STATES, ACTIONS, STATES, ops, b0="*", discount=0.95), ops


def greet_row(model, region: str) -> dict[str, float]:
    row = model.T[ACTIONS.index("greet")][STATES.index(f"{region}|NoDialog|Facing")]
    return {STATES.name(j): float(v) for j, v in zip(row.indices, row.data, strict=True)}


def test_greeting_at_labregc_sets_facing_to_greeted_only_there():
    model, _ = model_of("- [Introduction0, LabRegC]")
    assert greet_row(model, "LabRegC") == pytest.approx(
        {"LabRegC|Greeted|Facing": 0.8, "LabRegC|NoDialog|Facing": 0.2}
    )
    for region in ("LabRegA", "LabRegB"):  # the location argument selects LabRegC only
        assert greet_row(model, region) == {f"{region}|NoDialog|Facing": 1.0}
    # the condition of the block: only a facing person who is not in a dialog yet
    passing = model.T[ACTIONS.index("greet")][STATES.index("LabRegC|NoDialog|Passing")]
    assert passing.toarray().ravel()[STATES.index("LabRegC|NoDialog|Passing")] == 1.0
    assert model.R[:, ACTIONS.index("greet")].tolist() == [-1.0] * STATES.size  # whole row


def test_unknown_operator_changes_exactly_the_parameters_it_overrides():
    kb = load_knowledge_base()
    known, stranger = kb.resolve("Operator0"), kb.resolve("UnknownOperator0")
    changed = {k for k in known.parameters if known.value(k) != stranger.value(k)}
    assert changed == {"engagement"}  # responsiveness is inherited unchanged
    assert stranger.supplier("engagement") == "UnknownOperator0"
    assert stranger.supplier("responsiveness") == "Operator0"

    typical, _ = model_of("- [Introduction0, LabRegC, '*', Operator0]")
    new_peer, ops = model_of("- [Introduction0, LabRegC, '*', UnknownOperator0]")
    assert greet_row(typical, "LabRegC")["LabRegC|Greeted|Facing"] == pytest.approx(0.8)
    assert greet_row(new_peer, "LabRegC")["LabRegC|Greeted|Facing"] == pytest.approx(0.6)
    used = ops[1].origin["parameters"]["peer.engagement"]
    assert used == {
        "instance": "UnknownOperator0",
        "from": "UnknownOperator0",
        "value": 0.75,
        "overrides": ["Operator0"],
    }


def _entries(model) -> dict[tuple[str, int, int, int], float]:
    out = {}
    for table in ("T", "O"):
        for a, matrix in enumerate(getattr(model, table)):
            coo = matrix.tocoo()
            for r, c, v in zip(coo.row, coo.col, coo.data, strict=True):
                out[(table, a, int(r), int(c))] = float(v)
    for s, a in zip(*np.nonzero(model.R), strict=True):
        out[("R", int(a), int(s), 0)] = float(model.R[s, a])
    return out


def _uses(steps, instance, parameter) -> bool:
    for step in steps:
        used = step.op.origin.get("parameters", {})
        if any(
            name.split(".")[-1] == parameter and record["from"] == instance
            for name, record in used.items()
        ):
            return True
    return False


def _attributed(model, entries, instance, parameter) -> set:
    """Entries whose trace names an op that used ``instance``'s ``parameter``."""
    rows = {key[:3] for key in entries}
    hot = {row for row in rows if _uses(trace_entry(model, *row), instance, parameter)}
    return {
        key
        for key in entries
        if key[:3] in hot
        and (key[0] == "R" or _uses(trace_entry(model, *key), instance, parameter))
    }


@pytest.mark.parametrize(
    ("instance", "parameter", "value"),
    [
        ("Introduction0", "successProbability", 0.7),
        ("Attention0", "probability", 0.4),
        ("Introduction0", "cost", 3.0),
    ],
)
def test_changing_one_parameter_changes_exactly_the_entries_explain_attributes_to_it(
    instance, parameter, value
):
    rules = """
    - [Idle0]
    - [Introduction0, LabRegC]
    - [WishRequest0, LabRegC]
    - [Attention0]
    - [Leaving0]
    """
    kb = load_knowledge_base()
    before, _ = model_of(rules, kb)
    after, _ = model_of(rules, kb.with_parameter(instance, parameter, value))
    old, new = _entries(before), _entries(after)
    changed = {k for k in old.keys() | new.keys() if not np.isclose(old.get(k, 0), new.get(k, 0))}
    assert changed, "the parameter must matter"
    attributed = _attributed(after, old.keys() | new.keys(), instance, parameter)
    assert changed == attributed


def test_second_human_superimposes_by_composition():
    alone, _ = model_of("- [Introduction0, LabRegC]")
    both, ops = model_of("- [Introduction0, LabRegC]\n- [Interruption0]")
    interruption = load_knowledge_base().resolve("Interruption0").value("probability")
    row_alone, row_both = greet_row(alone, "LabRegC"), greet_row(both, "LabRegC")
    for dialog in ("Greeted", "NoDialog"):  # each facing outcome is split again, in order
        facing = row_alone[f"LabRegC|{dialog}|Facing"]
        assert row_both[f"LabRegC|{dialog}|Facing"] == pytest.approx(facing * (1 - interruption))
        assert row_both[f"LabRegC|{dialog}|Passing"] == pytest.approx(facing * interruption)
    assert ops[-1].origin["block"] == "Interruption0"


def test_action_costs_are_written_once_per_action_even_for_several_rules():
    model, ops = model_of("- [Introduction0, LabRegC]\n- [Introduction0, LabRegA]")
    assert model.R[:, ACTIONS.index("greet")].min() == -1.0
    assert sum(op.table == "R" for op in ops) == 1
    for region in ("LabRegA", "LabRegC"):
        assert greet_row(model, region)[f"{region}|Greeted|Facing"] == pytest.approx(0.8)
    assert greet_row(model, "LabRegB") == {"LabRegB|NoDialog|Facing": 1.0}


def test_keyed_form_equals_tuple_form():
    tuple_form, _ = model_of("- [Introduction0, LabRegC, '*', UnknownOperator0]")
    keyed, _ = model_of("- {block: Introduction0, location: LabRegC, peer: UnknownOperator0}")
    assert keyed.allclose(tuple_form)


def test_condition_argument_restricts_further():
    model, _ = model_of("- [Introduction0, '*', '*', '*', {navigation: [LabRegA, LabRegB]}]")
    assert greet_row(model, "LabRegC") == {"LabRegC|NoDialog|Facing": 1.0}
    assert greet_row(model, "LabRegA")["LabRegA|Greeted|Facing"] == pytest.approx(0.8)


def test_rule_actions_lists_the_actions_blocks_create():
    node = parse_yaml("[[Idle0], [Introduction0, LabRegC], [Introduction0, LabRegA]]")
    assert upper.rule_actions(node, "s.yaml") == ["idle", "greet"]


def test_scenario_local_instances_need_no_python():
    model = compile_text(
        """
name: local
discount: 0.9
variables:
  navigation: [LabRegA, LabRegB, LabRegC]
  dialog: [NoDialog, Greeted, WishCup]
  activity: [Absent, Passing, Facing, PointLeft, PointRight]
rules:
  instances:
    ShyGreeting:
      inherits: Introduction0
      source: this test
      parameters: {successProbability: 0.3}
  apply:
    - [Idle0]
    - [ShyGreeting, LabRegB]
    - [Localisation0]
"""
    )
    row = model.T[model.actions.index("greet")][model.states.index("LabRegB|NoDialog|Facing")]
    assert row[0, model.states.index("LabRegB|Greeted|Facing")] == pytest.approx(0.3)
    assert model.actions.names() == ["idle", "greet"]


def test_a_later_perception_rule_refines_an_earlier_one():
    model, ops = model_of(
        "- [Introduction0, LabRegC]\n- [Localisation0]\n- [SpeechSilence0]\n"
        "- [SpeechRecognition1, LabRegC]"
    )
    greet = ACTIONS.index("greet")
    heard = STATES.index("LabRegC|NoDialog|Facing")
    for region, informative in (("LabRegC", True), ("LabRegA", False)):
        row = model.O[greet][STATES.index(f"{region}|Greeted|Facing")].toarray().ravel()
        heard_greeting = row[STATES.mask({"dialog": "Greeted"})].sum()  # observations mirror
        assert (heard_greeting > 0.5) == informative
        assert row.sum() == pytest.approx(1.0)
    assert model.O[greet][heard].sum() == pytest.approx(1.0)
    combined = {tuple(o["block"] for o in op.origin["combined"]) for op in ops if op.table == "O"}
    assert ("Localisation0", "SpeechRecognition1") in combined  # silence was replaced there
    assert ("Localisation0", "SpeechSilence0") in combined
