"""Hostile input (issue 9, item 4): user text lands in every output as inert text, hostile
names and program paths are refused, through the command line.

The text fields of a configuration (title, description, cite, the computer's, the plant's
and a transfer's titles) and a program comment carry LaTeX commands (``\\input``,
``\\write18``), LaTeX specials, HTML (``<script>``, ``</math>``, entities) and both template
syntaxes (``{{ }}`` and the LaTeX templates' ``((* *))``/``((( )))``).  The report must hold
them as text: escaped in report.tex, escaped in report.html, printed verbatim in the PDF,
with no file read, no shell command run and no template evaluated.
"""
import html
import html.parser
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from derivations import cli
from derivations.report.render import latexmk_available

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "pi_euler"
PASSWD_LINE = Path("/etc/passwd").read_text().splitlines()[0] if Path("/etc/passwd").is_file() else "root:x:0:0"


def hostile(tag: str, trap: Path) -> str:
    """Hostile text, tagged so that each field can be found in the outputs."""
    return (rf"[{tag}] \input{{/etc/passwd}} \write18{{touch {trap}}} $x$ 100% #1 & ~ a_b c^d "
            r"<script>alert(1)</script> </math> {{ 7*1931 }} {% if 1 %}X{% endif %} ((* if 1 *))Y((* endif *)) "
            r"((( 9*4127 ))) &amp; &lt;b&gt; &#x3c;i&#x3e; \ { }")


FIELDS = ("title", "description", "cite", "computer", "plant", "transfer")


def _hostile_example(where: Path, trap: Path) -> tuple[Path, dict]:
    shutil.copytree(EXAMPLE, where)
    config = where / "system.toml"
    text = config.read_text()
    texts = {field: hostile(field, trap) for field in FIELDS}
    for old, field in ((r'^title = "Example.*"$', "title"), (r'^cite = ".*"$', "cite"),
                       (r'^title = "Controller"$', "computer"), (r'^title = "servo motor.*"$', "plant"),
                       (r'^title = "controller, .*"$', "transfer")):
        key = old[1:].split(" ")[0]
        text, n = re.subn(old, lambda m: f"{key} = '{texts[field]}'", text, count=1, flags=re.M)
        assert n == 1, old
    text, n = re.subn(r'^description = """.*?"""$', lambda m: f"description = '{texts['description']}'",
                      text, count=1, flags=re.M | re.S)
    assert n == 1
    config.write_text(text)
    program = where / "pi.f"
    texts["comment"] = hostile("comment", trap)
    program.write_text(f"C     {texts['comment']}\n" + program.read_text())
    return config, texts


