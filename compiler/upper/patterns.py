"""Template values and rule arguments turned into lower-tier patterns over the scenario's spaces.

A block's op template writes ``actions``, ``rows`` and ``cols`` as template values (lists,
``{variable: value}`` mappings, ``"*"``); here they become the patterns of
:class:`~compiler.lower.build.Op`, the actions are narrowed to those the scenario has, and the
rows are intersected with the rule's location and condition (:func:`restrict_rows`).

Examples
--------
>>> template_pattern({"dialog": ["*"], "activity": "Facing"})
{'activity': 'Facing'}
>>> from compiler.ir.space import FactoredSpace
>>> action_pattern(["greet"], FactoredSpace.flat(["greet", "idle"], "action"))
{'action': ['greet']}
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from compiler.errors import did_you_mean
from compiler.ir.space import WILDCARD, FactoredSpace, Pattern, PatternError
from compiler.upper.knowledge import instance_values
from compiler.upper.rules import Rule, block_error, condition_role, rule_error
from ontology import ResolvedInstance


def template_pattern(value: Any) -> Any:
    """A template value as a lower-tier pattern: ``["*"]`` and ``{}`` mean everything.

    Examples
    --------
    >>> template_pattern(["*"]), template_pattern({}), template_pattern(["a", "b"])
    ('*', '*', ['a', 'b'])
    """
    if isinstance(value, list):
        return WILDCARD if WILDCARD in value or not value else value
    if isinstance(value, Mapping):
        out = {k: template_pattern(v) for k, v in value.items()}
        out = {k: v for k, v in out.items() if v != WILDCARD}
        return out or WILDCARD
    return value


def scenario_actions(
    value: Any,
    actions: FactoredSpace,
    kb_actions: set[str],
    rule: Rule,
    block: ResolvedInstance,
) -> Any:
    """Drop listed actions the scenario does not have but other knowledge-base blocks create.

    A perception or behaviour block lists the actions it concerns (``[greet, ask_wish, ...]``);
    a scenario reusing the block may have only some of them. A name no block creates is a
    mistake and reported with a did-you-mean hint.
    """
    pattern = template_pattern(value)
    if not isinstance(pattern, list):
        return pattern
    have = set(actions.variables[0].values) if actions.is_flat else set(actions.names())
    for name in pattern:
        if str(name) not in have and str(name) not in kb_actions:
            raise block_error(
                rule, block, f"unknown action '{name}'", did_you_mean(str(name), sorted(have))
            )
    return [str(n) for n in pattern if str(n) in have]


def action_pattern(value: Any, actions: FactoredSpace) -> Any:
    """Action names as a pattern: a list of names becomes ``{variable: [names]}``."""
    pattern = template_pattern(value)
    if isinstance(pattern, list) and actions.is_flat:
        return {actions.variables[0].name: [str(v) for v in pattern]}
    return pattern


def restrict_rows(
    rows: Any,
    rule: Rule,
    arguments: Mapping[str, ResolvedInstance],
    states: FactoredSpace,
) -> Pattern:
    """``rows`` intersected with the rule's location and condition, per variable.

    Raises
    ------
    ScenarioError
        At the rule argument that names an unknown variable or value, or that leaves no state.
    """
    parts: list[tuple[Any, str]] = [(rows, "the block's rows")]
    location = arguments.get("location")
    if location is not None:
        values = instance_values(location)
        parts.append(({values["variable"].value: values["value"].value}, "location"))
    if "condition" in rule.arguments:
        parts.append((rule.arguments["condition"], "condition"))
    allowed: dict[str, set[int]] = {}
    for pattern, role in parts:
        pattern = template_pattern(pattern)
        if pattern == WILDCARD:
            continue
        if not isinstance(pattern, Mapping):
            raise rule_error(rule, role, f"{role} must be a mapping {{variable: value}}")
        for name, value in pattern.items():
            at = role if role != "the block's rows" else "block"
            try:
                variable = states.variable(str(name))
            except PatternError as exc:
                where = condition_role(str(name), at_key=True) if role == "condition" else at
                message = f"rule {rule.text}: {exc.message} ({role})"
                raise rule_error(rule, where, message, exc.hint or None) from None
            try:
                chosen = set(variable.select(value).tolist())
            except PatternError as exc:
                where = condition_role(str(name)) if role == "condition" else at
                message = f"rule {rule.text}: {exc.message} ({role})"
                raise rule_error(rule, where, message, exc.hint or None) from None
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
