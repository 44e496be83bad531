"""The upper tier: rules over knowledge-base instances become lower-tier ops (seed 002 IV.F).

A scenario's ``rules:`` section (:mod:`compiler.upper.rules`) names block instances of the
ontology (:mod:`ontology`) together with their arguments, e.g.
``[Introduction0, LabRegC, "*", UnknownOperator0, "*", "*"]``. For every rule, the block's
class supplies op templates (:mod:`compiler.upper.template`) and the instance, resolved along
its inheritance chain, supplies the numbers. Each template becomes one
:class:`~compiler.lower.build.Op`:

- its ``rows`` are restricted to the states the rule's arguments select: the location's
  variable has the location's value, and the condition (position 5) holds (ops marked
  ``scope: action``, the whole-row action costs, are written once per action and never
  restricted);
- the peer argument's parameters (``$peer.engagement``) scale the interaction
  probabilities; without a peer the ``Peer`` class defaults apply;
- perception blocks give one similarity metric per modality; for every action and location
  the metrics of all perception rules that apply are combined into one ``similarity`` op
  (the product observation model, seed 002 IV.C); when two rules model the same modality
  there, the later one wins (a general rule refined by a specific one).

Ops keep rule order (which is the superimposition order of the lower tier), perception ops
come last (they write only ``O``).

``Op.origin`` (JSON-ready, shown by ``pomdpc explain``)::

    {"tier": "upper",
     "rule": {"index": 2, "text": "[Introduction0, LabRegC, *, UnknownOperator0]",
              "where": "scenarios/waiter.yaml:42:5"},
     "block": "Introduction0", "class": "Introduction",
     "template": {"class": "Dialog", "index": 0, "each": null},
     "arguments": {"location": "LabRegC", "peer": "UnknownOperator0"},
     "parameters": {"successProbability": {"instance": "Introduction0",
                                           "from": "Introduction0", "value": 0.8,
                                           "overrides": []},
                    "peer.engagement": {"instance": "UnknownOperator0",
                                        "from": "UnknownOperator0", "value": 0.75,
                                        "overrides": ["Operator0"]}}}

A combined observation op has ``{"tier": "upper", "combined": [origin, ...]}``, one origin per
perception rule it combines.

Hooks called by :mod:`compiler.scenario.document`: :func:`expand_rules` and :func:`rule_actions`.

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> from compiler.ir.space import FactoredSpace, Variable
>>> from compiler.scenario.ops import ScenarioSpaces
>>> S = FactoredSpace([Variable("navigation", ("LabRegC", "Kitchen")),
...                    Variable("dialog", ("NoDialog", "Greeted")),
...                    Variable("activity", ("Absent", "Facing"))])
>>> spaces = ScenarioSpaces(S, FactoredSpace.flat(["greet"], "action"), S)
>>> ops = expand_rules(parse_yaml("- [Introduction0, LabRegC]"), spaces, "s.yaml")
>>> [(op.function, op.table, op.rows) for op in ops][1]
('effect', 'T', {'dialog': 'NoDialog', 'activity': 'Facing', 'navigation': 'LabRegC'})
>>> ops[1].origin["parameters"]["successProbability"]["from"]
'Introduction0'
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from compiler.errors import OntologyError, ScenarioError, did_you_mean
from compiler.ir.space import WILDCARD, FactoredSpace, PatternError
from compiler.lower.build import Op
from compiler.upper.rules import ROLE_CLASSES, ROLES, Rule, RulesSection, parse_rules, rule_error
from compiler.upper.similarity import MetricError, metric_from_spec
from compiler.upper.template import Environment, TemplateError, Value
from compiler.yaml_lines import YamlNode

TEMPLATE_KEYS = ("function", "table", "actions", "rows", "cols", "params", "scope", "foreach", "if")
#: Roles whose argument is an instance (the condition is a pattern).
INSTANCE_ROLES = ("location", "object", "peer", "target")


# -- hooks for compiler.scenario.document -----------------------------------------------------------
def expand_rules(node: YamlNode, spaces: Any, scenario_path: str) -> list[Op]:
    """Ops of a scenario's ``rules:`` section (the hook :mod:`compiler.scenario.document` calls).

    Parameters
    ----------
    node : YamlNode
        The located ``rules:`` node.
    spaces : ScenarioSpaces
        The scenario's ``states``, ``actions`` and ``observations``.
    scenario_path : str
        The scenario file (relative ``ontology:`` paths start from its folder).

    Returns
    -------
    list of Op
        In superimposition order, each with ``source`` (the rule) and ``origin``.
    """
    section = parse_rules(node)
    return expand(section.rules, knowledge_base(section, scenario_path), spaces)


def rule_actions(node: YamlNode, scenario_path: str) -> list[str]:
    """The actions the rules' blocks create (their ``action`` parameter), in rule order.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> rule_actions(parse_yaml("[[Idle0], [Introduction0, LabRegC]]"), "s.yaml")
    ['idle', 'greet']
    """
    section = parse_rules(node)
    kb = knowledge_base(section, scenario_path)
    names: list[str] = []
    for rule in section.rules:
        block = _resolve(kb, rule, "block", rule.block)
        if "action" in block.parameters:
            names.append(str(block.value("action")))
    return list(dict.fromkeys(names))


def knowledge_base(section: RulesSection, scenario_path: str) -> Any:
    """The knowledge base a rules section uses: the ontology plus its local instances."""
    from ontology import load_knowledge_base
    from ontology.source import instances_from_node

    path = None
    if section.ontology is not None:
        path = Path(scenario_path).parent / section.ontology.as_name("ontology")
        if not path.is_file():
            raise section.ontology.error(f"no ontology file '{path}'")
    try:
        kb = load_knowledge_base(path)
        if section.instances is not None:
            kb = kb.extended(instances_from_node(section.instances))
    except OntologyError as exc:
        raise ScenarioError(exc.message, exc.location, exc.hint) from None
    return kb


# -- expansion -----------------------------------------------------------------------------
@dataclass
class _Perception:
    """One perception rule's metrics, before they are combined per action and location."""

    rule: Rule
    actions: np.ndarray
    location: tuple[str, str] | None
    metrics: dict[str, np.ndarray]
    origin: dict[str, Any]


