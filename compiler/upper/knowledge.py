"""The knowledge base a rules section uses, and the instances its rules name, resolved.

:func:`knowledge_base` loads the ontology (or the section's own ``ontology:`` file) plus the
section's local ``instances:``; :func:`resolve_argument` checks that a rule's argument is an
instance of the class its position needs; :func:`instance_values` gives an instance's
parameters with their provenance, as op templates read them.

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> from compiler.upper.rules import parse_rules
>>> section = parse_rules(parse_yaml("[[Introduction0, LabRegC]]", "s.yaml"))
>>> kb = knowledge_base(section, "s.yaml")
>>> block = resolve_argument(kb, section.rules[0], "block", "Introduction0")
>>> instance_values(block)["successProbability"].value
0.8
"""

from __future__ import annotations

from pathlib import Path

from compiler.errors import OntologyError, ScenarioError
from compiler.upper.rules import ROLE_CLASSES, Rule, RulesSection, rule_error, rule_position
from compiler.upper.template import Value
from ontology import KnowledgeBase, ResolvedInstance, load_knowledge_base
from ontology.source import instances_from_node


def knowledge_base(section: RulesSection, scenario_path: str) -> KnowledgeBase:
    """The knowledge base a rules section uses: the ontology plus its local instances.

    Parameters
    ----------
    section : RulesSection
        The parsed ``rules:`` section (its ``ontology:`` and ``instances:``, if any).
    scenario_path : str
        The scenario file; a relative ``ontology:`` path starts from its folder.

    Returns
    -------
    KnowledgeBase

    Raises
    ------
    ScenarioError
        For a missing ontology file or a mistake in the local instances.
    """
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


def resolve_argument(kb: KnowledgeBase, rule: Rule, role: str, name: str) -> ResolvedInstance:
    """The instance ``name`` a rule gives for ``role``, checked against the role's class.

    Raises
    ------
    ScenarioError
        At the argument, for an unknown instance (with a did-you-mean hint) or one of the
        wrong class (with examples of the right one).
    """
    wanted = ROLE_CLASSES[role]
    position = rule_position(role)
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


def instance_values(resolved: ResolvedInstance) -> dict[str, Value]:
    """An instance's parameters as template values; a location's ``value`` defaults to its name.

    Examples
    --------
    >>> from ontology import load_knowledge_base
    >>> instance_values(load_knowledge_base().resolve("LabRegC"))["value"].value
    'LabRegC'
    """
    values = {
        key: Value(p.value, resolved.name, p.supplier, p.overrides)
        for key, p in resolved.parameters.items()
    }
    if resolved.is_a("Location") and not values.get("value", Value("", "", "")).value:
        values["value"] = Value(resolved.name, resolved.name, f"{resolved.name} (its name)")
    return values


def knowledge_base_actions(kb: KnowledgeBase) -> set[str]:
    """Every action name some instance of the knowledge base creates.

    Examples
    --------
    >>> from ontology import load_knowledge_base
    >>> "greet" in knowledge_base_actions(load_knowledge_base())
    True
    """
    names = set()
    for name in kb.instances:
        parameter = kb.resolve(name).parameters.get("action")
        if parameter is not None:
            names.add(str(parameter.value))
    return names
