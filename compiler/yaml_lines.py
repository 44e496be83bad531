"""Line-aware YAML: a tree of :class:`YamlNode` that remembers where every value was written.

The scenario loader needs ``FILE:LINE:COL`` for every mistake, so it never sees plain Python
data: :func:`load_yaml` composes the document with PyYAML's *safe* composer (no object is ever
constructed from a tag) and wraps each mapping, sequence and scalar in a :class:`YamlNode`
holding its :class:`~compiler.errors.Location`. Scalars keep both their resolved value
(``0.5`` -> float, ``true`` -> bool) and their raw text, because names must stay what the user
typed: a variable value written ``on`` or ``1`` is the name ``"on"`` / ``"1"``, not a bool or int
(the YAML 1.1 "Norway problem").

Refused with a located :class:`~compiler.errors.ScenarioError`: YAML syntax errors, duplicate
mapping keys, non-scalar keys, merge keys (``<<``), and any tag other than the core ones
(``!!python/object``, ``!custom``, ...).

Examples
--------
>>> root = parse_yaml("name: tiger\\ndiscount: 0.95\\nvalues: [on, off]\\n", "s.yaml")
>>> root["discount"].value, str(root["discount"].location)
(0.95, 's.yaml:2:11')
>>> [v.text for v in root["values"].items()]
['on', 'off']
>>> parse_yaml("a: 1\\na: 2\\n", "s.yaml")
Traceback (most recent call last):
...
compiler.errors.ScenarioError: s.yaml:2:1: error: duplicate key 'a' (first written at line 1)
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

import yaml

from compiler.errors import Location, ScenarioError, did_you_mean

#: The pure-Python safe loader, not libyaml's: its error messages are the same everywhere.
_SafeLoader = yaml.SafeLoader

_CORE = "tag:yaml.org,2002:"
#: Scalar tags whose value is built by the safe constructor; everything else is refused.
_SCALAR_TAGS = {f"{_CORE}{t}" for t in ("str", "int", "float", "bool", "null")}
#: Tags read as their raw text (a date is just a name here).
_TEXT_TAGS = {f"{_CORE}timestamp", f"{_CORE}binary"}
_MAPPING_TAGS = {f"{_CORE}map", f"{_CORE}omap"}
_SEQUENCE_TAGS = {f"{_CORE}seq"}


@dataclass(frozen=True, eq=False)
class YamlNode:
    """One YAML value and where it was written.

    Parameters
    ----------
    kind : {"mapping", "sequence", "scalar"}
        The node type.
    value : dict, list or scalar
        ``dict[str, YamlNode]`` for a mapping (insertion order kept), ``list[YamlNode]`` for a
        sequence, or the resolved scalar (``str``, ``int``, ``float``, ``bool``, ``None``).
    location : Location
        File, 1-based line and column of the value's first character.
    text : str
        The raw text of a scalar as written (``""`` for collections).
    key_locations : dict of str to Location
        For a mapping: where each key was written.
    style : str or None
        A scalar's quoting: None (plain), ``"'"`` or ``'"'`` (``"|"`` / ``">"`` for blocks).

    Examples
    --------
    >>> node = parse_yaml("p: .5", "f.yaml")["p"]
    >>> node.kind, node.value, node.text
    ('scalar', 0.5, '.5')
    """

    kind: str
    value: Any
    location: Location
    text: str = ""
    key_locations: dict[str, Location] = field(default_factory=dict)
    style: str | None = None

    # -- access ----------------------------------------------------------------------
    @property
    def is_mapping(self) -> bool:
        """True for a mapping node."""
        return self.kind == "mapping"

    @property
    def is_sequence(self) -> bool:
        """True for a sequence node."""
        return self.kind == "sequence"

    @property
    def is_scalar(self) -> bool:
        """True for a scalar node."""
        return self.kind == "scalar"

    def __contains__(self, key: str) -> bool:
        return self.is_mapping and key in self.value

    def __getitem__(self, key: str) -> YamlNode:
        return self.value[key]

    def get(self, key: str) -> YamlNode | None:
        """The child under ``key`` of a mapping, or None."""
        return self.value.get(key) if self.is_mapping else None

    def keys(self) -> list[str]:
        """The keys of a mapping, in file order."""
        return list(self.value) if self.is_mapping else []

    def entries(self) -> Iterator[tuple[str, Location, YamlNode]]:
        """``(key, key_location, child)`` of a mapping, in file order."""
        for key, child in self.value.items():
            yield key, self.key_locations[key], child

    def items(self) -> list[YamlNode]:
        """The children of a sequence (a scalar or mapping counts as a one-item list)."""
        return list(self.value) if self.is_sequence else [self]

    def location_of(self, offset: int) -> Location:
        """Where character ``offset`` of a scalar's text was written.

        Exact for one-line plain and quoted scalars without escapes; otherwise the scalar's
        own location.

        Examples
        --------
        >>> node = parse_yaml('rows: "Hall|Kitchn"', "f.yaml")["rows"]
        >>> str(node.location_of(5))
        'f.yaml:1:13'
        """
        quoted = self.style in ("'", '"')
        escaped = any(c in self.text for c in "\n\t\\'\"")
        if self.style not in (None, "'", '"') or (quoted and escaped) or "\n" in self.text:
            return self.location
        column = self.location.column + (1 if quoted else 0) + offset
        return Location(self.location.file, self.location.line, column)

    # -- checked conversions ---------------------------------------------------------
    def error(self, message: str, hint: str | None = None) -> ScenarioError:
        """A :class:`ScenarioError` located at this node (raise it)."""
        return ScenarioError(message, self.location, hint)

    def expect(self, kind: str, what: str) -> YamlNode:
        """Return self if it is a ``kind`` node, else raise naming ``what`` was expected."""
        if self.kind != kind:
            raise self.error(f"{what} must be a {kind}, not {self.describe()}")
        return self

    def check_keys(
        self, allowed: Iterable[str], what: str, required: Iterable[str] = ()
    ) -> YamlNode:
        """Refuse unknown keys (with a did-you-mean hint) and missing required keys."""
        self.expect("mapping", what)
        allowed = list(allowed)
        for key, key_location, _ in self.entries():
            if key not in allowed:
                raise ScenarioError(
                    f"unknown key '{key}' in {what}", key_location, did_you_mean(key, allowed)
                )
        for key in required:
            if key not in self.value:
                raise self.error(f"{what} needs a '{key}' key")
        return self

    def as_name(self, what: str) -> str:
        """A non-empty name: the scalar's raw text (``on`` stays ``"on"``)."""
        if not self.is_scalar or self.value is None:
            raise self.error(f"{what} must be a name, not {self.describe()}")
        name = self.text.strip()
        if not name:
            raise self.error(f"{what} must not be empty")
        return name

    def as_number(self, what: str, low: float | None = None, high: float | None = None) -> float:
        """A finite number, optionally checked to lie in ``[low, high]``."""
        if not self.is_scalar or isinstance(self.value, bool) or self.value is None:
            raise self.error(f"{what} must be a number, not {self.describe()}")
        if not isinstance(self.value, int | float):
            raise self.error(f"{what} must be a number, not the text '{self.text}'")
        number = float(self.value)
        if math.isnan(number):
            raise self.error(f"{what} is NaN")
        if math.isinf(number):
            raise self.error(f"{what} is infinite")
        if (low is not None and number < low) or (high is not None and number > high):
            raise self.error(f"{what} must lie in [{low:g}, {high:g}], not {self.text}")
        return number

    def as_bool(self, what: str) -> bool:
        """A ``true`` / ``false`` scalar."""
        if not self.is_scalar or not isinstance(self.value, bool):
            raise self.error(f"{what} must be true or false, not {self.describe()}")
        return self.value

    def describe(self) -> str:
        """A short description for error messages (``"a mapping"``, ``"'abc'"``)."""
        if self.is_scalar:
            return "nothing" if self.value is None else f"'{self.text}'"
        return f"a {self.kind}"

    def to_python(self) -> Any:
        """Plain Python data (dicts, lists, scalars) without locations."""
        if self.is_mapping:
            return {key: child.to_python() for key, child in self.value.items()}
        if self.is_sequence:
            return [child.to_python() for child in self.value]
        return self.value


