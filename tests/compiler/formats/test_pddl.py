"""PDDL / PPDDL export: the ``pddl`` package and unified-planning parse the classical
abstraction, pypddl parses the probabilistic one, and the abstraction says what the module
docstring promises (transitions, determinisation, costs, goal, initial state)."""

from __future__ import annotations

import dataclasses
import functools
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler.errors import PomdpcWarning, ValidationError
from compiler.formats import pddl as export
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace
from tests.compiler.formats.export_cases import (
    benchmark_files,
    load,
    refused,
    scenario_files,
    tiger,
    valve2,
)

pddl = pytest.importorskip("pddl", reason="the PyPI 'pddl' parser is not installed")

#: unified-planning's pyparsing reader needs ~1.5 s per thousand lines (RockSample_5_7's
#: 32,000-line problem: 60 s); the required reader (``pddl``) covers every file,
#: unified-planning the problems up to this size here and the five longer ones in
#: ``benchmarks/exports.py --validators``
UP_LINE_LIMIT = 5000

MODEL_FILES = scenario_files() + benchmark_files()


def write(model: Model, tmp_path: Path, **options) -> dict[str, Path]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PomdpcWarning)  # scenarios without a 'goal' label
        export.write(model, tmp_path / f"{model.name}_domain.pddl", **options)
    return export.companion_paths(tmp_path / f"{model.name}_domain.pddl")


@functools.cache
def pddl_parsers():
    """The ``pddl`` package's domain and problem parsers, built once (``pddl.parse_domain``
    builds its Lark parser on every call, about a second each)."""
    from pddl.parser.domain import DomainParser
    from pddl.parser.problem import ProblemParser

    return DomainParser(), ProblemParser()


def parse_classical(paths: dict[str, Path]):
    domain_parser, problem_parser = pddl_parsers()
    domain = domain_parser(paths["domain"].read_text())
    problem = problem_parser(paths["problem"].read_text())
    if len(paths["problem"].read_text().splitlines()) <= UP_LINE_LIMIT:
        up_io = pytest.importorskip("unified_planning.io")
        up_problem = up_io.PDDLReader().parse_problem(str(paths["domain"]), str(paths["problem"]))
        assert len(up_problem.actions) == len(domain.actions)
    return domain, problem


def parse_probabilistic(paths: dict[str, Path]):
    formalism = pytest.importorskip("pypddl.formalism")
    parser = formalism.Parser(paths["ppddl_domain"], formalism.ParserOptions())
    return parser.parse_task(paths["ppddl_problem"])


def facts(problem, name: str) -> set[tuple[str, ...]]:
    return {
        tuple(str(t) for t in atom.terms)
        for atom in problem.init
        if getattr(atom, "name", None) == name
    }


@pytest.mark.parametrize("path", MODEL_FILES, ids=[p.name for p in MODEL_FILES])
def test_every_scenario_and_benchmark_parses(path, tmp_path):
    model = load(path)
    if refused(model, export.write, tmp_path / "refused_domain.pddl"):
        return
    paths = write(model, tmp_path)
    domain, _ = parse_classical(paths)
    assert {a.name for a in domain.actions} >= set(export._Vocabulary(model).actions)
    parse_probabilistic(paths)


def test_valve2_transitions_costs_goal_and_start(tmp_path):
    model = valve2()
    paths = write(model, tmp_path)
    _, problem = parse_classical(paths)
    parse_probabilistic(paths)
    # all outcomes that change the state, e.g. inspect lets an ok valve start leaking
    assert facts(problem, "succ-inspect") == {
        ("off", "ok", "off", "leaking"),
        ("on", "ok", "on", "leaking"),
    }
    assert ("on", "ok", "on", "ok") not in facts(problem, "succ-repair")  # no self-loops
    text = paths["problem"].read_text()
    assert "(= (cost-repair off leaking) 15.0)" in text  # max R (0) - R(off leaking, repair)
    assert "(:goal (and (power on) (valve ok)))" in text  # the 'goal' label
    assert "(power on)\n    (valve ok)" in text  # argmax b0


def test_most_likely_keeps_one_successor_per_state_and_action(tmp_path):
    model = valve2()
    _, problem = parse_classical(write(model, tmp_path, determinisation="most-likely"))
    toggles = facts(problem, "succ-toggle")
    assert ("off", "ok", "on", "ok") in toggles and ("off", "ok", "on", "leaking") not in toggles
    assert facts(problem, "succ-inspect") == set()  # staying ok is the most likely outcome


def test_all_outcomes_lists_every_nonzero_transition():
    model = tiger()
    texts = export.build(model)
    changing = sum(int((t.tocoo().row != t.tocoo().col).sum()) for t in model.T)
    assert texts.problem.count("(succ-") == changing


