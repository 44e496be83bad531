"""Scenario YAML files: load, check line by line, compile through the lower tier to a Model.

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
    rules: [...]                     # handed to compiler.upper.expand.expand_rules

Ops apply in a fixed order: the ``rules:`` expansion first (knowledge-base blocks), then the
``ops:`` entries in file order (hand-written refinements), then ``rewards:``. After compiling,
every row of every ``T[a]`` and ``O[a]`` must be a distribution (no negative entry, a sum of 1
within :data:`ROW_ATOL`); the first row that is not is reported at the line of the first op
that wrote it, naming the action, the state and every op that wrote the row.

Every mistake raises :class:`~compiler.errors.ScenarioError` with ``FILE:LINE:COL``.

Examples
--------
>>> model = compile_text('''
... name: coin
... discount: 0.9
... variables: {side: [heads, tails]}
... actions: [look]
... ops:
...   - {function: set, table: O, rows: "*", cols: "*", params: {value: 0.5}}
... rewards:
...   - {states: heads, value: 1}
... ''')
>>> model.num_states, model.R[:, 0].tolist(), model.metadata["scenario"]
(2, [1.0, 0.0], '<string>')
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from compiler.errors import Location, ScenarioError
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Pattern
from compiler.lower.build import Op, compile_ops
from compiler.scenario.check import check_observed, check_rows
from compiler.scenario.ops import (
    ScenarioSpaces,
    expand_rules,
    parse_labels,
    parse_ops,
    parse_rewards,
    rule_actions,
)
from compiler.scenario.spaces import (
    parse_actions,
    parse_initial,
    parse_name,
    parse_observations,
    parse_variables,
    variable_locations,
)
from compiler.yaml_lines import YamlNode, load_yaml, parse_yaml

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
    "rules",
)
SENSES = ("reward", "cost")
#: Tolerance on the row sums of compiled T and O (they are built exactly, so it is tight).
ROW_ATOL = 1e-9


@dataclass(frozen=True)
class Scenario:
    """A checked scenario, ready to compile.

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
        Every lower-tier op in application order (rules, ops, rewards).
    labels : dict of str to Pattern
        Atomic propositions as state patterns.
    description : str
    location : Location
        Where the document starts (for errors that belong to no single op).
    variable_locations : dict of str to Location
        Where each state variable was defined.
    """

    path: str
    name: str
    spaces: ScenarioSpaces
    discount: float
    sense: str
    b0: np.ndarray
    ops: tuple[Op, ...]
    labels: dict[str, Pattern] = field(default_factory=dict)
    description: str = ""
    location: Location = Location("<string>", 1, 1)
    variable_locations: dict[str, Location] = field(default_factory=dict)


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


def _actions(root: YamlNode, path: str) -> FactoredSpace:
    extra = rule_actions(root.get("rules"), path)
    node = root.get("actions")
    if node is None and not extra:
        raise root.error("the scenario needs 'actions'")
    listed = parse_actions(node).variables[0].values if node is not None else ()
    names = list(dict.fromkeys([*listed, *extra]))
    return FactoredSpace.flat(names, "action")


def scenario_from_node(root: YamlNode, path: str) -> Scenario:
    """Check a parsed scenario document and build its :class:`Scenario`.

    Parameters
    ----------
    root : YamlNode
        The document (see :mod:`compiler.yaml_lines`).
    path : str
        The scenario file, handed to the upper tier and kept in the model's metadata.

    Returns
    -------
    Scenario

    Examples
    --------
    >>> root = parse_yaml("name: n\\ndiscount: 1\\nvariables: {v: [a, b]}\\nactions: [go]")
    >>> scenario_from_node(root, "<string>").spaces.states.names()
    ['a', 'b']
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
    actions = _actions(root, path)
    observations = parse_observations(root.get("observations"), states)
    spaces = ScenarioSpaces(states, actions, observations)
    ops = [
        *expand_rules(root.get("rules"), spaces, path),
        *parse_ops(root.get("ops"), spaces),
        *parse_rewards(root.get("rewards"), spaces),
    ]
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
        description=description,
        location=root.location,
        variable_locations=variable_locations(variables_node),
    )


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read and check a scenario file (no matrices are built yet).

    Parameters
    ----------
    path : path-like

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        For a missing file, YAML syntax errors and every schema mistake.

    Examples
    --------
    >>> load_scenario("no/such.yaml")
    Traceback (most recent call last):
    ...
    compiler.errors.ScenarioError: no/such.yaml: error: no such file
    """
    filename = os.fspath(path)
    return scenario_from_node(load_yaml(filename), filename)


def compile_scenario(scenario: Scenario, *, check: bool = True) -> Model:
    """Compile a checked scenario through the lower tier.

    Parameters
    ----------
    scenario : Scenario
    check : bool
        Refuse rows of T or O that are not distributions and ``observed`` variables that O
        does not reveal (:func:`~compiler.scenario.check.check_rows`,
        :func:`~compiler.scenario.check.check_observed`).

    Returns
    -------
    Model
        With ``metadata["scenario"]`` set to the scenario's path.

    Examples
    --------
    >>> s = scenario_from_node(parse_yaml(
    ...     "name: n\\ndiscount: 0.5\\nvariables: {v: [a]}\\nactions: [go]\\n"
    ...     "ops: [{function: set, table: O, params: {value: 1}}]"), "<string>")
    >>> compile_scenario(s).T[0].toarray().tolist()
    [[1.0]]
    """
    spaces = scenario.spaces
    metadata = {"scenario": scenario.path}
    if scenario.description:
        metadata["description"] = scenario.description
    model = compile_ops(
        spaces.states,
        spaces.actions,
        spaces.observations,
        list(scenario.ops),
        b0=scenario.b0,
        discount=scenario.discount,
        labels=scenario.labels,
        name=scenario.name,
        sense=scenario.sense,
        metadata=metadata,
    )
    if check:
        check_rows(model, scenario.ops, scenario.location, atol=ROW_ATOL)
        check_observed(model, scenario.variable_locations, scenario.location)
    return model


def compile_file(path: str | os.PathLike[str]) -> Model:
    """Load, check and compile a scenario file (the ``.yaml`` reader of :mod:`compiler.io`).

    Parameters
    ----------
    path : path-like

    Returns
    -------
    Model

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "one.yaml"
    >>> _ = f.write_text("name: one\\ndiscount: 0.9\\nvariables: {v: [a]}\\nactions: [go]\\n"
    ...                  "ops: [{function: set, table: O, params: {value: 1}}]\\n")
    >>> compile_file(f).summary()["states"]
    1
    """
    return compile_scenario(load_scenario(path))


def compile_text(text: str, filename: str = "<string>") -> Model:
    """Compile scenario YAML given as text (for tests and notebooks); see :func:`compile_file`."""
    return compile_scenario(scenario_from_node(parse_yaml(text, filename), filename))
