"""docs/configuration.md documents every key the configuration reader accepts (issue 8, item 6)."""
import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "configuration.md"
READERS = sorted((ROOT / "derivations" / "program").glob("*.py"))


def accepted_keys() -> set[str]:
    """The key names in every ``r.keys(data, key, {allowed...}, ...)`` call of the reader."""
    keys = set()
    for path in READERS:
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "keys"
                    and len(node.args) >= 3 and isinstance(node.args[2], ast.Set)):
                keys |= {e.value for e in node.args[2].elts if isinstance(e, ast.Constant)}
    return keys


def test_the_reader_is_found():
    # the scan must see the reader's key sets, or the next test would pass on nothing
    assert {"title", "frame_time", "reads", "cut", "positive", "numerator"} <= accepted_keys()


@pytest.mark.parametrize("key", sorted(accepted_keys()))
def test_every_accepted_key_is_documented(key):
    assert re.search(r"^\| `%s` \|" % re.escape(key), DOC.read_text(), re.M), \
        f"{key} is accepted by the reader but has no row in docs/configuration.md"


def test_readme_links_the_format():
    assert "docs/configuration.md" in (ROOT / "README.md").read_text()