class _Text(html.parser.HTMLParser):
    """The page's text and its tags, as a browser parses them."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.text, self.tags = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)

    def handle_data(self, data):
        self.text.append(data)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("hostile")
    trap = tmp / "PWNED"
    config, texts = _hostile_example(tmp / "case", trap)
    out = tmp / "report"
    formats = "all" if latexmk_available() else "html"
    # the full view: every text of the configuration reaches the LaTeX, listings included
    assert cli.main(["--config", str(config), "--out", str(out), "--quiet", "--full", "--format", formats]) == 0
    return out, texts, trap


def test_no_command_of_the_text_ran(built):
    out, texts, trap = built
    assert not trap.exists(), r"\write18 ran a shell command"
    for name in ("report.tex", "report.html", "checks.json"):
        if (out / name).exists():
            text = (out / name).read_text()
            assert PASSWD_LINE not in text, f"{name} holds a line of /etc/passwd"
            # 7*1931 and 9*4127: a template evaluated the text
            assert "13517" not in text and "37143" not in text, f"{name}: a template evaluated user text"


def test_latex_holds_the_text_escaped(built):
    out, texts, _ = built
    tex = (out / "report.tex").read_text() if (out / "report.tex").exists() else pytest.skip("no LaTeX")
    for field, text in texts.items():
        tag = f"[{field}]"
        assert tag in tex, f"{field} is not in report.tex"
        # every occurrence of the field: no raw command, special or template syntax survives
        for at in (m.start() for m in re.finditer(re.escape(tag), tex)):
            # \allowbreak{} after a slash only lets a long word break (report/render.py)
            piece = tex[at:at + 600].replace(r"\allowbreak{}", "")
            assert r"\input{" not in piece and r"\write18{" not in piece, piece
            assert r"\textbackslash{}input\{/etc/passwd\}" in piece, piece
            # outside formulas (the title's own $x$, a caption's names after it)
            prose = re.sub(r"\\\(.*?\\\)", "", piece.split("\n")[0])
            assert not re.search(r"(?<!\\)[$%#&~_]", prose), piece
            assert "((* if 1 *))Y((* endif *))" in piece and "((( 9*4127 )))" in piece, piece
            assert r"\{\{ 7*1931 \}\}" in piece and r"\{\% if 1 \%\}X" in piece, piece


def test_html_holds_the_text_escaped(built):
    out, texts, _ = built
    page = (out / "report.html").read_text()
    assert "<script" not in page.lower(), "a script element reached the page"
    assert page.count("</math>") == page.count("<math"), "a </math> of the text closed a formula"
    parser = _Text()
    parser.feed(page)
    assert "script" not in parser.tags and parser.tags.count("math") == page.count("<math")
    shown = "".join(parser.text)
    for field, text in texts.items():
        # what the reader sees is the text itself, entities and all (its & escaped once more); a
        # title's (and the description's) $x$ is a formula, checked when read: MathML whose text is x
        seen = [t for t in (text, text.replace("$x$", "x"))
                if t in shown or " ".join(t.split()) in " ".join(shown.split())]
        assert seen, f"{field} not shown verbatim"
    assert html.escape("&amp;") in page


@pytest.mark.skipif(not latexmk_available() or shutil.which("pdftotext") is None,
                    reason="needs latexmk and pdftotext")
def test_pdf_prints_the_text(built):
    out, texts, _ = built
    pdf_text = subprocess.run(["pdftotext", "-layout", str(out / "report.pdf"), "-"], capture_output=True,
                              text=True, check=True).stdout
    flat = " ".join(pdf_text.split())
    assert PASSWD_LINE not in pdf_text, "the PDF holds a line of /etc/passwd"
    dense = flat.replace(" ", "")
    assert "[title]" in flat and r"\input{/etc/passwd}" in dense and "<script>alert(1)</script>" in dense
    assert "{{7*1931}}" in dense and "((*if1*))Y((*endif*))" in dense and "13517" not in dense


def test_audit_json_keeps_the_text(built, tmp_path, capsys):
    _, texts, trap = built
    config, texts = _hostile_example(tmp_path / "case", trap)
    assert cli.main(["audit", str(config), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["configuration"] == texts["title"]


# ------------------------------------------------------------------ names and paths, refused

@pytest.mark.parametrize("latex, message", [
    (r"u^^5cinput{/etc/passwd}", r"\^\^"),
    (r"\write18{touch x}", r"command \\write not allowed"),
    (r"\input{/etc/passwd}", r"input"),
    (r"u_{", r"brace|unbalanced|\{"),
])
def test_a_hostile_name_is_refused(latex, message, tmp_path, capfd):
    shutil.copytree(EXAMPLE, tmp_path / "case")
    config = tmp_path / "case" / "system.toml"
    config.write_text(config.read_text().replace("YC = 'y_c'", f"YC = '{latex}'"))
    capfd.readouterr()
    assert cli.main(["--config", str(config), "--out", str(tmp_path / "r"), "--quiet", "--format", "html"]) == 2
    err = capfd.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("system.toml: names.YC: ") and re.search(message, err[0]), err
    assert not (tmp_path / "r").exists()


def _outside(tmp_path: Path, program: str) -> Path:
    shutil.copytree(EXAMPLE, tmp_path / "case")
    config = tmp_path / "case" / "system.toml"
    config.write_text(config.read_text().replace('programs = ["pi.f"]', f'programs = ["{program}"]'))
    return config


@pytest.mark.parametrize("command", ["build", "audit"])
def test_a_program_outside_the_configuration_needs_allow_outside(command, tmp_path, capfd):
    shutil.copy(EXAMPLE / "pi.f", tmp_path / "shared.f")
    config = _outside(tmp_path, "../shared.f")
    run = [command, str(config)] if command == "audit" else ["build", "--config", str(config), "--out",
                                                               str(tmp_path / "r"), "--format", "html"]
    capfd.readouterr()
    assert cli.main([*run, "--quiet"] if command == "build" else run) == 2
    err = capfd.readouterr().err.splitlines()
    assert len(err) == 1 and re.search(r"system\.toml: .*outside.*--allow-outside", err[0]), err
    assert cli.main([*run, "--allow-outside"] + (["--quiet"] if command == "build" else [])) == 0


def test_an_outside_file_is_never_quoted(tmp_path, capfd):
    config = _outside(tmp_path, "/etc/passwd")
    capfd.readouterr()
    status = cli.main(["--config", str(config), "--out", str(tmp_path / "r"), "--quiet", "--format", "html"])
    err = capfd.readouterr().err.splitlines()
    assert status == 2 and len(err) == 1 and "--allow-outside" in err[0], err
    status = cli.main(["--config", str(config), "--out", str(tmp_path / "r"), "--quiet", "--format", "html",
                       "--allow-outside"])
    err = capfd.readouterr().err.splitlines()
    assert status == 2 and len(err) == 1, err
    assert PASSWD_LINE not in err[0] and "root:" not in err[0], err
