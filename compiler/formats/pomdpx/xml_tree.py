"""A small XML tree that remembers where each element starts (for located errors).

:mod:`xml.etree` drops line numbers; the expat parser underneath it knows them. This module
drives expat directly (C speed, no third-party dependency) and keeps, for each element, its
tag, attributes, text, children, line and column. A document that declares entities (the
``<!ENTITY x SYSTEM "file:///etc/passwd">`` of XXE, or an entity bomb) is refused at its
``<!DOCTYPE>``, before any entity is expanded, and bytes that are not XML at all (empty,
binary, a zip archive) are refused saying what they are.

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
from compiler.ir.model import describe_content

#: What :func:`~compiler.ir.model.describe_content` calls files that cannot be XML.
NOT_XML = ("an empty file", "a blank file", "a zip archive", "binary data", "UTF-32 text")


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
        At the line and column expat reports for malformed XML; at ``1:1`` for a file that is
        not XML; at the ``<!DOCTYPE>`` of a document declaring entities.

    Examples
    --------
    >>> parse_text('<!DOCTYPE p [<!ENTITY x SYSTEM "file:///etc/passwd">]><p>&x;</p>', "p.xml")
    Traceback (most recent call last):
    ...
    compiler.errors.ModelFileError: p.xml:1:1: error: the <!DOCTYPE> declares the external \
entity 'x' (SYSTEM 'file:///etc/passwd'); entity declarations are refused (POMDPX needs no DTD; \
remove the <!DOCTYPE>)
    """
    document = text.encode("utf-8") if isinstance(text, str) else text
    content = describe_content(document[:4096])
    if content in NOT_XML or not _starts_like_xml(document):
        what = content if content in NOT_XML else "text that does not start with '<'"
        raise ModelFileError(
            f"not an XML file (it is {what})", Location(path, 1, 1), "expected a POMDPX file"
        )
    parser = xml.parsers.expat.ParserCreate()
    refuse_entities(parser, path, "POMDPX needs no DTD; remove the <!DOCTYPE>", document)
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
        if not root:  # nothing XML-like was read: say so rather than blame a detail
            message = f"not an XML file ({message} before the first element)"
        else:
            message = f"malformed XML: {message}"
        raise ModelFileError(message, Location(path, exc.lineno, exc.offset + 1)) from None
    except (LookupError, UnicodeError) as exc:  # an encoding Python does not know or decode
        raise ModelFileError(
            f"the XML declaration's encoding cannot be read ({exc})", Location(path, 1, 1)
        ) from None
    return root[0]


def _starts_like_xml(data: bytes) -> bool:
    """True when the first non-blank character is ``<`` (UTF-8, or UTF-16 with its mark)."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return data[:4096].decode("utf-16", errors="ignore").lstrip("\ufeff \t\r\n")[:1] == "<"
        except UnicodeDecodeError:
            return False
    return data.lstrip(b"\xef\xbb\xbf").lstrip()[:1] == b"<"


def refuse_entities(
    parser: xml.parsers.expat.XMLParserType, path: str, hint: str, data: bytes | None = None
) -> None:
    """Make ``parser`` raise at the ``<!DOCTYPE>`` of a document that declares an entity.

    expat expands internal entities and silently drops references to external ones, so an
    ``<!ENTITY x SYSTEM "file:///etc/passwd">`` would vanish and the error blame a table
    further down; no model or policy file needs entities, so any declaration is refused.

    Parameters
    ----------
    parser : expat parser
        Before :meth:`Parse` is called.
    path : str
        File name for the location.
    hint : str
        How to fix it (names the kind of file).
    data : bytes, optional
        The document, to point at the ``<`` of ``<!DOCTYPE`` (UTF-8 documents).
    """
    doctype = [Location(path, 1, 1)]

    def start_doctype(*_: object) -> None:
        # expat reports a position past '<!DOCTYPE name [': step back to the '<' on that line
        line, column = parser.CurrentLineNumber, parser.CurrentColumnNumber
        if data is not None:
            start = data.rfind(b"<!DOCTYPE", 0, parser.CurrentByteIndex + 1)
            if start >= 0:
                line = data.count(b"\n", 0, start) + 1
                column = start - (data.rfind(b"\n", 0, start) + 1)
        doctype[0] = Location(path, line, column + 1)

    def entity(
        name: str,
        is_parameter: bool,
        value: str | None,
        base: str | None,
        system_id: str | None,
        public_id: str | None,
        notation: str | None,
    ) -> None:
        kind = "parameter entity" if is_parameter else "entity"
        source = f"SYSTEM '{system_id}'" if system_id is not None else None
        described = f"external {kind} '{name}' ({source})" if source else f"{kind} '{name}'"
        raise ModelFileError(
            f"the <!DOCTYPE> declares the {described}; entity declarations are refused",
            doctype[0],
            hint,
        )

    parser.StartDoctypeDeclHandler = start_doctype
    parser.EntityDeclHandler = entity
