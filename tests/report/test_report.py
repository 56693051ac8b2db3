"""The report build: both formats, their content, escaping, and all-or-nothing output."""
import json
from html.parser import HTMLParser
from pathlib import Path

import pytest

import build
from derivations.core.printing import Math, escape_latex
from derivations.report.render import ReportBuildError, Section, anchor, html_environment, latex_environment

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pi_euler" / "system.toml"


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
    document = json.loads((built / "checks.json").read_text())
    rows = document["published"]
    assert {tuple(sorted(r)) for r in rows} == {("computed", "id", "note", "published", "quantity", "status", "where")}
    # every cross-check of every section, with its margin (issue 19 item 2)
    routes = [r for r in document["verifications"] if r["kind"] == "cross-check"]
    assert len(routes) >= 40 and all(r["ratio"] <= 0.01 for r in routes)
    assert {r["section"] for r in routes} >= {"case1", "case4", "beyond", "translation"}
    assert {r["status"] for r in rows} <= {"agrees", "transcription", "disagrees"}
    ids = [r["id"] for r in rows]
    assert len(ids) == len(set(ids)) and "case3.CL.pair1" in ids


@pytest.mark.slow  # a full report build
def test_no_errata_row_contradicts_its_status(built):
    # issue 21: a row "disagrees" whose cause said "within rounding"
    from derivations.seed.causes import likely_cause
    from tests.seed.test_causes import AGREEING

    rows = json.loads((built / "checks.json").read_text())["published"]
    disagreeing = [r for r in rows if r["status"] == "disagrees"]
    assert disagreeing
    for r in disagreeing:
        assert not any(word in likely_cause(r["note"]) for word in AGREEING), r["id"]


@pytest.mark.slow  # a full report build
def test_checks_json_matches_the_shipped_schema(built):
    from tests.report.test_checks_file import validate

    validate(json.loads((built / "checks.json").read_text()))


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


@pytest.mark.slow  # full report builds and LaTeX runs
@pytest.mark.parametrize("view", ["summary", "full"])
def test_no_line_runs_past_the_margin(view, request, tmp_path):
    import re

    log = _latex_log(request.getfixturevalue("built" if view == "summary" else "built_full"), tmp_path)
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


@pytest.fixture(scope="module")
def built_full(tmp_path_factory):
    """The full view's LaTeX and PDF (every ledger in an appendix)."""
    out = tmp_path_factory.mktemp("full") / "report"
    assert build.main(["--out", str(out), "--full", "--format", "pdf", "--quiet"]) == 0
    return out


#: ASCII mathematics as it would reach a reader: a caret, a subscript underscore (x_1, Z_w,
#: delta_Tc, e_{n+1}; not the underscore inside an identifier such as adams_trap), exp( and
#: sqrt, and a code point in brackets where a damaged OCR cell should be.
ASCII_MATH = {"caret": r"\^", "subscript": r"(?<=[A-Za-z0-9)])_(?:\{|[A-Za-z0-9]{1,2}\b)",
              "exp(": r"\bexp\(", "sqrt": r"\bsqrt\b", "[U+xxxx]": r"\[U\+[0-9A-F]{4}"}


def _braced(tex: str, start: int) -> int:
    """The index just past the brace group that opens at ``tex[start]``."""
    depth, k = 0, start
    while k < len(tex):
        if tex[k] == "\\":
            k += 2
            continue
        depth += {"{": 1, "}": -1}.get(tex[k], 0)
        k += 1
        if depth == 0:
            return k
    return k


#: Sections whose own text is not typeset yet, and why (their rows in the errata and the check
#: table are left out with them); ``test_the_untypeset_sections_are_still_listed_for_a_reason``
#: fails once one is clean.  None now: Case 4's ledgers and notes are typeset too.
NOT_YET_TYPESET: tuple[str, ...] = ()


def _tex_prose(tex: str, skip=NOT_YET_TYPESET) -> str:
    """The .tex body a reader reads as text: formulas and \\texttt{...} (code, ids, file names)
    taken out, LaTeX's own escapes (\\_, \\^{} and \\textasciicircum{}) turned back into the characters
    they print."""
    import re

    body = tex[tex.index(r"\begin{document}"):]
    parts = re.split(r"(?=\\hypertarget\{part-)", body)
    body = "".join(q for q in parts if not any(q.startswith(rf"\hypertarget{{part-{k}}}") for k in skip))
    body = "\n".join(line for line in body.split("\n")
                     if not any(rf"\texttt{{{k}." in line for k in skip))
    body = re.sub(r"\\begin\{dmath\*\}.*?\\end\{dmath\*\}|\\\[.*?\\\]|\\\(.*?\\\)|(?<!\\)\$.*?(?<!\\)\$", " ",
                  body, flags=re.S)
    out, k = [], 0
    for m in re.finditer(r"\\(?:texttt|label|ref|hyperlink|hypertarget|includegraphics(?:\[[^]]*\])?)\{", body):
        if m.start() < k:
            continue
        out.append(body[k:m.start()])
        k = _braced(body, m.end() - 1)
    out.append(body[k:])
    return "".join(out).replace(r"\_", "_").replace(r"\^{}", "^").replace(r"\textasciicircum{}", "^")


