"""Scenario sections that define spaces: variables, actions, observations, initial belief.

:class:`ScenarioSpaces` holds the three spaces that ops, rewards, labels and rules select from.

Each function reads one located YAML section (:class:`~compiler.yaml_lines.YamlNode`) and
returns IR objects, raising :class:`~compiler.errors.ScenarioError` at the offending node for
empty spaces, duplicate or malformed names, unknown values and beliefs that are not
distributions. The schema is documented in ``docs/scenario-format.md``.

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> node = parse_yaml("door: [open, closed]\\nbattery: {values: [low, high], observed: true}")
>>> space = parse_variables(node, "variables")
>>> space.names()
['open|low', 'open|high', 'closed|low', 'closed|high']
>>> parse_initial(parse_yaml("door: open\\nbattery: {low: 0.25, high: 0.75}"), space).tolist()
[0.25, 0.75, 0.0, 0.0]
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from compiler.errors import Location, ScenarioError, did_you_mean
from compiler.ir.check import TOLERANCES, off_one
from compiler.ir.limits import LimitError
from compiler.ir.space import SEPARATOR, WILDCARD, FactoredSpace, PatternError, Variable
from compiler.yaml_lines import YamlNode

#: Characters a name may not contain, because patterns give them a meaning.
RESERVED_CHARACTERS = (SEPARATOR, ",", WILDCARD)
VARIABLE_KEYS = ("name", "values", "observed", "description")
VARIABLE_ENTRY_KEYS = ("values", "observed", "description")


@dataclass(frozen=True)
class ScenarioSpaces:
    """The spaces a scenario defines, which its ops and the upper tier's rules select from.

    Parameters
    ----------
    states, actions, observations : FactoredSpace

    Examples
    --------
    >>> S = FactoredSpace.flat(["l", "r"])
    >>> ScenarioSpaces(S, FactoredSpace.flat(["go"], "action"), S).actions.names()
    ['go']
    """

    states: FactoredSpace
    actions: FactoredSpace
    observations: FactoredSpace


def parse_name(node: YamlNode, what: str, context: str = "") -> str:
    """A name without pattern characters (``|``, ``,``, ``*``); ``context`` ends messages."""
    name = node.as_name(what + context)
    for character in RESERVED_CHARACTERS:
        if character in name:
            raise node.error(
                f"{what} '{name}'{context} contains '{character}'",
                f"'{character}' is reserved for patterns: choose another name",
            )
    return name


def parse_names(node: YamlNode, what: str, context: str = "") -> list[str]:
    """A non-empty sequence of distinct names; duplicates are refused at their second use."""
    node.expect("sequence", f"the list of {what}s{context}")
    if not node.value:
        raise node.error(f"the list of {what}s{context} is empty", f"name at least one {what}")
    names: dict[str, Location] = {}
    for item in node.items():
        name = parse_name(item, what, context)
        if name in names:
            first = names[name].line
            raise item.error(f"duplicate {what} '{name}'{context} (first written at line {first})")
        names[name] = item.location
    return list(names)


def _variable(name: str, spec: YamlNode, what: str, keys: tuple[str, ...]) -> Variable:
    if spec.is_sequence:
        values, observed = spec, False
    else:
        spec.check_keys(keys, f"{what} '{name}'", required=("values",))
        values = spec["values"]
        observed = spec["observed"].as_bool("observed") if "observed" in spec else False
    if values.is_sequence and not values.value:
        raise values.error(f"{what} '{name}' has no values", "list at least one value")
    return Variable(name, tuple(parse_names(values, "value", f" of {what} '{name}'")), observed)


def parse_variables(node: YamlNode, what: str) -> FactoredSpace:
    """A factored space from a variables section.

    Parameters
    ----------
    node : YamlNode
        Either a mapping ``{name: [values]}`` / ``{name: {values: [...], observed: true}}`` or a
        sequence of ``{name: ..., values: [...], observed: ...}`` entries.
    what : str
        ``"variable"`` or ``"observation variable"``, for messages.

    Returns
    -------
    FactoredSpace

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> parse_variables(parse_yaml("- {name: tiger, values: [left, right]}"), "variable")
    FactoredSpace(tiger[2]; size=2)
    """
    entries: list[tuple[str, Location, YamlNode]] = []
    keys = VARIABLE_ENTRY_KEYS
    if node.is_mapping:
        entries = [(parse_name(_key_node(node, k), what), loc, v) for k, loc, v in node.entries()]
    elif node.is_sequence:
        keys = VARIABLE_KEYS
        for item in node.items():
            item.check_keys(keys, what, required=("name", "values"))
            entries.append((parse_name(item["name"], f"{what} name"), item.location, item))
    else:
        raise node.error(f"the {what}s must be a list or a mapping, not {node.describe()}")
    if not entries:
        raise node.error(f"no {what}s are defined", f"define at least one {what}")
    seen: dict[str, Location] = {}
    variables = []
    for name, location, spec in entries:
        if name in seen:
            raise ScenarioError(
                f"duplicate {what} '{name}' (first written at line {seen[name].line})", location
            )
        seen[name] = location
        variables.append(_variable(name, spec, what, keys))
    kind = "observation" if what.startswith("observation") else "state"
    try:
        return FactoredSpace(variables, kind)
    except LimitError as exc:  # too many elements: refused before anything is allocated
        raise exc.located(node.location) from None


def variable_locations(node: YamlNode) -> dict[str, Location]:
    """Where each variable of a (checked) variables section was defined.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> {k: str(v) for k, v in variable_locations(parse_yaml("a: [x]\\nb: [y]", "f")).items()}
    {'a': 'f:1:1', 'b': 'f:2:1'}
    """
    if node.is_mapping:
        return dict(node.key_locations)
    return {item["name"].text.strip(): item.location for item in node.items()}


def _key_node(mapping: YamlNode, key: str) -> YamlNode:
    """A scalar node standing for a mapping key (so keys get the same name checks)."""
    return YamlNode("scalar", key, mapping.key_locations[key], key)


def parse_actions(node: YamlNode) -> FactoredSpace:
    """The action space: a sequence of distinct action names (one flat ``action`` variable).

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> parse_actions(parse_yaml("[listen, open-left]")).names()
    ['listen', 'open-left']
    """
    return FactoredSpace.flat(parse_names(node, "action"), "action")


def mirror_observations(states: FactoredSpace) -> FactoredSpace:
    """One observation variable per state variable, with the same name and values (seed 002).

    Examples
    --------
    >>> s = FactoredSpace([Variable("door", ("open", "shut"), observed=True)])
    >>> mirror_observations(s).variables[0]
    Variable(name='door', values=('open', 'shut'), observed=False)
    """
    return FactoredSpace(Variable(v.name, v.values) for v in states.variables)


def parse_observations(node: YamlNode | None, states: FactoredSpace) -> FactoredSpace:
    """The observation space: names (flat), variables (factored), or mirrored states if absent.

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> s = FactoredSpace.flat(["l", "r"])
    >>> parse_observations(parse_yaml("[hear-l, hear-r]"), s).names()
    ['hear-l', 'hear-r']
    """
    if node is None:
        return mirror_observations(states)
    if node.is_sequence and node.value and all(item.is_scalar for item in node.items()):
        return FactoredSpace.flat(parse_names(node, "observation"), "observation")
    if node.is_sequence and not node.value:
        raise node.error("the list of observations is empty", "name at least one observation")
    return parse_variables(node, "observation variable")


def _marginal(variable: Variable, node: YamlNode) -> np.ndarray:
    """One variable's initial distribution from a value pattern or ``{value: probability}``."""
    what = f"initial belief of '{variable.name}'"
    out = np.zeros(variable.size)
    if node.is_mapping:
        for value, location, prob in node.entries():
            try:
                index = variable.index(value)
            except PatternError as exc:
                raise ScenarioError(f"{exc.message} in the {what}", location, exc.hint) from None
            out[index] = prob.as_number(f"probability of '{value}'", 0.0, 1.0)
        total = float(out.sum())
        if off_one(total, TOLERANCES.exact):  # written by the user in pomdpc's own format
            raise node.error(f"{what} sums to {total:.12g}, not 1", "make the probabilities add up")
        return out
    allowed = [
        value.strip()
        for item in node.items()
        for value in item.as_name(f"value of '{variable.name}'").split(",")
    ]
    if allowed == ["uniform"]:
        allowed = [WILDCARD]
    try:
        chosen = np.unique(np.concatenate([variable.select(v) for v in allowed]))
    except PatternError as exc:
        raise node.error(f"{exc.message} in the {what}", exc.hint) from None
    out[chosen] = 1.0 / chosen.size
    return out


