"""One printing boundary: sympy's LaTeX printer for every formula, MathML derived from it.

The LaTeX printer is sympy's own, told the report's symbol names
(:data:`derivations.core.symbols.LATEX_NAMES`); HTML gets MathML converted from that same
LaTeX by ``latex2mathml``, so the two formats cannot drift apart.
"""
import re

import sympy as sp
from latex2mathml.converter import convert as _latex_to_mathml

from .symbols import LATEX_NAMES

__all__ = ["to_latex", "to_mathml", "escape_latex", "Math", "Prose", "Transcribed", "ILLEGIBLE", "configured"]


class _SymbolNames(dict):
    """sympy's ``symbol_names`` setting, read by the symbol's name (:data:`LATEX_NAMES`)."""

    def __contains__(self, q):
        return getattr(q, "name", None) in LATEX_NAMES

    def __getitem__(self, q):
        return LATEX_NAMES[q.name]

    def get(self, q, default=None):
        return LATEX_NAMES.get(getattr(q, "name", None), default)


_SYMBOL_NAMES = _SymbolNames()


def to_latex(expr, **settings) -> str:
    """LaTeX for a sympy object, with the report's symbol names.

    >>> print(to_latex(sp.Symbol("Z_deltaT", real=True) * sp.Symbol("Delta", positive=True)))
    \\Delta Z_{\\delta_T}
    """
    settings.setdefault("symbol_names", _SYMBOL_NAMES)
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
    # a caret as the ASCII glyph (copied from the PDF as "^"), never the circumflex accent \^{}
    "#": r"\#", "^": r"\textasciicircum{}", "_": r"\_", "%": r"\%", "~": r"\textasciitilde{}",
}
_LATEX_RE = re.compile("|".join(re.escape(k) for k in _LATEX_SPECIALS))


def escape_latex(text) -> str:
    """Escape text that is not ours (titles, program variable names) for LaTeX: shown as written,
    so ``--`` stays two hyphens (``build.py --full``), never TeX's en dash ligature.

    >>> escape_latex("build.py --full, 50%")
    'build.py -{}-full, 50\\\\%'
    """
    escaped = _LATEX_RE.sub(lambda m: _LATEX_SPECIALS[m.group()], str(text))
    return escaped.replace("--", "-{}-").replace("--", "-{}-")


class Prose:
    """Text with inline formulas written as LaTeX between ``$`` signs, for both formats.

    The derivations' own step descriptions and captions carry their mathematics this way
    (``"$z^{-n}$ to $n$"``), so a reader sees typeset formulas, never ASCII ``^``, ``_`` or
    ``exp(...)``; text that is not ours (a user's title) stays a plain ``str`` and is escaped.
    ``.tex`` is LaTeX (text escaped, formulas in ``$...$``), ``__html__`` is HTML with MathML,
    ``.plain`` is the text with the formulas' LaTeX source (an ``alt`` attribute, a log line);
    ``.source`` is the text as written.  ``\\$`` is a literal dollar: :meth:`quote` text that is
    not ours (a configuration's title) before putting it into a Prose string.

    >>> print(Prose("the shift $z^{-1}$ of x_1").tex)
    the shift \\(z^{-1}\\) of x\\_1
    >>> Prose("no formula").plain
    'no formula'
    """

    __slots__ = ("parts", "source")

    def __init__(self, text: str):
        self.source = str(text)
        pieces = re.split(r"(?<!\\)\$", self.source)
        if len(pieces) % 2 == 0:
            raise ValueError(f"unbalanced $ in {text!r}")
        self.parts = tuple(Math(q) if k % 2 else q.replace("\\$", "$")
                           for k, q in enumerate(pieces) if q)

    @staticmethod
    def quote(text) -> str:
        """``text`` with its dollars escaped: shown as written, never read as a formula."""
        return str(text).replace("$", "\\$")

    @property
    def tex(self) -> str:
        # \( \) rather than $: robust in moving arguments, and no $ next to text that is not ours
        return "".join(f"\\({q.tex}\\)" if isinstance(q, Math) else escape_latex(q) for q in self.parts)

    @property
    def plain(self) -> str:
        return "".join(q.tex if isinstance(q, Math) else q for q in self.parts)

    def __html__(self) -> str:
        from markupsafe import escape
        return "".join(q.mathml if isinstance(q, Math) else str(escape(q)) for q in self.parts)

    def __str__(self) -> str:
        return self.plain

    def __repr__(self):
        return f"Prose({self.plain!r})"


