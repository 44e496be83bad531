"""The knowledge-base scenarios (waiter, hospital) through both tiers and the CLI; rule errors."""

import json
from pathlib import Path

import pytest

from compiler.cli import main
from compiler.errors import PomdpcWarning, ScenarioError
from compiler.ir.check import check_model
from compiler.lower.build import trace_entry
from compiler.pipeline import compile_file, compile_text

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"
WAITER = SCENARIOS / "waiter.yaml"
HOSPITAL = SCENARIOS / "hospital.yaml"


@pytest.fixture(scope="module")
def waiter():
    return compile_file(WAITER)


def test_waiter_compiles_to_200_states_and_11_actions_and_validates(tmp_path, capsys):
    assert main(["compile", str(WAITER), "-o", str(tmp_path), "--format", "npz"]) == 0
    capsys.readouterr()
    assert main(["info", str(tmp_path / "waiter.npz"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert (info["states"], info["actions"], info["observations"]) == (200, 11, 200)
    assert info["state_variables"] == ["navigation", "dialog", "activity"]
    assert info["reward_categories"] == ["delivery", "fetching", "other", "reassurance"]
    assert main(["validate", str(tmp_path / "waiter.npz")]) == 0


def test_waiter_is_written_only_as_rules(waiter):
    text = WAITER.read_text()
    assert "\nops:" not in text and "\nrewards:" not in text
    assert all(op.origin.get("tier") == "upper" for op in _ops(waiter))
    assert "idle" in waiter.actions.names()


def test_waiter_has_no_validation_errors(waiter):
    errors = [d for d in check_model(waiter) if d.severity == "error"]
    assert errors == []


def test_waiter_greeting_is_explained_by_rule_instance_and_ancestor(waiter):
    steps = trace_entry(waiter, "T", "greet", "LabRegC|NoDialog|Facing", "LabRegC|Greeted|Facing")
    first = steps[0]
    assert first.value_after == pytest.approx(0.8 * 0.75)  # Introduction0 x UnknownOperator0
    origin = first.op.origin
    assert origin["block"] == "Introduction0" and origin["arguments"]["location"] == "LabRegC"
    assert origin["parameters"]["successProbability"]["from"] == "Introduction0"
    assert origin["parameters"]["peer.engagement"]["overrides"] == ["Operator0"]
    assert origin["rule"]["where"].startswith(f"{WAITER}:")
    assert [s.op.origin["block"] for s in steps[1:]] == ["Leaving0"]  # people may leave


def test_waiter_speech_observations_confuse_the_destinations(waiter):
    row = waiter.O[waiter.actions.index("ask_again")]
    state = waiter.states.index("LabRegB|DestLeft|Facing")
    obs = waiter.observations

    def p(name: str) -> float:
        return float(row[state, obs.index(name)])

    assert (
        p("LabRegB|DestLeft|Facing") > p("LabRegB|DestRight|Facing") > p("LabRegB|Greeted|Facing")
    )
    silent = waiter.O[waiter.actions.index("idle")]
    assert silent[state, obs.index("LabRegB|NoDialog|Facing")] > 0.5  # nothing is said


def test_hospital_is_a_second_scenario_from_the_same_knowledge_base():
    model = compile_file(HOSPITAL)
    assert (model.num_states, model.num_actions) == (75, 10)
    assert [d for d in check_model(model) if d.severity == "error"] == []
    blocks = {op.origin.get("block") for op in _ops(model)}
    assert {"Introduction0", "RoomRequest0", "DeliverRoom12", "Arrival0"} <= blocks
    order = next(
        op for op in _ops(model) if op.origin.get("block") == "RoomRequest0" and op.table == "T"
    )
    supplied = order.origin["parameters"]["successProbability"]["from"]
    assert supplied == "DestinationRequest0"  # inherited from the waiter's block
    assert model.reward_categories == ["delivery", "fetching", "other", "reassurance"]
    end = model.states.index("NurseStation|DestRoom12|Facing")
    room20 = model.observations.mask({"dialog": "DestRoom20"})

    def confused(action):  # heard "twenty" when the nurse said "twelve"
        return float(model.O[model.actions.index(action)][end].toarray().ravel()[room20].sum())

    assert confused("ask_again") < confused("ask_room") / 2  # the repeat is clearer


def _ops(model):
    from compiler.lower.build import Op

    return [Op.from_json(record) for record in model.provenance]


HEADER = """name: bad
discount: 0.9
variables:
  navigation: [LabRegB, LabRegC]
  dialog: [NoDialog, Greeted, WishCup]
  activity: [Absent, Passing, Facing, PointLeft, PointRight]
rules:
"""


@pytest.mark.parametrize(
    ("rule", "message", "hint", "column"),
    [
        (
            "  - [Introducton0, LabRegC]",
            "unknown instance 'Introducton0' (rule position 1, block)",
            "did you mean 'Introduction0'?",
            6,
        ),
        (
            "  - [Introduction0, LabRegX]",
            "unknown instance 'LabRegX' (rule position 2, location)",
            "did you mean 'LabRegC'?",
            21,
        ),
        (
            "  - [Introduction0, LabRegC, '*', Cup0]",
            "'Cup0' is a Cup, but position 4 (peer) needs a Peer",
            "instances of Peer: KnownOperator0, Operator0, UnknownOperator0",
            35,
        ),
        ("  - [Introduction0, '*', '*', '*', '*', '*', '*']", "at most 6 positions", None, 5),
        ("  - {block: Introduction0, where: LabRegC}", "unknown key 'where' in a rule", None, 28),
    ],
)
def test_rule_errors_are_located_with_hints(rule, message, hint, column):
    with pytest.raises(ScenarioError) as err:
        compile_text(HEADER + rule + "\n", "bad.yaml")
    assert message in err.value.message
    if hint is not None:
        assert err.value.hint.startswith(hint)
    assert (err.value.location.file, err.value.location.line) == ("bad.yaml", 8)
    assert err.value.location.column == column


def test_missing_parameter_names_the_argument_to_give():
    with pytest.raises(ScenarioError, match=r"needs a target argument") as err:
        compile_text(HEADER + "  - [Fetch0, LabRegC, Cup0]\n", "bad.yaml")
    assert "position 6" in err.value.hint


def test_missing_parameter_names_the_chain_to_set_it_in():
    text = (
        HEADER.replace("rules:\n", "")
        + """rules:
  instances:
    Chat0:
      class: Dialog
      parameters: {action: chat, condition: {dialog: NoDialog}, outcome: {dialog: Greeted}}
  apply: [[Chat0, LabRegC]]
"""
    )
    with pytest.raises(ScenarioError) as err:
        compile_text(text, "bad.yaml")
    assert "block 'Chat0' (class Dialog) has no value for parameter 'successProbability'" in (
        err.value.message
    )
    assert err.value.hint == "set it in one of Chat0, or give class Dialog a default"
    assert err.value.location.line == 12


def test_inheritance_cycle_in_scenario_instances_is_a_scenario_error():
    text = (
        HEADER.replace("rules:\n", "")
        + """rules:
  instances:
    A: {inherits: B}
    B: {inherits: A}
  apply: [[Idle0]]
"""
    )
    with pytest.raises(ScenarioError, match="instance inheritance cycle: A -> B -> A") as err:
        compile_text(text, "bad.yaml")
    assert err.value.location.line == 9


def test_cli_reports_rule_errors_without_traceback(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(HEADER + "  - [Introducton0, LabRegC]\n")
    assert main(["compile", str(bad), "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{bad}:8:6: error: unknown instance 'Introducton0'")
    assert "Traceback" not in err


def test_ontology_cli_lists_and_shows(capsys):
    assert main(["ontology", "list", "Peer"]) == 0
    out = capsys.readouterr().out
    assert out.splitlines() == [
        "Peer",
        "  Operator: Operator0",
        "    KnownOperator: KnownOperator0",
        "    UnknownOperator: UnknownOperator0",
    ]
    assert main(["ontology", "show", "UnknownOperator0", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["parameters"]["engagement"]["from"] == "UnknownOperator0"
    assert shown["parameters"]["responsiveness"]["from"] == "Operator0"
    assert shown["inherits"] == ["Operator0"]
    assert main(["ontology", "show", "Introducton0"]) == 2
    assert "did you mean 'Introduction0'?" in capsys.readouterr().err


def test_the_tutorials_greeter_compiles_as_written():
    text = (Path(__file__).resolve().parents[3] / "docs" / "tutorial-knowledge-base.md").read_text()
    blocks = text.split("```yaml\n")[1:3]  # the modalities, then the rules
    scenario = "".join(block.split("```")[0] for block in blocks)
    model = compile_text(scenario, "greeter.yaml")
    assert model.actions.names() == ["idle", "call_out", "greet", "ask_wish", "farewell"]
    steps = trace_entry(model, "T", "greet", "LabRegC|NoDialog|Facing", "LabRegC|Greeted|Facing")
    assert steps[0].value_after == pytest.approx(0.6)
    assert [d for d in check_model(model) if d.severity == "error"] == []


def test_block_action_lists_drop_actions_of_other_scenarios_but_not_typos():
    # SpeechRecognition1 lists the waiter's ask_destination, which this scenario lacks
    with pytest.warns(PomdpcWarning, match="no rule makes an idle action"):  # no [Idle0]
        model = compile_text(HEADER + "  - [Introduction0, LabRegC]\n  - [SpeechRecognition1]\n")
    assert model.actions.names() == ["greet"]
    text = (
        HEADER.replace("rules:\n", "")
        + """rules:
  instances:
    Ears0: {inherits: SpeechRecognition1, parameters: {actions: [greet, gret]}}
  apply: [[Introduction0, LabRegC], [Ears0]]
"""
    )
    with pytest.raises(ScenarioError, match="unknown action 'gret'") as err:
        compile_text(text, "bad.yaml")
    assert err.value.hint == "did you mean 'greet'?"
