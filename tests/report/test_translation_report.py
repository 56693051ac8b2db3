"""The translation section: data for the templates, and both renderings."""
import shutil
import textwrap

import pytest

from derivations.program.config import load_configuration
from derivations.seed.sources import BUILTIN
from derivations.core.printing import Math
from derivations.report.render import Section, build_report, render
from derivations.report.translation import build_sections, translation_section
from derivations.seed.translation import seed_comparison
from tests.translation_cache import translated

META = {"title": "t", "subtitle": "s", "abstract": "a"}
ACC = "      SUBROUTINE P\n      Y=Y+G*U\n      END\n"


@pytest.fixture(scope="module")
def section():
    return translation_section([translated(k) for k in BUILTIN], list(BUILTIN),
                               [[seed_comparison(k, translated(k))] for k in BUILTIN])


def test_section_data(section):
    assert isinstance(section, Section) and section.key == "translation"
    cases = section.data["cases"]
    assert [c["key"] for c in cases] == list(BUILTIN)
    row = cases[1]["computers"][0]["rows"][4]
    assert row["where"] == "engine.f:6" and row["fortran"] == "DELT=EXP(-A*DT)*DELT+(1-EXP(-A*DT))*DELTC"
    assert isinstance(row["difference"], Math) and isinstance(row["z"], Math)
    assert [c["name"] for c in cases[2]["computers"]] == ["FCC", "SIM"]
    assert any("DELIC" in q["text"] for q in cases[2]["corrections"])
    assert cases[0]["plant"] and cases[0]["transfer"][0]["numeric"] is not None
    # the ledgers follow the results, in Section.ledgers, each under its configuration's title
    case2 = [l for l in section.ledgers if l["group"] == cases[1]["title"]]
    assert case2 and all(q["check"] == "exact" for q in case2[-1]["steps"])   # the seed's G(z)


def test_both_renderings(section):
    tex, html = render([section], META)
    assert r"\section{Mechanical translation of the programs (Sec. II.D)}" in tex
    assert r"\texttt{control.f:8}" in tex and r"\begin{longtable}" in tex
    assert "<h2>Mechanical translation of the programs (Sec. II.D)</h2>" in html
    assert "DELTC=RK*(TL*EDOTHT+E)" in html and "<math" in html


def test_a_users_names_and_titles_are_escaped(tmp_path):
    (tmp_path / "p.f").write_text("      SUBROUTINE P\n      Y=Y+G*U\n      END\n")
    (tmp_path / "c.toml").write_text(textwrap.dedent(r"""
        title = "<script>x</script> & 100% $y$ \\input{/etc/passwd}"
        [parameters]
        G = { symbol = "g", value = 0.5 }
        DT = { symbol = "T", value = 0.1 }
        [computer.C]
        frame_time = "DT"
        programs = ["p.f"]
        calls = ["P"]
        reads = { U = "outside" }
        writes = ["Y"]
        [transfer.H]
        title = "<b>bold</b> & #"
        output = "Y"
        input = "U"
        """))
    sections = build_sections(load_configuration(tmp_path / "c.toml"))
    tex, html = render(sections, META)
    assert r"\textbackslash{}input" in tex and r"100\%" in tex and r"\&" in tex
    assert "<script>" not in html and "&lt;script&gt;" in html and "<b>bold" not in html


def test_labels_are_anchors_whatever_the_file_name(tmp_path):
    # a label is read inside \csname: an escaped underscore there is a fatal LaTeX error
    import re

    tex, _ = render(_user(tmp_path, ACC, name="lead_lag_v2.toml"), META)
    labels = re.findall(r"\\label\{([^}]*)\}", tex)
    assert "translation-lead-lag-v2" in labels
    assert all(re.fullmatch(r"[A-Za-z0-9:-]+", q) for q in labels), labels


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("latexmk") is None, reason="latexmk not installed")
def test_an_underscored_configuration_compiles(tmp_path):
    names = build_report(_user(tmp_path, ACC, name="lead_lag_v2.toml"), META, out_dir=tmp_path / "report", extra=[], progress=lambda m: None)
    assert "report.pdf" in names


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("latexmk") is None, reason="latexmk not installed")
def test_the_section_compiles(section, tmp_path):
    names = build_report([section], META, out_dir=tmp_path / "report", extra=[], progress=lambda m: None)
    assert "report.pdf" in names and (tmp_path / "report" / "report.pdf").stat().st_size > 10000