def parse_initial(node: YamlNode | None, states: FactoredSpace) -> np.ndarray:
    """The initial belief ``b0`` as a dense vector over states.

    Parameters
    ----------
    node : YamlNode or None
        ``uniform`` (also the default when absent); a state pattern such as ``"Hall|*"``
        (uniform over the states it selects); or a mapping ``{variable: marginal}`` where a
        marginal is ``uniform``, a value, a list of values (uniform over them) or
        ``{value: probability}``. Variables left out are uniform; the belief is the product of
        the marginals.
    states : FactoredSpace

    Returns
    -------
    numpy.ndarray of shape (|S|,)

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> s = FactoredSpace([Variable("a", ("x", "y")), Variable("b", ("u", "v"))])
    >>> parse_initial(parse_yaml("x|*"), s).tolist()
    [0.5, 0.5, 0.0, 0.0]
    """
    if node is None or (node.is_scalar and node.text == "uniform"):
        return np.full(states.size, 1.0 / states.size)
    if node.is_scalar:
        try:
            chosen = states.select(node.as_name("initial state pattern"))
        except PatternError as exc:
            raise node.error(f"{exc.message} in the initial belief", exc.hint) from None
        belief = np.zeros(states.size)
        belief[chosen] = 1.0 / chosen.size
        return belief
    node.expect("mapping", "the initial belief")
    names = [v.name for v in states.variables]
    marginals = {}
    for name, location, spec in node.entries():
        if name not in names:
            raise ScenarioError(
                f"unknown variable '{name}' in the initial belief",
                location,
                did_you_mean(name, names),
            )
        marginals[name] = _marginal(states.variable(name), spec)
    factors = [marginals.get(v.name, np.full(v.size, 1.0 / v.size)) for v in states.variables]
    return functools.reduce(np.multiply.outer, factors).ravel()
