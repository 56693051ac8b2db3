"""The bad-input corpus (issue 9, item 3): one clean line, exit 2, the previous report untouched.

The cases are data, in ``tests/bad_inputs/cases.toml``: each one changes the worked example
``examples/pi_euler`` and states the message it must produce.
"""
import collections
import re
import shutil
import tomllib
from pathlib import Path

import pytest

from derivations import cli

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "pi_euler"
CASES = tomllib.loads((Path(__file__).parent / "bad_inputs" / "cases.toml").read_text())["case"]
# placeholders for inputs too large to write out in the corpus
_DEEP = "(" * 300 + "Y" + ")" * 300
PLACEHOLDERS = {"{long}": "x" * 250_000,
                "{deep}": "\n     1".join(_DEEP[k:k + 60] for k in range(0, len(_DEEP), 60)),
                "{paren5000}": "(" * 5000 + "1.5" + ")" * 5000,
                "{sum100k}": ("1.5+" * 25_000)[:99_996] + "1.50",
                "{statements5000}": "\n".join(f"      X{k}=ERR+1." for k in range(5000)),
                "{nested5000}": "[" * 5000 + "]" * 5000,
                "{megabytes9}": "x" * (9 << 20)}


def _fill(text: str) -> str:
    for key, value in PLACEHOLDERS.items():
        text = text.replace(key, value)
    return text


def _patch(path: Path, pairs):
    text = path.read_text()
    for old, new in pairs:
        assert old in text, f"corpus error: {old!r} is not in {path.name}"
        text = text.replace(old, _fill(new), 1)
    path.write_text(text)


def make_case(case: dict, where: Path) -> Path:
    """The example with the case's changes, in ``where``; returns the configuration's path."""
    shutil.copytree(EXAMPLE, where)
    _patch(where / "system.toml", case.get("replace", []))
    _patch(where / "pi.f", case.get("program", []))
    if "prepend" in case:  # a top-level key: `append` would land in the last TOML table
        text = (where / "system.toml").read_text()
        (where / "system.toml").write_text(_fill(case["prepend"]) + "\n" + text)
    if "append" in case:
        with open(where / "system.toml", "a") as f:
            f.write("\n" + _fill(case["append"]) + "\n")
    for name, text in case.get("files", {}).items():
        (where / name).parent.mkdir(parents=True, exist_ok=True)
        (where / name).write_text(_fill(text))
    for name, hexed in case.get("bytes", {}).items():
        (where / name).write_bytes(bytes.fromhex(hexed))
    return where / "system.toml"


def snapshot(directory: Path) -> dict:
    return {str(p.relative_to(directory)): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def previous(tmp_path_factory):
    """A report built from the good example, which no bad input may change."""
    out = tmp_path_factory.mktemp("previous") / "report"
    assert cli.main(["--config", str(EXAMPLE / "system.toml"), "--out", str(out), "--quiet",
                     "--format", "html"]) == 0
    return out, snapshot(out)


def test_the_corpus_covers_every_category():
    counts = collections.Counter(c["category"] for c in CASES)
    assert len(CASES) >= 60
    assert {"structure", "reference", "path", "encoding", "text", "name", "number", "program",
            "timing", "output"} <= set(counts)
    assert len({c["name"] for c in CASES}) == len(CASES), "case names must be unique"


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_bad_input_is_one_clean_line(case, tmp_path, previous, capfd):
    out, before = previous
    config = make_case(case, tmp_path / "case")
    capfd.readouterr()
    # a case's own arguments come last, so that its --out replaces the previous report's
    args = [a.replace("{config}", str(config)).replace("{dir}", str(config.parent)) for a in case.get("args", [])]
    fresh = tmp_path / "fresh" if case.get("status", 2) == 0 else out
    try:
        status = cli.main(["--config", str(config), "--out", str(fresh), "--quiet", "--format", "html", *args])
    except SystemExit as exc:  # argparse ends a usage error (already one line) this way
        status = exc.code
    err = capfd.readouterr().err.splitlines()
    if case.get("status", 2) == 0:   # inert: built, the text shown as text
        assert status == 0 and err == []
        html = (fresh / "report.html").read_text()
        assert case["html_has"] in html and case.get("html_lacks", "\0") not in html
        assert snapshot(out) == before
        return
    assert len(err) == 1, f"expected one line on stderr, got {len(err)}: {err[:5]}"
    assert re.search(case["expect"], err[0]), err[0]
    assert status == 2
    assert snapshot(out) == before
