"""Scenario sections that become lower-tier ops: ``ops:``, ``rewards:``, ``labels:``.

Each ``ops:`` entry maps one to one onto :class:`compiler.lower.build.Op` (``function``, ``table``,
``actions``, ``rows``, ``cols``, ``params``); its ``source`` is the entry's ``FILE:LINE:COL``.
Patterns are checked against the spaces here, at the line that wrote them, so a misspelt
value is reported with a did-you-mean hint before any matrix is built. A ``rewards:`` entry is
shorthand for an ``add`` op on ``R`` (rewards superimpose, seed 002 IV.E). The ``rules:`` section
is left to the upper tier (:mod:`compiler.upper.expand`, called by :mod:`compiler.pipeline`).

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["left", "right"])
>>> parse_pattern(parse_yaml("lefft"), S, "rows")
Traceback (most recent call last):
...
compiler.errors.ScenarioError: <string>:1:1: error: unknown value 'lefft' for variable 'state' in rows (did you mean 'left'?)
"""  # noqa: E501

from __future__ import annotations

import math
from typing import Any

import numpy as np

from compiler.errors import ScenarioError, did_you_mean
from compiler.ir.space import SEPARATOR, WILDCARD, FactoredSpace, Pattern, PatternError
from compiler.lower.build import FUNCTIONS, Op
from compiler.scenario.spaces import ScenarioSpaces
from compiler.yaml_lines import YamlNode

TABLES = ("T", "O", "R")
OP_KEYS = ("function", "table", "actions", "rows", "cols", "params")
REWARD_KEYS = ("actions", "states", "value")
#: Parameters that hold probabilities of T or O under ``set`` (checked to lie in [0, 1]);
#: ``values`` may be a nested list of them.
PROBABILITY_PARAMS = ("value", "values", "probability")
#: ``params`` key of an effect relative to the from-state (see compiler.lower.build).
EFFECT_PARAM = "effect"


def _pattern_error(node: YamlNode, exc: PatternError, what: str) -> ScenarioError:
    return node.error(f"{exc.message} in {what}", exc.hint or None)


def _value_pattern(node: YamlNode, what: str) -> str | list[str]:
    if node.is_sequence:
        return [item.as_name(what) for item in node.items()]
    return node.as_name(what)


def parse_pattern(node: YamlNode, space: FactoredSpace, what: str) -> Pattern:
    """A pattern over ``space``, checked name by name at the node that wrote it.

    Parameters
    ----------
    node : YamlNode
        ``"*"``, ``"A|*|C"`` (``a,b`` inside a part means either), a mapping
        ``{variable: value or [values]}``, or a list of such patterns (their union).
    space : FactoredSpace
    what : str
        Which field, for messages (``"rows"``, ``"actions"``).

    Returns
    -------
    Pattern
        A string or mapping pattern as written, or for a list the sorted flat indices.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> from compiler.ir.space import Variable
    >>> S = FactoredSpace([Variable("a", ("x", "y")), Variable("b", ("u", "v"))])
    >>> parse_pattern(parse_yaml("{b: v}"), S, "rows")
    {'b': 'v'}
    >>> parse_pattern(parse_yaml("[x|u, y|v]"), S, "rows")
    [0, 3]
    """
    if node.is_sequence:
        if not node.value:
            raise node.error(f"{what} is an empty list", "use '*' for every element")
        chosen = [space.select(parse_pattern(item, space, what)) for item in node.items()]
        return np.unique(np.concatenate(chosen)).tolist()
    if node.is_mapping:
        pattern: dict[str, str | list[str]] = {}
        for name, location, value in node.entries():
            try:
                variable = space.variable(name)
            except PatternError as exc:
                raise ScenarioError(f"{exc.message} in {what}", location, exc.hint) from None
            value_pattern = _value_pattern(value, f"value of '{name}'")
            try:
                variable.select(_alternatives(value_pattern))
            except PatternError as exc:
                raise _pattern_error(value, exc, what) from None
            pattern[name] = value_pattern
        return pattern
    text = node.as_name(what)
    if text != WILDCARD:
        try:
            space.select(text)
        except PatternError as exc:
            location = node.location_of(_bad_part_offset(space, text))
            raise ScenarioError(f"{exc.message} in {what}", location, exc.hint or None) from None
    return text