def _html_prose(html: str, skip=NOT_YET_TYPESET) -> str:
    """The page's text outside formulas (math), code (code, pre) and the stylesheet (and outside
    the sections ``skip`` names, with their rows elsewhere)."""
    import re
    from html.parser import HTMLParser

    left_out = re.compile(r"^(?:%s)$|-(?:%s)-" % ("|".join(skip), "|".join(skip))) if skip else None

    class Text(HTMLParser):
        def __init__(self):
            super().__init__()
            self.skip, self.parts, self.out = 0, [], None   # out: [tag, depth] of a left-out element

        def handle_starttag(self, tag, attrs):
            if self.out:
                self.out[1] += tag == self.out[0]
            elif left_out and tag in ("section", "tr", "dt", "details") and left_out.search(dict(attrs).get("id") or ""):
                self.out = [tag, 1]
            self.skip += tag in ("math", "code", "pre", "style", "script")

        def handle_endtag(self, tag):
            if self.out and tag == self.out[0]:
                self.out[1] -= 1
                self.out = self.out if self.out[1] else None
            self.skip -= tag in ("math", "code", "pre", "style", "script")

        def handle_data(self, data):
            if not self.skip and not self.out:
                self.parts.append(data)

    parser = Text()
    parser.feed(html)
    return " ".join(parser.parts)


def _ascii_math(text: str, patterns: dict = ASCII_MATH) -> dict:
    """Each pattern's first five hits in ``text``, with their context."""
    import re

    found = {}
    for name, pattern in patterns.items():
        hits = [text[max(0, m.start() - 50):m.end() + 20] for m in re.finditer(pattern, text)]
        if hits:
            found[name] = hits[:5]
    return found


def test_the_scan_finds_ascii_math_where_there_is_some():
    # the scan itself can fail: each pattern is seen in text, none in formulas or code
    text = _tex_prose(r"\begin{document} gain of (GM\_0)\textasciicircum{}T, exp(st), sqrt 2, Z\_w, [U+1270] "
                      r"$z^{-1}$ \(z_1\) \texttt{t2.adams\_trap.x_1} adams\_trap")
    assert set(_ascii_math(text)) == set(ASCII_MATH)
    assert _ascii_math(_html_prose("<p><math><msup><mi>z</mi></msup></math> <code>x_1^2</code> adams_trap</p>")) == {}


@pytest.mark.slow  # full report builds
def test_no_ascii_math_reaches_the_reader(built, built_full):
    found = {"report.html": _ascii_math(_html_prose((built / "report.html").read_text())),
             "report.tex": _ascii_math(_tex_prose((built / "report.tex").read_text())),
             "report.tex (--full)": _ascii_math(_tex_prose((built_full / "report.tex").read_text()))}
    assert found == {name: {} for name in found}


#: What must not reach a reader of the PDF's text layer (issue 21): LaTeX source, the spacing caret
#: U+02C6 of a caret set as text, an en dash where a command's "--" was meant.
PDF_SOURCE = {"LaTeX command": r"\\[A-Za-z]+", "modifier caret": "\u02c6", "en dash option": r"\u2013[a-z]"}


def _pdf_text(pdf: Path) -> str:
    """The PDF's text as a reader copies it (poppler's pdftotext), file names and check ids taken out."""
    import re
    import shutil
    import subprocess

    if shutil.which("pdftotext") is None:
        pytest.skip("pdftotext (poppler) is not installed")
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    text = re.sub(r"\S*(?:figures/|\.csv|\.toml|\.f\b|\.py\b)\S*", " ", text)
    # check ids (t2.best.single_T, case1.gm0.zero1) are names, not formulas
    return re.sub(r"\b[a-z][a-z0-9]*(?:\.[A-Za-z0-9_{},]+)+", " ", text)


