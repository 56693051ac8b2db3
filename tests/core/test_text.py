"""derivations.core.text: text the report cannot set is refused where it is written."""
import pytest

from derivations.core.errors import InputError
from derivations.core.text import MAX_LINE, TEX_UNICODE, check_text


@pytest.mark.parametrize("text", ["plain", "Zürich façade", "Δ = 0.818, ω ≤ π"])
def test_settable_text_passes_unchanged(text):
    assert check_text(text, "k") == text


@pytest.mark.parametrize("text, message", [
    ("a\u4e2d", r"^k: character U\+4E2D"),
    ("rocket \U0001F680", r"^k: character U\+1F680"),
    ("bell\x07", r"^k: control character U\+0007"),
    ("nul\x00", r"^k: control character U\+0000"),
    ("two\nlines", r"^k: a line break in a one-line text"),
    ("x" * (MAX_LINE + 1), r"^k: a line of 2001 characters: too long"),
])
def test_unsettable_text_is_refused(text, message):
    with pytest.raises(InputError, match=message):
        check_text(text, "k")


def test_a_paragraph_may_break_lines_but_not_hold_a_blank_one():
    assert check_text("one\ntwo", "k", lines="paragraph")
    with pytest.raises(InputError, match=r"^k: a blank line"):
        check_text("one\n\ntwo", "k", lines="paragraph")


def test_the_template_declares_exactly_the_declared_symbols():
    from pathlib import Path

    template = (Path(__file__).resolve().parents[2] / "templates" / "report.tex.j2").read_text()
    for ch in TEX_UNICODE:
        assert f"{ord(ch):04X}" in template.upper(), ch
