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

:mod:`compiler.pipeline` calls :func:`rule_actions` (before the scenario's ``ops:`` are parsed,
as they may name those actions) and :func:`expand_rules`. The steps live in their own modules:
:mod:`compiler.upper.knowledge` (the knowledge base and its instances),
:mod:`compiler.upper.instantiate` (templates into ops), :mod:`compiler.upper.patterns` (rows and
actions) and :mod:`compiler.upper.perception` (observation models combined).

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> from compiler.ir.space import FactoredSpace, Variable
>>> from compiler.scenario.spaces import ScenarioSpaces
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

from collections.abc import Sequence
from pathlib import Path

from building_blocks import BLOCKS_DIR
from compiler.lower.build import Op
from compiler.scenario.spaces import ScenarioSpaces
from compiler.upper.instantiate import Context, environment, expansions, instantiate, templates
from compiler.upper.knowledge import knowledge_base, knowledge_base_actions, resolve_argument
from compiler.upper.perception import Perception, combine_perception
from compiler.upper.rules import INSTANCE_ROLES, Rule, parse_rules
from compiler.yaml_lines import YamlNode
from ontology import KnowledgeBase


def expand_rules(node: YamlNode, spaces: ScenarioSpaces, scenario_path: str) -> list[Op]:
    """Ops of a scenario's ``rules:`` section.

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
        block = resolve_argument(kb, rule, "block", rule.block)
        if "action" in block.parameters:
            names.append(str(block.value("action")))
    return list(dict.fromkeys(names))


def expand(
    rules: Sequence[Rule],
    kb: KnowledgeBase,
    spaces: ScenarioSpaces,
    data_dir: Path = BLOCKS_DIR,
) -> list[Op]:
    """Expand parsed rules against a knowledge base into lower-tier ops.

    Parameters
    ----------
    rules : sequence of Rule
    kb : KnowledgeBase
    spaces : ScenarioSpaces
    data_dir : Path, optional
        Folder of tables that instances name (default ``building_blocks/``).

    Returns
    -------
    list of Op
        Rule order, then the combined perception ops.
    """
    context = Context(kb, spaces, data_dir, knowledge_base_actions(kb))
    ops: list[Op] = []
    perceptions: list[Perception] = []
    for rule in rules:
        block = resolve_argument(kb, rule, "block", rule.block)
        arguments = {
            role: resolve_argument(kb, rule, role, rule.arguments[role])
            for role in INSTANCE_ROLES
            if role in rule.arguments
        }
        base = environment(kb, block, arguments)
        for declaring, index, template in templates(kb, block.cls):
            for each_key, env in expansions(template, base, rule, block):
                made = instantiate(
                    context, rule, block, arguments, (declaring, index, each_key), template, env
                )
                if isinstance(made, Op):
                    ops.append(made)
                elif made is not None:
                    perceptions.append(made)
    return ops + combine_perception(perceptions, spaces)