def _user(tmp_path, program, toml_extra="", title_computer="", name="c.toml"):
    """A user's one-computer configuration (file ``name``: its key names the section's label)."""
    (tmp_path / "p.f").write_text(program)
    (tmp_path / name).write_text(textwrap.dedent(f"""
        title = "user"
        [parameters]
        G = {{ symbol = "g", value = 0.5 }}
        DT = {{ symbol = "T", value = 0.1 }}
        [computer.CPU]
        {title_computer}
        frame_time = "DT"
        programs = ["p.f"]
        calls = ["P"]
        reads = {{ U = "outside" }}
        writes = ["Y"]
        [transfer.H]
        output = "Y"
        input = "U"
        """) + toml_extra)
    return build_sections(load_configuration(tmp_path / name))


def test_a_zero_transfer_function_names_the_statement_and_its_note(tmp_path):
    sections = _user(tmp_path, "      SUBROUTINE P\n      V=1/2*U\n      Y=Y+G*V\n      END\n")
    [tf] = sections[0].data["cases"][0]["transfer"]
    assert tf["zero"] and tf["numeric"] is None and tf["figure"] is None
    [cause] = tf["causes"]
    assert cause["where"] == "p.f:2" and cause["dropped"] == "U"
    assert any("integer division 1/2 truncates to 0" in q for q in cause["notes"])
    tex, html = render(sections, META)
    for text in (tex, html):
        assert "Identically zero" in text and "The statement that makes it so:" in text
        assert "p.f:2" in text and "integer division 1/2 truncates to 0" in text
        assert "How the compiler reads the programs" in text   # every program note, as a note


def test_a_nonzero_transfer_function_has_no_zero_note_and_a_figure(tmp_path):
    sections = _user(tmp_path, "      SUBROUTINE P\n      Y=Y+G*U\n      END\n")
    [tf] = sections[0].data["cases"][0]["transfer"]
    assert not tf["zero"] and tf["causes"] == [] and tf["figure"]["pdf"].endswith("_H_pole_zero.pdf")
    names = {a.name for a in sections[0].artifacts}
    assert {tf["figure"]["pdf"], tf["figure"]["svg"]} <= names
    tex, html = render(sections, META)
    assert "Identically zero" not in tex and tf["figure"]["pdf"].replace("_", r"\_") in tex
    assert tf["figure"]["svg"] in html


def test_sequence_field_notes_are_shown(tmp_path):
    line = "      Y=Y+G*U"
    sections = _user(tmp_path, "      SUBROUTINE P\n" + line + " " * (72 - len(line)) + "SEQ00020\n      END\n")
    notes = sections[0].data["cases"][0]["program_notes"]
    assert notes == [{"where": "p.f:2", "text": notes[0]["text"]}] and "SEQ00020" in notes[0]["text"]
    tex, html = render(sections, META)
    assert "columns 73-80 ignored" in tex and "columns 73-80 ignored" in html


def test_untitled_items_are_named_once(tmp_path):
    tex, html = render(_user(tmp_path, "      SUBROUTINE P\n      Y=Y+G*U\n      END\n"), META)
    assert r"\subsubsection*{\texttt{CPU}}" in tex and r"CPU (\texttt{CPU})" not in tex
    assert r"\texttt{H}:" in tex and r"\texttt{H}, H:" not in tex
    assert "<h4><code>CPU</code></h4>" in html and "<code>H</code>, H:" not in html
    assert "H: H" not in tex   # the ledger's step for the ratio
    titled, _ = render(_user(tmp_path, "      SUBROUTINE P\n      Y=Y+G*U\n      END\n",
                             title_computer='title = "Host"'), META)
    assert r"Host (\texttt{CPU})" in titled


