"""TOTE loops: each of the four exits in a scripted situation, and monitor scopes (4.2-4.4)."""

from __future__ import annotations

from runtime.executive import (
    Executive,
    PrimitiveStarted,
    ScopeChanged,
    Status,
    TipFinished,
    parse_plans,
)
from runtime.world import WorldModel
from tests.runtime.executive.fake_robot import PALM_HEIGHT, FakeRobot, small_world

EXITS = """
plans:
  GO:
    args: [Z]
    primitive: "MOVE_TO(POINT(0.3, 0.0, Z), 0.2)"
    until: "ARRIVED(0.001) then done"
    while: "NOT SEES('ahead', 0.05) if-fail fail 'the hand would hit the table'"
    if-fail: "fail 'the arm did not move'"
    default-end: "ELAPSED > 5 then fail 'too slow'"
  GRIP:
    primitive: "CLOSE_JAWS(0.05, 20)"
    until: "JAW_FORCE > 5 then SETHELD('Rock #12'); done"
    default-end: "GAP < 0.005 then fail 'closed on nothing'"
"""


def run(text: str, action: str, robot: FakeRobot | None = None, **args: object):
    world = WorldModel(small_world())
    robot = robot or FakeRobot.from_world(small_world())
    events: list[object] = []
    executive = Executive(parse_plans(text), world, robot, events.append)
    executive.start(action, **args)
    for _ in range(2000):
        if executive.tick().status is not Status.RUNNING:
            break
    return executive.report(), events, robot, executive


def exits(events: list[object]) -> list[tuple[str, str]]:
    return [(e.node, e.exit) for e in events if isinstance(e, TipFinished)]


def test_until_is_the_intended_exit():
    report, events, robot, _ = run(EXITS, "GO", Z=0.8)
    assert report.status is Status.DONE and exits(events) == [("1 GO", "until")]
    assert abs(robot.hand[2] - 0.8) < 1e-9
    assert len(robot.log) == 10  # 0.1 m at 0.2 m/s in 0.05 s increments


def test_while_must_hold_throughout():
    report, events, robot, _ = run(EXITS, "GO", Z=0.55)  # the palm nears the table top
    assert exits(events) == [("1 GO", "while")]
    assert report.failure == "GO failed: the hand would hit the table"
    palm_to_table = robot.hand[2] + PALM_HEIGHT - 0.625
    assert palm_to_table < 0.05 <= palm_to_table + 0.01  # stopped at the first tick it saw it


def test_if_fail_is_the_position_monitor():
    robot = FakeRobot.from_world(small_world(), stall_at=3)
    report, events, robot, _ = run(EXITS, "GO", robot, Z=0.8)
    assert exits(events) == [("1 GO", "if-fail")]
    assert report.failure == "GO failed: the arm did not move"
    # two increments moved the hand (to t = 0.1 s); at t = 0.35 s it has not moved for 0.25 s
    assert len(robot.log) == 7


def test_default_end_stops_a_grasp_on_nothing():
    report, events, robot, _ = run(EXITS, "GRIP")
    assert exits(events) == [("1 GRIP", "default-end")]
    assert report.failure == "GRIP failed: closed on nothing"
    assert robot.gap < 0.005


SCOPES = """
plans:
  TOP: {subplans: [T1(), HIGH(), T5()]}
  HIGH:
    while: "Z(HAND) > LIMIT if-fail fail 'the hand went below {LIMIT}'"
    args: ["LIMIT = 0.7"]
    subplans: [T2(), SUB(), T4()]
  SUB: {subplans: [T3()]}
  T1: &wait {primitive: WAIT(), until: "ELAPSED >= 0.1 then done"}
  T2: *wait
  T3: *wait
  T4: *wait
  T5: *wait
  DIP:
    subplans: [T1(), LOW(), "DOWN(0.65)"]
  LOW:
    while: "Z(HAND) > 0.7 if-fail fail 'the hand went below 0.7'"
    subplans: [T2(), "DOWN(0.65)", T4()]
  DOWN:
    args: [Z]
    primitive: "MOVE_TO(POINT(0.3, 0.0, Z), 0.2)"
    until: "ARRIVED(0.001) then done"
"""


def test_a_monitor_on_a_high_node_lives_over_all_its_descendants_and_no_longer():
    seen: dict[str, list[str]] = {}
    scope: list[tuple[str, bool]] = []
    times: dict[tuple[str, bool], float] = {}
    starts: dict[str, float] = {}
    executive: Executive

    def record(event: object) -> None:
        if isinstance(event, PrimitiveStarted):
            seen[event.node] = [m.owner.name for m in executive.loop.monitors]
        if isinstance(event, ScopeChanged):
            scope.append((event.node.split()[1], event.active))
            times[(event.node.split()[1], event.active)] = event.time
        if isinstance(event, PrimitiveStarted):
            starts[event.node] = executive.robot.readings().time

    world = WorldModel(small_world())
    executive = Executive(parse_plans(SCOPES), world, FakeRobot.from_world(small_world()), record)
    executive.start("TOP")
    while executive.tick().status is Status.RUNNING:
        pass
    assert executive.report().status is Status.DONE
    # SUB has no monitor of its own: T3 sees HIGH's, as T2 and T4 do; T1 and T5 see none
    assert seen == {"T1": [], "T2": ["HIGH"], "T3": ["HIGH"], "T4": ["HIGH"], "T5": []}
    # established climbing from T1 (TOP), T2 (HIGH), T3 (SUB); removed after T3, T4, T5
    assert scope == [
        ("TOP", True), ("HIGH", True), ("SUB", True), ("SUB", False), ("HIGH", False),
        ("TOP", False),
    ]  # fmt: skip
    # HIGH's monitor is established when T2 starts and removed when T4 ends (before T5)
    assert times[("HIGH", True)] == starts["T2"] > starts["T1"]
    assert starts["T4"] < times[("HIGH", False)] <= starts["T5"]


def test_a_monitor_fires_in_a_descendant_but_not_outside_its_scope():
    report, events, robot, _ = run(SCOPES, "DIP")
    assert exits(events)[-1] == ("6 DOWN", "monitor")
    assert report.failure == ("DOWN failed: the hand went below 0.7, while LOW, while DIP")
    # the same motion after LOW's scope (node 4 DOWN, outside) was never reached
    assert all(node != "4 DOWN" for node, _ in exits(events))


def test_retry_reruns_the_primitive_a_bounded_number_of_times():
    text = EXITS.replace("if-fail: \"fail 'the arm did not move'\"", 'if-fail: "retry"')
    robot = FakeRobot.from_world(small_world(), stall_at=1)
    report, events, robot, _ = run(text, "GO", robot, Z=0.8)
    assert exits(events) == [("1 GO", "if-fail")] * 4
    assert (
        report.steps == 4 and report.failure == "GO failed: still failing after 3 retries (IF-FAIL)"
    )
