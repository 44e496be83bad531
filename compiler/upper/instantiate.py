"""A block's op templates instantiated under one rule: the environment, ``foreach``, the Op.

For a rule, the block's class and its ancestors supply op templates
(:meth:`ontology.KnowledgeBase.op_templates`); each is evaluated
(:mod:`compiler.upper.template`) in an environment of the block's parameters and the rule
arguments' (``$peer.engagement``), once per ``foreach`` entry, and becomes one
:class:`~compiler.lower.build.Op` whose ``origin`` records the rule, the template and every
parameter read with the instance that supplied it. Templates of function ``similarity``
become :class:`~compiler.upper.perception.Perception` parts instead, combined later.

Examples
--------
>>> from ontology import load_knowledge_base
>>> [(cls, index) for cls, index, _ in templates(load_knowledge_base(), "Introduction")]
[('Interaction', 0), ('Dialog', 0)]
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from compiler.errors import OntologyError, ScenarioError, did_you_mean
from compiler.ir.space import WILDCARD
from compiler.lower.build import Op
from compiler.scenario.spaces import ScenarioSpaces
from compiler.upper.knowledge import instance_values
from compiler.upper.patterns import (
    action_pattern,
    restrict_rows,
    scenario_actions,
    template_pattern,
)
from compiler.upper.perception import Perception, perception_of
from compiler.upper.rules import INSTANCE_ROLES, Rule, block_error, rule_position
from compiler.upper.template import Environment, TemplateError, Value
from ontology import KnowledgeBase, ResolvedInstance

TEMPLATE_KEYS = ("function", "table", "actions", "rows", "cols", "params", "scope", "foreach", "if")
#: Which template of which class, and which ``foreach`` entry: ``(class, index, each key)``.
TemplateSite = tuple[str, int, str | None]


@dataclass
class Context:
    """What every template instantiation of one expansion needs.

    Parameters
    ----------
    kb : KnowledgeBase
    spaces : ScenarioSpaces
    data_dir : Path
        Folder of the tables that instances name.
    kb_actions : set of str
        Every action some block of the knowledge base creates.
    written_once : set of str
        Keys of the ``scope: action`` ops already written (each is written once).
    """

    kb: KnowledgeBase
    spaces: ScenarioSpaces
    data_dir: Path
    kb_actions: set[str]
    written_once: set[str] = field(default_factory=set)


def instantiate(
    context: Context,
    rule: Rule,
    block: ResolvedInstance,
    arguments: Mapping[str, ResolvedInstance],
    where: TemplateSite,
    template: Mapping[str, Any],
    env: Environment,
) -> Op | Perception | None:
    """One template of ``block`` under ``rule``: an Op, a perception part, or nothing.

    Nothing when the template's ``if`` is false, when it lists only actions this scenario
    does not have, or for a ``scope: action`` op already written by an earlier rule.
    """
    if "if" in template and not evaluate(env, template["if"], rule, block):
        return None
    defaults = (("actions", WILDCARD), ("rows", WILDCARD), ("cols", WILDCARD), ("params", {}))
    fields = {k: evaluate(env, template.get(k, d), rule, block) for k, d in defaults}
    spaces = context.spaces
    fields["actions"] = scenario_actions(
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
        rows = template_pattern(fields["rows"])
    else:
        rows = restrict_rows(fields["rows"], rule, arguments, spaces.states)
    if template["function"] == "similarity":
        return perception_of(rule, block, fields, arguments, spaces, context.data_dir, origin)
    return Op(
        function=template["function"],
        table=template["table"],
        actions=action_pattern(fields["actions"], spaces.actions),
        rows=rows,
        cols=template_pattern(fields["cols"]),
        params=fields["params"],
        source=rule.location,
        origin=origin,
    )


def _unset(resolved: ResolvedInstance, role: str) -> dict[str, str]:
    owner = f"block '{resolved.name}'" if role == "" else f"{role} '{resolved.name}'"
    chain = " -> ".join(resolved.chain) or resolved.name
    return {
        name: f"{owner} (class {resolved.cls}) has no value for parameter '{name}'\n"
        f"set it in one of {chain}, or give class {resolved.cls} a default"
        for name in resolved.missing
    }


def environment(
    kb: KnowledgeBase, block: ResolvedInstance, arguments: Mapping[str, ResolvedInstance]
) -> Environment:
    """The template environment of a rule: the block's parameters and its arguments'.

    Without a peer argument, ``$peer.*`` reads the ``Peer`` class defaults; a role the rule
    does not give, and a parameter no instance along the chain sets, are errors only when a
    template reads them (the message says which position or instance to fill in).
    """
    scopes: dict[str, Mapping[str, Value]] = {"": instance_values(block)}
    unset = {"": _unset(block, "")}
    for role, resolved in arguments.items():
        scopes[role] = instance_values(resolved)
        unset[role] = _unset(resolved, role)
    if "peer" not in arguments and "Peer" in kb.classes:
        defaults = kb.resolve_class_defaults("Peer")
        scopes["peer"] = {
            k: Value(p.value, "(no peer)", p.supplier) for k, p in defaults.parameters.items()
        }
    missing = {
        role: f"give the rule a {role} (position {rule_position(role)})"
        for role in INSTANCE_ROLES
        if role not in scopes
    }
    return Environment(scopes, missing, unset)


def templates(kb: KnowledgeBase, cls: str) -> list[tuple[str, int, Mapping[str, Any]]]:
    """``(declaring class, index, template)`` for every op template class ``cls`` inherits.

    Raises
    ------
    OntologyError
        At the declaring class, for a template with an unknown key or without ``function``
        and ``table``.
    """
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


def expansions(
    template: Mapping[str, Any], base: Environment, rule: Rule, block: ResolvedInstance
) -> list[tuple[str | None, Environment]]:
    """One environment per ``foreach`` entry (or just one without ``foreach``)."""
    fresh = base.with_scope("each", {})
    fresh.used = {}
    if "foreach" not in template:
        return [(None, fresh)]
    table = evaluate(fresh, template["foreach"], rule, block)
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


def evaluate(env: Environment, template: Any, rule: Rule, block: ResolvedInstance) -> Any:
    """A template value evaluated in ``env``; a mistake becomes a ScenarioError at the rule."""
    try:
        return env.evaluate(template)
    except TemplateError as exc:
        raise block_error(rule, block, exc.message, exc.hint) from None


def _origin(
    rule: Rule,
    block: ResolvedInstance,
    declaring: str,
    index: int,
    each: str | None,
    arguments: Mapping[str, ResolvedInstance],
    env: Environment,
) -> dict[str, Any]:
    shown: dict[str, Any] = {role: value.name for role, value in arguments.items()}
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
