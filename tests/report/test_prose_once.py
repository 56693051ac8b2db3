"""Prose typed once (issue 23): benchmarks/prose_duplication.py's measure of the HTML templates' words
typed again in their LaTeX twins, and the shared prose (templates/prose/*.j2) readable in both formats."""
import importlib.util
import shutil
from pathlib import Path

import jinja2
import pytest

from derivations.core.text import settable
from derivations.report.render import PROSE_DIR, TEMPLATES, html_environment, latex_environment

_SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "prose_duplication.py"

#: The share of the HTML templates' words typed again in their LaTeX twins, at most: 88.3 % before
#: issue 23 (1638 of 1854 words), 28.1 % after it (81 of 288; the sections and macros converted below).
TOTAL_SHARE = 0.32
#: ... and the duplicated words themselves, at most (1638 before, 81 after): the share alone would let
#: duplication grow with the words around it.
TOTAL_WORDS = 110
#: The pairs whose prose moved into templates/prose/: duplicated words each, at most (what is left
#: is table headers and unit names such as ``rad s``; a typed-twice sentence is more).
CONVERTED = ["sections/jsbsim", "sections/translation", "sections/beyond", "sections/case4",
             "sections/algorithmic_delay", "sections/parameters", "sections/formulation", "sections/checks",
             "sections/responses", "sections/case", "macros", "macros_study"]
CONVERTED_WORDS = 20
#: Characters a prose template's own text may not hold: markup in LaTeX or HTML (``--`` too, an en
#: dash in LaTeX); the others must be settable (core/text.py) or the few inputenc sets as T1 glyphs.
_MARKUP = set("\\{}$%&_^~#<>")
_T1_EXTRA = set("–“”")


def _script():
    spec = importlib.util.spec_from_file_location("prose_duplication", _SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _problems(templates: Path) -> list[str]:
    result = _script().measure(templates)
    out = []
    if result["total"]["share"] > TOTAL_SHARE:
        out.append(f"total: {result['total']['share']:.1%} of the HTML words typed again (at most {TOTAL_SHARE:.0%})")
    if result["total"]["duplicated"] > TOTAL_WORDS:
        out.append(f"total: {result['total']['duplicated']} words typed again (at most {TOTAL_WORDS})")
    for name in CONVERTED:
        row = result["pairs"][name]
        if row["duplicated"] > CONVERTED_WORDS:
            out.append(f"{name}: {row['duplicated']} words typed again: {row['runs']}")
    return out


def test_prose_is_typed_once():
    assert _problems(TEMPLATES) == []


def test_a_paragraph_typed_twice_is_found(tmp_path):
    # the check must be able to fail: one paragraph typed into both twins of a converted section,
    # as main's templates had it before issue 23
    copy = tmp_path / "templates"
    shutil.copytree(TEMPLATES, copy)
    paragraph = ("The event-driven simulator runs the configuration as written and projects its steady "
                 "state onto the fundamental; the normwise relative difference is printed with its tolerance.\n")
    for suffix in ("html.j2", "tex.j2"):
        path = copy / "sections" / f"beyond.{suffix}"
        path.write_text(path.read_text(encoding="utf-8") + paragraph, encoding="utf-8")
    problems = _problems(copy)
    assert any(p.startswith("sections/beyond: ") for p in problems), problems


def test_the_measure_counts_runs_of_four_words():
    duplicated = _script().duplicated
    html = "the output of the loop is held".split()
    assert sum(duplicated(html, "an output of the loop".split())) == 4
    assert sum(duplicated(html, "the output of it".split())) == 0


def _prose_files():
    return sorted((TEMPLATES / PROSE_DIR).glob("*.j2"))


@pytest.mark.parametrize("path", _prose_files(), ids=lambda p: p.stem)
def test_prose_text_reads_the_same_in_both_formats(path):
    """A prose template's own text goes into LaTeX and HTML unescaped: no markup character of
    either, nothing the PDF cannot set.  Values and formulas come through ``{{ }}``."""
    source = path.read_text(encoding="utf-8")
    for line, kind, value in jinja2.Environment().lex(source):
        if kind != "data":
            continue
        bad = sorted({ch for ch in value if ch in _MARKUP or not (settable(ch) or ch in _T1_EXTRA or ch == "\n")})
        assert not bad and "--" not in value, f"{path.name}:{line}: {bad or '--'} in {value!r}"


@pytest.mark.parametrize("path", _prose_files(), ids=lambda p: p.stem)
def test_prose_templates_load_in_both_formats(path):
    for env in (latex_environment(), html_environment()):
        module = env.globals["prose"](path.stem)
        assert [name for name in dir(module) if not name.startswith("_")], path.name


def test_formulas_in_prose_are_latex_in_the_pdf():
    # a Prose string written in a prose template is the LaTeX printer's in the PDF, MathML in HTML
    # (a constant folded when the template compiled would be escaped as HTML first)
    tex = latex_environment().from_string('((* set p = prose("beyond") *))((( p.slip_path() )))').render()
    html = html_environment().from_string('{% set p = prose("beyond") %}{{ p.slip_path() }}').render()
    assert r"\(z_{r}/x\)" in tex or r"\(z_r/x\)" in tex, tex
    assert "<math" not in tex and "<math" in html


@pytest.mark.parametrize("path", sorted(TEMPLATES.rglob("*.tex.j2")), ids=lambda p: p.name)
def test_a_parenthesis_before_a_latex_variable_is_kept(path):
    # "((((" opens the LaTeX environment's ((( variable with its own "(" as the expression's:
    # the parenthesis the HTML shows would vanish from the PDF; "{(}" keeps it
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        assert "((((" not in line, f"{path.name}:{number}: {line.strip()}"
