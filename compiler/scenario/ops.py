"""Scenario sections that become lower-tier ops: ``ops:``, ``rewards:``, ``labels:``.

Each ``ops:`` entry maps one to one onto :class:`compiler.lower.build.Op` (``function``, ``table``,
``actions``, ``rows``, ``cols``, ``params``); its ``source`` is the entry's ``FILE:LINE:COL``.
Patterns are checked against the spaces here, at the line that wrote them, so a misspelt
value is reported with a did-you-mean hint before any matrix is built. A ``rewards:`` entry is
shorthand for an ``add`` op on ``R`` (rewards superimpose, seed 002 IV.E); its optional
``category`` (what the reward is for: ``delivery``) becomes the op's ``params.category``, so the
compiled model keeps R per category. The ``rules:`` section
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

import dataclasses
from typing import Any

import numpy as np

from compiler.errors import ScenarioError
from compiler.ir.space import SEPARATOR, WILDCARD, FactoredSpace, Pattern, PatternError
from compiler.lower.op import CATEGORY_PARAM, PROBABILITY_PARAMS, Op, OpError, check_op
from compiler.scenario.spaces import ScenarioSpaces
from compiler.yaml_lines import YamlNode, reads_as_number

OP_KEYS = ("function", "table", "actions", "rows", "cols", "params")
REWARD_KEYS = ("actions", "states", "value", "category")
#: Op parameters that hold a number or a (nested) list of numbers, and the inclusive range a
#: typed-in one must lie in (``"positive"``: greater than 0). A ``set`` on T or O further keeps
#: its :data:`~compiler.lower.op.PROBABILITY_PARAMS` in [0, 1].
NUMBER_PARAMS: dict[str, tuple[float | None, float | None] | str] = {
    "value": (None, None),
    "values": (None, None),
    "probability": (0.0, 1.0),
    "factor": (None, None),
    "weight": (0.0, 1.0),
    "shift": (None, None),
    "sigma": "positive",
    "cutoff": "positive",
}
#: Op parameters that mix names and numbers (``identity``, ``[[9, 1], [1, 9]]``): text there
#: that reads as a number is a number written wrong.
MIXED_PARAMS = ("factors", "metrics")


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


def _located(node: YamlNode, error: OpError) -> ScenarioError:
    """``error`` of the op written at ``node``, located at the YAML node its path leads to.

    The path is followed as deep as the YAML goes; a mistake in a key itself (an unknown
    parameter or variable name) is located at the key.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> node = parse_yaml("{function: set, table: R, params: {valeu: 1}}")
    >>> str(_located(node, OpError("unknown parameter", None, ("params", "valeu"), True)))
    '<string>:1:36: error: unknown parameter'
    """
    target = node
    for depth, step in enumerate(error.path):
        if isinstance(step, str) and step in target:
            if error.at_key and depth == len(error.path) - 1:
                return ScenarioError(error.message, target.key_locations[step], error.hint)
            target = target[step]
        elif isinstance(step, int) and target.is_sequence and 0 <= step < len(target.value):
            target = target.value[step]
        else:
            break
    return target.error(error.message, error.hint)


def check_param_numbers(function: str, table: str, params: YamlNode) -> None:
    """Apply the one number rule (:meth:`YamlNode.as_number`) to an op's number parameters.

    Each number is checked at its own token: written as a number (``"0.5"`` is refused with
    the hint to drop the quotes), finite, and in the parameter's range (:data:`NUMBER_PARAMS`;
    probabilities of a ``set`` on T or O in [0, 1]). Unknown parameters are left to
    :func:`~compiler.lower.op.check_op`.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> check_param_numbers("add", "R", parse_yaml('{value: "0.5"}'))
    Traceback (most recent call last):
    ...
    compiler.errors.ScenarioError: <string>:1:9: error: parameter 'value' must be a number, not the text '0.5' (drop the quotes: write 0.5)
    """  # noqa: E501
    if not params.is_mapping:
        return  # check_op says what params must be
    probabilities = function == "set" and table in ("T", "O")
    for name, _, value in params.entries():
        what = f"parameter '{name}'"
        if name in MIXED_PARAMS:
            value.check_number_text(what)
        if name not in NUMBER_PARAMS:
            continue
        bounds = NUMBER_PARAMS[name]
        if probabilities and name in PROBABILITY_PARAMS:
            value.check_numbers(f"probability '{name}'", 0.0, 1.0)
        elif bounds == "positive":
            value.as_number(what, positive=True)
        else:
            value.check_numbers(what, *bounds)


def _params_python(params: YamlNode) -> Any:
    """``params`` as plain data, a plain ``1e-3`` under a number parameter as the number.

    YAML 1.1 reads ``1e-3`` (no dot) as text; :meth:`YamlNode.as_number` takes it as the number
    it reads as, so the op must receive that number too.
    """
    if not params.is_mapping:
        return params.to_python()
    return {
        name: _numbers_python(value)
        if name in NUMBER_PARAMS or name in MIXED_PARAMS
        else value.to_python()
        for name, value in params.value.items()
    }


def _numbers_python(node: YamlNode) -> Any:
    if node.is_mapping:
        return {key: _numbers_python(child) for key, child in node.value.items()}
    if node.is_sequence:
        return [_numbers_python(child) for child in node.value]
    if isinstance(node.value, str) and node.style is None and reads_as_number(node.text):
        return float(node.text)
    return node.value


def _optional_pattern(node: YamlNode, key: str, space: FactoredSpace) -> Pattern:
    """The pattern under ``key``, or ``"*"`` when the key is left out."""
    return parse_pattern(node[key], space, key) if key in node else WILDCARD


def parse_op(node: YamlNode, spaces: ScenarioSpaces) -> Op:
    """One ``ops:`` entry as an :class:`~compiler.lower.op.Op` located at the entry.

    The op is checked by :func:`compiler.lower.op.check_op` (with ``typed=True``: a ``set`` on
    T or O writes probabilities) and each mistake is reported at the YAML node that wrote it;
    its patterns are then checked name by name (:func:`parse_pattern`).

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
    params = node.get("params")
    if params is not None:
        check_param_numbers(node["function"].text, node["table"].text, params)
    written = Op(
        function=node["function"].as_name("function"),
        table=node["table"].as_name("table"),
        cols=node["cols"].to_python() if "cols" in node else WILDCARD,
        params={} if params is None else _params_python(params),
        source=node.location,
        origin={},
    )
    try:  # the lower tier's one check of an op, its mistakes located in the YAML
        check_op(written, spaces.states, spaces.observations, typed=True)
    except OpError as exc:
        raise _located(node, exc) from None
    columns = {"T": spaces.states, "O": spaces.observations}.get(written.table)
    return dataclasses.replace(
        written,
        actions=_optional_pattern(node, "actions", spaces.actions),
        rows=_optional_pattern(node, "rows", spaces.states),
        cols=WILDCARD if columns is None else _optional_pattern(node, "cols", columns),
    )


