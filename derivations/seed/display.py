"""The seed's ASCII notation shown as mathematics: its text as :class:`~derivations.core.printing.Prose`.

Some of the seed's text must stay as it is written: the quantities and notes of
``checks.json`` (a published file whose bytes are pinned) and the titles, descriptions and
notes of its configurations (plain text, as any user's configuration is).  They write the
report's symbols in ASCII (``(GM_0)^T``, ``delta_Tc``, ``d_c``).  :func:`display` shows that
text to a reader with those symbols typeset, by the fixed list :data:`NOTATION` of the seed's
own spellings -- a lookup, not a parser: a spelling not in the list stays text, and
``tests/report/test_report.py`` scans the built report for any ASCII mathematics left over.
"""
from __future__ import annotations

import re
from functools import lru_cache

from ..core.printing import Prose

__all__ = ["NOTATION", "PROSE_KEYS", "CODE_KEYS", "display", "displayed"]

#: The seed's ASCII spellings (in its registry, its case modules and its configurations) and
#: the LaTeX each stands for (Table 8's symbols; Eq. 15's loop; Eq. 14's normalisation).
NOTATION = {
    "[1 + G_1^T (GM_0)^T]^{-1}": r"\left[1 + G_1^T (GM_0)^T\right]^{-1}",
    "[1 + G_1^T (GM_0)^T]^-1": r"\left[1 + G_1^T (GM_0)^T\right]^{-1}",
    "[1 + G_1 (GM_0)^T]^{-1}": r"\left[1 + G_1 (GM_0)^T\right]^{-1}",
    "(GM_0)^T [1 + G_1 (GM_0)^T]^{-1} G_1": r"(GM_0)^T \left[1 + G_1 (GM_0)^T\right]^{-1} G_1",
    "G_2^T M_0^T G_1^T": r"G_2^T M_0^T G_1^T",
    "(GM_0)^T": r"(GM_0)^T",
    "d^T/d_c^T": r"d^T/d_c^T",
    "delta_Tc/(d_c - d)": r"\delta_{T_c}/(d_c - d)",
    "d/(d_c - d)": r"d/(d_c - d)",
    "delta_Tc/d_c": r"\delta_{T_c}/d_c",
    "delta_Tc/e": r"\delta_{T_c}/e",
    "e/(d_c - d)": r"e/(d_c - d)",
    "d/delta_Tc": r"d/\delta_{T_c}",
    "d/d_c": r"d/d_c",
    "(d_c - d)/z": r"(d_c - d)/z",
    "z delta_Tc": r"z\,\delta_{T_c}",
    "z delta_T": r"z\,\delta_T",
    "delta_Tc": r"\delta_{T_c}",
    "delta_T'": r"\delta_T'",
    "delta_T": r"\delta_T",
    "Z_deltaT": r"Z_{\delta_T}",
    "Z_w": r"Z_w",
    "d_c^T": r"d_c^T",
    "d^T": r"d^T",
    "d_c": r"d_c",
    "G_1(z)": r"G_1(z)",
    "G_2(z)": r"G_2(z)",
    "G_1^T": r"G_1^T",
    "G_1": r"G_1",
    "G_2": r"G_2",
    "M_0(s)": r"M_0(s)",
    "M_0": r"M_0",
    "T_L": r"T_L",
    "e_{n+1}": r"e_{n+1}",
    "z e_p": r"z\,e_p",
    "e_p": r"e_p",
    "d''_p": r"\ddot{d}_p",
    "d'_p": r"\dot{d}_p",
    "e^{-aT}": r"e^{-aT}",
    "s^2 d": r"s^2 d",
    "0.3^2 sqrt(2)": r"0.3^2\sqrt{2}",
    "0.3^2 sqrt 2": r"0.3^2\sqrt{2}",
    "[a; b]_z": r"[a; b]_z",
    "Y_u + Y_c V_u/(1 - V_c)": r"Y_u + Y_c V_u/(1 - V_c)",
    "d = M_0 [1 + G]^{-1} G d_c^T": r"d = M_0 \left[1 + G\right]^{-1} G\, d_c^T",
    "[1 + G]^{-1} G": r"\left[1 + G\right]^{-1} G",
    # Case 4 (Table 15): the vector switches W_n, the lifted elements, Sec. III's printed forms
    "[W_3* G_1 W_3]^T": r"[W_3^* G_1 W_3]^T",
    "[W_2* G_2 W_2]^T": r"[W_2^* G_2 W_2]^T",
    "[W_2* G_3 W_2]^T": r"[W_2^* G_3 W_2]^T",
    "W_3* G_1 W_3": r"W_3^* G_1 W_3",
    "[W_2* G_4 W_2]^T": r"[W_2^* G_4 W_2]^T",
    "[W_2* G_5 W_2]^T": r"[W_2^* G_5 W_2]^T",
    "(W_2* M_3 W_3)^T": r"(W_2^* M_3 W_3)^T",
    "(W_3* M_2 W_2)^T": r"(W_3^* M_2 W_2)^T",
    "W_3* M_2 W_2": r"W_3^* M_2 W_2",
    "G_2^{T/2}": r"G_2^{T/2}",
    "G_3^{T/2}": r"G_3^{T/2}",
    "G_4^{T/2}": r"G_4^{T/2}",
    "G_5^{T/2}": r"G_5^{T/2}",
    "W_2* M_3 W_3": r"W_2^* M_3 W_3",
    "G_1^{T/3}": r"G_1^{T/3}",
    "[1 e^{-sT/3} e^{-2sT/3}]": r"[1\; e^{-sT/3}\; e^{-2sT/3}]",
    "[[p, e^{-aT/2}], [e^{-aT/2} p, p]]": r"\begin{bmatrix} p & e^{-aT/2} \\ e^{-aT/2} p & p \end{bmatrix}",
    "p = z^6 = e^{-sT}": r"p = z^6 = e^{-sT}",
    "1 - e^{-aT/2}": r"1 - e^{-aT/2}",
    "1 - e^{-aT}": r"1 - e^{-aT}",
    "p - e^{-aT}": r"p - e^{-aT}",
    "e^{-sT/6}": r"e^{-sT/6}",
    "e^{-sT/3}": r"e^{-sT/3}",
    "e^{-2sT/3}": r"e^{-2sT/3}",
    "e^{-sT}": r"e^{-sT}",
    "e^{sT}": r"e^{sT}",
    "p = e^{sT}": r"p = e^{sT}",
    "(a_0*z_3 - a_1)/z_3**2": r"(a_0 z_3 - a_1)/z_3^2",
    "(a_0 z_3 - a_1)/z_3": r"(a_0 z_3 - a_1)/z_3",
    "-(a_1/p)": r"-(a_1/p)",
    "-(a_1)": r"-(a_1)",
    "z_3^-1": r"z_3^{-1}",
    "z_2^-1": r"z_2^{-1}",
    ".../z^2": r"\ldots/z^2",
    "a_0": r"a_0",
    "a_1": r"a_1",
    "b_1": r"b_1",
    "b_2": r"b_2",
    "G_3": r"G_3",
}


