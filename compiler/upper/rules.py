"""The ``rules:`` section of a scenario: rules over knowledge-base instances, located.

A rule combines instances in the paper's tuple form (seed 002 IV.F)::

    - [Introduction0, LabRegC, "*", UnknownOperator0, "*", "*"]

with these positions (``"*"`` = not given):

====  =========  ==========  ===================================================================
pos   role       class       meaning
====  =========  ==========  ===================================================================
1     block      BuildingBlock  the block instance whose rule (op templates) is applied
2     location   Location    restrict the rule to states where the location variable has it
3     object     Item        the object manipulated (``$object.storedAt``, ...)
4     peer       Peer        the interaction peer; modifies the interaction probabilities
5     condition  (pattern)   an extra state restriction, e.g. ``{dialog: Greeted}``
6     target     Location    where a navigation or manipulation block goes
====  =========  ==========  ===================================================================

Shorter tuples leave the remaining positions ``"*"``. The equivalent keyed form is
``{block: Introduction0, location: LabRegC, peer: UnknownOperator0}``.

The section is either a list of rules, or a mapping with ``apply:`` (the rules),
``instances:`` (scenario-local instances, same format as ``building_blocks/*.yaml``) and
``ontology:`` (another ``.owl`` file, relative to the scenario).

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> node = parse_yaml('- [Introduction0, LabRegC, "*", UnknownOperator0]', "s.yaml")
>>> rule = parse_rules(node).rules[0]
>>> rule.block, rule.arguments["location"], rule.arguments.get("object"), str(rule.location)
('Introduction0', 'LabRegC', None, 's.yaml:1:3')
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from compiler.errors import Location, ScenarioError
from compiler.ir.space import WILDCARD
from compiler.yaml_lines import YamlNode
from ontology import ResolvedInstance

#: Tuple positions after the block, in order.
ROLES = ("location", "object", "peer", "condition", "target")
#: The class an argument of each role must belong to (the condition is a state pattern).
ROLE_CLASSES = {
    "block": "BuildingBlock",
    "location": "Location",
    "object": "Item",
    "peer": "Peer",
    "target": "Location",
}
#: Roles whose argument is an instance (the condition is a pattern).
INSTANCE_ROLES = ("location", "object", "peer", "target")
SECTION_KEYS = ("apply", "instances", "ontology")


@dataclass(frozen=True)
class Rule:
    """One rule: a block instance and its arguments, with where each was written.

    Parameters
    ----------
    index : int
        Position in the ``rules`` list (0-based).
    block : str
        The block instance.
    arguments : dict
        Role -> instance name (``condition`` -> a state pattern); absent roles are ``"*"``.
    location : Location
        Where the rule was written.
    argument_locations : dict
        Role -> where the argument was written (``"block"`` included).
    text : str
        The rule as the user would write it in tuple form.
    """

    index: int
    block: str
    arguments: dict[str, Any]
    location: Location
    argument_locations: dict[str, Location] = field(default_factory=dict)
    text: str = ""

    def to_json(self) -> dict[str, Any]:
        """The JSON-ready record stored in ``Op.origin["rule"]``."""
        return {"index": self.index, "text": self.text, "where": str(self.location)}


@dataclass(frozen=True)
class RulesSection:
    """The parsed ``rules:`` section."""

    rules: list[Rule]
    instances: YamlNode | None = None
    ontology: YamlNode | None = None


def parse_rules(node: YamlNode) -> RulesSection:
    """Read the ``rules:`` section (see the module docstring).

    Parameters
    ----------
    node : YamlNode
        The located ``rules:`` node.

    Returns
    -------
    RulesSection

    Raises
    ------
    ScenarioError
        For a malformed rule, located at it.
    """
    instances = ontology = None
    rules_node = node
    if node.is_mapping:
        node.check_keys(SECTION_KEYS, "the rules section")
        rules_node = node.get("apply") or YamlNode("sequence", [], node.location)
        instances, ontology = node.get("instances"), node.get("ontology")
    rules_node.expect("sequence", "rules")
    return RulesSection(
        [_rule(i, item) for i, item in enumerate(rules_node.items())], instances, ontology
    )


def _rule(index: int, node: YamlNode) -> Rule:
    if node.is_sequence:
        items = node.items()
        if not items:
            raise node.error("a rule needs at least a block instance")
        if len(items) > 1 + len(ROLES):
            raise node.error(
                f"a rule has at most {1 + len(ROLES)} positions, not {len(items)}",
                "positions: block, " + ", ".join(ROLES),
            )
        entries = dict(zip(("block", *ROLES), items, strict=False))
    elif node.is_mapping:
        node.check_keys(("block", *ROLES), "a rule", required=("block",))
        entries = dict(node.value)
    else:
        raise node.error(
            f"a rule must be a list [block, {', '.join(ROLES)}] or a mapping, not {node.describe()}"
        )
    arguments: dict[str, Any] = {}
    where: dict[str, Location] = {}
    for role, child in entries.items():
        where[role] = child.location
        if role == "condition":
            for variable, key_location, value_node in child.entries() if child.is_mapping else ():
                where[condition_role(variable, at_key=True)] = key_location
                where[condition_role(variable)] = value_node.location
            value = child.to_python()
            if value != WILDCARD:
                if not isinstance(value, dict):
                    raise child.error(
                        "the condition (position 5) must be a mapping {variable: value} or '*'"
                    )
                arguments[role] = value
            continue
        name = child.as_name(f"the {role} of a rule")
        if role == "block" and name == WILDCARD:
            raise child.error("the block (position 1) of a rule cannot be '*'")
        if name != WILDCARD:
            arguments[role] = name
    block = arguments.pop("block")
    return Rule(index, block, arguments, node.location, where, _text(block, arguments))


def _text(block: str, arguments: dict[str, Any]) -> str:
    parts = [block]
    for role in ROLES:
        value = arguments.get(role, WILDCARD)
        parts.append(_show(value))
    while len(parts) > 1 and parts[-1] == WILDCARD:
        parts.pop()
    return "[" + ", ".join(parts) + "]"


def _show(value: Any) -> str:
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k}: {v}" for k, v in value.items()) + "}"
    return str(value)


def condition_role(variable: str, *, at_key: bool = False) -> str:
    """The ``argument_locations`` key of one variable of a rule's condition (or of its name).

    Errors about one variable of a condition are located at its token, not the condition.

    Examples
    --------
    >>> condition_role("dialog"), condition_role("dialog", at_key=True)
    ('condition.dialog', 'condition.dialog (name)')
    """
    return f"condition.{variable}" + (" (name)" if at_key else "")


def rule_error(rule: Rule, role: str, message: str, hint: str | None = None) -> ScenarioError:
    """A ScenarioError located at one argument of a rule (``condition.VARIABLE``: at that token).

    A role the rule did not record falls back to its argument (``condition``), then the rule.
    """
    where = rule.argument_locations
    location = where.get(role) or where.get(role.split(".", 1)[0]) or rule.location
    return ScenarioError(message, location, hint)


def rule_position(role: str) -> int:
    """The 1-based tuple position of a rule role (see the table above).

    Examples
    --------
    >>> rule_position("block"), rule_position("peer")
    (1, 4)
    """
    return 1 if role == "block" else 2 + ROLES.index(role)


def block_error(
    rule: Rule, block: ResolvedInstance, message: str, hint: str | None = None
) -> ScenarioError:
    """A ScenarioError at ``rule`` naming the rule and its block: ``rule [...]: block 'X' ...``."""
    return ScenarioError(
        f"rule {rule.text}: block '{block.name}' (class {block.cls}): {message}",
        rule.location,
        hint or None,
    )
