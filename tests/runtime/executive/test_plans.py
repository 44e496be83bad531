"""Skeleton plan files: every mistake a located error with a did-you-mean; the expressions."""

from __future__ import annotations

import pytest

from runtime.executive import PlanError, load_plans, parse_plans
from runtime.executive.expressions import Constants, ExpressionError, parse
from runtime.executive.statements import parse_clause
from tests.conftest import PROJECT

GOOD = """
plans:
  TOP:
    args: [OBJ]
    subplans: [STEP(OBJ)]
  STEP:
    args: [OBJ]
    primitive: "MOVE_TO(ABOVE(LOCATION(OBJ), 0.1), 0.2)"
    until: "ARRIVED(0.005) then done"
"""


def error_of(text: str) -> str:
    with pytest.raises(PlanError) as caught:
        parse_plans(text, "p.yaml")
    return str(caught.value)


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("subplans: [STEP(OBJ)]", "subplans: [STPE(OBJ)]",
         "p.yaml:5:16: error: unknown plan 'STPE' (did you mean 'STEP'?)"),
        ("subplans: [STEP(OBJ)]", 'subplans: ["STEP(OBJ, OBJ)"]',
         "p.yaml:5:17: error: STEP takes 1 arguments (OBJ), not 2"),
        ('"MOVE_TO(ABOVE', '"MOVE_T(ABOVE',
         "p.yaml:8:17: error: unknown primitive 'MOVE_T' (did you mean 'MOVE_TO'?)"),
        ("0.1), 0.2)", "0.1))",
         "p.yaml:8:17: error: MOVE_TO takes 2 arguments (target, speed), not 1"),
        ("LOCATION(OBJ)", "LOCATON(OBJ)",
         "p.yaml:8:31: error: unknown function 'LOCATON' (did you mean 'LOCATION'?)"),
        ("LOCATION(OBJ)", "LOCATION(OBJ, 1)",
         "p.yaml:8:31: error: LOCATION takes 1 arguments, not 2"),
        ("LOCATION(OBJ)", "LOCATION(OJB)",
         "p.yaml:8:40: error: unknown name 'OJB' (did you mean 'OBJ'?)"),
        ('"ARRIVED(0.005) then done"', '"ARRIVED(0.005) done"',
         "p.yaml:9:28: error: expected 'then' after the condition, found 'done'"),
        ('"ARRIVED(0.005) then done"', '"ARRIVED(0.005 then done"',
         "p.yaml:9:27: error: expected ')' to close the call of 'ARRIVED', found 'then'"),
        ('"ARRIVED(0.005) then done"', '"ARRIVED(0.005) then SETLOK(OBJ, HAND)"',
         "p.yaml:9:33: error: unknown world-model change 'SETLOK' (did you mean 'SETLOC'?)"),
        ('"ARRIVED(0.005) then done"', "\"ARRIVED(0.005) then fail 'lost {OBJECT}'\"",
         # a text with quotes inside is located at its start (compiler.yaml_lines' rule)
         "p.yaml:9:12: error: unknown parameter 'OBJECT' in the message (did you mean 'OBJ'?)"),
        ("    until:", "    untill:",
         "p.yaml:9:5: error: unknown key 'untill' in plan 'STEP' (did you mean 'until'?)"),
        ("    subplans: [STEP(OBJ)]", '    subplans: [STEP(OBJ)]\n    goal: "do {OBJ} {X}"',
         "p.yaml:6:22: error: unknown parameter 'X' in the goal (expected one of 'OBJ')"),
    ],
)  # fmt: skip
def test_bad_plan_files_give_located_errors(old: str, new: str, expected: str):
    assert old in GOOD
    assert error_of(GOOD.replace(old, new, 1)).startswith(expected)


def test_structure_mistakes_are_located():
    assert error_of("plans:\n  A: {primitive: WAIT(), subplans: []}\n").startswith(
        "p.yaml:2:36: error: a tip (a plan with a primitive) has no subplans"
    )
    assert error_of("plans:\n  A: {until: 'HOLDING then done'}\n").startswith(
        "p.yaml:2:15: error: 'until' belongs to a tip: give the plan a primitive"
    )
    assert error_of("plans:\n  A: {edit: [{delete: B}]}\n").startswith(
        "p.yaml:2:23: error: unknown plan 'B'"
    )
    assert error_of("plans:\n  A: {args: [X, X]}\n").startswith(
        "p.yaml:2:17: error: argument 'X' is listed twice"
    )
    assert error_of("plan:\n  A: {}\n").startswith("p.yaml:1:1: error: unknown key 'plan'")


def test_a_plan_defined_twice_across_files(tmp_path):
    (tmp_path / "a.yaml").write_text("plans:\n  A: {}\n")
    (tmp_path / "b.yaml").write_text("plans:\n  B: {}\n  A: {}\n")
    with pytest.raises(PlanError, match=r"b.yaml:3:3: error: plan 'A' is defined twice"):
        load_plans(tmp_path)


def test_the_shipped_plans_load():
    library = load_plans(PROJECT / "building_blocks" / "plans")
    assert {"PUT", "TRANSFER", "PICKUP", "CARRY", "PUTDOWN", "PUSH", "LOCATE"} <= set(library.plans)
    assert library["CARRY"].monitors[0].text == "HOLDING if-fail DROPPED(OBJ); plan PICKUP(OBJ)"
    assert library["PUT"].required == 2 and library["DESCEND"].alternatives


def test_expressions_evaluate_without_eval():
    scope = Constants({"A": 2.0, "P": (1.0, 2.0, 3.0), "S": "left"})
    assert parse("A * 3 + 1 > 6 and not (A == 3) OR false").evaluate(scope) is True
    assert parse("P + 2 * [0, 0, 1] - [1, 1, 1]").evaluate(scope) == (0.0, 1.0, 4.0)
    assert parse("S == 'left' AND S != \"right\"").evaluate(scope) is True
    assert parse("-A / 4").evaluate(scope) == -0.5
    with pytest.raises(ExpressionError, match="cannot apply '\\+' to a vector and a number"):
        parse("P + 1").evaluate(scope)
    with pytest.raises(ExpressionError, match="unknown function '__import__'"):
        parse("__import__('os')").evaluate(scope)  # a call of a name: only the vocabulary's


def test_clause_syntax_errors_point_at_the_column():
    with pytest.raises(ExpressionError) as caught:
        parse_clause("HOLDING if-fail plan", "IF-FAIL")
    assert caught.value.offset == 20 and "expected NAME(arguments)" in caught.value.message