def test_disjunctive_goal_is_compiled_into_reach_goal(tmp_path):
    model = dataclasses.replace(tiger(), labels={"goal": [True, True]})
    assert "(:goal (and))" in export.build(model).problem  # every state: trivially true
    model = valve2()
    model.labels["goal"] = np.array([True, False, False, True])  # off-ok or on-leaking
    paths = write(model, tmp_path)
    _, problem = parse_classical(paths)
    parse_probabilistic(paths)
    assert facts(problem, "goal-state") == {("off", "ok"), ("on", "leaking")}
    assert "(:goal (reached-goal))" in paths["problem"].read_text()


def test_goal_choice_without_a_goal_label():
    model = dataclasses.replace(valve2(), labels={})
    texts = export.build(model)  # no labels: states of maximal reward (toggle, valve ok)
    assert texts.goal_states.tolist() == [0, 2]
    several = dataclasses.replace(valve2(), labels={"a": [1, 0, 0, 0], "b": [0, 1, 0, 0]})
    with pytest.warns(PomdpcWarning, match="none is called 'goal'"):
        export.build(several)
    assert export.build(several, goal="b").goal_states.tolist() == [1]
    with pytest.raises(ValidationError, match="no label 'c'") as caught:
        export.build(several, goal="c")
    assert "expected one of 'a', 'b'" in caught.value.hint


def test_unknown_determinisation_is_refused():
    with pytest.raises(ValidationError, match="unknown determinisation 'most-likley'") as caught:
        export.build(tiger(), determinisation="most-likley")
    assert caught.value.hint == "did you mean 'most-likely'?"


def test_names_are_lower_case_and_unique_across_kinds():
    model = tiger()  # states and observations share names; actions hold '-'
    words = export._Vocabulary(model)
    names = [*words.predicates, *words.types, *words.actions, *sum(words.objects, [])]
    assert len({n.lower() for n in names}) == len(names)
    assert all(re.fullmatch(r"[a-z][a-z0-9_-]*", n) for n in names)


def test_ppddl_probabilities_match_the_model(tmp_path):
    text = export.build(valve2()).ppddl_domain
    blocks = {b.split("\n", 1)[0]: b for b in text.split("(:action ")[1:]}
    toggle = blocks["toggle--s0"]  # power off -> on; the valve stays ok (0.9) or leaks (0.1)
    assert re.findall(r"(?:probabilistic|\)\)) ([\d.]+) \(and", toggle) == ["0.9", "0.1"]


@settings(deadline=None)  # timing-free: the machine may be busy
@given(st.lists(st.floats(1e-9, 1.0), min_size=1, max_size=12))
def test_subunit_probabilities_never_sum_above_one(weights):
    probs = (np.array(weights) / np.sum(weights)).tolist()
    nudged = export._subunit(probs)
    assert sum(nudged) <= 1.0 and float(np.sum(nudged)) <= 1.0
    assert np.allclose(nudged, probs, rtol=0, atol=1e-12)


def optimal_plan(paths: dict[str, Path]) -> list[tuple[str, tuple[str, ...]]]:
    """Fast Downward's optimal plan for the classical files, as (action, parameters)."""
    pytest.importorskip("up_fast_downward", reason="up-fast-downward is not installed")
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    get_environment().credits_stream = None
    problem = PDDLReader().parse_problem(str(paths["domain"]), str(paths["problem"]))
    with OneshotPlanner(name="fast-downward-opt") as planner:
        plan = planner.solve(problem).plan
    return [(a.action.name, tuple(str(p) for p in a.actual_parameters)) for a in plan.actions]


#: unified-planning cannot classify static cost functions for Fast Downward and warns, yet
#: Fast Downward reads them as action costs (the plans below depend on them)
static_costs = pytest.mark.filterwarnings("ignore:We cannot establish whether Fast Downward")


@static_costs
def test_fast_downward_finds_the_optimal_plan_of_the_abstraction(tmp_path):
    """From (power off, leaking) the cheapest way to (power on, ok) is repair then toggle:
    cost 15 + 0 (toggling first costs 10 and leaves repair impossible with power on)."""
    model = dataclasses.replace(valve2(), b0=np.array([0.0, 1.0, 0.0, 0.0]))
    for determinisation in ("all-outcomes", "most-likely"):
        paths = write(model, tmp_path, determinisation=determinisation)
        assert optimal_plan(paths) == [
            ("repair", ("off", "leaking", "off", "ok")),
            ("toggle", ("off", "ok", "on", "ok")),
        ]


@static_costs
def test_fast_downward_pays_the_exported_costs(tmp_path):
    """Two cheap steps (cost 1 each) beat one expensive jump (cost 5): only true costs make
    an optimal planner take the longer plan."""
    step = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    jump = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    model = Model(
        FactoredSpace.flat(["start", "middle", "end"]),
        FactoredSpace.flat(["step", "jump"], "action"),
        FactoredSpace.flat(["nothing"], "observation"),
        [step, jump],
        [np.ones((3, 1))] * 2,
        np.array([[-1.0, -5.0], [-1.0, 0.0], [0.0, 0.0]]),
        [1.0, 0.0, 0.0],
        0.95,
        labels={"goal": [False, False, True]},
        name="detour",
    )
    plan = optimal_plan(write(model, tmp_path))
    assert [action for action, _ in plan] == ["step", "step"]