def load_yaml(path: str | os.PathLike[str]) -> YamlNode:
    """Read a YAML file into a located :class:`YamlNode` tree.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    YamlNode
        The document's root node.

    Raises
    ------
    ScenarioError
        If the file is missing, unreadable, empty, or not valid YAML.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "s.yaml"
    >>> _ = f.write_text("name: x\\n")
    >>> load_yaml(f)["name"].value
    'x'
    """
    filename = os.fspath(path)
    try:
        with open(filename, encoding="utf-8") as handle:
            text = handle.read()
    except FileNotFoundError:
        raise ScenarioError("no such file", Location(filename)) from None
    except IsADirectoryError:
        raise ScenarioError("is a directory, not a scenario file", Location(filename)) from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"not UTF-8 text ({exc.reason})", Location(filename)) from None
    except OSError as exc:
        raise ScenarioError(f"cannot read: {exc.strerror}", Location(filename)) from None
    return parse_yaml(text, filename)


def parse_yaml(text: str, filename: str = "<string>") -> YamlNode:
    """Parse YAML text into a located :class:`YamlNode` tree (see :func:`load_yaml`).

    Parameters
    ----------
    text : str
        The YAML document.
    filename : str
        Used in locations.

    Returns
    -------
    YamlNode

    Examples
    --------
    >>> parse_yaml("[1, two]", "f.yaml").to_python()
    [1, 'two']
    """
    loader = _SafeLoader(text)
    try:
        root = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        raise ScenarioError(f"YAML syntax error: {problem}", _location(filename, mark)) from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"YAML syntax error: {exc}", Location(filename)) from None
    if root is None:
        raise ScenarioError("the file is empty", Location(filename, 1, 1))
    try:
        return _Converter(filename, loader).convert(root)
    finally:
        loader.dispose()


