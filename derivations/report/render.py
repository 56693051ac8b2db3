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
import signal
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import jinja2
import markupsafe

from .output import Artifact
from .publish import publish
from .scratch import scratch_directory, write_log
from ..core.printing import Math, Prose, Transcribed, escape_latex

__all__ = ["Section", "TeX", "latex_environment", "html_environment", "render", "build_report",
           "ReportBuildError", "TEX_INSTALL_HINT", "TEX_PACKAGES", "FORMATS", "latexmk_available", "json_bytes",
           "widest_fraction", "FRACTION_CHARS", "anchor", "step_anchor", "ledgers_anchor", "figure_anchor"]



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
#: The Debian packages the PDF needs (tools/install.sh installs them; tests/test_install.py
#: checks that they provide every package the templates load).
TEX_PACKAGES = "latexmk texlive-latex-base texlive-latex-recommended texlive-fonts-recommended lmodern"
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

    ``ledgers`` (:meth:`~derivations.core.ledger.Ledger.to_data` dicts) opt the section into
    results first, derivations on demand: its template renders only its results, and the
    report's frame (``report.*.j2``) follows them with a one-line summary of the ledgers
    (:attr:`ledger_summary`), the ledgers themselves folded in a ``<details>`` in HTML and, in
    the full view, in an appendix of the PDF, linked both ways.  A ledger dict may carry a
    ``group`` (the configuration it belongs to), shown above it.
    """

    key: str
    title: str
    cite: str
    data: dict = field(default_factory=dict)
    artifacts: list[Artifact] = field(default_factory=list)
    template: str = ""
    ledgers: list[dict] = field(default_factory=list)

    def __post_init__(self):
        self.template = self.template or self.key

    @property
    def ledger_summary(self) -> dict:
        """How many ledgers and steps, and how the steps were verified, in a fixed order
        (``exact``, ``numeric``, ``cross-check``, ``given``; absent kinds left out)."""
        checks = [step["check"] for ledger in self.ledgers for step in ledger["steps"]]
        order = ["exact", "numeric", "cross-check", "given"]
        kinds = order + sorted(set(checks) - set(order))
        return {"ledgers": len(self.ledgers), "steps": len(checks),
                "by_check": [{"check": k, "count": checks.count(k)} for k in kinds if k in checks]}


# The LaTeX environment runs with autoescape on so that macro output comes back as
# Markup (already rendered LaTeX); finalize turns every other value into LaTeX-escaped
# Markup, which keeps markupsafe's HTML escaping out of the LaTeX.
def _tex_finalize(value):
    if isinstance(value, markupsafe.Markup):
        return value
    if isinstance(value, (Math, Prose, Transcribed)):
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
    env.filters["breakable"] = _tex_breakable
    env.filters["display"] = _tex_display
    # the PDF's metadata are text: a title's formulas as their LaTeX source
    env.filters["plain"] = lambda text: text.plain if isinstance(text, Prose) else str(text)
    env.filters["breakwords"] = _break_long_words
    _anchors(env)
    # a transcribed formula shown as code may break after its braces and operators
    env.filters["breakcode"] = lambda text: markupsafe.Markup(
        re.sub(r"(\\\}|[=+,(*])", r"\1\\allowbreak{}", escape_latex(text)))
    _shared_prose(env, finalize=_tex_inline,
                  code=lambda text: markupsafe.Markup(r"\texttt{" + _tex_breakable(text) + "}"),
                  strong=lambda text: markupsafe.Markup(r"\textbf{" + _tex_inline(text) + "}"),
                  em=lambda text: markupsafe.Markup(r"\emph{" + _tex_inline(text) + "}"))
    return env


def _tex_inline(value) -> markupsafe.Markup:
    """A value in running text (the prose templates): a :class:`Math` an inline formula, as in a
    :class:`Prose`; anything else as :func:`_tex_finalize` prints it."""
    return markupsafe.Markup(f"\\({value.tex}\\)") if isinstance(value, Math) else _tex_finalize(value)


def _tex_breakable(text) -> markupsafe.Markup:
    """Long identifiers (case1.gm0.partial_fractions, JSBSim's simulation/integrator/rate/rotational)
    may break after their dots and slashes."""
    return markupsafe.Markup(
        text.tex if isinstance(text, Transcribed)
        else escape_latex(text).replace(".", r".\allowbreak{}").replace("/", r"/\allowbreak{}"))


@jinja2.pass_context
def _formulas(context, text: str) -> Prose:
    """A Prose string written in a prose template.  Bound to the render (``pass_context``), never
    folded into a constant when the template compiles: a folded constant is escaped as HTML
    before the LaTeX environment's finalize could print it."""
    return Prose(text)


#: Where the prose typed once lives: ``templates/prose/<name>.j2``, macros in Jinja's own syntax.
PROSE_DIR = "prose"


def _shared_prose(env: jinja2.Environment, finalize=None, **markup) -> jinja2.Environment:
    """The prose both formats place, typed once (issue 23): ``prose("jsbsim")`` in a template is
    ``templates/prose/jsbsim.j2``'s macros, rendered in ``env``'s format.

    Those files are written in Jinja's own delimiters, read by an overlay of ``env`` (its escaping
    and its filters; ``finalize``, if given, in place of ``env``'s), so a value they interpolate is
    escaped for the format it lands in, and a :class:`Math` value is an inline formula.  Their own
    text must read the same in both formats (no character LaTeX or HTML treats as markup:
    tests/report/test_prose_once.py checks it); formulas arrive as :class:`Math` or :class:`Prose` data,
    or are written as a :class:`Prose` string (``{{ "$d/d_c$"|formulas }}``), and the only other
    markup is ``markup``'s filters (``code``, ``strong``, ``em``), one per format.
    """
    env.filters.update(markup, formulas=_formulas)
    shared = env.overlay(block_start_string="{%", block_end_string="%}", variable_start_string="{{",
                         variable_end_string="}}", comment_start_string="{#", comment_end_string="#}",
                         **({"finalize": finalize} if finalize else {}))
    env.globals["prose"] = lambda name: shared.get_template(f"{PROSE_DIR}/{name}.j2").module
    return env


#: A word (no blanks) longer than this may not fit what is left of a line: it may break after
#: a dot or slash between letters (scipy.signal.cont2discrete, examples/io_front_end).
_LONG_WORD = 16


def _break_long_words(text) -> markupsafe.Markup:
    """``text`` escaped for LaTeX, long words breakable after a ``.`` or ``/`` between letters
    (a :class:`Prose`'s formulas are left as they are)."""
    if isinstance(text, Prose):
        return markupsafe.Markup("".join(f"\\({q.tex}\\)" if isinstance(q, Math) else _break_long_words(q)
                                         for q in text.parts))
    def word(match):
        raw = match.group()
        tex = escape_latex(raw)
        return tex if len(raw) <= _LONG_WORD else re.sub(r"(?<=[A-Za-z0-9])[./](?=[A-Za-z])",
                                                        lambda m: m.group() + r"\allowbreak{}", tex)
    return markupsafe.Markup("".join(word(m) if m.group().strip() else escape_latex(m.group())
                                     for m in re.finditer(r"\S+|\s+", str(text))))


#: A fraction whose longer side has more characters than this (commands and braces left
#: out) may not fit the line; breqn breaks sums at their operators, never inside a \frac.
FRACTION_CHARS = 90


def _groups(tex: str, start: int, count: int) -> list[str]:
    """The ``count`` brace groups of ``tex`` from ``start`` (a \frac's numerator, denominator)."""
    out, depth, begin, k = [], 0, None, start
    while k < len(tex) and len(out) < count:
        if tex[k] == "{":
            depth, begin = depth + 1, (k + 1 if depth == 0 else begin)
        elif tex[k] == "}":
            depth -= 1
            if depth == 0:
                out.append(tex[begin:k])
        k += 1
    return out


def widest_fraction(tex: str) -> int:
    """The printed length (roughly: characters less commands and braces) of the longest side
    of any \frac in ``tex``."""
    widest = 0
    for match in re.finditer(r"\\frac(?=\{)", tex):
        for side in _groups(tex, match.end(), 2):
            widest = max(widest, len(re.sub(r"\\[a-zA-Z]+|[{}]", "", side)))
    return widest


def _tex_display(math, prefix: str = "") -> markupsafe.Markup:
    """A displayed formula: breqn's ``dmath*``, which breaks long sums at their operators,
    or, where a single fraction is too long for the line, ``\fitline`` (report.tex.j2), which
    shrinks it to the line's width only if it is wider."""
    tex = math.tex if isinstance(math, Math) else str(math)
    if widest_fraction(tex) > FRACTION_CHARS:
        return markupsafe.Markup(r"\[\fitline{" + prefix + tex + r"}\]")
    return markupsafe.Markup(r"\begin{dmath*}" + prefix + tex + r"\end{dmath*}")


def html_environment() -> jinja2.Environment:
    """Jinja2 for HTML: autoescaped; :class:`Math` renders as MathML."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=True, trim_blocks=True,
        lstrip_blocks=True, undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
    env.filters["display"] = lambda m: markupsafe.Markup(
        m.mathml.replace('display="inline"', 'display="block"', 1))
    _anchors(env)
    env.filters["plain"] = lambda text: text.plain if isinstance(text, Prose) else str(text)
    return _shared_prose(env, code=lambda text: markupsafe.Markup("<code>%s</code>") % text,
                         strong=lambda text: markupsafe.Markup("<strong>%s</strong>") % text,
                         em=lambda text: markupsafe.Markup("<em>%s</em>") % text)


def anchor(text) -> str:
    """An HTML id / PDF destination from a name: ``case1.gm0.gain`` -> ``case1-gm0-gain``."""
    return re.sub(r"[^A-Za-z0-9]+", "-", str(text)).strip("-")


def step_anchor(section_key: str, ledger: int, step: int) -> str:
    """The anchor of step ``step`` of the section's ``ledger``-th ledger (both from 1)."""
    return anchor(f"ledger-{section_key}-{ledger}-{step}")


def ledgers_anchor(section_key: str) -> str:
    """The anchor of a section's ledgers: the folded block in HTML, the one-line account in the PDF."""
    return anchor(f"ledgers-{section_key}")


def figure_anchor(name: str) -> str:
    """The anchor of a figure, from its file's name (``figures/fig14_case1_frequency.svg``)."""
    return "fig-" + anchor(name)


def _anchors(env: jinja2.Environment) -> jinja2.Environment:
    """The one definition of the anchors, for both formats' templates and for the check rows'
    targets (:mod:`derivations.report.targets`)."""
    env.filters["anchor"] = anchor
    env.globals.update(step_anchor=step_anchor, ledgers_anchor=ledgers_anchor, figure_anchor=figure_anchor)
    return env


def render(sections: list[Section], meta: dict) -> tuple[str, str]:
    """Render the LaTeX source and the HTML page for ``sections``."""
    context = {"sections": sections, "meta": meta}
    tex = latex_environment().get_template("report.tex.j2").render(context)
    html = html_environment().get_template("report.html.j2").render(context)
    return tex, html


def _first_error(log: Path) -> str:
    text = log.read_text(encoding="utf-8", errors="replace") if log.exists() else ""
    match = re.search(r"^(?:!.*|\S+\.tex:\d+: .*)$", text, re.M)
    return match.group(0) if match else "no error line in the log"


def latexmk_available() -> bool:
    return shutil.which("latexmk") is not None


def _tex_environment() -> dict:
    """The TeX run's environment: fixed dates, and files read and written only below the scratch.

    ``openin_any``/``openout_any = p`` (paranoid) forbid TeX to open dot files, absolute
    paths and ``..`` paths, on top of ``-no-shell-escape``.
    """
    return dict(os.environ, SOURCE_DATE_EPOCH="0", FORCE_SOURCE_DATE="1", openin_any="p", openout_any="p")


def _run(command: list[str], cwd: Path, env: dict) -> subprocess.CompletedProcess:
    """Run a TeX program in its own process group, killed with all its children on any exception.

    latexmk starts pdflatex; killing latexmk alone would leave pdflatex writing into a
    scratch directory that is being removed (Ctrl-C, SIGTERM).
    """
    with subprocess.Popen(command, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, errors="replace",
                          start_new_session=True) as process:
        try:
            output, _ = process.communicate()
        except BaseException:
            try:
                os.killpg(process.pid, signal.SIGKILL)
            except OSError:
                pass
            process.wait()
            raise
    return subprocess.CompletedProcess(command, process.returncode, output)


def _compile_pdf(tex: str, artifacts: list[Artifact]) -> bytes:
    """Run latexmk (no shell escape, paranoid file access) in a scratch directory; return the PDF."""
    with scratch_directory() as scratch:
        for art in artifacts:
            (scratch / art.name).parent.mkdir(parents=True, exist_ok=True)
            (scratch / art.name).write_bytes(art.data)
        (scratch / "report.tex").write_text(tex, encoding="utf-8")
        env = _tex_environment()
        run = _run(["latexmk", "-pdf", "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error",
                    "-file-line-error", "report.tex"], scratch, env)
        if run.returncode == 0:
            run = _settle(scratch, env)
        if run.returncode != 0:
            log = scratch / "report.log"
            try:
                kept = f"log: {write_log('latex-failure', log.read_text(errors='replace') if log.exists() else run.stdout)}"
            except OSError as exc:
                kept = f"log not saved: {exc.strerror or exc}"
            raise ReportBuildError(f"LaTeX failed: {_first_error(log)} ({kept})")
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
        run = _run(["pdflatex", "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error",
                    "-file-line-error", "report.tex"], scratch, env)
        if run.returncode != 0 or state() == before:
            break
    return run


#: Which outputs each ``--format`` keeps: the HTML page and its SVG figures, or the LaTeX
#: source, the PDF and its PDF figures; data (checks.json, CSVs) goes with either.
FORMATS = ("pdf", "html")


def _format_of(name: str) -> str | None:
    if name == "report.html" or name.endswith(".svg"):
        return "html"
    if name in ("report.tex", "report.pdf") or name.endswith(".pdf"):
        return "pdf"
    return None


def build_report(sections: list[Section], meta: dict, out_dir: Path, extra: list[Artifact],
                 progress=lambda msg: None, formats=FORMATS,
                 warn=lambda msg: print(msg, file=sys.stderr), cache=None) -> list[str]:
    """Render, compile and publish the report into ``out_dir`` all at once.

    Returns the names written.  Nothing in ``out_dir`` changes unless every step
    succeeds (:func:`~derivations.report.publish.publish`).  ``formats`` is a subset of
    :data:`FORMATS`.  Without latexmk the PDF is not produced and ``warn`` says so in one
    line; the previous PDF is not carried over, since it would disagree with the new
    HTML and checks.json beside it, and the manifest records what was not produced.
    ``cache`` (a :class:`~derivations.report.cache.Cache`) may hold the PDF of this .tex.
    """
    out_dir = Path(out_dir)
    artifacts = [a for sec in sections for a in sec.artifacts] + list(extra)
    progress("rendering LaTeX and HTML")
    tex, html = render(sections, meta)
    files = {a.name: a.data for a in artifacts}
    files["report.tex"] = tex.encode("utf-8")
    files["report.html"] = html.encode("utf-8")
    files = {name: data for name, data in files.items() if _format_of(name) in (None, *formats)}
    not_produced = {}
    if "pdf" in formats and latexmk_available():
        progress("compiling report.pdf with latexmk")
        files["report.pdf"] = cache.pdf(tex, artifacts, _compile_pdf) if cache else _compile_pdf(tex, artifacts)
    elif "pdf" in formats:
        not_produced["report.pdf"] = "latexmk not found"
        warn(f"report.pdf not produced: latexmk not found (install: {TEX_INSTALL_HINT}); "
             f"{out_dir} has the other outputs and no PDF")
    progress(f"publishing {out_dir}")
    publish(files, out_dir, not_produced, warn=warn)
    return sorted(files)


def json_bytes(obj) -> bytes:
    """Deterministic JSON (sorted keys, fixed separators)."""
    return (json.dumps(obj, indent=2, sort_keys=True, ensure_ascii=False, allow_nan=False) + "\n").encode()
