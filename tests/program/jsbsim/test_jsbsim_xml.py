"""derivations.program.jsbsim.xmlfile: JSBSim's XML read safely, every element with file:line."""
import re

import pytest

from derivations.core.errors import InputError
from derivations.program.jsbsim.xmlfile import MAX_ENTITY, parse_xml, read_xml


def test_elements_know_their_line_and_data_lines():
    root = parse_xml(b"<a>\n  <b name='x'>\n   one \n\n two\n  </b>\n  <c/>\n</a>\n", "f.xml")
    b, c = root.find("b"), root.find("c")
    assert (b.where, b.get("name"), b.data) == ("f.xml:2", "x", ("one", "two"))
    assert (c.where, c.data) == ("f.xml:7", ())
    with pytest.raises(InputError, match=r"^f.xml:2: <b> must hold one value, found 2 lines$"):
        b.value()


def test_internal_plain_entities_are_expanded():
    # systems/Autopilot.xml of jsbsim 1.3.3 names its constants so
    root = parse_xml(b'<?xml version="1.0"?>\n<!DOCTYPE s [\n <!ENTITY on "1">\n]>\n<s>&on;</s>', "s.xml")
    assert root.data == ("1",)


@pytest.mark.parametrize("text, line, what", [
    (b'<!DOCTYPE a [<!ENTITY e SYSTEM "file:///etc/passwd">]>\n<a>&e;</a>', 1, "external and parameter entities"),
    (b'<!DOCTYPE a [\n<!ENTITY % p "x">]>\n<a/>', 2, "external and parameter entities"),
    (b'<!DOCTYPE a SYSTEM "http://example.org/a.dtd">\n<a/>', 1, "an external document type is not fetched"),
    (b'<!DOCTYPE a [<!ENTITY a "x"><!ENTITY b "&a;&a;&a;">]><a>&b;</a>', 1, "only plain text"),
    (b'<!DOCTYPE a [<!ENTITY b "' + b"x" * (MAX_ENTITY + 1) + b'">]><a>&b;</a>', 1, "only plain text"),
    (b"<a>\n<b>\n</a>", 3, "not well-formed XML (mismatched tag)"),
    (b"<a>&nope;</a>", 1, "not well-formed XML (undefined entity)"),
])
def test_refusals_name_file_and_line(text, line, what):
    with pytest.raises(InputError, match=rf"^bad.xml:{line}: .*{re.escape(what)}"):
        parse_xml(text, "bad.xml")


def test_a_missing_file(tmp_path):
    with pytest.raises(InputError, match=r"nope.xml: cannot read"):
        read_xml(tmp_path / "nope.xml", "nope.xml")