def configured(text):
    """A configuration's own text (a title): its ``$...$`` formulas set as mathematics, as the
    derivations' :class:`Prose` is, the rest shown as written; text without a ``$`` stays a
    ``str``.  The configuration reader has checked every formula against its LaTeX grammar
    (:func:`derivations.program.config.check_latex`) and refused an unpaired ``$``.

    >>> print(configured("loop $d/d_c$").tex)
    loop \\(d/d_c\\)
    >>> configured("x/u")
    'x/u'
    """
    return Prose(text) if isinstance(text, str) and "$" in text else text


#: What a reader sees where the transcription holds a glyph the PDF's fonts cannot set.
ILLEGIBLE = "illegible in the transcription"
#: Glyphs of damaged OCR cells that LaTeX can set, beyond :data:`~derivations.core.text.TEX_UNICODE`.
_OCR_TEX = {"•": r"\textbullet{}", "·": r"\textperiodcentered{}"}


class Transcribed(str):
    """Text exactly as the OCR transcription holds it, damaged cells included (Table 2).

    The PDF sets a glyph where its fonts have it (Latin-1, the declared symbols, Greek letters,
    a bullet) and a run of the others as the placeholder :data:`ILLEGIBLE`; the HTML follows the
    same rule (a browser without the font would show empty boxes), each other glyph kept in its
    element's ``data-glyph`` and titled with its Unicode name.  Never a code point in brackets.

    >>> print(Transcribed("\u1270 \u2022 \u1270").tex)
    \\allowbreak{}\\textnormal{\\emph{(illegible in the transcription)}}\\allowbreak{} \\textbullet{} \\allowbreak{}\\textnormal{\\emph{(illegible in the transcription)}}\\allowbreak{}
    >>> print(Transcribed("\u03b1 1").tex)
    \\(\\alpha\\) 1
    """

    __slots__ = ()

    @staticmethod
    def _glyph_tex(ch: str) -> str | None:
        import unicodedata
        from .text import settable
        if ch in _OCR_TEX:
            return _OCR_TEX[ch]
        if settable(ch):
            return escape_latex(ch)
        name = unicodedata.name(ch, "")
        if name.startswith("GREEK SMALL LETTER ") and len(name.split()) == 4:
            return "\\(\\" + name.split()[-1].lower() + "\\)"
        return None

    @property
    def tex(self) -> str:
        out, run = [], False
        for ch in self:
            glyph = self._glyph_tex(ch)
            if glyph is None:
                if not run:
                    out.append(r"\allowbreak{}\textnormal{\emph{(" + ILLEGIBLE + r")}}\allowbreak{}")
                run = True
            else:
                run = False
                out.append(glyph)
        return "".join(out)

    def __html__(self) -> str:
        # the PDF's rule: a glyph no font of the report is known to have (Debian's chromium has no
        # Ethiopic font) is the same note as in the PDF; the glyph and its name stay in the element
        import unicodedata
        from markupsafe import escape
        return "".join(
            f'<span class="ocr" title="{ILLEGIBLE}: U+{ord(ch):04X} {unicodedata.name(ch, "")}" '
            f'data-glyph="{escape(ch)}"><em>({ILLEGIBLE})</em></span>'
            if ord(ch) > 0xFF and self._glyph_tex(ch) is None else str(escape(ch)) for ch in self)
