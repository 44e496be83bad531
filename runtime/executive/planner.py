"""The planning interpreter (seed 003 sections 3.3-3.6): skeleton plans grow a procedural net.

Expanding a node interprets its plan's statements against the world model *as seen before
that node*: the base seen through the hypothetical layers of the nodes that finish before it
(its earlier brothers' sub-trees and those of its ancestors' earlier brothers, each sub-tree
in post-order, since a father's changes summarise its sons'). Each new node's
``changes:`` are evaluated there and pushed as its own layer (5.4).

* context dependency (3.4): ``{if, then, else}`` entries are decided while the node expands;
* forward planning (3.6): a ``defer`` entry makes a son ``?`` that stores its condition, and
  gets its name (and plan) only when it is itself expanded, with one more level of the net
  (its earlier brothers' changes) visible;
* backward planning (3.5): ``edit`` operations delete, insert or interchange sub-trees
  already in the net (the nearest node of the named plan, found by climbing the father links
  and searching each ancestor's sub-tree breadth first), or copy features;
* a world-model function whose fact is unknown raises :class:`MissingFact`; one expansion is
  atomic (everything is decided before the net changes), so the executive can run a
  surveillance plan (4.5.1) and call :meth:`Planner.expand_one` again.

Examples
--------
>>> from runtime.executive.plans import parse_plans
>>> library = parse_plans('''
... plans:
...   A: {subplans: [B(), C()]}
...   B: {subplans: [D()]}
...   C: {}
...   D: {}
... ''')
>>> planner = Planner(library, None)
>>> net = planner.command("A", {})
>>> while not net.complete:
...     _ = planner.expand_one(net, None)
>>> net.chain_text()
'START -> 4 D -> 3 C -> END'
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from compiler.errors import PomdpcError, did_you_mean
from runtime.executive.expressions import Call, Value
from runtime.executive.net import Node, ProceduralNet
from runtime.executive.plans import Conditional, Deferred, Edit, Plan, PlanError, PlanLibrary
from runtime.executive.robot import Readings
from runtime.executive.statements import Ask, Fail, PlanStatement, render
from runtime.executive.tokens import ExpressionError
from runtime.executive.vocabulary import Fact, MissingFact, Situation, WorldView
from runtime.world import Layer, WorldModel

__all__ = ["PlanningFailed", "Planner", "Step", "Stuck", "error_text", "layers_before"]


class PlanningFailed(Exception):
    """Planning cannot go on: a ``fail`` entry, or an expression that cannot be evaluated."""

    def __init__(self, message: str, node: Node):
        self.message, self.node = message, node
        super().__init__(message)


class Stuck(Exception):
    """Planning needs an answer only the user can give (an ``ask`` entry, 3.7)."""

    def __init__(self, question: str, node: Node):
        self.question, self.node = question, node
        super().__init__(question)


@dataclass(eq=False)
class Step:
    """What the planner stores at a node (``Node.spec``)."""

    plan: Plan | None  # None while the node is deferred
    deferred: Deferred | None = None
    goal: str = ""
    layer: Layer | None = None
    changes: list[tuple[Fact, Value]] = field(default_factory=list)
    started: int = -1  # the executive's count of actual changes when the node started


class Planner:
    """Grows procedural nets from a plan library over a world model.

    Parameters
    ----------
    library : PlanLibrary
        The skeleton plans.
    world : WorldModel or None
        The world model (None only for nets that ask it nothing).
    """

    def __init__(self, library: PlanLibrary, world: WorldModel | None):
        self.library, self.world = library, world

    # -- the command node -----------------------------------------------------------------
    def command(
        self, action: str, args: Mapping[str, Value], readings: Readings | None = None
    ) -> ProceduralNet:
        """A net holding only the command node ``action`` with its named arguments.

        Raises
        ------
        PlanError
            For an unknown action or argument, or a missing one.
        """
        if action not in self.library:
            raise PlanError(
                f"unknown action '{action}'", hint=did_you_mean(action, self.library.plans)
            )
        plan = self.library[action]
        for name in args:
            if name not in plan.args:
                raise PlanError(
                    f"{action} has no argument '{name}'", hint=did_you_mean(name, plan.args)
                )
        missing = [a for a in plan.args if a not in args and a not in plan.defaults]
        if missing:
            raise PlanError(
                f"{action} needs {', '.join(missing)}", hint=f"{action}({', '.join(plan.args)})"
            )
        net = ProceduralNet(action, {}, Step(plan))
        situation = Situation({}, self.view_before(net.root), readings)
        try:
            net.root.params = self._bind(plan, dict(args), situation)
            self._attach(net.root, readings)
        except (ExpressionError, PomdpcError) as exc:
            raise PlanningFailed(error_text(exc), net.root) from None
        return net

    # -- one expansion cycle --------------------------------------------------------------
    def expand_one(self, net: ProceduralNet, readings: Readings | None) -> list[Node]:
        """Expand the node at the top of the stack (one cycle of Figure 10).

        Returns
        -------
        list of Node
            The new sons (all alternatives' sons for a branch node).

        Raises
        ------
        MissingFact
            Nothing in the net changed; supply the fact and call again.
        PlanningFailed, Stuck
        """
        node = net.top
        assert node is not None and isinstance(node.spec, Step)
        step = node.spec
        params = node.params
        try:
            situation = Situation(params, self.view_before(node), readings)
            if step.deferred is not None:  # forward planning: decide the name now
                call = (
                    step.deferred.then
                    if self._truth(step.deferred.condition, situation)
                    else step.deferred.otherwise
                )
                plan = self.library[call.function]
                params = self._bind(plan, self._args(call, situation), situation)
                situation = Situation(params, situation.world, readings)
            else:
                plan = step.plan
            assert plan is not None
            edits = [
                (e, self._targets(node, e))
                for e in plan.edits
                if e.condition is None or self._truth(e.condition, situation)
            ]
            inserts = {id(e): self._args(e.call, situation) for e, _ in edits if e.call is not None}
            if plan.alternatives:
                branches = [(a, self._sons(a.subplans, situation, node)) for a in plan.alternatives]
            else:
                sons = self._sons(plan.subplans, situation, node)
        except (ExpressionError, PomdpcError) as exc:
            raise PlanningFailed(error_text(exc), node) from None
        # everything is decided: now change the net
        if step.deferred is not None:
            net.rename(node, plan.name, params, Step(plan))
            self._attach(node, readings)
        for edit, targets in edits:
            self._edit(net, node, edit, targets, inserts.get(id(edit)), readings)
        if plan.alternatives:
            made = net.expand_top_alternatives([(a.when, s) for a, s in branches])
            new = [son for alternative in made for son in alternative.sons]
        else:
            new = net.expand_top(sons)
        for son in new:
            self._attach(son, readings)
        return new

    def _sons(
        self, entries: Sequence[object], situation: Situation, node: Node
    ) -> list[tuple[str, dict, Step]]:
        sons: list[tuple[str, dict, Step]] = []
        for entry in entries:
            if isinstance(entry, Conditional):
                branch = entry.then if self._truth(entry.condition, situation) else entry.otherwise
                sons.extend(self._sons(branch, situation, node))
            elif isinstance(entry, Deferred):
                sons.append(("?", dict(situation.params), Step(None, entry)))
            elif isinstance(entry, PlanStatement):
                plan = self.library[entry.call.function]
                params = self._bind(plan, self._args(entry.call, situation), situation)
                sons.append((plan.name, params, Step(plan)))
            elif isinstance(entry, Fail):
                raise PlanningFailed(render(entry.message, dict(situation.params)), node)
            elif isinstance(entry, Ask):
                raise Stuck(render(entry.question, dict(situation.params)), node)
        return sons

    # -- nodes' procedures, goals and layers ----------------------------------------------
    def _attach(self, node: Node, readings: Readings | None) -> None:
        """Render the goal, evaluate features and changes, push the node's layer."""
        step = node.spec
        assert isinstance(step, Step)
        if step.plan is None:
            step.goal = "(to be decided)"
            return
        step.goal = render(step.plan.phrase(), node.params)
        if not step.plan.features and not step.plan.changes:
            return
        situation = Situation(node.params, self.view_before(node), readings)
        try:
            node.features.update({k: e.evaluate(situation) for k, e in step.plan.features.items()})
            step.changes = [
                change
                for call in step.plan.changes
                for change in situation.changes(call.function, self._args(call, situation))
            ]
        except (ExpressionError, MissingFact, PomdpcError) as exc:
            raise PlanningFailed(error_text(exc), node) from None
        if step.changes and self.world is not None:
            step.layer = self.world.push_layer(f"{node.id} {step.goal}")
            for (subject, attribute), value in step.changes:
                step.layer.set(subject, attribute, value)  # type: ignore[arg-type]

    def _bind(self, plan: Plan, values: Sequence[Value] | dict, situation: Situation) -> dict:
        params = (
            dict(values) if isinstance(values, dict) else dict(zip(plan.args, values, strict=False))
        )
        for name in plan.args:
            if name not in params:
                scope = Situation(params, situation.world, situation.readings)
                params[name] = plan.defaults[name].evaluate(scope)
        return params

    @staticmethod
    def _args(call: Call, situation: Situation) -> list[Value]:
        return [arg.evaluate(situation) for arg in call.args]

    @staticmethod
    def _truth(condition: object, situation: Situation) -> bool:
        value = condition.evaluate(situation)  # type: ignore[attr-defined]
        if not isinstance(value, bool):
            raise ExpressionError(f"a condition must be true or false, not {value!r}")
        return value

    # -- the world as seen before a node (5.4) --------------------------------------------
    def view_before(self, node: Node) -> WorldView | None:
        """The world model seen through the layers of the nodes finishing before ``node``."""
        if self.world is None:
            return None
        return self.world.view(layers_before(node))

    # -- backward planning (3.5) ----------------------------------------------------------
    def _targets(self, node: Node, edit: Edit) -> list[Node]:
        targets = []
        for name in edit.targets:
            found = nearest(node, name)
            if found is None:
                raise ExpressionError(
                    f"{edit.operation}: no node '{name}' in the net near {node.label}"
                )
            targets.append(found)
        return targets

    def _edit(
        self,
        net: ProceduralNet,
        node: Node,
        edit: Edit,
        targets: list[Node],
        args: list[Value] | None,
        readings: Readings | None,
    ) -> None:
        if edit.operation == "delete":
            for gone in net.delete(targets[0]):
                step = gone.spec
                if isinstance(step, Step) and step.layer is not None and self.world is not None:
                    self.world.rollback(step.layer)
                    step.layer = None
        elif edit.operation == "insert":
            assert edit.call is not None and args is not None
            plan = self.library[edit.call.function]
            situation = Situation(node.params, self.view_before(node), readings)
            params = self._bind(plan, args, situation)
            where = {"before": targets[0]} if edit.where == "before" else {"after": targets[0]}
            inserted = net.insert(plan.name, params, Step(plan), **where)
            self._attach(inserted, readings)
        elif edit.operation == "interchange":
            net.interchange(targets[0], targets[1])
        else:
            net.copy_features(targets[0], targets[1])


def error_text(exc: Exception) -> str:
    """An evaluation error's message with its hint, for a failure trace.

    >>> error_text(ExpressionError("unknown object 'Rok'", 0, "did you mean 'Rock'?"))
    "unknown object 'Rok' (did you mean 'Rock'?)"
    """
    message = str(getattr(exc, "message", exc))
    hint = getattr(exc, "hint", None)
    return f"{message} ({hint})" if hint else message


def layers_before(node: Node) -> list[Layer]:
    """The open layers of the sub-trees that finish before ``node`` starts, in time order."""
    path = [node, *node.ancestors()][::-1]
    layers: list[Layer] = []
    for father, child in zip(path, path[1:], strict=False):
        brothers = child.alternative.sons if child.alternative is not None else father.sons
        for brother in brothers[: brothers.index(child)]:
            _post_order(brother, layers)
    return layers


def _post_order(node: Node, into: list[Layer]) -> None:
    """Append the open layers of ``node``'s sub-tree, sons before fathers."""
    for son in node.sons:
        _post_order(son, into)
    step = node.spec
    layer = step.layer if isinstance(step, Step) else None
    if layer is not None and not getattr(layer, "closed", False):
        into.append(layer)


def nearest(node: Node, name: str) -> Node | None:
    """The nearest other node named ``name``: climbing the father links, each ancestor's
    sub-tree searched breadth first (``node``'s own sub-tree and ancestors excluded)."""
    excluded = {id(n) for n in node.subtree()} | {id(n) for n in node.ancestors()}
    for ancestor in node.ancestors():
        for candidate in ancestor.subtree():
            if candidate.name == name and id(candidate) not in excluded and not candidate.removed:
                return candidate
    return None
