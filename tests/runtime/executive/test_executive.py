"""The executive on the manipulation plans with the kinematic fake robot (issue 12)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from runtime.executive import (
    Executive,
    MonitorFired,
    PlanError,
    PlanTimeExecution,
    PrimitiveStarted,
    Replanned,
    Status,
    TipFinished,
    load_plans,
    parse_plans,
)
from runtime.world import WorldModel
from tests.conftest import PROJECT
from tests.runtime.executive.fake_robot import FakeRobot, small_world

PLANS = load_plans(Path(PROJECT) / "building_blocks" / "plans")
SHELF_TOP = 0.73


class Task:
    """One PUT run: the world model, the fake robot, the executive and every event."""

    def __init__(self, rock_at: str = "[0.55, 0.12]", true_at: str = "", drop_at_held=None,
                 drop_every_held=None, **robot_options):  # fmt: skip
        description = small_world(rock_at, true_at)
        self.world = WorldModel(description)
        self.robot = FakeRobot.from_world(description, **robot_options)
        self.events: list[object] = []
        self.held_starts = 0
        self.drop_at_held, self.drop_every_held = drop_at_held, drop_every_held
        self.executive = Executive(PLANS, self.world, self.robot, self.record)

    def record(self, event: object) -> None:
        self.events.append(event)
        if isinstance(event, PrimitiveStarted) and event.holding:
            self.held_starts += 1  # the --drop-at-step K fault of the CLI, by the lead's rule
            if self.held_starts == self.drop_at_held or event.node == self.drop_every_held:
                self.robot.drop_at = self.robot.acts + 5

    def run(self, action: str = "PUT", **args: object):
        self.executive.start(action, **(args or {"OBJ": "Rock #12", "DEST": "shelf"}))
        for _ in range(20000):
            if self.executive.tick().status is not Status.RUNNING:
                break
        return self.executive.report()

    def started(self) -> list[str]:
        return [e.node for e in self.events if isinstance(e, PrimitiveStarted)]


def on_shelf(robot: FakeRobot) -> bool:
    x, y, z = robot.boxes["Rock #12"].center
    return 0.2 <= x <= 0.5 and -0.65 <= y <= -0.45 and abs(z - (SHELF_TOP + 0.0225)) < 1e-6


def test_put_rock_12_on_the_shelf():
    task = Task()
    report = task.run()
    assert (report.status, report.steps, report.replans) == (Status.DONE, 11, 0)
    assert task.started() == [
        "OPEN", "APPROACH", "ALIGN", "LOWER", "GRASP", "LIFT", "RAISE", "TRAVEL", "PLACE",
        "RELEASE", "RETRACT",
    ]  # fmt: skip
    assert on_shelf(task.robot)
    assert math.dist(task.world.location("Rock #12"), task.robot.boxes["Rock #12"].center) < 0.01
    assert task.world.held() is None and task.world.layers == ()  # nothing hypothetical left


def test_hypothetical_changes_are_seen_by_later_nodes_only():
    task = Task()
    task.executive.start("PUT", OBJ="Rock #12", DEST="shelf")
    task.executive.plan()
    net, planner = task.executive.net, task.executive.planner
    by_name = {n.name: n for n in net.nodes()}
    assert planner.view_before(by_name["APPROACH"]).held() is None
    assert planner.view_before(by_name["TRAVEL"]).held() == "Rock #12"  # PICKUP's layer
    target = net.root.params["TARGET"]
    assert planner.view_before(by_name["RETRACT"]).location("Rock #12") == pytest.approx(
        task.world.view([]).location("Rock #12")
    )  # PUTDOWN's own SETLOC is not seen inside PUTDOWN
    assert task.world.location("Rock #12") == pytest.approx(target)  # the whole stack
    assert task.world.view([]).location("Rock #12") == pytest.approx((0.55, 0.12, 0.6475))
    task.executive._rollback_all()
    assert task.world.layers == ()


LOCATING = ["SCAN", *["SIDE", "SWEEP_IN", "SIDE", "SWEEP_BACK"] * 3]


@pytest.mark.parametrize("shift", [(0.0, 0.0), (0.05, -0.03), (-0.04, 0.06)])
def test_a_drop_during_carry_is_replanned_and_the_task_completes(shift):
    # the third primitive started holding the rock is TRAVEL; the rock falls `shift` aside
    task = Task(drop_at_held=3, drop_shift=shift)
    report = task.run()
    assert report.status is Status.DONE and report.replans == 1, report.failure
    fired = [e for e in task.events if isinstance(e, MonitorFired)]
    assert [(e.owner, e.node) for e in fired] == [("4 CARRY", "13 TRAVEL")]
    assert [e.plan for e in task.events if isinstance(e, Replanned)] == ["PICKUP"]
    # DROPPED made the location unknown: planning PICKUP ran LOCATE first (plan-time
    # execution inside execution-time planning), then PICKUP, then the interrupted TRAVEL
    # again from its start
    surveys = [e.plan for e in task.events if isinstance(e, PlanTimeExecution)]
    assert surveys == ["LOCATE"]
    assert task.started()[7:] == [
        "TRAVEL", *LOCATING, "OPEN", "APPROACH", "ALIGN", "LOWER", "GRASP", "LIFT", "TRAVEL",
        "PLACE", "RELEASE", "RETRACT",
    ]  # fmt: skip
    assert task.robot.dropped_at is not None and on_shelf(task.robot)


def test_locate_finds_the_centre_of_a_knocked_object():
    task = Task(drop_at_held=3, drop_shift=(0.05, -0.03))
    found: list[tuple] = []

    def record(event: object) -> None:
        task.record(event)
        if isinstance(event, PrimitiveStarted) and event.node == "OPEN" and task.robot.dropped_at:
            actual = task.world.view([]).location("Rock #12")  # the base: no hypothesis
            found.append((actual, task.robot.boxes["Rock #12"].center))

    task.executive.shared.events = record
    assert task.run().status is Status.DONE
    estimate, truth = found[0]
    assert math.dist(estimate, truth) < 0.005  # three chords centre it within 5 mm


def test_re_plans_are_bounded():
    task = Task(drop_every_held="TRAVEL")
    report = task.run()
    assert report.status is Status.FAILED and report.replans == 3
    assert report.failure.startswith("TRAVEL failed: gave up after 3 re-plans (HOLDING")
    assert report.failure.endswith(
        ", while CARRY Rock #12 to shelf, while TRANSFER Rock #12, while PUT Rock #12 ON shelf"
    )
    assert task.world.layers == ()


def test_failure_message_traced_to_the_top():
    acts_at_travel = []

    def record(event: object) -> None:
        task.record(event)
        if isinstance(event, PrimitiveStarted) and event.node == "TRAVEL":
            acts_at_travel.append(task.robot.acts)
            task.robot.stall_at = task.robot.acts + 3  # the arm stops moving while carrying

    task = Task()
    task.executive.shared.events = record
    report = task.run()
    assert acts_at_travel, "TRAVEL never started"
    assert report.status is Status.FAILED
    assert report.failure == (
        "TRAVEL failed: the arm did not move, while CARRY Rock #12 to shelf, "
        "while TRANSFER Rock #12, while PUT Rock #12 ON shelf"
    )


def test_a_drop_while_lowering_onto_the_place_is_picked_up_again():
    task = Task(drop_at_held=4)  # the rock falls while PLACE lowers it onto the shelf
    report = task.run()
    assert task.robot.dropped_at is not None
    assert report.status is Status.DONE, report.failure
    assert report.replans == 1 and on_shelf(task.robot)


def test_plan_time_execution_locates_an_object_of_unknown_location():
    task = Task("unknown", true_at="[0.47, 0.05]")
    assert task.world.location("Rock #12") is None
    report = task.run()
    assert report.status is Status.DONE, report.failure
    events = task.events
    survey = next(i for i, e in enumerate(events) if isinstance(e, PlanTimeExecution))
    assert events[survey].plan == "LOCATE" and events[survey].fact == "location of Rock #12"
    # planning was suspended at the command node: LOCATE was planned and its scan ran (the
    # first primitive of all) before PUT's expansion resumed
    scan = next(i for i, e in enumerate(events) if isinstance(e, TipFinished))
    put = next(i for i, e in enumerate(events) if getattr(e, "node", "") == "1 PUT")
    assert survey < scan < put and events[scan].node == "2 SCAN"
    assert events[scan].exit == "until" and task.started()[0] == "SCAN"
    assert on_shelf(task.robot)


def test_no_room_on_the_destination_asks_the_user():
    task = Task()
    for i in range(16):  # something the model cannot name covers the whole shelf
        for j in range(11):
            task.world.set_occup((0.2 + 0.02 * i, -0.65 + 0.02 * j, 0.74), "<obstacle>")
    assert task.world.free_spot("shelf", "Rock #12") is None
    report = task.run()
    assert report.status is Status.CLARIFY
    assert report.question == "There is no room on the shelf: where should I put Rock #12?"
    assert report.steps == 0 and task.world.layers == ()


def test_a_heavy_object_is_pushed_not_lifted_and_cannot_go_up():
    report = Task().run(OBJ="heavy block", DEST="shelf")
    assert report.status is Status.FAILED
    assert report.failure == (
        "PUSH failed: heavy block is too heavy to lift onto the shelf: it can only be pushed "
        "along its surface, while PUT heavy block ON shelf"
    )


def test_unknown_action_and_arguments_are_user_errors():
    task = Task()
    with pytest.raises(PlanError, match=r"unknown action 'PUTT' \(did you mean 'PUT'\?\)"):
        task.executive.start("PUTT", OBJ="Rock #12")
    with pytest.raises(PlanError, match=r"PUT has no argument 'DST' \(did you mean 'DEST'\?\)"):
        task.executive.start("PUT", OBJ="Rock #12", DST="shelf")


def test_promised_changes_are_compared_with_the_sensed_world():
    plans = parse_plans("""