def expand(rules: Sequence[Rule], kb: Any, spaces: Any, data_dir: Path | None = None) -> list[Op]:
    """Expand parsed rules against a knowledge base into lower-tier ops.

    Parameters
    ----------
    rules : sequence of Rule
    kb : ontology.KnowledgeBase
    spaces : ScenarioSpaces
    data_dir : Path, optional
        Folder of tables that instances name (default ``building_blocks/``).

    Returns
    -------
    list of Op
    """
    if data_dir is None:
        from building_blocks import BLOCKS_DIR

        data_dir = BLOCKS_DIR
    context = _Context(kb, spaces, data_dir, _knowledge_base_actions(kb))
    ops: list[Op] = []
    perceptions: list[_Perception] = []
    for rule in rules:
        block = _resolve(kb, rule, "block", rule.block)
        arguments = {
            role: _resolve(kb, rule, role, rule.arguments[role])
            for role in INSTANCE_ROLES
            if role in rule.arguments
        }
        base = _environment(kb, block, arguments)
        for declaring, index, template in _templates(kb, block.cls):
            for each_key, env in _expansions(template, base, rule, block):
                made = _instantiate(
                    context, rule, block, arguments, (declaring, index, each_key), template, env
                )
                if isinstance(made, Op):
                    ops.append(made)
                elif made is not None:
                    perceptions.append(made)
    return ops + _combine_perception(perceptions, spaces)


@dataclass
class _Context:
    """What every template instantiation of one expansion needs."""

    kb: Any
    spaces: Any
    data_dir: Path
    kb_actions: set[str]
    written_once: set[str] = field(default_factory=set)


def _instantiate(
    context: _Context,
    rule: Rule,
    block: Any,
    arguments: Mapping[str, Any],
    where: tuple[str, int, str | None],
    template: Mapping[str, Any],
    env: Environment,
) -> Op | _Perception | None:
    """One template of ``block`` under ``rule``: an Op, a perception metric, or nothing."""
    if "if" in template and not _evaluate(env, template["if"], rule, block):
        return None
    defaults = (("actions", WILDCARD), ("rows", WILDCARD), ("cols", WILDCARD), ("params", {}))
    fields = {k: _evaluate(env, template.get(k, d), rule, block) for k, d in defaults}
    spaces = context.spaces
    fields["actions"] = _scenario_actions(
        fields["actions"], spaces.actions, context.kb_actions, rule, block
    )
    if not fields["actions"]:
        return None  # a list of actions none of which this scenario has
    origin = _origin(rule, block, *where, arguments, env)
    if template.get("scope", "rule") == "action":
        key = json.dumps([block.name, *where, fields], default=str)
        if key in context.written_once:
            return None
        context.written_once.add(key)
        rows = _pattern(fields["rows"])
    else:
        rows = _restrict(fields["rows"], rule, arguments, spaces.states)
    if template["function"] == "similarity":
        return _perception(rule, block, fields, arguments, spaces, context.data_dir, origin)
    return Op(
        function=template["function"],
        table=template["table"],
        actions=_action_pattern(fields["actions"], spaces.actions),
        rows=rows,
        cols=_pattern(fields["cols"]),
        params=fields["params"],
        source=rule.location,
        origin=origin,
    )


