"""Skeleton plans: the YAML format of ``building_blocks/plans/*.yaml`` (docs/plan-format.md).

One plan per name, after seed 003 section 3.3's ``PLAN NAME (ARGS) / GOAL / SUBPLANS /
EXECUTION EXPRESSION / WORLD MODEL CHANGES / FEATURES``. Every expression is parsed once, here,
and every name is checked (plans, their number of arguments, primitives, functions,
parameters), each mistake a :class:`PlanError` at ``FILE:LINE:COL`` with a did-you-mean.

Why this module is long: reading the format and checking every name of it are one pass over
the located YAML tree; split, the checks would need the tree's locations passed around again.

Examples
--------
>>> library = parse_plans('''
... plans:
...   TRANSFER:
...     args: [OBJ, TARGET]
...     goal: "transfer {OBJ}"
...     subplans: [PICKUP(OBJ), "PUTDOWN(OBJ, TARGET)"]
...   PICKUP: {args: [OBJ], primitive: "CLOSE_JAWS(0.05, 20)", until: "HOLDING then done"}
...   PUTDOWN: {args: [OBJ, TARGET], primitive: "OPEN_JAWS(0.05)", until: "GAP > 0.07 then done"}
... ''')
>>> sorted(library.plans), library["PICKUP"].is_tip
(['PICKUP', 'PUTDOWN', 'TRANSFER'], True)
>>> parse_plans("plans:\\n  A: {subplans: [PIKUP()]}\\n  PICKUP: {}\\n", "p.yaml")
Traceback (most recent call last):
...
runtime.executive.plans.PlanError: p.yaml:2:18: error: unknown plan 'PIKUP' (did you mean 'PICKUP'?)
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

from compiler.errors import Location, PomdpcError, ScenarioError, did_you_mean
from compiler.yaml_lines import YamlNode, load_yaml, parse_yaml
from runtime.executive.expressions import Call, Expr, Name, parse
from runtime.executive.robot import PRIMITIVES
from runtime.executive.statements import (
    TEMPLATE_NAME,
    Ask,
    Change,
    Clause,
    Fail,
    PlanStatement,
    Statement,
    parse_call,
    parse_clause,
    parse_statements,
    parse_subplan,
)
from runtime.executive.tokens import ExpressionError
from runtime.executive.vocabulary import FUNCTIONS

__all__ = [
    "Alternative",
    "Conditional",
    "Deferred",
    "Edit",
    "Plan",
    "PlanError",
    "PlanLibrary",
    "load_plans",
    "parse_plans",
]

PLAN_KEYS = (
    "args", "goal", "subplans", "alternatives", "edit", "changes", "features", "needs",
    "while", "primitive", "until", "if-fail", "default-end",
)  # fmt: skip
EDIT_OPERATIONS = ("delete", "insert", "interchange", "copy-features")


class PlanError(ScenarioError):
    """A mistake in a skeleton plan file."""


@dataclass(frozen=True)
class Conditional:
    """``{if: C, then: [...], else: [...]}`` in subplans: decided when the father expands (3.4)."""

    condition: Expr
    then: tuple[object, ...]
    otherwise: tuple[object, ...]


@dataclass(frozen=True)
class Deferred:
    """``{defer: {if: C, then: CALL, else: CALL}}``: a son whose name is decided when it is
    itself expanded (forward planning, 3.6)."""

    condition: Expr
    then: Call
    otherwise: Call


@dataclass(frozen=True)
class Edit:
    """A backward-planning operation (3.5) on sub-trees already in the net.

    ``operation`` is one of :data:`EDIT_OPERATIONS`; ``targets`` the plan names it refers to
    (the nearest node of that name, see docs/plan-format.md); ``call`` the inserted plan;
    ``where`` ``"before"`` / ``"after"`` for an insert; ``condition`` an optional guard.
    """

    operation: str
    targets: tuple[str, ...]
    condition: Expr | None = None
    call: Call | None = None
    where: str = ""


@dataclass(frozen=True)
class Alternative:
    """One alternative son sequence, chosen at execution time by ``when`` (4.6)."""

    when: Expr
    subplans: tuple[object, ...]


@dataclass(frozen=True)
class Plan:
    """One skeleton plan. A plan with a ``primitive`` is a tip (an execution expression)."""

    name: str
    location: Location
    args: tuple[str, ...] = ()
    defaults: Mapping[str, Expr] = field(default_factory=dict)
    goal: str = ""
    subplans: tuple[object, ...] = ()
    alternatives: tuple[Alternative, ...] = ()
    edits: tuple[Edit, ...] = ()
    changes: tuple[Call, ...] = ()
    features: Mapping[str, Expr] = field(default_factory=dict)
    needs: tuple[tuple[Call, Call], ...] = ()
    monitors: tuple[Clause, ...] = ()  # WHILE clauses
    primitive: Call | None = None
    until: tuple[Clause, ...] = ()
    if_fail: tuple[Statement, ...] = ()
    default_end: tuple[Clause, ...] = ()

    @property
    def is_tip(self) -> bool:
        """Whether the plan is a primitive action (has an execution expression)."""
        return self.primitive is not None

    @property
    def required(self) -> int:
        """How many arguments a call must give (the others have defaults)."""
        return len([a for a in self.args if a not in self.defaults])

    def phrase(self) -> str:
        """The goal template, or ``NAME {ARG} ...``."""
        return self.goal or " ".join([self.name, *(f"{{{a}}}" for a in self.args)])


@dataclass(frozen=True)
class PlanLibrary:
    """The skeleton plans by name, every name in them checked."""

    plans: Mapping[str, Plan]

    def __getitem__(self, name: str) -> Plan:
        return self.plans[name]

    def __contains__(self, name: str) -> bool:
        return name in self.plans


def load_plans(paths: str | os.PathLike[str] | Iterable[str | os.PathLike[str]]) -> PlanLibrary:
    """Read skeleton plan files (a file, a directory of ``*.yaml``, or several of these).

    Parameters
    ----------
    paths : path or iterable of paths

    Returns
    -------
    PlanLibrary

    Raises
    ------
    PlanError
        At the file, line and column of the first mistake.
    """
    items = [paths] if isinstance(paths, str | os.PathLike) else list(paths)
    files: list[Path] = []
    for item in items:
        path = Path(item)
        files.extend(sorted(path.glob("*.yaml")) if path.is_dir() else [path])
    return _build([_yaml(lambda f=f: load_yaml(f)) for f in files])


def parse_plans(text: str, filename: str = "<plans>") -> PlanLibrary:
    """Read skeleton plans from YAML text (see :func:`load_plans`)."""
    return _build([_yaml(lambda: parse_yaml(text, filename))])


def _yaml(read) -> YamlNode:  # type: ignore[no-untyped-def]
    try:
        return read()
    except PomdpcError as exc:
        raise PlanError(exc.message, exc.location, exc.hint) from None


def _build(documents: list[YamlNode]) -> PlanLibrary:
    try:
        return _read(documents)
    except ScenarioError as exc:  # a YamlNode check (keys, kinds): the same error, as a PlanError
        if isinstance(exc, PlanError):
            raise
        raise PlanError(exc.message, exc.location, exc.hint) from None


def _read(documents: list[YamlNode]) -> PlanLibrary:
    reader = _Reader()
    for root in documents:
        root.check_keys(["plans"], "a plan file", required=["plans"])
        for name, key_location, node in root["plans"].expect("mapping", "plans").entries():
            if name in reader.plans:
                first = reader.plans[name].location
                raise PlanError(f"plan '{name}' is defined twice", key_location,
                                f"first at {first}")  # fmt: skip
            reader.plans[name] = reader.plan(name, key_location, node)
    reader.check_references()
    return PlanLibrary(dict(reader.plans))


class _Reader:
    """Reads plans, remembering every plan call to check once all plans are known."""

    def __init__(self) -> None:
        self.plans: dict[str, Plan] = {}
        self.calls: list[tuple[Call, YamlNode]] = []
        self.named: list[tuple[str, YamlNode]] = []  # plans named by edits (no arguments)
        self.names: tuple[str, ...] = ()

    # -- errors ---------------------------------------------------------------------------
    def error(self, node: YamlNode, message: str, offset: int = 0, hint: str | None = None):
        where = node.location_of(offset) if node.is_scalar else node.location
        return PlanError(message, where, hint)

    def parsed(self, node: YamlNode, parser, *args):  # type: ignore[no-untyped-def]
        """``parser(text, *args)``, an ExpressionError located inside the YAML string."""
        if not node.is_scalar or node.value is None:
            raise self.error(node, f"expected a text, not {node.describe()}")
        try:
            return parser(node.text, *args)
        except ExpressionError as exc:
            raise self.error(node, exc.message, exc.offset, exc.hint) from None

    # -- one plan -------------------------------------------------------------------------
    def plan(self, name: str, location: Location, node: YamlNode) -> Plan:
        if node.is_scalar and node.value is None:
            return Plan(name, location)
        node.check_keys(PLAN_KEYS, f"plan '{name}'")
        args, defaults = self.arguments(node.get("args"))
        self.names = args
        fields: dict[str, object] = {"args": args, "defaults": defaults}
        if "goal" in node:
            fields["goal"] = self.template(node["goal"], "goal")
        if "subplans" in node and "alternatives" in node:
            raise self.error(node["alternatives"], "a plan has subplans or alternatives, not both")
        if "primitive" in node:
            for key in ("subplans", "alternatives", "edit"):
                if key in node:
                    raise self.error(node[key], f"a tip (a plan with a primitive) has no {key}")
            fields["primitive"] = self.primitive(node["primitive"])
        elif any(k in node for k in ("until", "if-fail", "default-end")):
            key = next(k for k in ("until", "if-fail", "default-end") if k in node)
            raise self.error(node[key], f"'{key}' belongs to a tip: give the plan a primitive")
        if "subplans" in node:
            fields["subplans"] = self.entries(node["subplans"])
        if "alternatives" in node:
            fields["alternatives"] = tuple(
                self.alternative(n)
                for n in node["alternatives"].expect("sequence", "alternatives").items()
            )
        if "edit" in node:
            fields["edits"] = tuple(self.edit(n) for n in node["edit"].items())
        if "changes" in node:
            fields["changes"] = tuple(self.change(n) for n in node["changes"].items())
        if "features" in node:
            features = node["features"].expect("mapping", "features")
            fields["features"] = {k: self.expression(v) for k, _, v in features.entries()}
        if "needs" in node:
            fields["needs"] = tuple(
                (self.parsed_key(key, key_node_location), self.plan_call(value))
                for key, key_node_location, value in node["needs"]
                .expect("mapping", "needs")
                .entries()
            )
        clauses = {"while": "IF-FAIL", "until": "THEN", "default-end": "THEN"}
        for key, keyword in clauses.items():
            if key in node:
                made = tuple(self.clause(n, keyword) for n in node[key].items())
                fields["monitors" if key == "while" else key.replace("-", "_")] = made
        if "if-fail" in node:
            fields["if_fail"] = self.statements(node["if-fail"])
        return Plan(name, location, **fields)  # type: ignore[arg-type]

    def arguments(self, node: YamlNode | None) -> tuple[tuple[str, ...], dict[str, Expr]]:
        if node is None:
            return (), {}
        names, defaults = [], {}
        for item in node.expect("sequence", "args").items():
            text = item.as_name("an argument")
            name, _, default = text.partition("=")
            name = name.strip()
            if not name.isidentifier():
                raise self.error(item, f"argument '{name}' is not a name")
            if name in names:
                raise self.error(item, f"argument '{name}' is listed twice")
            if default.strip():
                self.names = tuple(names)
                offset = text.index("=") + 1 + (len(default) - len(default.lstrip()))
                try:
                    defaults[name] = parse(default.strip())
                except ExpressionError as exc:
                    raise self.error(item, exc.message, offset + exc.offset) from None
                self.check(defaults[name], item, offset)
            names.append(name)
        return tuple(names), defaults

    def template(self, node: YamlNode, what: str) -> str:
        text = node.as_name(what)
        for match in TEMPLATE_NAME.finditer(text):
            word = match.group(1)
            if word not in self.names:
                hint = did_you_mean(word, self.names)
                raise self.error(node, f"unknown parameter '{word}' in the {what}",
                                 match.start(1), hint)  # fmt: skip
        return text

    def entries(self, node: YamlNode) -> tuple[object, ...]:
        return tuple(self.entry(item) for item in node.items())

    def entry(self, node: YamlNode) -> object:
        if node.is_scalar:
            statement = self.parsed(node, parse_subplan)
            self.statement_check(statement, node, in_subplans=True)
            return statement
        node.expect("mapping", "a subplans entry")
        if "defer" in node:
            node.check_keys(["defer"], "a deferred son")
            inner = node["defer"].check_keys(
                ["if", "then", "else"], "defer", ["if", "then", "else"]
            )
            return Deferred(self.expression(inner["if"]), self.plan_call(inner["then"]),
                            self.plan_call(inner["else"]))  # fmt: skip
        node.check_keys(["if", "then", "else"], "a conditional entry", required=["if", "then"])
        otherwise = self.entries(node["else"]) if "else" in node else ()
        return Conditional(self.expression(node["if"]), self.entries(node["then"]), otherwise)

    def alternative(self, node: YamlNode) -> Alternative:
        node.check_keys(["when", "subplans"], "an alternative", required=["when", "subplans"])
        if not node["subplans"].items():
            raise self.error(node["subplans"], "an alternative needs at least one subplan")
        return Alternative(self.expression(node["when"]), self.entries(node["subplans"]))

    def edit(self, node: YamlNode) -> Edit:
        node.check_keys(["if", *EDIT_OPERATIONS, "before", "after"], "an edit")
        operations = [k for k in EDIT_OPERATIONS if k in node]
        if len(operations) != 1:
            raise self.error(node, f"an edit names one operation of {', '.join(EDIT_OPERATIONS)}")
        operation = operations[0]
        condition = self.expression(node["if"]) if "if" in node else None
        if operation == "insert":
            places = [k for k in ("before", "after") if k in node]
            if len(places) != 1:
                raise self.error(node, "an insert says 'before: NAME' or 'after: NAME'")
            target = self.plan_name(node[places[0]])
            return Edit("insert", (target,), condition, self.plan_call(node["insert"]), places[0])
        targets = node[operation].items()
        wanted = 1 if operation == "delete" else 2
        if len(targets) != wanted:
            raise self.error(
                node[operation], f"'{operation}' names {wanted} plan(s), not {len(targets)}"
            )
        return Edit(operation, tuple(self.plan_name(t) for t in targets), condition)

    def plan_name(self, node: YamlNode) -> str:
        name = node.as_name("a plan name")
        self.named.append((name, node))
        return name

    def change(self, node: YamlNode) -> Call:
        call = self.parsed(node, parse_call)
        self.check_change(call, node)
        return call

    def primitive(self, node: YamlNode) -> Call:
        call = self.parsed(node, parse_call)
        if call.function not in PRIMITIVES:
            raise self.error(node, f"unknown primitive '{call.function}'", call.offset,
                             did_you_mean(call.function, PRIMITIVES))  # fmt: skip
        wanted = PRIMITIVES[call.function]
        if len(call.args) != len(wanted):
            message = (f"{call.function} takes {len(wanted)} arguments ({', '.join(wanted)}), "
                       f"not {len(call.args)}")  # fmt: skip
            raise self.error(node, message, call.offset)
        for arg in call.args:
            self.check(arg, node)
        return call

    def plan_call(self, node: YamlNode) -> Call:
        call = self.parsed(node, parse_call)
        self.calls.append((call, node))
        for arg in call.args:
            self.check(arg, node)
        return call

    def parsed_key(self, key: str, location: Location) -> Call:
        key_node = YamlNode("scalar", key, location, key)
        call = self.parsed(key_node, parse_call)
        self.check(call, key_node)
        return call

    def expression(self, node: YamlNode) -> Expr:
        if node.is_scalar and isinstance(node.value, bool):
            return parse("true" if node.value else "false")
        if node.is_scalar and isinstance(node.value, int | float):
            return parse(node.text)
        tree = self.parsed(node, parse)
        self.check(tree, node)
        return tree

    def clause(self, node: YamlNode, keyword: str) -> Clause:
        clause = self.parsed(node, parse_clause, keyword)
        assert clause.condition is not None
        self.check(clause.condition, node)
        for statement in clause.statements:
            self.statement_check(statement, node, in_subplans=False)
        return clause

    def statements(self, node: YamlNode) -> tuple[Statement, ...]:
        statements = self.parsed(node, parse_statements)
        for statement in statements:
            self.statement_check(statement, node, in_subplans=False)
        return statements

    # -- checks ---------------------------------------------------------------------------
    def statement_check(self, statement: Statement, node: YamlNode, in_subplans: bool) -> None:
        if isinstance(statement, PlanStatement):
            self.calls.append((statement.call, node))
            for arg in statement.call.args:
                self.check(arg, node)
        elif isinstance(statement, Change):
            self.check_change(statement.call, node)
        elif isinstance(statement, Fail | Ask):
            text = statement.message if isinstance(statement, Fail) else statement.question
            for match in TEMPLATE_NAME.finditer(text):
                word = match.group(1)
                if word not in self.names:
                    hint = did_you_mean(word, self.names)
                    message = f"unknown parameter '{word}' in the message"
                    raise self.error(node, message, statement.offset, hint)
        elif in_subplans:
            raise self.error(node, "subplans hold plan calls, fail or ask", statement.offset)

    def check_change(self, call: Call, node: YamlNode) -> None:
        function = FUNCTIONS.get(call.function)
        if function is None or function.kind != "change":
            changes = [n for n, f in FUNCTIONS.items() if f.kind == "change"]
            raise self.error(node, f"unknown world-model change '{call.function}'", call.offset,
                             did_you_mean(call.function, changes))  # fmt: skip
        if len(call.args) != function.arity:
            raise self.error(node, f"{call.function} takes {function.arity} arguments, "
                             f"not {len(call.args)}", call.offset)  # fmt: skip
        for arg in call.args:
            self.check(arg, node)

    def check(self, tree: Expr, node: YamlNode, shift: int = 0) -> None:
        """Every function known with its arity, every bare name a parameter or a function."""
        usable = {n: f for n, f in FUNCTIONS.items() if f.kind != "change"}
        for part in tree.walk():
            if isinstance(part, Call):
                function = usable.get(part.function)
                if function is None:
                    hint = did_you_mean(part.function, usable)
                    message = f"unknown function '{part.function}'"
                    raise self.error(node, message, shift + part.offset, hint)
                if len(part.args) != function.arity:
                    raise self.error(node, f"{part.function} takes {function.arity} arguments, "
                                     f"not {len(part.args)}", shift + part.offset)  # fmt: skip
            elif isinstance(part, Name) and part.name not in self.names:
                function = usable.get(part.name)
                if function is None or function.arity != 0:
                    choices = [*self.names, *(n for n, f in usable.items() if f.arity == 0)]
                    raise self.error(node, f"unknown name '{part.name}'", shift + part.offset,
                                     did_you_mean(part.name, choices))  # fmt: skip

    def check_references(self) -> None:
        for name, node in self.named:
            if name not in self.plans:
                raise self.error(node, f"unknown plan '{name}'", 0, did_you_mean(name, self.plans))
        for call, node in self.calls:
            plan = self.plans.get(call.function)
            if plan is None:
                raise self.error(node, f"unknown plan '{call.function}'", call.offset,
                                 did_you_mean(call.function, self.plans))  # fmt: skip
            if not plan.required <= len(call.args) <= len(plan.args):
                wanted = (f"{plan.required} to {len(plan.args)}" if plan.defaults
                          else str(len(plan.args)))  # fmt: skip
                message = (f"{call.function} takes {wanted} arguments ({', '.join(plan.args)}), "
                           f"not {len(call.args)}")  # fmt: skip
                raise self.error(node, message, call.offset)