plans:
  FAKEPICK: {subplans: [NAP()], changes: ["SETHELD('Rock #12')"]}
  NAP: {primitive: WAIT(), until: "ELAPSED >= 0.1 then done"}
""")
    world = WorldModel(small_world())
    executive = Executive(plans, world, FakeRobot.from_world(small_world()))
    executive.start("FAKEPICK")
    while executive.tick().status is Status.RUNNING:
        pass
    report = executive.report()
    assert report.failure == (
        "FAKEPICK failed: not as planned: HOLDING(hand): expected 'Rock #12', sensed None"
    )
    assert world.held() is None and world.layers == ()


BRANCHING = """
plans:
  TASK: {subplans: ["DOWN(0.8)", CHOOSE()]}
  CHOOSE:
    alternatives:
      - when: Z(HAND) > 0.85
        subplans: [HIGH()]
      - when: true
        subplans: [LOW(), LOW()]
  DOWN:
    args: [Z]
    primitive: "MOVE_TO(POINT(0.3, 0.0, Z), 0.2)"
    until: "ARRIVED(0.001) then done"
  HIGH: &nap {primitive: WAIT(), until: "ELAPSED >= 0.1 then done"}
  LOW: *nap
"""


def test_execution_time_branching_chooses_on_the_readings_when_executed():
    plans = parse_plans(BRANCHING)
    world = WorldModel(small_world())
    robot = FakeRobot.from_world(small_world(), hand=(0.3, 0.0, 0.9))
    events: list[object] = []
    executive = Executive(plans, world, robot, events.append)
    executive.start("TASK")
    executive.plan()
    choose = executive.net.root.sons[1]
    # both alternatives were planned (a "flat bottom"); the hand is high at planning time
    assert [[s.name for s in a.sons] for a in choose.alternatives] == [["HIGH"], ["LOW", "LOW"]]
    assert choose.in_chain and executive.net.chain_text() == "START -> 2 DOWN -> 3 CHOOSE -> END"
    while executive.tick().status is Status.RUNNING:
        pass
    # DOWN lowered the hand to 0.8 first, so the second alternative ran
    assert [e.node for e in events if isinstance(e, TipFinished)] == ["2 DOWN", "5 LOW", "6 LOW"]
    assert "branch 3 CHOOSE: alternative 2" in executive.report().trace


def test_an_object_that_is_not_there_fails_clearly():
    report = Task().run(OBJ="Rock #21", DEST="shelf")
    assert report.status is Status.FAILED
    assert report.failure == "PUT failed: unknown object 'Rock #21' (did you mean 'Rock #12'?)"