def test_trivial_lines_are_dropped(section):
    tex, html = render([section], META)
    assert "{(GM_0)^T} = {(GM_0)^T}" not in tex   # in the transfer functions and in the ledgers
    gm0 = next(t for t in section.data["cases"][0]["transfer"] if t["name"] == "GM0")
    assert gm0["math"] == [] and gm0["numeric"] is not None


def test_a_long_fraction_is_split_into_numerator_and_denominator(tmp_path):
    import sympy as sp
    from derivations.report.translation import _shown
    from derivations.core.symbols import z

    label = sp.Symbol("H")
    long = sum(sp.Symbol(f"k_{i}") * z ** i for i in range(12)) / (z ** 13 - sp.Symbol("a"))
    shown = _shown(label, long)
    assert [str(q.lhs) for q in shown] == ["H", "N(z)", "D(z)"]
    assert sp.simplify(shown[1].rhs / shown[2].rhs - long) == 0
    assert _shown(label, 1 / (z - 1)) == [sp.Eq(label, 1 / (z - 1), evaluate=False)]


def test_displays_break_or_shrink():
    from derivations.report.render import latex_environment

    display = latex_environment().filters["display"]
    assert str(display(Math(r"x = a + b"))).startswith(r"\begin{dmath*}")
    wide = Math(r"x = \frac{" + " + ".join(f"k_{{{i}}} z^{{{i}}}" for i in range(30)) + "}{z - 1}")
    assert str(display(wide)) == r"\[\fitline{" + wide.tex + r"}\]"


def test_parameter_values_written_as_decimals_print_as_decimals():
    import sympy as sp
    from derivations.report.translation import _decimals

    assert _decimals(sp.Rational(6283185307179586, 500000000000000)) == sp.Float("12.566370614359172", 17)
    assert _decimals(sp.Rational(1, 20)) == sp.Rational(1, 20) and _decimals(sp.Rational(1, 3)) == sp.Rational(1, 3)


def test_wide_partial_fractions_are_shown_one_term_a_line():
    """A plant whose partial fractions are each wider than a line (two lightly damped modes with
    symbolic damping ratios) is shown as (GM_0)^T = R_1 + ... + R_k and each R_i on its own line,
    not as one hairline; the terms shown are the terms; a short sum stays on one line."""
    import sympy as sp
    from derivations.core.symbols import T, s, z
    from derivations.report.render import FRACTION_CHARS, widest_fraction
    from derivations.report.translation import _partial_fractions_shown
    from derivations.core.printing import to_latex
    from derivations.transforms.zoh import zoh_partial_fractions

    label = sp.Symbol("{(GM_0)^T}")
    w1, w2, z1, z2 = sp.symbols("omega_1 omega_2 zeta_1 zeta_2", positive=True)
    G = w1**2 * w2**2 / ((s**2 + 2 * z1 * w1 * s + w1**2) * (s**2 + 2 * z2 * w2 * s + w2**2))
    terms = zoh_partial_fractions(G, s, z, T)
    shown = _partial_fractions_shown(label, terms)
    assert len(shown) == len(terms) + 1
    assert shown[0].rhs == sp.Add(*[q.lhs for q in shown[1:]])
    assert [q.rhs for q in shown[1:]] == terms
    whole = len(to_latex(sp.Eq(label, sp.Add(*terms, evaluate=False), evaluate=False)))
    assert max(len(to_latex(q)) for q in shown) < whole / 2    # a line holds one term, not four
    short = zoh_partial_fractions(1 / (s + 1), s, z, T)
    (one,) = _partial_fractions_shown(label, short)
    assert widest_fraction(to_latex(one)) <= FRACTION_CHARS
    from derivations.report.translation import _partial_fractions_data
    assert _partial_fractions_data(label, short)["GM0_legible"]
    assert not _partial_fractions_data(label, terms)["GM0_legible"]    # the PDF says so; the HTML scrolls