def _location(filename: str, mark: Any) -> Location:
    if mark is None:
        return Location(filename)
    return Location(filename, mark.line + 1, mark.column + 1)


class _Converter:
    """Turns composed PyYAML nodes into YamlNodes, constructing only core scalars."""

    def __init__(self, filename: str, loader: Any):
        self.filename = filename
        self.loader = loader

    def convert(self, node: yaml.Node) -> YamlNode:
        location = _location(self.filename, node.start_mark)
        if isinstance(node, yaml.ScalarNode):
            return self._scalar(node, location)
        if isinstance(node, yaml.SequenceNode):
            self._check_tag(node, _SEQUENCE_TAGS, location)
            return YamlNode("sequence", [self.convert(child) for child in node.value], location)
        if isinstance(node, yaml.MappingNode):
            self._check_tag(node, _MAPPING_TAGS, location)
            return self._mapping(node, location)
        raise ScenarioError(f"unsupported YAML node {type(node).__name__}", location)

    def _check_tag(self, node: yaml.Node, allowed: set[str], location: Location) -> None:
        if node.tag not in allowed:
            raise ScenarioError(
                f"unsupported YAML tag '{node.tag}'",
                location,
                "scenarios hold plain data only: remove the tag",
            )

    def _scalar(self, node: yaml.ScalarNode, location: Location) -> YamlNode:
        if node.tag in _TEXT_TAGS:
            return YamlNode("scalar", node.value, location, node.value, style=node.style)
        self._check_tag(node, _SCALAR_TAGS, location)
        value = self.loader.construct_object(node)
        return YamlNode("scalar", value, location, node.value, style=node.style)

    def _mapping(self, node: yaml.MappingNode, location: Location) -> YamlNode:
        children: dict[str, YamlNode] = {}
        key_locations: dict[str, Location] = {}
        for key_node, value_node in node.value:
            key_location = _location(self.filename, key_node.start_mark)
            if not isinstance(key_node, yaml.ScalarNode):
                raise ScenarioError("a mapping key must be a plain name", key_location)
            if key_node.tag == f"{_CORE}merge":
                raise ScenarioError(
                    "merge keys ('<<') are not supported",
                    key_location,
                    "write the entries out, or use an anchor for the whole value",
                )
            key = key_node.value
            if key in children:
                first = key_locations[key]
                raise ScenarioError(
                    f"duplicate key '{key}' (first written at line {first.line})", key_location
                )
            key_locations[key] = key_location
            children[key] = self.convert(value_node)
        return YamlNode("mapping", children, location, "", key_locations)