def _position(role: str) -> int:
    """The 1-based tuple position of a rule role (documented in compiler.upper.rules)."""
    return 1 if role == "block" else 2 + ROLES.index(role)


def _resolve(kb: Any, rule: Rule, role: str, name: str) -> Any:
    wanted = ROLE_CLASSES[role]
    position = _position(role)
    if name not in kb.instances:
        raise rule_error(
            rule,
            role,
            f"unknown instance '{name}' (rule position {position}, {role})",
            kb.suggest_instance(name, wanted if wanted in kb.classes else None),
        )
    resolved = kb.resolve(name)
    if wanted in kb.classes and not resolved.is_a(wanted):
        examples = ", ".join(kb.instances_of(wanted)[:5]) or "none defined"
        raise rule_error(
            rule,
            role,
            f"'{name}' is a {resolved.cls}, but position {position} ({role}) needs a {wanted}",
            f"instances of {wanted}: {examples}",
        )
    return resolved


def _values(resolved: Any) -> dict[str, Value]:
    values = {
        key: Value(p.value, resolved.name, p.supplier, p.overrides)
        for key, p in resolved.parameters.items()
    }
    if resolved.is_a("Location") and not values.get("value", Value("", "", "")).value:
        values["value"] = Value(resolved.name, resolved.name, f"{resolved.name} (its name)")
    return values


def _unset(resolved: Any, role: str) -> dict[str, str]:
    owner = f"block '{resolved.name}'" if role == "" else f"{role} '{resolved.name}'"
    chain = " -> ".join(resolved.chain) or resolved.name
    return {
        name: f"{owner} (class {resolved.cls}) has no value for parameter '{name}'\n"
        f"set it in one of {chain}, or give class {resolved.cls} a default"
        for name in resolved.missing
    }


def _environment(kb: Any, block: Any, arguments: Mapping[str, Any]) -> Environment:
    scopes: dict[str, Mapping[str, Value]] = {"": _values(block)}
    unset = {"": _unset(block, "")}
    for role, resolved in arguments.items():
        scopes[role] = _values(resolved)
        unset[role] = _unset(resolved, role)
    if "peer" not in arguments and "Peer" in kb.classes:
        defaults = kb.resolve_class_defaults("Peer")
        scopes["peer"] = {
            k: Value(p.value, "(no peer)", p.supplier) for k, p in defaults.parameters.items()
        }
    missing = {
        role: f"give the rule a {role} (position {_position(role)})"
        for role in INSTANCE_ROLES
        if role not in scopes
    }
    return Environment(scopes, missing, unset)


def _templates(kb: Any, cls: str) -> list[tuple[str, int, Mapping[str, Any]]]:
    out = []
    counters: dict[str, int] = {}
    for declaring, template in kb.op_templates(cls):
        index = counters.get(declaring, 0)
        counters[declaring] = index + 1
        unknown = [k for k in template if k not in TEMPLATE_KEYS]
        if unknown or "function" not in template or "table" not in template:
            where = kb.classes[declaring].location
            problem = f"unknown key '{unknown[0]}'" if unknown else "needs 'function' and 'table'"
            raise OntologyError(
                f"op template {index} of class '{declaring}': {problem}",
                where,
                did_you_mean(unknown[0], TEMPLATE_KEYS) if unknown else None,
            )
        out.append((declaring, index, template))
    return out


def _expansions(
    template: Mapping[str, Any], base: Environment, rule: Rule, block: Any
) -> list[tuple[str | None, Environment]]:
    """One environment per ``foreach`` entry (or just one without ``foreach``)."""
    fresh = base.with_scope("each", {})
    fresh.used = {}
    if "foreach" not in template:
        return [(None, fresh)]
    table = _evaluate(fresh, template["foreach"], rule, block)
    if not isinstance(table, Mapping):
        raise ScenarioError(
            f"block '{block.name}': foreach needs a table parameter, got {table!r}", rule.location
        )
    out = []
    for key, item in table.items():
        fields = {"key": key, "value": item}
        if isinstance(item, Mapping):
            fields.update({str(k): v for k, v in item.items() if k not in ("key", "value")})
        each = {k: Value(v, block.name, block.name) for k, v in fields.items()}
        env = base.with_scope("each", each)
        env.used = dict(fresh.used)
        out.append((str(key), env))
    return out


