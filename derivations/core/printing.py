"""One printing boundary: sympy's LaTeX printer for every formula, MathML derived from it.

The LaTeX printer is sympy's own, told the report's symbol names
(:data:`derivations.core.symbols.LATEX_NAMES`); HTML gets MathML converted from that same
LaTeX by ``latex2mathml``, so the two formats cannot drift apart.
"""
import re

import sympy as sp
from latex2mathml.converter import convert as _latex_to_mathml

from .symbols import LATEX_NAMES

__all__ = ["to_latex", "to_mathml", "escape_latex", "Math"]


def to_latex(expr, **settings) -> str:
    """LaTeX for a sympy object, with the report's symbol names."""
    settings.setdefault("symbol_names", LATEX_NAMES)
    return sp.latex(expr, **settings)


def to_mathml(latex: str, display: bool = False) -> str:
    """Presentation MathML for a LaTeX formula (no network, no script)."""
    return _latex_to_mathml(latex, display="block" if display else "inline")


class Math:
    """A formula ready for both formats: ``.tex`` for LaTeX, ``.mathml`` for HTML."""

    __slots__ = ("tex", "mathml")

    def __init__(self, tex: str):
        self.tex = tex
        self.mathml = to_mathml(tex)

    @classmethod
    def of(cls, expr, **settings) -> "Math":
        return cls(to_latex(expr, **settings))

    def __html__(self) -> str:
        return self.mathml

    def __repr__(self):
        return f"Math({self.tex!r})"


_LATEX_SPECIALS = {
    "\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&",
    "#": r"\#", "^": r"\^{}", "_": r"\_", "%": r"\%", "~": r"\textasciitilde{}",
}
_LATEX_RE = re.compile("|".join(re.escape(k) for k in _LATEX_SPECIALS))


def escape_latex(text) -> str:
    """Escape text that is not ours (titles, program variable names) for LaTeX."""
    return _LATEX_RE.sub(lambda m: _LATEX_SPECIALS[m.group()], str(text))
