"""The whole path of seed 003 Figure 2 on the kinematic test robot: command -> net -> motion."""

from __future__ import annotations

import pytest

from compiler.errors import PomdpcError
from runtime.executive import PrimitiveStarted, load_plans
from runtime.language import Understood, understand
from runtime.system import DropAtStep, run_command
from runtime.world import WorldModel, load_world
from tests.conftest import PROJECT
from tests.runtime.executive.fake_robot import FakeRobot

ROCKS = PROJECT / "scenarios" / "worlds" / "rocks.yaml"
PLANS = load_plans(PROJECT / "building_blocks" / "plans")


def _setup():
    description = load_world(ROCKS)
    return WorldModel(description), FakeRobot.from_world(description)


def test_put_rock_12_on_the_shelf_is_planned_level_by_level_and_done() -> None:
    world, robot = _setup()
    planned = []
    outcome = run_command(
        "Put Rock #12 on the shelf", world, PLANS, robot, on_planned=planned.append
    )
    assert outcome.status == "done", outcome.failure
    assert outcome.understood == "PUT Rock #12 ON shelf"
    assert outcome.inferred == ("PICKUP Rock #12",)
    assert outcome.levels[0] == ("1 PUT",)
    assert outcome.plan.startswith("START -> ") and outcome.plan.endswith(" -> END")
    assert outcome.steps > 5 and outcome.replans == 0
    # the net was handed over before any motion
    assert [p.status for p in planned] == ["planned"] and planned[0].steps == 0
    assert world.held() is None and world.on("Rock #12") == "shelf"


def test_plan_only_moves_nothing() -> None:
    world, robot = _setup()
    before = robot.readings()
    outcome = run_command("Put Rock #12 on the shelf", world, PLANS, robot, plan_only=True)
    assert outcome.status == "planned" and outcome.steps == 0
    assert robot.readings().hand == before.hand
    assert len(outcome.levels) >= 4  # PUT, TRANSFER, PICKUP/CARRY/PUTDOWN, their primitives


def test_an_ambiguous_reference_is_a_question_and_nothing_moves() -> None:
    world, robot = _setup()
    outcome = run_command("put the rock on the shelf", world, PLANS, robot)
    assert outcome.status == "clarify" and outcome.steps == 0
    for rock in ("Rock #3", "Rock #7", "Rock #12"):
        assert rock in outcome.question


def test_an_object_that_is_not_there_is_a_located_error() -> None:
    world, robot = _setup()
    with pytest.raises(PomdpcError) as caught:
        run_command("put the lamp on the shelf", world, PLANS, robot)
    assert caught.value.format().startswith("command:1:5: error: no lamp here")


def test_a_knock_during_carry_is_replanned_and_the_task_completes() -> None:
    world, robot = _setup()
    starts: list[PrimitiveStarted] = []

    def record(event) -> None:
        if isinstance(event, PrimitiveStarted):
            starts.append(event)
        faulty.on_event(event)

    faulty = DropAtStep(robot, robot.drop, step=3)
    outcome = run_command("Put Rock #12 on the shelf", world, PLANS, faulty, events=record)
    assert faulty.fired_at is not None
    held = [s for s in starts if s.holding]
    assert held[2].index == faulty.fired_at  # the third primitive that started held
    assert outcome.status == "done", outcome.failure
    assert outcome.replans >= 1
    assert world.on("Rock #12") == "shelf"


def test_robot_time_runs_out_as_a_traced_failure() -> None:
    world, robot = _setup()
    outcome = run_command("Put Rock #12 on the shelf", world, PLANS, robot, max_seconds=0.5)
    assert outcome.status == "failed"
    assert "not done after 0.5 s of robot time" in outcome.failure
    assert outcome.failure.endswith("while PUT Rock #12 ON shelf")


def test_every_action_the_language_gives_is_a_plan_with_those_arguments() -> None:
    """The language's verbs and the plans' signatures must agree, or a command cannot start."""
    world, _ = _setup()
    commands = [
        "Put Rock #12 on the shelf",
        "pick up the big rock",
        "push the heavy block to the left",
        "PUT THE BIG BAR AT THE CENTER OF THE VEHICLE",
    ]
    for text in commands:
        meaning = understand(text, world)
        assert isinstance(meaning, Understood), text
        plan = PLANS[meaning.action]
        assert set(meaning.args) <= set(plan.args), (text, meaning.args, plan.args)