def block_error(rule: Rule, block: Any, message: str, hint: str | None = None) -> ScenarioError:
    """A ScenarioError at ``rule`` naming the rule and its block: ``rule [...]: block 'X' ...``."""
    return ScenarioError(
        f"rule {rule.text}: block '{block.name}' (class {block.cls}): {message}",
        rule.location,
        hint or None,
    )


def _evaluate(env: Environment, template: Any, rule: Rule, block: Any) -> Any:
    try:
        return env.evaluate(template)
    except TemplateError as exc:
        raise block_error(rule, block, exc.message, exc.hint) from None


def _origin(
    rule: Rule,
    block: Any,
    declaring: str,
    index: int,
    each: str | None,
    arguments: Mapping[str, Any],
    env: Environment,
) -> dict[str, Any]:
    shown = {role: value.name for role, value in arguments.items()}
    if "condition" in rule.arguments:
        shown["condition"] = rule.arguments["condition"]
    return {
        "tier": "upper",
        "rule": rule.to_json(),
        "block": block.name,
        "class": block.cls,
        "template": {"class": declaring, "index": index, "each": each},
        "arguments": shown,
        "parameters": {name: value.to_json() for name, value in env.used.items()},
    }


# -- patterns --------------------------------------------------------------------------------
def _pattern(value: Any) -> Any:
    """A template value as a lower-tier pattern: ``["*"]`` and ``{}`` mean everything."""
    if isinstance(value, list):
        return WILDCARD if WILDCARD in value or not value else value
    if isinstance(value, Mapping):
        out = {k: _pattern(v) for k, v in value.items()}
        out = {k: v for k, v in out.items() if v != WILDCARD}
        return out or WILDCARD
    return value


def _knowledge_base_actions(kb: Any) -> set[str]:
    """Every action name some instance of the knowledge base creates."""
    names = set()
    for name in kb.instances:
        parameter = kb.resolve(name).parameters.get("action")
        if parameter is not None:
            names.add(str(parameter.value))
    return names


def _scenario_actions(
    value: Any, actions: FactoredSpace, kb_actions: set[str], rule: Rule, block: Any
) -> Any:
    """Drop listed actions the scenario does not have but other knowledge-base blocks create.

    A perception or behaviour block lists the actions it concerns (``[greet, ask_wish, ...]``);
    a scenario reusing the block may have only some of them. A name no block creates is a
    mistake and reported with a did-you-mean hint.
    """
    pattern = _pattern(value)
    if not isinstance(pattern, list):
        return pattern
    have = set(actions.variables[0].values) if actions.is_flat else set(actions.names())
    for name in pattern:
        if str(name) not in have and str(name) not in kb_actions:
            raise block_error(
                rule, block, f"unknown action '{name}'", did_you_mean(str(name), sorted(have))
            )
    return [str(n) for n in pattern if str(n) in have]


def _action_pattern(value: Any, actions: FactoredSpace) -> Any:
    """Action names as a pattern: a list of names becomes ``{variable: [names]}``."""
    pattern = _pattern(value)
    if isinstance(pattern, list) and actions.is_flat:
        return {actions.variables[0].name: [str(v) for v in pattern]}
    return pattern


def _restrict(rows: Any, rule: Rule, arguments: Mapping[str, Any], states: FactoredSpace) -> Any:
    """``rows`` intersected with the rule's location and condition, per variable."""
    parts: list[tuple[Any, str]] = [(rows, "the block's rows")]
    location = arguments.get("location")
    if location is not None:
        values = _values(location)
        parts.append(({values["variable"].value: values["value"].value}, "location"))
    if "condition" in rule.arguments:
        parts.append((rule.arguments["condition"], "condition"))
    allowed: dict[str, set[int]] = {}
    for pattern, role in parts:
        pattern = _pattern(pattern)
        if pattern == WILDCARD:
            continue
        if not isinstance(pattern, Mapping):
            raise rule_error(rule, role, f"{role} must be a mapping {{variable: value}}")
        for name, value in pattern.items():
            try:
                variable = states.variable(str(name))
                chosen = set(variable.select(value).tolist())
            except PatternError as exc:
                hint = exc.hint or None
                raise rule_error(
                    rule,
                    role if role != "the block's rows" else "block",
                    f"rule {rule.text}: {exc.message} ({role})",
                    hint,
                ) from None
            allowed[name] = allowed.get(name, chosen) & chosen
            if not allowed[name]:
                raise rule_error(
                    rule,
                    role,
                    f"rule {rule.text} selects no state: '{name}' cannot satisfy both the "
                    f"block's rows and the {role}",
                )
    if not allowed:
        return WILDCARD
    out: dict[str, Any] = {}
    for name, chosen in allowed.items():
        variable = states.variable(name)
        if len(chosen) == variable.size:
            continue
        names = [variable.values[i] for i in sorted(chosen)]
        out[name] = names[0] if len(names) == 1 else names
    return out or WILDCARD


