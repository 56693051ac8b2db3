"""JSBSim's XML files read safely, every element knowing its file and line.

JSBSim reads its aircraft, system and autopilot files with expat (``FGXMLParse``): an
element's *data lines* are its character data split at line breaks, each trimmed, the
empty ones dropped (``Element::GetDataLine``, src/input_output/FGXMLElement.cpp).  This
module reads them with the same parser, Python's :mod:`xml.parsers.expat`, into
:class:`xml.etree.ElementTree.Element` nodes that carry their ``file``, ``line`` and
``data`` lines, so that every later refusal can say ``file.xml:12: what``.

The reading is defused, as the ``defusedxml`` package's is, with one allowance: two of the
system files shipped with jsbsim 1.3.3 (``systems/Autopilot.xml``, ``systems/GNCUtilities.xml``)
name constants in their internal DTD (``<!ENTITY on "1">``).  An internal entity whose
value is plain text of at most :data:`MAX_ENTITY` characters (no ``&``, ``%`` or ``<``) is
therefore expanded: its expansion cannot nest, so a document grows at most linearly (no
"billion laughs").  Everything else is refused: a document type naming an external DTD,
an external or unparsed entity, a parameter entity, an entity whose value holds markup or
references; parameter entities are never parsed and nothing is fetched.  A file is read
whole, at most :data:`MAX_BYTES` bytes.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
import xml.parsers.expat as expat
from pathlib import Path

from ...core.errors import InputError

__all__ = ["Node", "parse_xml", "read_xml", "MAX_BYTES", "MAX_ENTITY"]

#: The largest XML file read (the largest shipped with jsbsim 1.3.3 is under 1 MB).
MAX_BYTES = 20_000_000
#: The longest internal entity value expanded.
MAX_ENTITY = 64


class Node(ET.Element):
    """An element with where it was written (``file``, ``line``) and its data lines."""

    file: str = ""
    line: int = 0
    data: tuple[str, ...] = ()

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"

    def value(self) -> str:
        """The one data line (``Element::GetDataLine()``), refusing none or several."""
        if len(self.data) != 1:
            raise InputError(self.where, f"<{self.tag}> must hold one value, found {len(self.data)} lines")
        return self.data[0]


class _Refused(Exception):
    def __init__(self, line: int, what: str):
        self.line, self.what = line, what


def parse_xml(data: bytes, name: str) -> Node:
    """The element tree of an XML document's bytes; errors read ``name:line: what``.

    >>> root = parse_xml(b"<a>\\n <b> x \\n y </b>\\n</a>", "t.xml")
    >>> b = root.find("b"); (b.where, b.data)
    ('t.xml:2', ('x', 'y'))
    >>> parse_xml(b'<!DOCTYPE a [<!ENTITY on "1">]><a>&on;</a>', "t.xml").data
    ('1',)
    >>> parse_xml(b'<!DOCTYPE a [<!ENTITY e "&on;&on;">]><a>&e;</a>', "t.xml")
    Traceback (most recent call last):
    ...
    derivations.core.errors.InputError: t.xml:1: entity e: only plain text of at most 64 characters is expanded (no &, % or <)
    """
    if len(data) > MAX_BYTES:
        raise InputError(name, f"{len(data)} bytes: larger than the {MAX_BYTES} read")
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[Node] = []
    texts: list[list[str]] = []
    root: list[Node] = []

    def refuse(what):
        def handler(*_):
            raise _Refused(parser.CurrentLineNumber, what)
        return handler

    def start(tag, attrib):
        node = Node(tag, dict(attrib))
        node.file, node.line = name, parser.CurrentLineNumber
        if stack:
            stack[-1].append(node)
        else:
            root.append(node)
        stack.append(node)
        texts.append([])

    def end(tag):
        node = stack.pop()
        node.data = tuple(q.strip() for q in "".join(texts.pop()).splitlines() if q.strip())
        node.text = "\n".join(node.data) or None

    def chars(text):
        if texts:
            texts[-1].append(text)

    parser.StartElementHandler, parser.EndElementHandler, parser.CharacterDataHandler = start, end, chars
    def doctype(name, system_id, public_id, internal):
        if system_id or public_id:
            raise _Refused(parser.CurrentLineNumber, "an external document type is not fetched")

    def entity(name, parameter, value, base, system_id, public_id, notation):
        if parameter or value is None:
            raise _Refused(parser.CurrentLineNumber, f"entity {name}: external and parameter entities are not read")
        if len(value) > MAX_ENTITY or any(c in value for c in "&%<"):
            raise _Refused(parser.CurrentLineNumber, f"entity {name}: only plain text of at most {MAX_ENTITY} "
                                                     "characters is expanded (no &, % or <)")

    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = entity
    parser.ExternalEntityRefHandler = refuse("an external entity is not fetched")
    parser.UnparsedEntityDeclHandler = refuse("an unparsed entity is not read")
    try:
        parser.Parse(data, True)
    except _Refused as exc:
        raise InputError(f"{name}:{exc.line}", exc.what) from None
    except expat.ExpatError as exc:
        raise InputError(f"{name}:{exc.lineno}", f"not well-formed XML ({expat.errors.messages[exc.code]})") from None
    return root[0]


def read_xml(path: Path, name: str | None = None) -> Node:
    """Read and parse the XML file at ``path``; errors name it ``name`` (default: its path)."""
    label = name or str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise InputError(label, f"cannot read: {exc.strerror}") from None
    return parse_xml(data, label)
