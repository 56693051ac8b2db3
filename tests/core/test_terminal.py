"""Formulas for a terminal (derivations.core.terminal): readable text, never LaTeX source."""
import sympy as sp

from derivations.core.printing import Prose
from derivations.seed.symbols import Z_dT
from derivations.core.terminal import latex_text, pretty, prose_text


def test_names_are_the_report_names_in_unicode():
    assert latex_text(r"\hat{\dot{e}}") == "ė̂"
    assert latex_text(r"\delta_{T_c}") == "δ_T_c"
    assert latex_text(r"\mathrm{DELTC}") == "DELTC"


def test_a_fraction_keeps_its_grouping_on_one_line():
    assert latex_text(r"\frac{K (z - 1)}{T z^{2}}") == "(K (z - 1))/(T z²)"
    assert latex_text(r"z^{-1}") == "z⁻¹" and latex_text(r"e^{-aT}") == "e^-aT"


def test_pretty_lays_out_an_equation_under_the_report_names():
    n = sp.Symbol("n")
    e = sp.IndexedBase(sp.Symbol(r"{\hat{\dot{e}}}{}"))
    text = pretty(sp.Eq(sp.IndexedBase(sp.Symbol(r"{\delta_{T_c}}{}"))[n + 1], 2 * Z_dT * e[n + 1] / sp.Symbol("T")))
    assert "δ_T_c[n + 1] =" in text and "ė̂[n + 1]" in text and "─" in text
    assert "\\" not in text and "{" not in text


def test_prose_text_converts_only_the_formulas():
    assert prose_text(Prose("the ideal $1/s^2$, as printed")) == "the ideal 1/s², as printed"
    assert prose_text("a price of $5") == "a price of $5"     # an unpaired $ is no formula
