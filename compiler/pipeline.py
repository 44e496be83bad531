"""The scenario compiler's one pipeline: parse -> expand the rules -> lower -> check.

This is the one caller of the upper tier. A scenario file is parsed
(:func:`compiler.scenario.document.parse_scenario`, with the actions its ``rules:`` blocks
create, :func:`compiler.upper.expand.rule_actions`, known before the ``ops:`` that may name
them), its rules are expanded into lower-tier ops (:func:`expand_scenario`), all ops are
lowered to matrices (:func:`lower_scenario`), and the rows of T and O and the ``observed``
variables are checked (:func:`check_compiled`). Ops apply in a fixed order: the rules'
expansion first (knowledge-base blocks), then the ``ops:`` entries in file order (hand-written
refinements), then ``rewards:``.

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

import dataclasses
import os

from compiler.ir.check import TOLERANCES
from compiler.ir.limits import LimitError
from compiler.ir.model import Model
from compiler.lower.build import compile_ops
from compiler.scenario.check import check_observed, check_rows
from compiler.scenario.document import Scenario, parse_scenario
from compiler.upper.expand import expand_rules, rule_actions
from compiler.yaml_lines import YamlNode, load_yaml, parse_yaml

__all__ = [
    "check_compiled",
    "compile_file",
    "compile_scenario",
    "compile_text",
    "expand_scenario",
    "load_scenario",
    "lower_scenario",
    "scenario_from_node",
]


def scenario_from_node(root: YamlNode, path: str) -> Scenario:
    """Parse a scenario document, with the actions its rules create (rules not expanded yet).

    Parameters
    ----------
    root : YamlNode
        The document (see :mod:`compiler.yaml_lines`).
    path : str
        The scenario file (relative ``ontology:`` paths of the rules start from its folder).

    Returns
    -------
    Scenario

    Examples
    --------
    >>> root = parse_yaml("name: n\\ndiscount: 1\\nvariables: {v: [a]}\\nrules: [[Idle0]]")
    >>> scenario = scenario_from_node(root, "<string>")
    >>> scenario.spaces.actions.names(), scenario.rules is not None
    (['idle'], True)
    """
    rules = root.get("rules")
    extra = rule_actions(rules, path) if rules is not None else []
    return parse_scenario(root, path, rule_actions=extra)


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read and parse a scenario file (rules not expanded, no matrices built).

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


def expand_scenario(scenario: Scenario) -> Scenario:
    """The scenario with its ``rules:`` expanded into ops placed before its own ops.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    Scenario
        With ``rules`` None; the same object when it has no rules left to expand.

    Examples
    --------
    >>> root = parse_yaml("name: n\\ndiscount: 1\\nvariables: {v: [a]}\\nrules: [[Idle0]]")
    >>> expanded = expand_scenario(scenario_from_node(root, "<string>"))
    >>> [op.origin["block"] for op in expanded.ops], expanded.rules
    (['Idle0'], None)
    """
    if scenario.rules is None:
        return scenario
    ops = expand_rules(scenario.rules, scenario.spaces, scenario.path)
    return dataclasses.replace(scenario, ops=(*ops, *scenario.ops), rules=None)


def lower_scenario(scenario: Scenario) -> Model:
    """Build the matrices of an expanded scenario's ops through the lower tier (unchecked).

    Parameters
    ----------
    scenario : Scenario
        Expanded (:func:`expand_scenario`): rules still unexpanded are refused.

    Returns
    -------
    Model
        With ``metadata["scenario"]`` set to the scenario's path.

    Raises
    ------
    ValueError
        For a scenario whose rules are not expanded yet.
    """
    if scenario.rules is not None:
        raise ValueError("expand the scenario's rules first (compiler.pipeline.expand_scenario)")
    spaces = scenario.spaces
    metadata = {"scenario": scenario.path}
    if scenario.description:
        metadata["description"] = scenario.description
    if scenario.specifications:  # parsed by their users (solver.ltl.specifications)
        metadata["specifications"] = scenario.specifications
    try:
        return compile_ops(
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
    except LimitError as exc:  # |S| x |A| over max_nonzeros, refused before any op: the file
        raise exc.located(exc.location or scenario.location) from None


def check_compiled(model: Model, scenario: Scenario) -> None:
    """Refuse rows of T or O that are not distributions and ``observed`` variables O hides.

    Each mistake is a :class:`~compiler.errors.ScenarioError` at the scenario line responsible:
    the first op that wrote the row (:func:`compiler.scenario.check.check_rows`, tolerance
    ``TOLERANCES.exact`` of :mod:`compiler.ir.check`), or the variable's definition
    (:func:`compiler.scenario.check.check_observed`).

    Parameters
    ----------
    model : Model
        Compiled from ``scenario`` by :func:`lower_scenario`.
    scenario : Scenario
        Expanded: its ops are the ones the model was compiled from.
    """
    check_rows(model, scenario.ops, scenario.location, atol=TOLERANCES.exact)
    check_observed(model, scenario.variable_locations, scenario.location)


def compile_scenario(scenario: Scenario, *, check: bool = True) -> Model:
    """Expand, lower and (unless ``check`` is False) check a parsed scenario.

    Parameters
    ----------
    scenario : Scenario
        As :func:`load_scenario` returns it (expanded or not).
    check : bool
        Run :func:`check_compiled` (``pomdpc explain`` turns it off to explain bad rows).

    Returns
    -------
    Model

    Examples
    --------
    >>> s = scenario_from_node(parse_yaml(
    ...     "name: n\\ndiscount: 0.5\\nvariables: {v: [a]}\\nactions: [go]\\n"
    ...     "ops: [{function: set, table: O, params: {value: 1}}]"), "<string>")
    >>> compile_scenario(s).T[0].toarray().tolist()
    [[1.0]]
    """
    expanded = expand_scenario(scenario)
    model = lower_scenario(expanded)
    if check:
        check_compiled(model, expanded)
    return model


def compile_file(path: str | os.PathLike[str]) -> Model:
    """Load, expand, lower and check a scenario file (the ``.yaml`` reader of :mod:`compiler.io`).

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
    """Compile scenario YAML given as text (for tests and notebooks); see :func:`compile_file`.

    Examples
    --------
    >>> compile_text("name: n\\ndiscount: 0.9\\nvariables: {v: [a]}\\nactions: [go]\\n"
    ...              "ops: [{function: set, table: O, params: {value: 1}}]").num_actions
    1
    """
    return compile_scenario(scenario_from_node(parse_yaml(text, filename), filename))
