"""Formulas for a terminal (``build.py audit``, ``compare``'s text): readable text, not LaTeX.

An expression is laid out by sympy's pretty printer (fractions over a bar, powers raised) with
every symbol under its report name, turned from LaTeX into Unicode text by pylatexenc
(``\\hat{\\dot{e}}`` -> ``ė̂``, ``\\delta_{T_c}`` -> ``δ_T_c``) and printed as it stands, so a
name reads as the report's, not as sympy's internal spelling.  Text with ``$...$`` formulas
(:class:`~derivations.core.printing.Prose`) gets each formula converted the same way, a fraction
bracketed (``\\frac{a}{b}`` -> ``(a)/(b)``) so that its grouping survives on one line.

>>> from sympy import Symbol
>>> print(pretty(Symbol(r"\\hat{\\dot{e}}") / 2))
ė̂
─
2
>>> prose_text("the shift $z^{-1}$ and $\\\\frac{T}{2}$")
'the shift z⁻¹ and (T)/(2)'
"""
from __future__ import annotations

import functools
import re

import sympy as sp
from sympy.printing.pretty.pretty import PrettyPrinter
from sympy.printing.pretty.stringpict import prettyForm

from .printing import Math, Prose
from .symbols import LATEX_NAMES

__all__ = ["latex_text", "pretty", "prose_text"]


@functools.lru_cache(maxsize=1)
def _converter():
    from pylatexenc import latexwalker, macrospec
    from pylatexenc.latex2text import LatexNodes2Text, MacroTextSpec, get_default_latex_context_db

    db = get_default_latex_context_db().filter_context(keep_categories=None)
    db.add_context_category("delay-analysis", prepend=True, macros=[
        # one line keeps a fraction's grouping only with its parentheses
        MacroTextSpec("frac", simplify_repl="(%(1)s)/(%(2)s)"),
        MacroTextSpec("dfrac", simplify_repl="(%(1)s)/(%(2)s)"),
    ])
    walker_db = latexwalker.get_default_latex_context_db()
    walker_db.add_context_category("delay-analysis", prepend=True, macros=[
        macrospec.MacroSpec("frac", "{{"), macrospec.MacroSpec("dfrac", "{{")])
    return LatexNodes2Text(latex_context=db, math_mode="text"), walker_db


@functools.lru_cache(maxsize=4096)
def latex_text(tex: str) -> str:
    """A LaTeX formula (a name, a short formula) as Unicode text on one line."""
    from pylatexenc.latexwalker import LatexWalker

    text, walker_db = _converter()
    nodes, _, _ = LatexWalker(tex, latex_context=walker_db, tolerant_parsing=True).get_latex_nodes()
    flat = " ".join(text.nodelist_to_text(nodes).split())
    # an integer power as Unicode superscripts (s^2 -> s², z^-1 -> z⁻¹); others stay as ^x
    return re.sub(r"\^(-?[0-9]+)(?![0-9.])", lambda m: m.group(1).translate(_SUPERSCRIPTS), flat)


_SUPERSCRIPTS = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


class _Printer(PrettyPrinter):
    """sympy's pretty printer, a symbol printed as its report name in text, verbatim."""

    def _print_Symbol(self, e, bold_name=False):
        return prettyForm(latex_text(LATEX_NAMES.get(e.name, e.name)))

    _print_Dummy = _print_Symbol

    def _print_IndexedBase(self, e):
        return self._print(e.label)

    def _print_Indexed(self, e):
        # x[n + 1], the difference equations' sequences, on one line
        indices = ", ".join(sp.sstr(i) for i in e.indices)
        return prettyForm(f"{self._print(e.base.label)}[{indices}]")


def pretty(expr) -> str:
    """``expr`` laid out in Unicode text (sympy's pretty printer, the report's symbol names)."""
    return _Printer({"use_unicode": True, "wrap_line": False}).doprint(expr)


def prose_text(text) -> str:
    """Text with ``$...$`` formulas (a :class:`Prose` or its source) with every formula as text."""
    try:
        prose = text if isinstance(text, Prose) else Prose(str(text))
    except ValueError:      # an unpaired $: the text has no formulas, it is shown as written
        return str(text)
    return "".join(latex_text(q.tex) if isinstance(q, Math) else q for q in prose.parts)
