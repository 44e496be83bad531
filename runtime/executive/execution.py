"""The executive: planning, then execution following the time-links (seed 003 section 4).

:class:`Executive` is driven through ``start(action, **args)``, ``tick()`` and ``report()``:

* ``start`` makes the command node (no planning, no motion);
* while planning, each ``tick`` expands one whole level of the net (breadth first, one
  :meth:`~runtime.executive.planner.Planner.expand_one` cycle per node; the time chain is a
  complete plan after every cycle). A missing fact suspends planning: the surveillance plan
  named by ``needs`` (of the expanding node's plan or an ancestor's) is planned and executed
  by a child executive, one tick at a time, then planning resumes (plan-time execution, 4.5.1);
* once the net is complete, each ``tick`` is one TOTE tick of the current tip: at most one
  ``Robot.act`` (tips that exit at their first Test cost no tick of their own);
* entering a first son establishes the monitors of the fathers its climb reaches; when a
  last son finishes, the fathers whose scope ends finish too (4.4). When a node finishes its
  hypothetical changes are compared with what is sensed and made actual
  (:mod:`~runtime.executive.ledger`); a mismatch fails the node;
* ``plan NAME(args)`` in an exit (execution-time planning, 4.5.2) halts the motion, plans and
  executes NAME in a child executive from the current world model, then re-runs the
  interrupted tip from its start; at most :data:`MAX_REPLANS` re-plans per task;
* a branch node chooses the first alternative whose ``when`` holds now (4.6);
* a failure is traced from the failed node to the root (3.7).

Why this module is long: the Executive is one state machine (planning levels, TOTE ticks,
child executives for surveys and re-plans, scopes, endings) whose transitions share its
private state; split across modules they would reach into each other's attributes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from compiler.errors import PomdpcError
from runtime.executive.events import (
    Event,
    EventSink,
    MonitorFired,
    NodeExpanded,
    NodeFinished,
    PlanTimeExecution,
    PrimitiveStarted,
    Replanned,
    Report,
    ScopeChanged,
    Status,
    TipFinished,
)
from runtime.executive.expressions import Call, Value
from runtime.executive.ledger import Ledger
from runtime.executive.monitors import Scopes
from runtime.executive.net import Node, ProceduralNet
from runtime.executive.planner import Planner, PlanningFailed, Step, Stuck, error_text
from runtime.executive.plans import PlanLibrary
from runtime.executive.robot import Readings, Robot
from runtime.executive.statements import Ask, Change, Done, Fail, PlanStatement, Retry, render
from runtime.executive.tokens import ExpressionError
from runtime.executive.tote import Exit, Monitor, ToteLoop
from runtime.executive.vocabulary import MissingFact, Situation, holding
from runtime.world import WorldModel

__all__ = ["MAX_REPLANS", "MAX_RETRIES", "Executive"]

#: Execution-time re-plans allowed per task before it fails.
MAX_REPLANS = 3
#: ``retry`` exits allowed per tip.
MAX_RETRIES = 3
#: Tips that may start and end within one tick without a motion (a guard against loops).
MAX_TRANSITIONS = 1000


@dataclass
class _Shared:
    """Counters and the trace, shared by an executive and the children it runs."""

    events: EventSink | None
    steps: int = 0
    replans: int = 0
    ledger: Ledger = field(default_factory=Ledger)
    trace: list[str] = field(default_factory=list)

    def emit(self, event: Event, line: str | None = None) -> None:
        if line is not None:
            self.trace.append(line)
        if self.events is not None:
            self.events(event)


class Executive:
    """Plans and executes one symbolic action on a robot.

    Parameters
    ----------
    plans : PlanLibrary
        The skeleton plans (:func:`~runtime.executive.load_plans`).
    world : WorldModel
        What the robot believes; changed as the task runs.
    robot : Robot
        Where the primitives go.
    events : callable, optional
        Receives each :mod:`~runtime.executive.events` record as it happens.
    """

    def __init__(
        self,
        plans: PlanLibrary,
        world: WorldModel,
        robot: Robot,
        events: EventSink | None = None,
        *,
        _shared: _Shared | None = None,
        _inherited: tuple[Monitor, ...] = (),
    ):
        self.plans, self.world, self.robot = plans, world, robot
        self.planner = Planner(plans, world)
        self.shared = _shared or _Shared(events)
        self.inherited = _inherited
        self.net: ProceduralNet | None = None
        self.status = Status.RUNNING
        self.failure: str | None = None
        self.question: str | None = None
        self.planning = False
        self.cursor: Node | None = None
        self.loop: ToteLoop | None = None
        self.branches: list[Node] = []
        self.scopes: Scopes[Monitor] = Scopes(self._monitors_of, _inherited)
        self.child: Executive | None = None
        self.resume: Node | None = None  # the tip to re-run once the child is done
        self.child_context: Node | None = None
        self.retries: dict[int, int] = {}
        self.surveyed: set[tuple] = set()

    # -- the interface --------------------------------------------------------------------
    def start(self, action: str, **args: Value) -> None:
        """Make the command node ``action(args)``; planning starts at the next tick.

        Raises
        ------
        PlanError
            For an unknown action or argument (a did-you-mean hint).
        RuntimeError
            If a task was started already (one task per executive).
        """
        if self.net is not None:
            raise RuntimeError("this executive has a task already: make a new one")
        try:
            self.net = self.planner.command(action, args, self.robot.readings())
        except PlanningFailed as exc:
            self.net = ProceduralNet(action, dict(args), Step(self.plans[action]))
            self._fail(exc.node, exc.message)
            return
        self.planning = True

    def tick(self) -> Report:
        """One control period: a planning level, or one TOTE tick (at most one act)."""
        if self.net is None:
            raise RuntimeError("Executive.tick() before start()")
        if self.status is not Status.RUNNING:
            return self.report()
        if self.child is not None:
            self._tick_child()
        elif self.planning:
            self._plan_level()
        else:
            self._execute_tick()
        return self.report()

    def plan(self) -> Report:
        """Tick until planning is over (surveillance motions included); for ``--plan-only``."""
        while self.status is Status.RUNNING and (self.planning or self.child is not None):
            if not self.planning and self.child is not None and self.cursor is not None:
                break  # an execution-time child: planning was over already
            self.tick()
        return self.report()

    def give_up(self, reason: str) -> Report:
        """End a running task as failed: ``reason`` traced from the node now running to the top.

        For the caller's own limits (``pomdpc do --max-seconds``); a corrective plan running
        at the time is given up first, so the trace passes through it.

        Parameters
        ----------
        reason : str
            Why, e.g. ``"not done after 120 s of robot time"``.

        Returns
        -------
        Report
        """
        if self.status is not Status.RUNNING or self.net is None:
            return self.report()
        if self.child is not None:
            self.child.give_up(reason)
            self._tick_child()  # takes the child's failure, traced through its context
            return self.report()
        node = self.loop.node if self.loop is not None else self.cursor
        self._fail(node if node is not None and node.id != 0 else self.net.root, reason)
        return self.report()

    def report(self) -> Report:
        """The task's state now."""
        return Report(self.status, self.shared.steps, self.shared.replans, self.failure,
                      self.question, tuple(self.shared.trace))  # fmt: skip

    def render(self) -> str:
        """The procedural net level by level with each node's goal, then the time chain."""
        if self.net is None:
            return "(no task)"
        return self.net.render(self._goal)

    # -- planning -------------------------------------------------------------------------
    def _plan_level(self) -> None:
        assert self.net is not None
        top = self.net.top
        level = _depth(top) if top is not None else 0
        while self.net.top is not None and _depth(self.net.top) == level:
            node = self.net.top
            try:
                sons = self.planner.expand_one(self.net, self.robot.readings())
            except MissingFact as missing:
                self._survey(node, missing)
                return
            except PlanningFailed as exc:
                self._fail(exc.node, exc.message)
                return
            except Stuck as exc:
                self._clarify(exc.question)
                return
            labels = tuple(s.label for s in sons)
            line = f"expand {node.label}" + (f" -> {', '.join(labels)}" if labels else " (tip)")
            self.shared.emit(NodeExpanded(node.label, labels), line)
        if self.net.complete:
            self.planning = False
            self.cursor = self.net.start.next

    def _survey(self, node: Node, missing: MissingFact) -> None:
        """Plan-time execution: run the surveillance plan ``needs`` names for the fact."""
        fact = f"{missing.fact[1]} of {missing.fact[0]}"
        for owner in (node, *node.ancestors()):
            step = owner.spec
            plan = step.plan if isinstance(step, Step) else None
            if plan is None:
                continue
            situation = Situation(
                owner.params, self.planner.view_before(owner), self.robot.readings()
            )
            for wanted, surveillance in plan.needs:
                try:
                    values = tuple(a.evaluate(situation) for a in wanted.args)
                except EVALUATION_ERRORS:
                    continue
                if wanted.function != missing.function or values != tuple(missing.arguments):
                    continue
                key = (missing.function, values)
                if key in self.surveyed:
                    self._fail(node, f"the {fact} is still unknown after {surveillance.function}")
                    return
                self.surveyed.add(key)
                line = f"plan-time execution: {surveillance.function} for the {fact}"
                self.shared.emit(PlanTimeExecution(surveillance.function, fact), line)
                self._spawn(surveillance, situation, node)
                return
        self._clarify(f"I do not know the {fact}: where is it?")

    # -- execution ------------------------------------------------------------------------
    def _execute_tick(self) -> None:
        assert self.net is not None
        for _ in range(MAX_TRANSITIONS):
            if self.status is not Status.RUNNING or self.child is not None:
                return
            if self.loop is None and not self._advance():
                return
            assert self.loop is not None
            readings = self.robot.readings()
            try:
                exit_ = self.loop.test(readings)
            except EVALUATION_ERRORS as exc:
                self._fail(self.loop.node, error_text(exc))
                return
            if exit_ is None:
                self.robot.act(self.loop.operate(readings))
                return
            self._exit(exit_, readings)
        self._fail(self.net.root, f"{MAX_TRANSITIONS} steps ended without any motion")

    def _advance(self) -> bool:
        """Move the cursor to the next tip and start its loop; False when nothing is left."""
        assert self.net is not None
        while self.loop is None:
            node = self.cursor
            assert node is not None
            if node is self.net.end:
                self.status = Status.DONE
                self.shared.trace.append(f"done: {self._goal(self.net.root)}")
                return False
            if node.id == 0:  # the END of an alternative: back to the branch node's chain
                self.cursor = self.branches.pop().next
                continue
            self._enter(node)
            if node.alternatives:
                self._branch(node)
                continue
            step = node.spec
            if isinstance(step, Step) and step.plan is not None and step.plan.is_tip:
                if not self._start_loop(node):
                    return False
            elif not self._finish_tip(node):
                return False
        return True

    def _enter(self, node: Node) -> None:
        time = self.robot.readings().time
        for started in (node, *self.scopes.enter(node)):
            if isinstance(started.spec, Step) and started.spec.started < 0:
                started.spec.started = self.shared.ledger.count
            if started is not node:
                self.shared.emit(ScopeChanged(started.label, True, time))

    def _branch(self, node: Node) -> None:
        situation = Situation(node.params, self.planner.view_before(node), self.robot.readings())
        for alternative in node.alternatives:
            try:
                chosen = alternative.spec.evaluate(situation) is True  # type: ignore[attr-defined]
            except EVALUATION_ERRORS as exc:
                self._fail(node, error_text(exc))
                return
            if chosen:
                self.shared.trace.append(
                    f"branch {node.label}: alternative {alternative.index + 1}"
                )
                self.branches.append(node)
                self.cursor = alternative.start.next
                return
        self._fail(node, "no alternative applies")

    def _start_loop(self, node: Node) -> bool:
        step = node.spec
        assert isinstance(step, Step) and step.plan is not None
        readings = self.robot.readings()
        try:
            self.loop = ToteLoop(node, step.plan, self.planner.view_before(node), readings,
                                 self.scopes.monitors)  # fmt: skip
        except EVALUATION_ERRORS as exc:
            self._fail(node, error_text(exc))
            return False
        self.shared.steps += 1
        event = PrimitiveStarted(self.shared.steps, node.name, holding(readings))
        self.shared.emit(
            event, f"step {self.shared.steps}: {node.label} {step.plan.primitive.function}"
        )
        return True

    def _exit(self, exit_: Exit, readings: Readings) -> None:
        loop = self.loop
        assert loop is not None
        tip = loop.node
        self.shared.emit(TipFinished(tip.label, exit_.kind, loop.ticks),
                         f"  {tip.label} exit {exit_.kind}: {exit_.text}")  # fmt: skip
        if exit_.kind == "monitor":
            self.shared.emit(MonitorFired(exit_.owner.label, tip.label, exit_.text))
        situation = loop.situation(readings, exit_.owner.params)
        outcome: object = None
        for statement in exit_.statements:
            if isinstance(statement, Change):
                try:
                    self._actual(statement.call, situation)
                except EVALUATION_ERRORS as exc:
                    self._fail(tip, error_text(exc))
                    return
            else:
                outcome = statement
                break
        self.loop = None
        if outcome is None:
            outcome = Done(0) if exit_.kind == "until" else Fail(0, _default_message(exit_))
        if isinstance(outcome, Done):
            self._finish_tip(tip)
        elif isinstance(outcome, Fail):
            self._fail(tip, render(outcome.message, dict(exit_.owner.params)))
        elif isinstance(outcome, Ask):
            self._clarify(render(outcome.question, dict(exit_.owner.params)))
        elif isinstance(outcome, Retry):
            self.retries[tip.id] = self.retries.get(tip.id, 0) + 1
            if self.retries[tip.id] > MAX_RETRIES:
                self._fail(tip, f"still failing after {MAX_RETRIES} retries ({exit_.text})")
            else:
                self._start_loop(tip)
        elif isinstance(outcome, PlanStatement):
            if self.shared.replans >= MAX_REPLANS:
                self._fail(tip, f"gave up after {MAX_REPLANS} re-plans ({exit_.text})")
                return
            self.shared.replans += 1
            self.shared.emit(Replanned(outcome.call.function, self.shared.replans),
                             f"execution-time planning: {outcome.call.function} "
                             f"(re-plan {self.shared.replans}) after '{exit_.text}'")  # fmt: skip
            self.resume = tip
            self._spawn(outcome.call, situation, exit_.owner)

    def _actual(self, call: Call, situation: Situation) -> None:
        """An actual world-model change (THEN / IF-FAIL statements)."""
        values = [arg.evaluate(situation) for arg in call.args]
        self.shared.ledger.change(self.world, situation.changes(call.function, values))

    def _finish_tip(self, tip: Node) -> bool:
        """The tip ended as intended: it and the fathers whose scope ends finish."""
        if not self._finish_node(tip):
            return False
        time = self.robot.readings().time
        for father in self.scopes.leave(tip):
            self.shared.emit(ScopeChanged(father.label, False, time))
            if not self._finish_node(father):
                return False
        self.cursor = tip.next
        return True

    def _finish_node(self, node: Node) -> bool:
        """Compare the node's hypothetical changes with the sensed world; make them actual."""
        step = node.spec
        if not isinstance(step, Step) or step.layer is None:
            self.shared.emit(NodeFinished(node.label))
            return True
        ledger = self.shared.ledger
        mismatches = ledger.settle(self.world, step.layer, self.robot.readings(), step.started)
        if mismatches:
            self._fail(node, "not as planned: " + "; ".join(str(m) for m in mismatches))
            return False
        step.layer = None
        self.shared.emit(NodeFinished(node.label))
        return True

    # -- children: plan-time execution and execution-time planning ------------------------
    def _spawn(self, call: Call, situation: Situation, context: Node) -> None:
        plan = self.plans[call.function]
        try:
            values = [arg.evaluate(situation) for arg in call.args]
        except EVALUATION_ERRORS as exc:
            self._fail(context, error_text(exc))
            return
        inherited = tuple(m for m in self.scopes.monitors if m.owner.father is None)
        child = Executive(self.plans, self.world, self.robot, _shared=self.shared,
                          _inherited=inherited if not self.planning else ())  # fmt: skip
        child.start(plan.name, **dict(zip(plan.args, values, strict=False)))
        self.child, self.child_context = child, context

    def _tick_child(self) -> None:
        child = self.child
        assert child is not None and self.child_context is not None
        report = child.tick()
        if report.status is Status.RUNNING:
            return
        context, self.child = self.child_context, None
        if report.status is Status.DONE:
            if self.resume is not None:
                tip, self.resume = self.resume, None
                self._start_loop(tip)
            return
        if report.status is Status.CLARIFY:
            self._clarify(report.question or "")
            return
        self.status = Status.FAILED
        self.failure = (report.failure or "") + "".join(
            f", while {self._goal(n)}" for n in (context, *context.ancestors())
        )
        self._rollback_all()

    # -- endings --------------------------------------------------------------------------
    def _fail(self, node: Node, message: str) -> None:
        """Fail the task with the message traced from ``node`` to the top (3.7)."""
        self.status = Status.FAILED
        self.failure = f"{node.name} failed: {message}" + "".join(
            f", while {self._goal(n)}" for n in node.ancestors()
        )
        self.shared.trace.append(f"failed: {self.failure}")
        self.loop = None
        self._rollback_all()

    def _clarify(self, question: str) -> None:
        self.status, self.question = Status.CLARIFY, question
        self.shared.trace.append(f"clarify: {question}")
        self._rollback_all()

    def _rollback_all(self) -> None:
        """Remove every hypothetical layer still open: the model keeps only what happened."""
        if self.net is None:
            return
        for node in self.net.nodes():
            step = node.spec
            if isinstance(step, Step) and step.layer is not None:
                if not getattr(step.layer, "closed", False):
                    self.world.rollback(step.layer)
                step.layer = None

    @staticmethod
    def _goal(node: Node) -> str:
        step = node.spec
        return step.goal if isinstance(step, Step) and step.goal else node.name

    def _monitors_of(self, node: Node) -> list[Monitor]:
        step = node.spec
        if not isinstance(step, Step) or step.plan is None or step.plan.is_tip:
            return []
        return [Monitor(node, clause) for clause in step.plan.monitors]


#: What evaluating an expression may raise: its own errors, a missing fact, and a world
#: model's question about something it does not know (an unknown object's name).
EVALUATION_ERRORS = (ExpressionError, MissingFact, PomdpcError)


def _depth(node: Node) -> int:
    return sum(1 for _ in node.ancestors())


def _default_message(exit_: Exit) -> str:
    if exit_.kind == "if-fail":
        return "the arm did not move (stalled)"
    if exit_.kind == "timeout":
        return f"no exit condition met ({exit_.text})"
    if exit_.kind == "default-end":
        return f"default end: {exit_.text.split(' then')[0].split(' THEN')[0]}"
    condition = exit_.text.split(" if-fail")[0].split(" IF-FAIL")[0]
    return f"'{condition}' no longer holds"
