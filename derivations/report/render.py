"""The report: sections of data rendered by Jinja2 to LaTeX (then PDF) and to HTML.

Templates only render: every number, formula and table cell arrives here as data
(:class:`Section`).  Formulas are :class:`~derivations.core.printing.Math` objects, which
print as LaTeX in the LaTeX environment and as MathML in the HTML environment; any other
string is escaped for the format it lands in, so a title or a program's variable name
cannot break either document.
"""
from __future__ import annotations

import importlib.resources
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import jinja2
import markupsafe

from .output import Artifact, publish
from ..core.printing import Math, escape_latex

__all__ = ["Section", "TeX", "latex_environment", "html_environment", "render", "build_report",
           "ReportBuildError", "TEX_INSTALL_HINT"]



def _templates() -> Path:
    """The Jinja2 templates: ``templates/`` at the repository's top level.

    A wheel ships them as ``derivations/templates`` (pyproject maps that package onto
    ``templates/``); the source tree and an editable install read them where they are.
    """
    shipped = importlib.resources.files("derivations") / "templates"
    if shipped.is_dir():
        return Path(str(shipped))
    return Path(__file__).resolve().parents[2] / "templates"


TEMPLATES = _templates()
TEX_PACKAGES = "latexmk texlive-latex-base texlive-latex-recommended texlive-fonts-recommended"
TEX_INSTALL_HINT = f"apt-get install {TEX_PACKAGES}"


class ReportBuildError(RuntimeError):
    """The LaTeX run failed; the message quotes the log's first ``!`` line."""


class TeX(str):
    """A string that is already LaTeX (ours), passed through unescaped."""

    __slots__ = ()


@dataclass
class Section:
    """One section of the report, in the seed's order.

    ``key`` is the anchor; ``template`` (default: ``key``) names ``sections/<template>.tex.j2``
    and ``sections/<template>.html.j2``;
    ``data`` is whatever those templates render; ``artifacts`` are its figures and CSVs.
    """

    key: str
    title: str
    cite: str
    data: dict = field(default_factory=dict)
    artifacts: list[Artifact] = field(default_factory=list)
    template: str = ""

    def __post_init__(self):
        self.template = self.template or self.key


# The LaTeX environment runs with autoescape on so that macro output comes back as
# Markup (already rendered LaTeX); finalize turns every other value into LaTeX-escaped
# Markup, which keeps markupsafe's HTML escaping out of the LaTeX.
def _tex_finalize(value):
    if isinstance(value, markupsafe.Markup):
        return value
    if isinstance(value, Math):
        return markupsafe.Markup(value.tex)
    if isinstance(value, TeX):
        return markupsafe.Markup(str(value))
    if value is None:
        return markupsafe.Markup("")
    return markupsafe.Markup(escape_latex(value))


def latex_environment() -> jinja2.Environment:
    """Jinja2 for LaTeX: ``((* *))`` blocks, ``((( )))`` variables, escaping by default."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        block_start_string="((*", block_end_string="*))",
        variable_start_string="(((", variable_end_string=")))",
        comment_start_string="((=", comment_end_string="=))",
        line_statement_prefix=None, trim_blocks=True, lstrip_blocks=True,
        autoescape=True, finalize=_tex_finalize, undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True)
    # long identifiers (case1.gm0.partial_fractions) may break after their dots
    env.filters["breakable"] = lambda text: markupsafe.Markup(
        escape_latex(text).replace(".", r".\allowbreak{}"))
    return env


def html_environment() -> jinja2.Environment:
    """Jinja2 for HTML: autoescaped; :class:`Math` renders as MathML."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=True, trim_blocks=True,
        lstrip_blocks=True, undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
    env.filters["display"] = lambda m: markupsafe.Markup(
        m.mathml.replace('display="inline"', 'display="block"', 1))
    return env


def render(sections: list[Section], meta: dict) -> tuple[str, str]:
    """Render the LaTeX source and the HTML page for ``sections``."""
    context = {"sections": sections, "meta": meta}
    tex = latex_environment().get_template("report.tex.j2").render(context)
    html = html_environment().get_template("report.html.j2").render(context)
    return tex, html


def _first_error(log: Path) -> str:
    text = log.read_text(errors="replace") if log.exists() else ""
    match = re.search(r"^(?:!.*|\S+\.tex:\d+: .*)$", text, re.M)
    return match.group(0) if match else "no error line in the log"


def _compile_pdf(tex: str, artifacts: list[Artifact]) -> bytes:
    """Run latexmk (no shell escape) in a scratch directory; return the PDF's bytes."""
    with tempfile.TemporaryDirectory(prefix="delay-report-") as scratch:
        scratch = Path(scratch)
        for art in artifacts:
            (scratch / art.name).parent.mkdir(parents=True, exist_ok=True)
            (scratch / art.name).write_bytes(art.data)
        (scratch / "report.tex").write_text(tex)
        env = dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1")
        run = subprocess.run(
            ["latexmk", "-pdf", "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error",
             "-file-line-error", "report.tex"],
            cwd=scratch, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if run.returncode == 0:
            run = _settle(scratch, env)
        if run.returncode != 0:
            kept = Path(tempfile.mkdtemp(prefix="delay-report-failed-")) / "report.log"
            if (scratch / "report.log").exists():
                shutil.copy(scratch / "report.log", kept)
            raise ReportBuildError(f"LaTeX failed: {_first_error(scratch / 'report.log')} (log: {kept})")
        return (scratch / "report.pdf").read_bytes()


def _settle(scratch: Path, env: dict, passes: int = 4):
    """Rerun pdflatex until the .aux and .toc stop changing.

    latexmk decides on reruns partly from file times, and a fast machine sometimes stops
    one pass early with a stale table of contents; a fixed point makes the bytes a
    function of the source alone.
    """
    def state():
        return [(scratch / f"report.{ext}").read_bytes() for ext in ("aux", "toc") if (scratch / f"report.{ext}").exists()]
    run = None
    for _ in range(passes):
        before = state()
        run = subprocess.run(["pdflatex", "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error",
                              "-file-line-error", "report.tex"],
                             cwd=scratch, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if run.returncode != 0 or state() == before:
            break
    return run


def build_report(sections: list[Section], meta: dict, out_dir: Path, extra: list[Artifact],
                 progress=lambda msg: print(msg, file=sys.stderr)) -> list[str]:
    """Render, compile and publish the report into ``out_dir`` all at once.

    Returns the names written.  Nothing in ``out_dir`` changes unless every step
    succeeds; without latexmk the HTML is still written and one line says what is missing.
    """
    out_dir = Path(out_dir)
    artifacts = [a for sec in sections for a in sec.artifacts] + list(extra)
    progress("rendering LaTeX and HTML")
    tex, html = render(sections, meta)
    files = {a.name: a.data for a in artifacts}
    files["report.tex"] = tex.encode()
    files["report.html"] = html.encode()
    if shutil.which("latexmk"):
        progress("compiling report.pdf with latexmk")
        files["report.pdf"] = _compile_pdf(tex, artifacts)
    else:
        progress(f"report.pdf not built: latexmk not found (install: {TEX_INSTALL_HINT}); "
                 "report.html written")
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.staging-", dir=out_dir.parent))
    try:
        for name in sorted(files):
            path = staging / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(files[name])
        publish(staging, out_dir)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return sorted(files)


def json_bytes(obj) -> bytes:
    """Deterministic JSON (sorted keys, fixed separators)."""
    return (json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=False) + "\n").encode()