def _bad_part_offset(space: FactoredSpace, text: str) -> int:
    """Offset in ``text`` of the first value a ``"A|*|C"`` pattern gets wrong (0 if none)."""
    parts = [text] if space.is_flat else text.split(SEPARATOR)
    if len(parts) != len(space.variables):
        return 0
    offset = 0
    for variable, part in zip(space.variables, parts, strict=True):
        inner = 0
        for alternative in part.split(",") if part != WILDCARD else []:
            stripped = alternative.strip()
            try:
                variable.index(stripped)
            except PatternError:
                return offset + inner + alternative.index(stripped)
            inner += len(alternative) + 1
        offset += len(part) + 1
    return 0


def _alternatives(value_pattern: str | list[str]) -> str | list[str]:
    if isinstance(value_pattern, str) and value_pattern != WILDCARD and "," in value_pattern:
        return [v.strip() for v in value_pattern.split(",")]
    return value_pattern


def _check_numbers(node: YamlNode, what: str) -> None:
    """Every number under ``node`` must be finite (NaN and infinities are refused)."""
    if node.is_mapping:
        for key, _, child in node.entries():
            _check_numbers(child, f"{what}.{key}")
    elif node.is_sequence:
        for i, child in enumerate(node.items()):
            _check_numbers(child, f"{what}[{i}]")
    elif isinstance(node.value, float) and not math.isfinite(node.value):
        raise node.error(f"{what} is {'NaN' if math.isnan(node.value) else 'infinite'}")


def _check_probabilities(node: YamlNode, key: str) -> None:
    """Every number of a (nested list) probability parameter must lie in [0, 1]."""
    if node.is_sequence:
        for child in node.items():
            _check_probabilities(child, key)
    elif (
        node.is_scalar and isinstance(node.value, int | float) and not isinstance(node.value, bool)
    ):
        node.as_number(f"probability '{key}'", 0.0, 1.0)


def _check_effect(node: YamlNode, space: FactoredSpace, what: str) -> None:
    """An effect ``{variable: value | {shift: k}}`` must name variables of ``space``."""
    node.expect("mapping", what)
    for name, location, target in node.entries():
        try:
            variable = space.variable(name)
        except PatternError as exc:
            raise ScenarioError(f"{exc.message} in {what}", location, exc.hint) from None
        if target.is_mapping:
            continue  # {shift: k}: checked by the lower tier, which defines the forms
        try:
            variable.index(target.as_name(f"value of '{name}'"))
        except PatternError as exc:
            raise _pattern_error(target, exc, what) from None


def parse_params(
    node: YamlNode | None, function: str, table: str, spaces: ScenarioSpaces
) -> dict[str, Any]:
    """An op's ``params`` as plain data, after the checks that need no lower-tier knowledge.

    Numbers must be finite; ``value`` / ``probability`` of a ``set`` on T or O must lie in
    [0, 1]; an ``effect`` must name variables of the column space (states for T,
    observations for O) and their values.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> S = FactoredSpace.flat(["l", "r"])
    >>> parse_params(parse_yaml("{value: 0.5}"), "set", "T", ScenarioSpaces(S, S, S))
    {'value': 0.5}
    """
    if node is None:
        return {}
    node.expect("mapping", "params")
    _check_numbers(node, "params")
    for key, _, child in node.entries():
        if table in ("T", "O") and function == "set" and key in PROBABILITY_PARAMS:
            _check_probabilities(child, key)
        if key == EFFECT_PARAM:
            space = spaces.observations if table == "O" else spaces.states
            _check_effect(child, space, f"params.{key}")
    return node.to_python()


def _field_space(field: str, table: str, spaces: ScenarioSpaces) -> FactoredSpace | None:
    """The space an op field selects from (None: R has no columns)."""
    if field == "actions":
        return spaces.actions
    if field == "rows":
        return spaces.states
    return {"T": spaces.states, "O": spaces.observations}.get(table)


