"""The readable source of the knowledge base: block classes and instances in YAML.

The ontology is *authored* as YAML and *generated* as OWL (see :mod:`ontology.owl` and
``python -m ontology.build``): ``ontology/classes.yaml`` holds the class taxonomy, each class's
parameter declarations and the rule (op templates) it applies; ``building_blocks/*.yaml`` hold
the instances that carry the numbers. This module reads both into plain frozen records,
checking names, types and references with located :class:`~compiler.errors.OntologyError` s.

A class entry::

    Introduction:
      parent: Interaction
      comment: The robot greets a person who faces it.
      parameters:
        successProbability: {type: probability, doc: share of people who join the dialog}
      ops:                    # op templates, see compiler.upper.expand
        - {function: set, table: T, actions: $action, ...}

An instance entry::

    Introduction0:
      class: Introduction     # or `inherits: OtherInstance` (class taken from it)
      source: seed 002 IV.D user study
      parameters: {action: greet, successProbability: 0.8}

Examples
--------
>>> source = parse_classes("A: {comment: root}\\nB: {parent: A}\\n", "c.yaml")
>>> [c.name for c in source], source[1].parent
(['A', 'B'], 'A')
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from compiler.errors import Location, OntologyError, PomdpcError, did_you_mean
from compiler.yaml_lines import YamlNode, load_yaml, number_text_hint, parse_yaml

#: Parameter types: how a value is checked and how it is stored in OWL.
PARAMETER_TYPES: dict[str, str] = {
    "probability": "a number in [0, 1] (xsd:double)",
    "number": "a finite number (xsd:double)",
    "name": "a name: a state value, an action, a variable (xsd:string)",
    "names": "a list of names (xsd:string holding JSON)",
    "table": "a mapping, e.g. a confusion table (xsd:string holding JSON)",
}
#: Types stored as JSON text in OWL.
JSON_TYPES = frozenset({"names", "table"})
#: Names owlready2 entities already use: a parameter so named would shadow them.
RESERVED_NAMES = frozenset(
    {"name", "iri", "is_a", "label", "comment", "namespace", "storid", "equivalent_to"}
)

_CLASS_KEYS = ("parent", "comment", "parameters", "ops")
_INSTANCE_KEYS = ("class", "inherits", "comment", "source", "parameters")
_PARAMETER_KEYS = ("type", "default", "doc")


@dataclass(frozen=True)
class ParameterSpec:
    """A declared parameter of a block class.

    Parameters
    ----------
    name : str
    type : str
        One of :data:`PARAMETER_TYPES`.
    default : object, optional
        Used when no instance in the chain sets the parameter (``None`` = required).
    doc : str
        What it means and its unit.
    """

    name: str
    type: str
    default: Any = None
    doc: str = ""

    def to_json(self) -> dict[str, Any]:
        """JSON-ready form (stored on the OWL class)."""
        return {"type": self.type, "default": self.default, "doc": self.doc}


@dataclass(frozen=True)
class ClassSpec:
    """A building-block class: its parent, declared parameters and op templates."""

    name: str
    parent: str | None
    comment: str = ""
    parameters: tuple[ParameterSpec, ...] = ()
    ops: tuple[Mapping[str, Any], ...] = ()
    location: Location | None = field(default=None, compare=False)


@dataclass(frozen=True)
class InstanceSpec:
    """A block instance: its class or parent instance and the parameters it sets itself."""

    name: str
    cls: str | None
    inherits: str | None
    parameters: Mapping[str, Any]
    comment: str = ""
    source: str = ""
    location: Location | None = field(default=None, compare=False)
    parameter_locations: Mapping[str, Location] = field(default_factory=dict, compare=False)
    #: Where each parameter's value was written (errors about the value point there).
    value_locations: Mapping[str, Location] = field(default_factory=dict, compare=False)


def _text(node: YamlNode | None, what: str) -> str:
    if node is None or (node.is_scalar and node.value is None):
        return ""
    if not node.is_scalar:
        raise OntologyError(f"{what} must be text, not {node.describe()}", node.location)
    return node.text.strip()


def _located(exc: PomdpcError) -> OntologyError:
    """Re-raise a YAML-level error as an ontology error (same location and hint)."""
    return OntologyError(exc.message, exc.location, exc.hint)


def _check_keys(node: YamlNode, allowed: Sequence[str], what: str) -> None:
    try:
        node.check_keys(allowed, what)
    except PomdpcError as exc:
        raise _located(exc) from None


def _identifier(name: str, location: Location, what: str) -> str:
    if not name.isidentifier():
        raise OntologyError(
            f"{what} '{name}' is not a valid name",
            location,
            "use letters, digits and '_' only, starting with a letter",
        )
    return name


def parse_classes(text: str, filename: str = "<classes>") -> list[ClassSpec]:
    """Read the class taxonomy from YAML text (see the module docstring for the format).

    Parameters
    ----------
    text : str
        YAML: a mapping of class names to ``{parent, comment, parameters, ops}``.
    filename : str
        Used in error locations.

    Returns
    -------
    list of ClassSpec
        In file order.

    Examples
    --------
    >>> c = parse_classes("Drive: {parameters: {speed: {type: number, default: 1}}}")
    >>> c[0].parameters[0]
    ParameterSpec(name='speed', type='number', default=1.0, doc='')
    """
    return _classes_from_node(_parse(text, filename))


def read_classes(path: str | os.PathLike[str]) -> list[ClassSpec]:
    """Read the class taxonomy from a YAML file (see :func:`parse_classes`)."""
    return _classes_from_node(_load(path))


def _parse(text: str, filename: str) -> YamlNode:
    try:
        return parse_yaml(text, filename)
    except PomdpcError as exc:
        raise _located(exc) from None


def _load(path: str | os.PathLike[str]) -> YamlNode:
    try:
        return load_yaml(path)
    except PomdpcError as exc:
        raise _located(exc) from None


def _classes_from_node(root: YamlNode) -> list[ClassSpec]:
    if not root.is_mapping:
        raise OntologyError("the class file must map class names to classes", root.location)
    classes = []
    for name, key_location, node in root.entries():
        _identifier(name, key_location, "class")
        if node.is_scalar and node.value is None:
            node = YamlNode("mapping", {}, node.location)
        _check_keys(node, _CLASS_KEYS, f"class '{name}'")
        parent = node.get("parent")
        ops = node.get("ops")
        if ops is not None and not ops.is_sequence:
            raise OntologyError(f"'ops' of class '{name}' must be a list", ops.location)
        classes.append(
            ClassSpec(
                name=name,
                parent=None if parent is None else _text(parent, "parent") or None,
                comment=_text(node.get("comment"), "comment"),
                parameters=_parameters(node.get("parameters"), name),
                ops=tuple(op.to_python() for op in (ops.items() if ops else [])),
                location=key_location,
            )
        )
    return classes


def _parameters(node: YamlNode | None, owner: str) -> tuple[ParameterSpec, ...]:
    if node is None:
        return ()
    if not node.is_mapping:
        raise OntologyError(f"'parameters' of class '{owner}' must be a mapping", node.location)
    specs = []
    for name, key_location, spec in node.entries():
        _identifier(name, key_location, "parameter")
        if name in RESERVED_NAMES:
            raise OntologyError(
                f"parameter name '{name}' is reserved by OWL tools", key_location, "rename it"
            )
        _check_keys(spec, _PARAMETER_KEYS, f"parameter '{name}'")
        kind = _text(spec.get("type"), "type") or "number"
        if kind not in PARAMETER_TYPES:
            raise OntologyError(
                f"unknown parameter type '{kind}'",
                spec["type"].location,
                did_you_mean(kind, PARAMETER_TYPES),
            )
        default_node = spec.get("default")
        default = None
        if default_node is not None and default_node.to_python() is not None:
            default = check_value(kind, default_node.to_python(), name, default_node.location)
        specs.append(ParameterSpec(name, kind, default, _text(spec.get("doc"), "doc")))
    return tuple(specs)


def check_value(kind: str, value: Any, name: str, location: Location | None) -> Any:
    """Check ``value`` against parameter type ``kind`` and return it normalised.

    Parameters
    ----------
    kind : str
        A key of :data:`PARAMETER_TYPES`.
    value : object
        The value as read (YAML scalar, list or mapping).
    name : str
        The parameter's name, for messages.
    location : Location or None
        Where the value was written.

    Returns
    -------
    object
        ``float`` for numbers, ``str`` for names, ``list`` / ``dict`` for JSON types.

    Examples
    --------
    >>> check_value("probability", 1, "p", None)
    1.0
    """
    if kind in ("probability", "number"):
        if isinstance(value, bool) or not isinstance(value, int | float):
            hint = number_text_hint(value) if isinstance(value, str) else None
            raise OntologyError(
                f"parameter '{name}' must be a number, not {value!r}", location, hint
            )
        number = float(value)
        if not math.isfinite(number):
            raise OntologyError(f"parameter '{name}' must be finite, not {value!r}", location)
        if kind == "probability" and not 0.0 <= number <= 1.0:
            raise OntologyError(
                f"parameter '{name}' is a probability and must lie in [0, 1], not {number:g}",
                location,
            )
        return number
    if kind == "name":
        if isinstance(value, bool) or not isinstance(value, str | int | float):
            raise OntologyError(f"parameter '{name}' must be a name, not {value!r}", location)
        return str(value)
    if kind == "names":
        items = value if isinstance(value, list) else [value]
        if not all(isinstance(v, str | int | float) and not isinstance(v, bool) for v in items):
            raise OntologyError(f"parameter '{name}' must be a list of names", location)
        return [str(v) for v in items]
    if not isinstance(value, dict):
        raise OntologyError(f"parameter '{name}' must be a mapping, not {value!r}", location)
    json.dumps(value)  # tables are stored as JSON text in OWL
    return value


def parse_instances(text: str, filename: str = "<instances>") -> list[InstanceSpec]:
    """Read block instances from YAML text (see the module docstring for the format).

    Parameters
    ----------
    text : str
        YAML: a mapping of instance names to ``{class | inherits, source, parameters}``.
    filename : str
        Used in error locations.

    Returns
    -------
    list of InstanceSpec
        In file order; types are checked later against the class declarations.

    Examples
    --------
    >>> i = parse_instances("Greet0: {class: Introduction, parameters: {p: 0.8}}")
    >>> i[0].cls, dict(i[0].parameters)
    ('Introduction', {'p': 0.8})
    """
    return instances_from_node(_parse(text, filename))


def read_instances(path: str | os.PathLike[str]) -> list[InstanceSpec]:
    """Read block instances from a YAML file (see :func:`parse_instances`)."""
    return instances_from_node(_load(path))


def instances_from_node(root: YamlNode) -> list[InstanceSpec]:
    """Read instances from an already parsed, located YAML mapping (e.g. a scenario section).

    Parameters
    ----------
    root : YamlNode
        A mapping of instance names to instance entries.

    Returns
    -------
    list of InstanceSpec

    Examples
    --------
    >>> node = parse_yaml("X1: {inherits: X0}", "s.yaml")
    >>> instances_from_node(node)[0].inherits
    'X0'
    """
    if not root.is_mapping:
        raise OntologyError("instances must be a mapping of names to instances", root.location)
    instances = []
    for name, key_location, node in root.entries():
        _identifier(name, key_location, "instance")
        _check_keys(node, _INSTANCE_KEYS, f"instance '{name}'")
        cls = _text(node.get("class"), "class") or None
        inherits = _text(node.get("inherits"), "inherits") or None
        if cls is None and inherits is None:
            raise OntologyError(
                f"instance '{name}' needs a 'class' or an 'inherits' key",
                key_location,
                "say which class it belongs to, or which instance it refines",
            )
        params_node = node.get("parameters")
        parameters: dict[str, Any] = {}
        locations: dict[str, Location] = {}
        value_locations: dict[str, Location] = {}
        if params_node is not None:
            if not params_node.is_mapping:
                raise OntologyError(
                    f"'parameters' of instance '{name}' must be a mapping", params_node.location
                )
            for key, key_loc, value in params_node.entries():
                parameters[key] = _scalar_text(value)
                locations[key] = key_loc
                value_locations[key] = value.location
        instances.append(
            InstanceSpec(
                name=name,
                cls=cls,
                inherits=inherits,
                parameters=parameters,
                comment=_text(node.get("comment"), "comment"),
                source=_text(node.get("source"), "source"),
                location=key_location,
                parameter_locations=locations,
                value_locations=value_locations,
            )
        )
    return instances


def _scalar_text(node: YamlNode) -> Any:
    """Plain data, but names keep the text the user typed (``on`` stays ``"on"``)."""
    if node.is_scalar and isinstance(node.value, bool):
        return node.text
    return node.to_python()


def unique_names(items: Iterable[ClassSpec | InstanceSpec], what: str) -> None:
    """Refuse two classes (or two instances) with one name, naming both places."""
    seen: dict[str, ClassSpec | InstanceSpec] = {}
    for item in items:
        if item.name in seen:
            first = seen[item.name].location
            raise OntologyError(
                f"{what} '{item.name}' is defined twice (first at {first})", item.location
            )
        seen[item.name] = item