def parse_ops(node: YamlNode | None, spaces: ScenarioSpaces) -> list[Op]:
    """Every ``ops:`` entry, in file order."""
    if node is None:
        return []
    return [parse_op(item, spaces) for item in node.expect("sequence", "ops").items()]


def parse_rewards(node: YamlNode | None, spaces: ScenarioSpaces) -> list[Op]:
    """``rewards:`` entries ``{actions, states, value, category}`` as ``add`` ops on R, in order.

    ``category`` (optional) names what the reward is for; the compiled model keeps R per
    category (``Model.reward_parts``), the entries without one under ``other``.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["go"], "action")
    >>> text = "[{value: -1}, {states: r, value: 5, category: goal}]"
    >>> [op.params for op in parse_rewards(parse_yaml(text), ScenarioSpaces(S, A, S))]
    [{'value': -1.0}, {'value': 5.0, 'category': 'goal'}]
    """
    if node is None:
        return []
    ops = []
    for item in node.expect("sequence", "rewards").items():
        item.check_keys(REWARD_KEYS, "a reward", required=("value",))
        actions = _optional_pattern(item, "actions", spaces.actions)
        states = _optional_pattern(item, "states", spaces.states)
        params: dict[str, Any] = {"value": item["value"].as_number("reward value")}
        if "category" in item:
            params[CATEGORY_PARAM] = item["category"].as_name("reward category")
        op = Op("add", "R", actions, states, WILDCARD, params, item.location, {})
        try:  # the one check of an op (a category must be a name)
            check_op(op, spaces.states, spaces.observations, typed=True)
        except OpError as exc:
            raise _located(item, exc) from None
        ops.append(op)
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


def parse_specifications(node: YamlNode | None) -> dict[str, dict[str, object]]:
    """``specifications:`` ``{name: LTL formula as text}``, kept unparsed with their places.

    The formulas are parsed where they are used (``solver.ltl.specifications``, the
    synthesis), so this tier never imports the solver; what it keeps is each text and where
    its first character stands in the file, so their errors point at the YAML line and column.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> parse_specifications(parse_yaml('reach: "F goal & G !crash"', "s.yaml"))
    {'reach': {'text': 'F goal & G !crash', 'file': 's.yaml', 'line': 1, 'column': 9}}
    """
    if node is None:
        return {}
    node.expect("mapping", "specifications")
    specifications: dict[str, dict[str, object]] = {}
    for name, _, formula in node.entries():
        if formula.kind != "scalar" or not isinstance(formula.value, str):
            raise formula.error(
                f"specification '{name}' must be an LTL formula as text, not {formula.describe()}",
                'quote it: reach: "F goal & G !crash"',
            )
        if not formula.text.strip():
            raise formula.error(f"specification '{name}' is empty", 'e.g. reach: "F goal"')
        start = formula.location_of(0)
        specifications[name] = {
            "text": formula.text,
            "file": start.file,
            "line": start.line,
            "column": start.column,
        }
    return specifications