@lru_cache(maxsize=1)
def _pattern() -> re.Pattern:
    # longest first, so that d_c^T is read before d_c; never inside a longer name
    keys = sorted(NOTATION, key=len, reverse=True)
    return re.compile(r"(?<![\w\\$])(?:" + "|".join(re.escape(k) for k in keys) + r")(?![\w])")


def display(text) -> Prose:
    """``text`` (a ``str``, or a :class:`Prose` whose formulas are kept) with the seed's
    ASCII notation typeset.

    >>> display("gain of (GM_0)^T, cost $5").tex
    'gain of \\\\((GM_0)^T\\\\), cost \\\\$5'
    >>> display("the factor a before delta_Tc lost").plain
    'the factor a before \\\\delta_{T_c} lost'
    """
    if isinstance(text, Prose):
        pieces = re.split(r"(?<!\\)(\$[^$]*(?<!\\)\$)", text.source)
    else:
        pieces = [Prose.quote(text)]
    out = []
    for piece in pieces:
        if piece.startswith("$") and piece.endswith("$") and len(piece) > 1 and isinstance(text, Prose):
            out.append(piece)
        else:
            out.append(_pattern().sub(lambda m: "$" + NOTATION[m.group()] + "$", piece))
    return Prose("".join(out))


#: The keys of section data whose text a reader reads as prose (never code: FORTRAN, file
#: names, check ids and configuration keys are under other keys).
PROSE_KEYS = frozenset({"title", "description", "text", "source", "caption", "intro", "quantity", "note",
                        "action", "where", "findings", "reading", "group", "cite", "notes", "hold_note",
                        "cause"})


#: Keys whose values are code or files as written (program and configuration listings).
CODE_KEYS = frozenset({"lines", "listings", "config", "fortran", "fortran_tex", "printed"})


def displayed(obj, key: str | None = None):
    """``obj`` (section data: dicts, lists, strings, formulas) with :func:`display` applied to
    the prose under :data:`PROSE_KEYS`; every other value is returned as it is."""
    if isinstance(obj, dict):
        return {k: v if k in CODE_KEYS else displayed(v, k) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(displayed(v, key) for v in obj)
    if key in PROSE_KEYS and (isinstance(obj, Prose) or (type(obj) is str)):
        shown = display(obj)
        return obj if not isinstance(obj, Prose) and shown.source == Prose.quote(obj) else shown
    return obj
