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
(``!!python/object``, ``!custom``, ...). Loading is bounded (docs/limits.md): a document may
expand to at most :data:`MAX_NODES` nodes, aliases counted at their expanded size (a "billion
laughs" file is refused at the alias that crosses the limit), and nest at most
:data:`MAX_DEPTH` collections deep; an alias inside its own anchor is refused.

Why this module is long: it is the one place YAML is read, and the located tree, its checked
conversions (the one rule for numbers, :meth:`YamlNode.as_number`) and the bounded composer
that builds the tree share the node type and the limits; split apart, each half would import
the other's internals.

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

#: Nodes a document may expand to, aliases counted at their expanded size (docs/limits.md).
MAX_NODES = 100_000
#: Collections a document may nest inside each other (docs/limits.md).
MAX_DEPTH = 100
#: Environment variables that raise (or lower) the two limits.
MAX_NODES_VARIABLE = "POMDPC_MAX_YAML_NODES"
MAX_DEPTH_VARIABLE = "POMDPC_MAX_YAML_DEPTH"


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

    def as_number(
        self,
        what: str,
        low: float | None = None,
        high: float | None = None,
        *,
        positive: bool = False,
    ) -> float:
        """The one rule for a number written in YAML: a number, finite, in range.

        A number must be written as a number: quoted (``"0.5"``) it is refused, with the hint
        to drop the quotes; a plain ``1e-3`` (text to YAML 1.1) is the number it reads as. NaN
        and infinities (``.nan``, ``nan``, ``.inf``) are refused; ``low``/``high`` bound it inclusively and
        ``positive`` asks for more than 0. Every error names the accepted range.

        Parameters
        ----------
        what : str
            What the number is, for messages (``"discount"``).
        low, high : float, optional
            Inclusive bounds.
        positive : bool
            The number must be greater than 0.

        Returns
        -------
        float

        Examples
        --------
        >>> parse_yaml("p: 0.5")["p"].as_number("p", 0.0, 1.0)
        0.5
        >>> parse_yaml('p: "0.5"')["p"].as_number("p", 0.0, 1.0)
        Traceback (most recent call last):
        ...
        compiler.errors.ScenarioError: <string>:1:4: error: p must be a number, not the text '0.5' (drop the quotes: write 0.5)
        """  # noqa: E501
        if not self.is_scalar or isinstance(self.value, bool) or self.value is None:
            raise self.error(f"{what} must be a number, not {self.describe()}")
        value = self.value
        if isinstance(value, str) and self.style is None and reads_as_number(self.text):
            value = float(self.text)  # a plain 1e-3 is a number, though YAML 1.1 reads text
        if not isinstance(value, int | float):
            hint = number_text_hint(self.text)
            raise self.error(f"{what} must be a number, not the text '{self.text}'", hint)
        try:
            number = float(value)
        except OverflowError:
            raise self.error(f"{what} is too large ({len(self.text)} digits)") from None
        bounded = low is not None or high is not None
        in_range = f"write a number in {accepted_range(low, high)}" if bounded else None
        if math.isnan(number):
            raise self.error(f"{what} is NaN", in_range)
        if math.isinf(number):
            raise self.error(f"{what} is infinite", in_range)
        if (low is not None and number < low) or (high is not None and number > high):
            raise self.error(f"{what} must lie in {accepted_range(low, high)}, not {self.text}")
        if positive and number <= 0:
            raise self.error(f"{what} must be greater than 0, not {self.text}")
        return number

    def check_numbers(self, what: str, low: float | None = None, high: float | None = None) -> None:
        """Apply :meth:`as_number` to every scalar under this node (list items, mapping values).

        For a value that is a number or a (nested) list or mapping of numbers, such as an
        op's ``values: [[0.9, 0.1], [0, 1]]``; each mistake is located at its own token.

        Examples
        --------
        >>> parse_yaml("v: [[0.9, 0.1], [0, 1.5]]")["v"].check_numbers("values", 0, 1)
        Traceback (most recent call last):
        ...
        compiler.errors.ScenarioError: <string>:1:21: error: values must lie in [0, 1], not 1.5
        """
        if self.is_scalar:
            self.as_number(what, low, high)
            return
        children = self.value.values() if self.is_mapping else self.value
        for child in children:
            child.check_numbers(what, low, high)

    def check_number_text(self, what: str) -> None:
        """Refuse, under this node, every scalar that is text reading as a number.

        For values that mix names and numbers (a ``product`` op's ``factors``, a similarity
        op's ``metrics``): a quoted ``"0.5"`` or a plain ``nan`` there is a number written
        wrong, refused by :meth:`as_number`'s rule.

        Examples
        --------
        >>> parse_yaml("f: [identity, 1]")["f"].check_number_text("factors")
        >>> parse_yaml("f: {a: nan}")["f"].check_number_text("factors")
        Traceback (most recent call last):
        ...
        compiler.errors.ScenarioError: <string>:1:8: error: factors is NaN
        """  # noqa: E501
        if self.is_scalar:
            if isinstance(self.value, str) and reads_as_number(self.text):
                self.as_number(what)
            elif isinstance(self.value, int | float) and not isinstance(self.value, bool):
                self.as_number(what)
            return
        children = self.value.values() if self.is_mapping else self.value
        for child in children:
            child.check_number_text(what)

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


def accepted_range(low: float | None, high: float | None) -> str:
    """The accepted range of a number in words, for error messages.

    Examples
    --------
    >>> accepted_range(0.0, 1.0), accepted_range(0.0, None), accepted_range(None, None)
    ('[0, 1]', '[0, inf)', '(-inf, inf)')
    """
    left = "(-inf" if low is None else f"[{low:g}"
    right = "inf)" if high is None else f"{high:g}]"
    return f"{left}, {right}"


def number_text_hint(text: str) -> str | None:
    """The hint for a number written as text (quoted), or None when it does not read as one.

    Examples
    --------
    >>> number_text_hint("0.5"), number_text_hint("nan"), number_text_hint("high")
    ('drop the quotes: write 0.5', 'a number must be finite', None)
    """
    if not reads_as_number(text):
        return None
    if not math.isfinite(float(text)):
        return "a number must be finite"
    return f"drop the quotes: write {text.strip()}"


def reads_as_number(text: str) -> bool:
    """True when Python's ``float()`` accepts ``text`` (``"0.5"``, ``"nan"``, ``"1e3"``).

    Examples
    --------
    >>> reads_as_number("1e-3"), reads_as_number("nan"), reads_as_number("left")
    (True, True, False)
    """
    try:
        float(text)
    except ValueError:
        return False
    return True


def _positive_setting(name: str, default: int, filename: str) -> int:
    """The positive integer in environment variable ``name``, or ``default`` when unset."""
    raw = os.environ.get(name, "").strip()
    if not raw:
        return default
    if not raw.isdigit() or int(raw) == 0:
        raise ScenarioError(
            f"environment variable {name} must be a positive integer, not {raw!r}",
            Location(filename),
        )
    return int(raw)


def load_yaml(
    path: str | os.PathLike[str], *, max_nodes: int | None = None, max_depth: int | None = None
) -> YamlNode:
    """Read a YAML file into a located :class:`YamlNode` tree.

    Parameters
    ----------
    path : path-like
        The file.
    max_nodes, max_depth : int, optional
        Loading limits (see :func:`parse_yaml`).

    Returns
    -------
    YamlNode
        The document's root node.

    Raises
    ------
    ScenarioError
        If the file is missing, unreadable, empty, not valid YAML, or past a loading limit.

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
    return parse_yaml(text, filename, max_nodes=max_nodes, max_depth=max_depth)


def parse_yaml(
    text: str,
    filename: str = "<string>",
    *,
    max_nodes: int | None = None,
    max_depth: int | None = None,
) -> YamlNode:
    """Parse YAML text into a located :class:`YamlNode` tree (see :func:`load_yaml`).

    Parameters
    ----------
    text : str
        The YAML document.
    filename : str
        Used in locations.
    max_nodes : int, optional
        Nodes the document may expand to, an alias counted at the size of what it repeats;
        default :data:`MAX_NODES` or the environment variable ``POMDPC_MAX_YAML_NODES``.
    max_depth : int, optional
        Collections that may nest inside each other; default :data:`MAX_DEPTH` or
        ``POMDPC_MAX_YAML_DEPTH``.

    Returns
    -------
    YamlNode

    Examples
    --------
    >>> parse_yaml("[1, two]", "f.yaml").to_python()
    [1, 'two']
    >>> parse_yaml("a: &a [x, x, x]\\nb: [*a, *a]\\n", "f.yaml", max_nodes=12)
    Traceback (most recent call last):
    ...
    compiler.errors.ScenarioError: f.yaml:2:9: error: the document expands to more than 12 YAML nodes here (an alias repeats 4) (raise the limit with the environment variable POMDPC_MAX_YAML_NODES; see docs/limits.md)
    >>> parse_yaml("[[[1]]]", "f.yaml", max_depth=2)
    Traceback (most recent call last):
    ...
    compiler.errors.ScenarioError: f.yaml:1:3: error: collections nest more than 2 deep here (raise the limit with the environment variable POMDPC_MAX_YAML_DEPTH; see docs/limits.md)
    """  # noqa: E501
    if max_nodes is None:
        max_nodes = _positive_setting(MAX_NODES_VARIABLE, MAX_NODES, filename)
    if max_depth is None:
        max_depth = _positive_setting(MAX_DEPTH_VARIABLE, MAX_DEPTH, filename)
    loader = _BoundedLoader(text, filename, max_depth)
    try:
        root = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        raise ScenarioError(f"YAML syntax error: {problem}", _location(filename, mark)) from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"YAML syntax error: {exc}", Location(filename)) from None
    except RecursionError:
        raise _too_deep_for_python(filename) from None
    if root is None:
        raise ScenarioError("the file is empty", Location(filename, 1, 1))
    try:
        return _Converter(filename, loader, max_nodes, max_depth).convert(root)
    except RecursionError:
        raise _too_deep_for_python(filename) from None
    finally:
        loader.dispose()


def _location(filename: str, mark: Any) -> Location:
    if mark is None:
        return Location(filename)
    return Location(filename, mark.line + 1, mark.column + 1)


def _too_deep_for_python(filename: str) -> ScenarioError:
    """Only when the depth limit was raised past what Python's recursion limit allows."""
    return ScenarioError(
        "the document nests too deep for Python's recursion limit",
        Location(filename),
        f"lower {MAX_DEPTH_VARIABLE}; see docs/limits.md",
    )


def _limit_hint(variable: str) -> str:
    return f"raise the limit with the environment variable {variable}; see docs/limits.md"


class _Alias(yaml.Node):
    """An alias as written: the node it repeats and where the ``*name`` is (to locate errors)."""

    def __init__(self, target: yaml.Node, start_mark: Any, end_mark: Any):
        super().__init__(target.tag, target.value, start_mark, end_mark)
        self.target = target


class _BoundedLoader(_SafeLoader):
    """The safe loader, composing at most ``max_depth`` nested collections, aliases kept apart.

    PyYAML's composer returns the anchored node itself for an alias; keeping an :class:`_Alias`
    in its place lets :class:`_Converter` count what the alias repeats and locate the alias.
    The composer recurses once per nesting level, so the depth is bounded here, before
    Python's own recursion limit is reached.
    """

    def __init__(self, text: str, filename: str, max_depth: int):
        super().__init__(text)
        self.filename, self.max_depth, self.depth = filename, max_depth, 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node:
        if self.check_event(yaml.AliasEvent):
            event = self.get_event()
            if event.anchor not in self.anchors:
                raise yaml.composer.ComposerError(
                    None, None, f"found undefined alias {event.anchor!r}", event.start_mark
                )
            return _Alias(self.anchors[event.anchor], event.start_mark, event.end_mark)
        nests = self.check_event(yaml.SequenceStartEvent, yaml.MappingStartEvent)
        if nests and self.depth >= self.max_depth:
            raise ScenarioError(
                f"collections nest more than {self.max_depth} deep here",
                _location(self.filename, self.peek_event().start_mark),
                _limit_hint(MAX_DEPTH_VARIABLE),
            )
        self.depth += nests
        try:
            return super().compose_node(parent, index)
        finally:
            self.depth -= nests


class _Converter:
    """Turns composed PyYAML nodes into YamlNodes, constructing only core scalars.

    Each composed node is converted once (an alias shares the converted node), while the
    document's expanded size (an alias counted at the size of what it repeats) and expanded
    depth are kept under the limits, so a "billion laughs" file costs no more than its text.
    """

    def __init__(self, filename: str, loader: Any, max_nodes: int, max_depth: int):
        self.filename = filename
        self.loader = loader
        self.max_nodes, self.max_depth = max_nodes, max_depth
        self.total = 0
        #: id of a converted node -> (its YamlNode, expanded size, expanded height)
        self.done: dict[int, tuple[YamlNode, int, int]] = {}
        self.open: set[int] = set()

    def convert(self, node: yaml.Node) -> YamlNode:
        return self._convert(node, 0)[0]

    def _count(self, size: int, location: Location, alias: bool) -> None:
        self.total += size
        if self.total > self.max_nodes:
            repeats = f" (an alias repeats {size})" if alias else ""
            raise ScenarioError(
                f"the document expands to more than {self.max_nodes} YAML nodes here{repeats}",
                location,
                _limit_hint(MAX_NODES_VARIABLE),
            )

    def _convert(self, node: yaml.Node, depth: int) -> tuple[YamlNode, int, int]:
        """``(YamlNode, expanded size, expanded height)`` of ``node`` at nesting ``depth``."""
        location = _location(self.filename, node.start_mark)
        if isinstance(node, _Alias):
            target = node.target
            if id(target) in self.open or id(target) not in self.done:
                raise ScenarioError(
                    "this alias repeats a value it is part of (an endless value)",
                    location,
                    "anchor a value and use its alias outside it",
                )
            converted, size, height = self.done[id(target)]
            self._count(size, location, alias=True)
            if depth + height > self.max_depth:
                raise ScenarioError(
                    f"collections nest more than {self.max_depth} deep through this alias",
                    location,
                    _limit_hint(MAX_DEPTH_VARIABLE),
                )
            return converted, size, height
        self._count(1, location, alias=False)
        self.open.add(id(node))
        try:
            result = self._convert_node(node, location, depth)
        finally:
            self.open.discard(id(node))
        self.done[id(node)] = result
        return result

    def _convert_node(
        self, node: yaml.Node, location: Location, depth: int
    ) -> tuple[YamlNode, int, int]:
        if isinstance(node, yaml.ScalarNode):
            return self._scalar(node, location), 1, 0
        if isinstance(node, yaml.SequenceNode):
            self._check_tag(node, _SEQUENCE_TAGS, location)
            children = [self._convert(child, depth + 1) for child in node.value]
            converted = YamlNode("sequence", [child[0] for child in children], location)
            return converted, *_size_and_height(children)
        if isinstance(node, yaml.MappingNode):
            self._check_tag(node, _MAPPING_TAGS, location)
            return self._mapping(node, location, depth)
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

    def _mapping(
        self, node: yaml.MappingNode, location: Location, depth: int
    ) -> tuple[YamlNode, int, int]:
        children: dict[str, YamlNode] = {}
        key_locations: dict[str, Location] = {}
        sizes = []
        for key_node, value_node in node.value:
            key_location = _location(self.filename, key_node.start_mark)
            if isinstance(key_node, _Alias):
                key_node = key_node.target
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
            child = self._convert(value_node, depth + 1)
            children[key] = child[0]
            sizes.append(child)
        converted = YamlNode("mapping", children, location, "", key_locations)
        return converted, *_size_and_height(sizes)


def _size_and_height(children: list[tuple[YamlNode, int, int]]) -> tuple[int, int]:
    """Expanded size and height of a collection from its converted children."""
    size = 1 + sum(child[1] for child in children)
    height = 1 + max((child[2] for child in children), default=0)
    return size, height