def _pdf_issues(text: str) -> dict:
    return _ascii_math(text, {**ASCII_MATH, **PDF_SOURCE})


def test_the_pdf_scan_finds_source_where_there_is_some():
    text = "Printed: \\hat{e}_{n+1}; s\u02c62 d(s); build.py \u2013full; d/d_c = D/DC; |A_i + jB_i|"
    assert set(_pdf_issues(text)) >= set(PDF_SOURCE) | {"subscript"}
    assert _pdf_issues("z ė̂n+1 = dcn − dn and build.py --full") == {}


@pytest.mark.slow  # full report builds
def test_no_source_or_ascii_math_in_the_pdf_text(built, built_full):
    # the done criterion of issue 21: the default PDF as text, figures included, holds no LaTeX source
    # and no ASCII mathematics; the full view's text also lists the programs and configurations as
    # written (code, LaTeX names and all: its prose is scanned in its .tex above), and holds neither a
    # modifier caret nor an en-dashed option anywhere
    assert _pdf_issues(_pdf_text(built / "report.pdf")) == {}
    full = _pdf_text(built_full / "report.pdf")
    assert _ascii_math(full, {k: PDF_SOURCE[k] for k in ("modifier caret", "en dash option")}) == {}


@pytest.mark.slow  # a full report build
def test_the_untypeset_sections_are_still_listed_for_a_reason(built):
    html = (built / "report.html").read_text()
    for key in NOT_YET_TYPESET:
        others = tuple(k for k in NOT_YET_TYPESET if k != key)
        assert _ascii_math(_html_prose(html, others)), f"{key} is typeset now: take it out of NOT_YET_TYPESET"


@pytest.mark.slow  # full report builds
def test_the_full_view_prints_every_ledger_in_an_appendix(built, built_full):
    from pypdf import PdfReader

    summary, full = (PdfReader(d / "report.pdf") for d in (built, built_full))
    full_text = "\n".join(page.extract_text() for page in full.pages)
    summary_text = "\n".join(page.extract_text() for page in summary.pages)
    assert "Derivations: Case 1" in full_text and "Derivations: Case 1" not in summary_text
    assert "This is the summary view" in summary_text and "This is the full view" in full_text
    assert len(summary.pages) < len(full.pages)


@pytest.mark.slow  # a full report build
def test_damaged_ocr_cells_are_glyphs_or_described(built):
    tex, html = (built / "report.tex").read_text(), (built / "report.html").read_text()
    rows = {r["id"]: r for r in json.loads((built / "checks.json").read_text())["published"]}
    assert "[U+" in rows["t2.eq13.amp"]["published"]   # checks.json keeps the escaped form
    assert "illegible in the transcription" in tex and r"\(\alpha\)" in tex
    # the HTML shows the PDF's note where no font of the page has the glyph (issue 21: Debian's
    # chromium showed two empty boxes), the glyph and its name kept in the element
    assert 'title="illegible in the transcription: U+1270 ETHIOPIC' in html and 'data-glyph="\u1270"' in html
    assert "<em>(illegible in the transcription)</em>" in html


@pytest.mark.slow  # a report build with its PDF
def test_a_users_report_reads_like_the_seeds(tmp_path):
    import tomllib

    from pypdf import PdfReader

    out = tmp_path / "report"
    assert build.main(["--config", str(EXAMPLE), "--out", str(out), "--quiet"]) == 0
    html, tex = (out / "report.html").read_text(), (out / "report.tex").read_text()
    assert _ascii_math(_html_prose(html)) == {} and _ascii_math(_tex_prose(tex)) == {}
    title = tomllib.loads(EXAMPLE.read_text())["title"]
    info = PdfReader(out / "report.pdf").metadata
    assert info.title == title and info.author and info.subject and info["/Keywords"]
    # results first: the ledgers follow the section, folded, with their one-line account
    assert html.index("Transfer functions") < html.index('<details class="ledgers" id="ledgers-translation">')
    assert "steps in" in tex and "Derivation:" not in tex   # the summary view


class _CheckRows(HTMLParser):
    """Every check row of the page (a row of a check table, a printed formula's entry) with the
    targets of its links, and every id of the page."""

    def __init__(self):
        super().__init__()
        self.ids, self.rows, self._in = set(), [], []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        classes = (attrs.get("class") or "").split()
        if (tag == "table" and "checks" in classes) or (tag == "dl" and "formula-checks" in classes):
            self._in.append(tag)
        elif self._in and ((tag == "tr" and self._in[-1] == "table" and "id" in attrs)
                           or (tag == "dt" and self._in[-1] == "dl")):
            self.rows.append((attrs.get("id"), []))
        elif self._in and self.rows and tag == "a" and "target" in classes:
            self.rows[-1][1].append(attrs["href"])

    def handle_endtag(self, tag):
        if self._in and tag == self._in[-1]:
            self._in.pop()


