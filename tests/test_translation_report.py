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
from translation_cache import translated

META = {"title": "t", "subtitle": "s", "abstract": "a"}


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
    assert all(q["check"] == "exact" for q in cases[1]["ledgers"][-1]["steps"])   # the seed's G(z)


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


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("latexmk") is None, reason="latexmk not installed")
def test_the_section_compiles(section, tmp_path):
    names = build_report([section], META, out_dir=tmp_path / "report", extra=[], progress=lambda m: None)
    assert "report.pdf" in names and (tmp_path / "report" / "report.pdf").stat().st_size > 10000
