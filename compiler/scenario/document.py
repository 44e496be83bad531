"""Scenario YAML documents parsed into a :class:`Scenario` (no matrices are built here).

A scenario names its variables (modalities), actions, observations, discount and initial
belief, and builds T, O and R from lower-tier ops (``ops:``), reward entries (``rewards:``) and,
through the upper tier, rules over knowledge-base instances (``rules:``). The full schema, with
examples, is ``docs/scenario-format.md``; in short::

    name: tiger                      # required; file stem of exports
    description: ...                 # optional free text
    discount: 0.95                   # required, in (0, 1]
    sense: reward                    # optional: reward (default) or cost
    variables:                       # required (alias: modalities)
      tiger: [tiger-left, tiger-right]
    actions: [listen, open-left, open-right]
    observations: [obs-left, obs-right]   # optional; default: mirror the state variables
    initial: uniform                 # optional; a state pattern or per-variable marginals
    ops:                             # lower-tier ops, 1:1 onto compiler.lower.build.Op
      - {function: set, table: O, actions: listen, rows: tiger-left, cols: obs-left,
         params: {value: 0.85}}
    rewards:                         # shorthand for "add" ops on R
      - {actions: listen, value: -1}
    labels:                          # atomic propositions: name -> state pattern
      tiger_left: tiger-left
    rules: [...]                     # left to the upper tier (compiler.upper.expand)

:func:`parse_scenario` checks every section but ``rules:``, which it keeps as its located node
(:attr:`Scenario.rules`); the actions the rules' blocks create are handed in by the caller
(``rule_actions``), so this floor never imports the upper tier. :mod:`compiler.pipeline` runs
the whole chain: parse, expand the rules, lower, check. Every mistake raises
:class:`~compiler.errors.ScenarioError` with ``FILE:LINE:COL``.

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> scenario = parse_scenario(parse_yaml('''
... name: coin
... discount: 0.9
... variables: {side: [heads, tails]}
... actions: [look]
... rewards:
...   - {states: heads, value: 1}
... '''), "<string>")
>>> scenario.spaces.states.names(), [op.function for op in scenario.ops], scenario.rules
(['heads', 'tails'], ['add'], None)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from compiler.errors import Location, ScenarioError
from compiler.ir.space import FactoredSpace, Pattern
from compiler.lower.build import Op
from compiler.scenario.ops import parse_labels, parse_ops, parse_rewards, parse_specifications
from compiler.scenario.spaces import (
    ScenarioSpaces,
    parse_actions,
    parse_initial,
    parse_name,
    parse_observations,
    parse_variables,
    variable_locations,
)
from compiler.yaml_lines import YamlNode

TOP_LEVEL_KEYS = (
    "name",
    "description",
    "discount",
    "sense",
    "variables",
    "modalities",
    "actions",
    "observations",
    "initial",
    "ops",
    "rewards",
    "labels",
    "specifications",
    "rules",
)
SENSES = ("reward", "cost")


@dataclass(frozen=True)
class Scenario:
    """A checked scenario document: its spaces, its own ops and its unexpanded rules.

    Parameters
    ----------
    path : str
        The file it came from (``"<string>"`` for text).
    name : str
        Model name.
    spaces : ScenarioSpaces
        State, action and observation spaces.
    discount : float
    sense : {"reward", "cost"}
    b0 : numpy.ndarray
        Initial belief over states.
    ops : tuple of Op
        Lower-tier ops in application order: the ``ops:`` entries, then the ``rewards:``
        (after :func:`compiler.pipeline.expand_scenario`, preceded by the rules' ops).
    labels : dict of str to Pattern
        Atomic propositions as state patterns.
    specifications : dict of str to dict
        LTL formulas over the labels, as text with where each starts (``text``, ``file``,
        ``line``, ``column``): parsed where they are used (``solver.ltl.specifications``).
    description : str
    location : Location
        Where the document starts (for errors that belong to no single op).
    variable_locations : dict of str to Location
        Where each state variable was defined.
    rules : YamlNode or None
        The located ``rules:`` section, for the upper tier (None: no rules, or already
        expanded).
    """

    path: str
    name: str
    spaces: ScenarioSpaces
    discount: float
    sense: str
    b0: np.ndarray
    ops: tuple[Op, ...]
    labels: dict[str, Pattern] = field(default_factory=dict)
    specifications: dict[str, dict[str, object]] = field(default_factory=dict)
    description: str = ""
    location: Location = Location("<string>", 1, 1)
    variable_locations: dict[str, Location] = field(default_factory=dict)
    rules: YamlNode | None = None


def _discount(node: YamlNode | None, root: YamlNode) -> float:
    if node is None:
        raise root.error("the scenario needs a 'discount' (e.g. discount: 0.95)")
    value = node.as_number("discount", 0.0, 1.0)
    if value == 0.0:
        raise node.error("discount must be greater than 0")
    return value


def _variables_node(root: YamlNode) -> YamlNode:
    if "variables" in root and "modalities" in root:
        raise ScenarioError(
            "give either 'variables' or 'modalities', not both",
            root.key_locations["modalities"],
            "they are two names for the same section",
        )
    node = root.get("variables") or root.get("modalities")
    if node is None:
        raise root.error("the scenario needs 'variables' (the state modalities)")
    return node


def _actions(root: YamlNode, extra: Sequence[str]) -> FactoredSpace:
    node = root.get("actions")
    if node is None and not extra:
        raise root.error("the scenario needs 'actions'")
    listed = parse_actions(node).variables[0].values if node is not None else ()
    names = list(dict.fromkeys([*listed, *extra]))
    return FactoredSpace.flat(names, "action")


def parse_scenario(root: YamlNode, path: str, rule_actions: Sequence[str] = ()) -> Scenario:
    """Check a scenario document and build its :class:`Scenario` (rules left unexpanded).

    Parameters
    ----------
    root : YamlNode
        The document (see :mod:`compiler.yaml_lines`).
    path : str
        The scenario file, kept for messages and the model's metadata.
    rule_actions : sequence of str
        Actions the ``rules:`` blocks create (:func:`compiler.upper.expand.rule_actions`); the
        action space is the ``actions:`` list followed by those not listed yet.

    Returns
    -------
    Scenario

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> root = parse_yaml("name: n\\ndiscount: 1\\nvariables: {v: [a, b]}\\nactions: [go]")
    >>> parse_scenario(root, "<string>").spaces.states.names()
    ['a', 'b']
    >>> parse_scenario(root, "<string>", rule_actions=["greet", "go"]).spaces.actions.names()
    ['go', 'greet']
    """
    root.check_keys(TOP_LEVEL_KEYS, "the scenario")
    if "name" not in root:
        raise root.error("the scenario needs a 'name' (used for output file names)")
    name = parse_name(root["name"], "scenario name")
    if "/" in name or "\\" in name:
        raise root["name"].error(f"scenario name '{name}' contains a path separator")
    discount = _discount(root.get("discount"), root)
    sense = "reward"
    if "sense" in root:
        sense = root["sense"].as_name("sense")
        if sense not in SENSES:
            raise root["sense"].error(f"sense must be 'reward' or 'cost', not '{sense}'")
    variables_node = _variables_node(root)
    states = parse_variables(variables_node, "variable")
    actions = _actions(root, rule_actions)
    observations = parse_observations(root.get("observations"), states)
    spaces = ScenarioSpaces(states, actions, observations)
    ops = [*parse_ops(root.get("ops"), spaces), *parse_rewards(root.get("rewards"), spaces)]
    description = root["description"].text if "description" in root else ""
    return Scenario(
        path=path,
        name=name,
        spaces=spaces,
        discount=discount,
        sense=sense,
        b0=parse_initial(root.get("initial"), states),
        ops=tuple(ops),
        labels=parse_labels(root.get("labels"), states),
        specifications=parse_specifications(root.get("specifications")),
        description=description,
        location=root.location,
        variable_locations=variable_locations(variables_node),
        rules=root.get("rules"),
    )
