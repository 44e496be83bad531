"""A small XML tree that remembers where each element starts (for located errors).

:mod:`xml.etree` drops line numbers; the expat parser underneath it knows them. This module
drives expat directly (C speed, no third-party dependency) and keeps, for each element, its
tag, attributes, text, children, line and column.

Examples
--------
>>> root = parse_text("<a>\\n <b x='1'>hi</b>\\n</a>", "demo.xml")
>>> b = root.child("b")
>>> b.text, b.attrib["x"], b.line, b.column
('hi', '1', 2, 2)
"""

from __future__ import annotations

import xml.parsers.expat
from dataclasses import dataclass, field

from compiler.errors import Location, ModelFileError


@dataclass
class Element:
    """One XML element with its position (1-based line and column) in the file."""

    tag: str
    attrib: dict[str, str]
    line: int
    column: int
    children: list[Element] = field(default_factory=list)
    parts: list[str] = field(default_factory=list, repr=False)

    @property
    def text(self) -> str:
        """The element's own character data (children's text excluded), stripped."""
        return "".join(self.parts).strip()

    def child(self, tag: str) -> Element | None:
        """The first child called ``tag`` (case-insensitive, as SARSOP reads keywords)."""
        wanted = tag.lower()
        return next((c for c in self.children if c.tag.lower() == wanted), None)

    def all(self, tag: str) -> list[Element]:
        """Every child called ``tag`` (case-insensitive)."""
        wanted = tag.lower()
        return [c for c in self.children if c.tag.lower() == wanted]


def parse_text(text: str | bytes, path: str) -> Element:
    """Parse an XML document and return its root :class:`Element`.

    Parameters
    ----------
    text : str or bytes
        The document (bytes keep the encoding its declaration names).
    path : str
        File name for error locations.

    Returns
    -------
    Element

    Raises
    ------
    ModelFileError
        At the line and column expat reports for malformed XML.
    """
    parser = xml.parsers.expat.ParserCreate()
    stack: list[Element] = []
    root: list[Element] = []

    def start(tag: str, attrib: dict[str, str]) -> None:
        element = Element(tag, attrib, parser.CurrentLineNumber, parser.CurrentColumnNumber + 1)
        if stack:
            stack[-1].children.append(element)
        else:
            root.append(element)
        stack.append(element)

    def end(tag: str) -> None:
        stack.pop()

    def data(chunk: str) -> None:
        if stack:
            stack[-1].parts.append(chunk)

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = data
    parser.buffer_text = True
    try:
        parser.Parse(text, True)
    except xml.parsers.expat.ExpatError as exc:
        message = xml.parsers.expat.ErrorString(exc.code)
        raise ModelFileError(
            f"malformed XML: {message}", Location(path, exc.lineno, exc.offset + 1)
        ) from None
    return root[0]
