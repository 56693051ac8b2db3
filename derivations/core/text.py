"""Text a user supplies (titles, descriptions, comments): what the report can set, checked once.

The report is typeset by pdfLaTeX with T1 fonts, so it sets printable Latin-1 and the few
symbols declared in :data:`TEX_UNICODE` (the report's template declares exactly these).
Anything else -- a CJK title, an emoji in a comment, a control character, a blank line in
a one-line title, a line of 200,000 characters -- is refused here, where the error can
name the configuration key or the file and line, never discovered later by LaTeX.
"""
from __future__ import annotations

import unicodedata

from .errors import InputError

__all__ = ["TEX_UNICODE", "check_text", "settable", "MAX_LINE", "MAX_TEXT"]

#: Characters beyond Latin-1 that the report declares for pdfLaTeX, and how it sets them.
TEX_UNICODE = {"≤": r"\le", "≥": r"\ge", "−": r"-", "×": r"\times", "√": r"\surd", "δ": r"\delta",
               "Δ": r"\Delta", "ω": r"\omega", "π": r"\pi", "±": r"\pm", "∞": r"\infty", "≈": r"\approx"}
#: The longest line and the longest text accepted (TeX's input buffer holds 200,000 characters).
MAX_LINE = 2000
MAX_TEXT = 50_000


def settable(ch: str) -> bool:
    """Whether the report can set ``ch``: printable Latin-1 or a declared symbol."""
    code = ord(ch)
    return 0x20 <= code <= 0x7E or 0xA0 <= code <= 0xFF or ch in TEX_UNICODE


def _describe(ch: str) -> str:
    name = unicodedata.name(ch, "")
    return f"U+{ord(ch):04X}" + (f" {name}" if name else "")


def check_text(text: str, where: str, *, lines: str = "one", located: bool = False) -> str:
    """``text`` unchanged if the report can set it, else :class:`InputError` at ``where``.

    Parameters
    ----------
    lines : ``"one"`` (a title: no line breaks), ``"paragraph"`` (line breaks, no blank
        line) or ``"many"`` (a program file: any lines).
    located : name the line (``where:line``) and column of a bad character, for files.

    >>> check_text("Case 3: T = 50 ms, Δ = 0.5", "cfg: title")
    'Case 3: T = 50 ms, Δ = 0.5'
    >>> check_text("中", "cfg: title")
    Traceback (most recent call last):
    ...
    derivations.core.errors.InputError: cfg: title: character U+4E2D CJK UNIFIED IDEOGRAPH-4E2D cannot be set in the report (printable Latin-1 and ≤ ≥ − × √ δ Δ ω π ± ∞ ≈ only)
    """
    if len(text) > MAX_TEXT:
        raise InputError(where, f"{len(text)} characters: too long (at most {MAX_TEXT})")
    rows = text.split("\n")
    if lines == "one" and len(rows) > 1:
        raise InputError(where, "a line break in a one-line text")
    if lines == "paragraph" and any(not q.strip() for q in rows[1:-1]):
        raise InputError(where, "a blank line: one paragraph is expected")
    for number, row in enumerate(rows, start=1):
        here = f"{where}:{number}" if located else where
        if len(row) > MAX_LINE:
            raise InputError(here, f"a line of {len(row)} characters: too long (at most {MAX_LINE})")
        for column, ch in enumerate(row, start=1):
            if ch == "\t" or settable(ch):
                continue
            at = f" in column {column}" if located else ""
            if unicodedata.category(ch) == "Cc" or ch == "\x7f":
                raise InputError(here, f"control character {_describe(ch)}{at}")
            raise InputError(here, f"character {_describe(ch)}{at} cannot be set in the report "
                                   f"(printable Latin-1 and {' '.join(TEX_UNICODE)} only)")
    return text