def _optional_pattern(node: YamlNode, key: str, space: FactoredSpace) -> Pattern:
    """The pattern under ``key``, or ``"*"`` when the key is left out."""
    return parse_pattern(node[key], space, key) if key in node else WILDCARD


def parse_op(node: YamlNode, spaces: ScenarioSpaces) -> Op:
    """One ``ops:`` entry as an :class:`~compiler.lower.build.Op` located at the entry.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> S = FactoredSpace.flat(["l", "r"])
    >>> A = FactoredSpace.flat(["listen"], "action")
    >>> op = parse_op(parse_yaml("{function: set, table: R, rows: l, params: {value: 1}}"),
    ...               ScenarioSpaces(S, A, S))
    >>> op.function, op.table, op.actions, op.rows, op.params
    ('set', 'R', '*', 'l', {'value': 1})
    """
    node.check_keys(OP_KEYS, "an op", required=("function", "table"))
    function = node["function"].as_name("function")
    if function not in FUNCTIONS:
        raise node["function"].error(
            f"unknown lower-tier function '{function}'", did_you_mean(function, FUNCTIONS)
        )
    spec = FUNCTIONS[function]
    table = node["table"].as_name("table")
    if table not in TABLES:
        raise node["table"].error(f"unknown table '{table}'", did_you_mean(table, TABLES))
    if table not in spec.tables:
        raise node["table"].error(
            f"'{function}' does not apply to {table}",
            "it applies to " + " and ".join(spec.tables),
        )
    fields: dict[str, Pattern] = {}
    for field in ("actions", "rows", "cols"):
        space = _field_space(field, table, spaces)
        if space is None:
            if field in node and node[field].text != WILDCARD:
                raise node[field].error("R has no columns", "leave 'cols' out for R")
            fields[field] = WILDCARD
        else:
            fields[field] = _optional_pattern(node, field, space)
    params_node = node.get("params")
    if params_node is not None:
        params_node.check_keys(sorted(spec.params), f"the params of '{function}'")
    params = parse_params(params_node, function, table, spaces)
    return Op(
        function=function,
        table=table,
        actions=fields["actions"],
        rows=fields["rows"],
        cols=fields["cols"],
        params=params,
        source=node.location,
        origin={},
    )


def parse_ops(node: YamlNode | None, spaces: ScenarioSpaces) -> list[Op]:
    """Every ``ops:`` entry, in file order."""
    if node is None:
        return []
    return [parse_op(item, spaces) for item in node.expect("sequence", "ops").items()]


def parse_rewards(node: YamlNode | None, spaces: ScenarioSpaces) -> list[Op]:
    """``rewards:`` entries ``{actions, states, value}`` as ``add`` ops on R, in file order.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["go"], "action")
    >>> [op.params for op in parse_rewards(parse_yaml("[{value: -1}]"), ScenarioSpaces(S, A, S))]
    [{'value': -1.0}]
    """
    if node is None:
        return []
    ops = []
    for item in node.expect("sequence", "rewards").items():
        item.check_keys(REWARD_KEYS, "a reward", required=("value",))
        actions = _optional_pattern(item, "actions", spaces.actions)
        states = _optional_pattern(item, "states", spaces.states)
        value = item["value"].as_number("reward value")
        ops.append(Op("add", "R", actions, states, WILDCARD, {"value": value}, item.location, {}))
    return ops


def parse_labels(node: YamlNode | None, states: FactoredSpace) -> dict[str, Pattern]:
    """``labels:`` ``{proposition: state pattern}`` (atomic propositions for LTL and goals).

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> parse_labels(parse_yaml("left: l"), FactoredSpace.flat(["l", "r"]))
    {'left': 'l'}
    """
    if node is None:
        return {}
    node.expect("mapping", "labels")
    labels: dict[str, Pattern] = {}
    for name, location, pattern in node.entries():
        if not name.isidentifier():
            raise ScenarioError(
                f"label '{name}' is not an identifier",
                location,
                "use letters, digits and '_' so LTL formulas can name it",
            )
        labels[name] = parse_pattern(pattern, states, f"label '{name}'")
    return labels
