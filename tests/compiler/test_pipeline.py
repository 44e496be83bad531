"""compiler.pipeline: parse, expand, lower and check as separate steps; light package imports."""

import ast
import subprocess
import sys

import pytest

from compiler import pipeline
from compiler.errors import ScenarioError
from compiler.scenario.document import parse_scenario
from compiler.yaml_lines import parse_yaml
from tests.conftest import PROJECT

WAITER = PROJECT / "scenarios" / "waiter.yaml"
WITH_RULES = (
    "name: s\ndiscount: 0.9\n"
    "variables: {navigation: [LabRegC, Kitchen], dialog: [NoDialog, Greeted],"
    " activity: [Absent, Facing]}\n"
    "actions: [wait]\n"
    "ops: [{function: set, table: O, params: {value: 0.125}}]\n"
    "rules: [[Introduction0, LabRegC]]\n"
)


def test_parsing_leaves_the_rules_to_the_upper_tier():
    scenario = parse_scenario(parse_yaml(WITH_RULES, "s.yaml"), "s.yaml")
    assert scenario.spaces.actions.names() == ["wait"]
    assert [op.function for op in scenario.ops] == ["set"]
    assert scenario.rules is not None and scenario.rules.to_python() == [
        ["Introduction0", "LabRegC"]
    ]


def test_the_rules_actions_join_the_action_space_before_the_ops_are_parsed():
    text = WITH_RULES.replace("table: O,", "table: O, actions: greet,")
    scenario = pipeline.scenario_from_node(parse_yaml(text, "s.yaml"), "s.yaml")
    assert scenario.spaces.actions.names() == ["wait", "greet"]
    with pytest.raises(ScenarioError, match="unknown value 'greet'"):
        parse_scenario(parse_yaml(text, "s.yaml"), "s.yaml")


def test_expansion_puts_the_rules_ops_first_and_happens_once():
    scenario = pipeline.scenario_from_node(parse_yaml(WITH_RULES, "s.yaml"), "s.yaml")
    expanded = pipeline.expand_scenario(scenario)
    assert expanded.rules is None and expanded.ops[-1] == scenario.ops[-1]
    assert all(op.origin["tier"] == "upper" for op in expanded.ops[:-1])
    assert pipeline.expand_scenario(expanded) is expanded


def test_lowering_refuses_unexpanded_rules():
    scenario = pipeline.scenario_from_node(parse_yaml(WITH_RULES, "s.yaml"), "s.yaml")
    with pytest.raises(ValueError, match="expand the scenario's rules first"):
        pipeline.lower_scenario(scenario)


def test_the_steps_compose_to_compile_file():
    expanded = pipeline.expand_scenario(pipeline.load_scenario(WAITER))
    model = pipeline.lower_scenario(expanded)
    pipeline.check_compiled(model, expanded)
    reference = pipeline.compile_file(WAITER)
    assert model.summary() == reference.summary()
    assert all((a != b).nnz == 0 for a, b in zip(model.T, reference.T, strict=True))


HEAVY = (
    "compiler.scenario",
    "compiler.upper",
    "compiler.lower",
    "compiler.pipeline",
    "compiler.io",
    "compiler.formats",
    "ontology",
    "building_blocks",
)


def loaded_after(code: str) -> list[str]:
    """Heavy modules in ``sys.modules`` after running ``code`` in a fresh interpreter."""
    probe = f"import sys\n{code}\nprint(sorted(m for m in sys.modules if m.startswith({HEAVY!r})))"
    result = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, cwd=PROJECT
    )
    return ast.literal_eval(result.stdout)


def test_importing_the_package_the_ir_or_the_pytest_plugin_loads_no_tier():
    assert loaded_after("import compiler, compiler.ir, compiler.testing.plugin") == []


def test_the_parsing_floor_never_loads_the_upper_tier():
    loaded = loaded_after("import compiler.scenario")
    assert not [m for m in loaded if m.startswith(("compiler.upper", "ontology", "compiler.pipe"))]


def test_the_public_names_are_re_exported_lazily():
    import compiler

    assert {"compile_file", "load_model", "save_model"} <= set(dir(compiler))
    from compiler import Model, compile_file, load_model, save_model
    from compiler.io import load_model as io_load_model

    assert compile_file is pipeline.compile_file and load_model is io_load_model
    assert Model.__module__ == "compiler.ir.model" and callable(save_model)
    with pytest.raises(AttributeError, match="no attribute 'compile_files'"):
        compiler.compile_files  # noqa: B018
