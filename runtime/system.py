"""The system of seed 003 Figure 2: a command, understood, planned and executed on a robot.

The fuzzy language translator (:func:`runtime.language.understand`) turns the sentence into a
semantic structure, or into a question when a reference is ambiguous; the planner expands the
skeleton plans into a procedural net (:class:`runtime.executive.Executive`, anytime, one level
per cycle); the execution controller follows the net's time-links and runs each primitive as
a TOTE loop on the robot, re-planning when a monitor fails. :func:`run_command` is that whole
path for one command, on any :class:`~runtime.executive.robot.Robot`: the pybullet arm of
``pomdpc do``, or a scripted robot in the tests.

:class:`DropAtStep` is the fault of ``--drop-at-step K``: it wraps a robot, counts the primitive
actions that start with the object held (the executive's
:class:`~runtime.executive.PrimitiveStarted` events) and, a few ticks into the K-th, calls
``knock`` (the scene's :meth:`~runtime.sim.Scene.knock_held_object`).

Examples
--------
>>> outcome = Outcome("put it", "clarify", question="Which rock do you mean?")
>>> outcome.as_dict()["status"], outcome.as_dict()["question"]
('clarify', 'Which rock do you mean?')
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace

from compiler.errors import Location, PomdpcError
from runtime.executive import (
    Event,
    Executive,
    PlanLibrary,
    Primitive,
    PrimitiveStarted,
    ProceduralNet,
    Readings,
    Robot,
    Status,
)
from runtime.language import Clarify, understand
from runtime.world import WorldModel

__all__ = ["DropAtStep", "Outcome", "net_levels", "run_command"]

#: Ticks into the faulty primitive at which the object is knocked out (about 40 ms at 240 Hz:
#: the motion is under way, as when a real grip slips while carrying).
KNOCK_DELAY_TICKS = 10
#: The robot's clock is read for ``max_seconds`` once every this many ticks.
CLOCK_CHECK_TICKS = 240


@dataclass(frozen=True)
class Outcome:
    """What became of one command.

    Attributes
    ----------
    command : str
        The sentence as given.
    status : str
        ``done``, ``failed``, ``clarify``, or ``planned`` (after planning only).
    understood : str or None
        The canonical semantic structure (``PUT Rock #12 ON shelf``).
    inferred : tuple of str
        Steps the command did not say (``PICKUP Rock #12``).
    question, failure : str or None
        The question (``clarify``) or the failure traced to the root (``failed``).
    steps, replans : int
        Primitive actions executed; execution-time re-plans.
    levels : tuple of tuple of str
        The procedural net after planning, level by level (node labels).
    plan : str
        The time chain after planning, ``START -> ... -> END``.
    robot_seconds, planning_wall_seconds, wall_seconds : float
        Robot time of the execution; wall time of planning; wall time of the whole command.
    notes, trace : tuple of str
        The language's notes (corrected words); the executive's trace, one line per event.
    """

    command: str
    status: str
    understood: str | None = None
    inferred: tuple[str, ...] = ()
    question: str | None = None
    failure: str | None = None
    steps: int = 0
    replans: int = 0
    levels: tuple[tuple[str, ...], ...] = ()
    plan: str = ""
    robot_seconds: float = 0.0
    planning_wall_seconds: float = 0.0
    wall_seconds: float = 0.0
    notes: tuple[str, ...] = ()
    trace: tuple[str, ...] = field(default=(), repr=False)

    def as_dict(self) -> dict[str, object]:
        """The outcome as plain JSON-ready data (lists for tuples)."""
        data = asdict(self)
        data["levels"] = [list(level) for level in self.levels]
        for key in ("inferred", "notes", "trace"):
            data[key] = list(data[key])
        return data


def net_levels(net: ProceduralNet) -> tuple[tuple[str, ...], ...]:
    """The labels of ``net``'s nodes, level by level (level 0 holds the command).

    Parameters
    ----------
    net : ProceduralNet

    Returns
    -------
    tuple of tuple of str
    """
    return tuple(tuple(node.label for node in level) for level in net.levels())


class DropAtStep:
    """A robot whose held object is knocked out during the K-th primitive that starts held.

    Parameters
    ----------
    robot : Robot
        The robot to wrap; every call goes through to it.
    knock : callable
        Takes the held object out of the gripper (``scene.knock_held_object``).
    step : int
        K, counted over the primitive actions that start with the object held (1-based).
    delay_ticks : int
        Ticks into that primitive before the knock.

    Examples
    --------
    >>> knocked = []
    >>> class Still:
    ...     period = 0.01
    ...     def readings(self): return None
    ...     def act(self, primitive): pass
    >>> robot = DropAtStep(Still(), lambda: knocked.append(True), step=2, delay_ticks=1)
    >>> for index in (1, 2):
    ...     robot.on_event(PrimitiveStarted(index, "CARRY", holding=True))
    ...     robot.act(Primitive("WAIT"))
    >>> knocked, robot.fired_at
    ([True], 2)
    """

    def __init__(
        self,
        robot: Robot,
        knock: Callable[[], object],
        step: int,
        delay_ticks: int = KNOCK_DELAY_TICKS,
    ):
        self.robot, self.knock, self.step, self.delay = robot, knock, step, delay_ticks
        self.period = robot.period
        self.held_starts = 0
        self.ticks_left: int | None = None
        self.fired_at: int | None = None  # the primitive index of the knock

    def on_event(self, event: Event) -> None:
        """Count the primitives that start with the object held; arm at the K-th."""
        if isinstance(event, PrimitiveStarted) and event.holding and self.fired_at is None:
            self.held_starts += 1
            if self.held_starts == self.step:
                self.ticks_left, self.armed_index = self.delay, event.index

    def readings(self) -> Readings:
        """The wrapped robot's readings."""
        return self.robot.readings()

    def act(self, primitive: Primitive) -> None:
        """One increment on the wrapped robot, then the knock if it is due."""
        self.robot.act(primitive)
        if self.ticks_left is None:
            return
        self.ticks_left -= 1
        if self.ticks_left <= 0:
            self.knock()
            self.ticks_left, self.fired_at = None, self.armed_index


def run_command(
    text: str,
    world: WorldModel,
    plans: PlanLibrary,
    robot: Robot,
    *,
    plan_only: bool = False,
    max_seconds: float = 120.0,
    events: Callable[[Event], None] | None = None,
    on_planned: Callable[[Outcome], None] | None = None,
) -> Outcome:
    """Understand ``text``, plan it, and (unless ``plan_only``) execute it on ``robot``.

    Parameters
    ----------
    text : str
        The command (``"Put Rock #12 on the shelf"``).
    world : WorldModel
        What the robot believes; changed as the task runs.
    plans : PlanLibrary
        The skeleton plans.
    robot : Robot
        Where the primitive actions go.
    plan_only : bool
        Stop after planning (surveillance motions during planning still run).
    max_seconds : float
        Robot time after which the execution is given up as failed.
    events : callable, optional
        Receives the executive's events.
    on_planned : callable, optional
        Called with the outcome so far (status ``planned``, the net) once planning is over,
        before any execution (``pomdpc do`` prints the net there).

    Returns
    -------
    Outcome

    Raises
    ------
    PomdpcError
        A command that cannot be read or names nothing in the world (``command:1:COL``).
    """
    began = time.perf_counter()
    meaning = understand(text, world)
    if isinstance(meaning, Clarify):
        return Outcome(
            text,
            "clarify",
            question=meaning.question,
            notes=tuple(meaning.notes),
            wall_seconds=time.perf_counter() - began,
        )
    if meaning.action not in plans:
        raise PomdpcError(
            f"the skeleton plans have no plan {meaning.action!r} for this command",
            Location("command", 1, 1),
            f"these plans have {', '.join(sorted(plans.plans))}; give --plans a file that has it",
        )
    executive = Executive(plans, world, robot, events=events)
    executive.start(meaning.action, **meaning.args)
    report = executive.plan()
    assert executive.net is not None
    planned = Outcome(
        text,
        "planned" if report.status is Status.RUNNING else report.status.value,
        understood=meaning.text,
        inferred=tuple(meaning.inferred),
        question=report.question,
        failure=report.failure,
        steps=report.steps,
        replans=report.replans,
        levels=net_levels(executive.net),
        plan=executive.net.chain_text(),
        planning_wall_seconds=time.perf_counter() - began,
        notes=tuple(meaning.notes),
        trace=report.trace,
    )
    if on_planned is not None:
        on_planned(planned)
    if plan_only or report.status is not Status.RUNNING:
        return replace(planned, wall_seconds=time.perf_counter() - began)
    started = robot.readings().time
    ticks = 0
    while report.status is Status.RUNNING:
        report = executive.tick()
        ticks += 1
        # reading the clock costs a sensor sweep: look once per simulated-second's worth
        if ticks % CLOCK_CHECK_TICKS == 0 and robot.readings().time - started > max_seconds:
            report = executive.give_up(f"not done after {max_seconds:g} s of robot time")
    return replace(
        planned,
        status=report.status.value,
        question=report.question,
        failure=report.failure,
        steps=report.steps,
        replans=report.replans,
        robot_seconds=robot.readings().time - started,
        wall_seconds=time.perf_counter() - began,
        trace=report.trace,
    )