# -- perception ------------------------------------------------------------------------------
def _perception(
    rule: Rule,
    block: Any,
    fields: Mapping[str, Any],
    arguments: Mapping[str, Any],
    spaces: Any,
    data_dir: Path,
    origin: dict[str, Any],
) -> _Perception:
    if "condition" in rule.arguments:
        raise rule_error(
            rule, "condition", "perception rules can be restricted by location and actions only"
        )
    metrics: dict[str, np.ndarray] = {}
    for name, spec in dict(fields["params"].get("metrics", {})).items():
        try:
            variable = spaces.states.variable(name)
            metric = metric_from_spec(spec, variable.values, data_dir)
        except PatternError as exc:
            raise block_error(rule, block, exc.message, exc.hint) from None
        except (MetricError, OSError, ScenarioError) as exc:
            hint = f"check the parameters of {' -> '.join(block.chain)}"
            raise block_error(rule, block, str(exc), hint) from None
        metrics[name] = metric  # an array: provenance converts it in one call
    location = None
    if "location" in arguments:
        values = _values(arguments["location"])
        location = (str(values["variable"].value), str(values["value"].value))
    try:
        action_ids = spaces.actions.select(_action_pattern(fields["actions"], spaces.actions))
    except PatternError as exc:
        raise block_error(rule, block, f"actions: {exc.message}", exc.hint) from None
    return _Perception(rule, action_ids, location, metrics, origin)


def _combine_perception(perceptions: list[_Perception], spaces: Any) -> list[Op]:
    """One ``similarity`` op per group of (actions, location values) sharing the same rules."""
    if not perceptions:
        return []
    variables = {p.location[0] for p in perceptions if p.location is not None}
    if len(variables) > 1:
        raise ScenarioError(
            f"perception rules restrict different location variables {sorted(variables)}",
            perceptions[0].rule.location,
            "use one location variable for perception rules",
        )
    cells: list[str | None] = [None]
    location_variable = variables.pop() if variables else None
    if location_variable is not None:
        cells = list(spaces.states.variable(location_variable).values)
    groups: dict[tuple[int, ...], dict[int, list[str | None]]] = {}
    for a in range(spaces.actions.size):
        for cell in cells:
            key = tuple(
                i
                for i, p in enumerate(perceptions)
                if a in set(p.actions.tolist()) and (p.location is None or p.location[1] == cell)
            )
            if key:
                groups.setdefault(key, {}).setdefault(a, []).append(cell)
    ops = []
    for key, by_action in groups.items():
        metrics, origins = _merged_metrics([perceptions[i] for i in key])
        by_cells: dict[tuple[str | None, ...], list[int]] = {}
        for a, chosen in by_action.items():
            by_cells.setdefault(tuple(chosen), []).append(a)
        for chosen, action_ids in by_cells.items():
            rows: Any = WILDCARD
            if location_variable is not None and chosen != tuple(cells):
                rows = {location_variable: list(chosen)}
            ops.append(
                Op(
                    function="similarity",
                    table="O",
                    actions=_action_pattern(
                        [spaces.actions.name(a) for a in action_ids], spaces.actions
                    ),
                    rows=rows,
                    params={"metrics": metrics},
                    source=perceptions[key[0]].rule.location,
                    origin={"tier": "upper", "combined": origins},
                )
            )
    return ops


def _merged_metrics(parts: list[_Perception]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Metrics per observed variable; a later rule for the same variable replaces an earlier.

    So a general rule (``[SpeechSilence0]``: nobody speaks) can be refined by a specific one
    (``[SpeechRecognition0, LabRegC]``), as later ``set`` ops win in the lower tier.
    """
    owner: dict[str, _Perception] = {}
    for part in parts:
        for name in part.metrics:
            owner[name] = part
    metrics = {name: part.metrics[name] for name, part in owner.items()}
    used = [p for p in parts if any(owner[name] is p for name in owner)]
    return metrics, [p.origin for p in used]