def _linked_rows(html: str) -> _CheckRows:
    parser = _CheckRows()
    parser.feed(html)
    return parser


@pytest.mark.slow  # a full report build
def test_every_check_row_links_to_where_its_value_was_computed(built):
    html, tex = (built / "report.html").read_text(), (built / "report.tex").read_text()
    checks = json.loads((built / "checks.json").read_text())["published"]
    page = _linked_rows(html)
    # each check appears at least in the whole table; every row has one link, to an id of the page
    rows = {row for row, _ in page.rows}
    assert all({f"check-table-{anchor(c['id'])}", f"check-formula-{anchor(c['id'])}"} & rows for c in checks)
    missing = [(row, links) for row, links in page.rows if len(links) != 1 or links[0][1:] not in page.ids]
    assert missing == []
    # most values come from ledger steps (folded in HTML); the rest say what computed them
    steps = sum(1 for _, links in page.rows if links[0].startswith("#ledger-"))
    assert steps > len(page.rows) / 2
    assert 'title="Table 2 regenerated: a numeric scan' in html


def _hyperlinks(tex: str) -> tuple[set, set]:
    import re

    return set(re.findall(r"\\hyperlink\{([^}]*)\}", tex)), set(re.findall(r"\\hypertarget\{([^}]*)\}", tex))


@pytest.mark.slow  # full report builds
def test_every_pdf_link_has_its_target_in_both_views(built, built_full):
    for d in (built, built_full):
        links, anchors = _hyperlinks((d / "report.tex").read_text())
        assert links and links - anchors == set()
    summary, full = (_hyperlinks((d / "report.tex").read_text())[0] for d in (built, built_full))
    # the summary prints no steps: its rows link to each section's ledger account; the full view to the step
    assert not any(x.startswith("ledger-") for x in summary) and any(x.startswith("ledgers-") for x in summary)
    assert any(x.startswith("ledger-case1-") for x in full)


@pytest.mark.slow  # a report build with its PDF
def test_a_users_formulas_in_titles_are_typeset(tmp_path):
    """double_integrator's titles write their formulas between $ signs ("closed loop $y/y_c$"):
    no ASCII mathematics reaches the reader of its report, and the formulas are set."""
    example = EXAMPLE.parent.parent / "double_integrator" / "system.toml"
    out = tmp_path / "report"
    assert build.main(["--config", str(example), "--out", str(out), "--quiet"]) == 0
    html, tex = (out / "report.html").read_text(), (out / "report.tex").read_text()
    assert _ascii_math(_html_prose(html)) == {} and _ascii_math(_tex_prose(tex)) == {}
    assert r"closed loop \(y/y_c\)" in tex and "closed loop <math" in html
    assert "$" not in _html_prose(html) and "$y" not in tex
    # and its PDF's text layer, figures included: the user's symbols, never the seed's d/d_c
    text = _pdf_text(out / "report.pdf")
    assert _pdf_issues(text) == {} and "D/DC" not in text


@pytest.mark.slow  # a report build with its PDF
@pytest.mark.parametrize("name", ["pi_euler", "case3_50_70"])
def test_more_users_reports_have_no_source_or_ascii_math(tmp_path, name):
    # issue 21: one more example beside double_integrator, single-rate and multirate
    example = EXAMPLE.parent.parent / name / "system.toml"
    out = tmp_path / "report"
    assert build.main(["--config", str(example), "--out", str(out), "--quiet"]) == 0
    html, tex = (out / "report.html").read_text(), (out / "report.tex").read_text()
    assert _ascii_math(_html_prose(html)) == {} and _ascii_math(_tex_prose(tex)) == {}
    assert _pdf_issues(_pdf_text(out / "report.pdf")) == {}


@pytest.mark.slow  # a full report build
def test_the_errata_fit_one_page(built):
    from pypdf import PdfReader

    reader = PdfReader(built / "report.pdf")
    top = [o for o in reader.outline if not isinstance(o, list)]
    assert "Errata" in top[0].title
    first, after = (reader.get_destination_page_number(o) for o in top[:2])
    assert after - first in (0, 1)
    if after == first + 1:  # the next section opens the next page: no errata row ran onto it
        assert reader.pages[after].extract_text().strip().startswith(top[1].title)
