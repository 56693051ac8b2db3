"""The report build: both formats, their content, escaping, and all-or-nothing output."""
import json
from html.parser import HTMLParser
from pathlib import Path

import pytest

import build
from derivations.core.printing import Math, escape_latex
from derivations.report.render import ReportBuildError, Section, html_environment, latex_environment

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "pi_euler" / "system.toml"


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("build") / "report"
    assert build.main(["--out", str(out)]) == 0
    return out


class _Tables(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.maths, self.scripts, self.rows = [], 0, 0, 0

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.append(attrs["id"])
        self.maths += tag == "math"
        self.scripts += tag == "script"
        self.rows += tag == "tr"


@pytest.mark.slow  # a full report build
def test_pdf_has_the_sections_and_check_table(built):
    from pypdf import PdfReader

    reader = PdfReader(built / "report.pdf")
    assert len(reader.pages) >= 8
    text = "\n".join(page.extract_text() for page in reader.pages)
    for phrase in ("Case 1", "Case 2", "Case 3", "Published values against regenerated values",
                   "Errata", "case1.gm0.gain", "transcription", "disagrees"):
        assert phrase in text


@pytest.mark.slow  # a full report build
def test_html_is_offline_and_holds_the_check_table(built):
    html = (built / "report.html").read_text()
    parser = _Tables()
    parser.feed(html)
    assert "check-table" in parser.ids and "errata-table" in parser.ids
    assert parser.maths > 50 and parser.scripts == 0
    assert "http://" not in html.replace("http://www.w3.org/1998/Math/MathML", "")
    assert "https://" not in html


@pytest.mark.slow  # a full report build
def test_checks_json_rows(built):
    rows = json.loads((built / "checks.json").read_text())
    assert {tuple(sorted(r)) for r in rows} == {("computed", "id", "note", "published", "quantity", "status", "where")}
    assert {r["status"] for r in rows} <= {"agrees", "transcription", "disagrees"}
    ids = [r["id"] for r in rows]
    assert len(ids) == len(set(ids)) and "case3.CL.pair1" in ids


@pytest.mark.slow  # a full report build
def test_rebuild_gives_the_same_bytes(built, tmp_path):
    again = tmp_path / "report"
    assert build.main(["--out", str(again)]) == 0
    for name in ("report.tex", "report.html", "checks.json", "report.pdf"):
        assert (again / name).read_bytes() == (built / name).read_bytes(), name


def test_failed_build_leaves_the_report_untouched(tmp_path, monkeypatch, capsys):
    out = tmp_path / "report"
    out.mkdir()
    (out / "report.html").write_text("old")
    import derivations.report.render as report

    def fail(tex, artifacts):
        raise ReportBuildError("LaTeX failed: ! Undefined control sequence.")

    monkeypatch.setattr(report, "_compile_pdf", fail)
    monkeypatch.setattr(report.shutil, "which", lambda name: "/usr/bin/latexmk")
    assert build.main(["--config", str(EXAMPLE), "--out", str(out)]) == 1  # the small example: same pipeline
    assert (out / "report.html").read_text() == "old" and sorted(p.name for p in out.iterdir()) == ["report.html"]
    assert "left untouched" in capsys.readouterr().err


def test_without_latexmk_html_is_written_and_one_line_says_why(tmp_path, monkeypatch, capsys):
    import derivations.report.render as report

    monkeypatch.setattr(report.shutil, "which", lambda name: None)
    out = tmp_path / "report"
    assert build.main(["--config", str(EXAMPLE), "--out", str(out)]) == 0
    assert (out / "report.html").exists() and not (out / "report.pdf").exists()
    err = capsys.readouterr().err
    assert "latexmk not found" in err and "apt-get install latexmk" in err and "Traceback" not in err


def test_foreign_strings_are_escaped_in_both_formats():
    title = r"Rate_50% & {x} #1 $ <script>"
    section = Section("s", title, "c")
    tex = latex_environment().from_string("((( section.title ))) ((( m )))").render(section=section, m=Math("x^2"))
    assert tex == escape_latex(title) + " x^2"
    assert r"\_" in tex and r"\%" in tex and r"\&" in tex
    html = html_environment().from_string("{{ section.title }} {{ m }}").render(section=section, m=Math("x^2"))
    assert "<script>" not in html and "&lt;script&gt;" in html and "<math" in html


#: The widest line the PDF may set past the text width, in TeX points (1 pt = 0.35 mm): a
#: table cell or formula this much into the margin still reads as aligned.
OVERFULL_LIMIT_PT = 8.0


def _latex_log(built, tmp_path) -> str:
    """The LaTeX log of compiling the built report.tex (with its figures) as the build does."""
    import shutil
    import subprocess

    shutil.copy(built / "report.tex", tmp_path / "report.tex")
    shutil.copytree(built / "figures", tmp_path / "figures")
    subprocess.run(["latexmk", "-pdf", "-no-shell-escape", "-interaction=nonstopmode", "report.tex"],
                   cwd=tmp_path, capture_output=True, check=True)
    return (tmp_path / "report.log").read_text(encoding="utf-8", errors="replace")


@pytest.mark.slow  # a full report build and a LaTeX run
def test_no_line_runs_past_the_margin(built, tmp_path):
    import re

    log = _latex_log(built, tmp_path)
    widths = [(float(w), where) for w, where in
              re.findall(r"Overfull \\hbox \(([0-9.]+)pt too wide\) (in .*? at lines [0-9-]+)", log)]
    too_wide = [f"{w:.1f}pt {where}" for w, where in widths if w > OVERFULL_LIMIT_PT]
    assert not too_wide, f"{len(too_wide)} lines wider than {OVERFULL_LIMIT_PT} pt: " + "; ".join(too_wide[:10])


@pytest.mark.slow  # a full report build
def test_pdf_metadata_and_bookmarks_come_from_the_report(built):
    from pypdf import PdfReader

    from derivations.seed.contents import META, SECTION_KEYS

    reader = PdfReader(built / "report.pdf")
    info = reader.metadata
    assert (info.title, info.author, info.subject) == (META["title"], META["author"], META["subject"])
    assert info["/Keywords"] == ", ".join(META["keywords"])
    top = [o.title for o in reader.outline if not isinstance(o, list)]
    assert len(top) == len(SECTION_KEYS) and "Errata" in top[0]  # the errata lead
