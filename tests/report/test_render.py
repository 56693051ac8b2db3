"""derivations.report.render's build: which files each format writes, TeX's environment, and its process group."""
import os
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest

from derivations.report import render
from derivations.report.output import Artifact
from derivations.report.render import Section, build_report

HAS_PDFLATEX = shutil.which("pdflatex") is not None
META = {"title": "t", "subtitle": "s", "abstract": "a"}


@pytest.mark.parametrize("formats, expected", [
    (("html",), {"report.html", "checks.json", "figures/f.svg", "figures/f.csv"}),
    (("pdf",), {"report.tex", "checks.json", "figures/f.pdf", "figures/f.csv"}),
])
def test_each_format_writes_its_files(tmp_path, monkeypatch, formats, expected):
    monkeypatch.setattr(render, "_compile_pdf", lambda tex, artifacts: b"%PDF")
    monkeypatch.setattr(render, "latexmk_available", lambda: True)
    arts = [Artifact("figures/f.svg", b"<svg/>"), Artifact("figures/f.pdf", b"%PDF"), Artifact("figures/f.csv", b"1\n")]
    names = build_report([], META, tmp_path / "r", arts + [Artifact("checks.json", b"[]")], formats=formats)
    expected = expected | ({"report.pdf"} if "pdf" in formats else set())
    assert set(names) == expected
    assert {p.relative_to(tmp_path / "r").as_posix() for p in (tmp_path / "r").rglob("*")
            if p.is_file() and p.name != ".manifest.json"} == expected


def test_without_latexmk_the_warning_names_the_missing_pdf(tmp_path, monkeypatch):
    monkeypatch.setattr(render, "latexmk_available", lambda: False)
    warnings = []
    names = build_report([], META, tmp_path / "r", [], warn=warnings.append)
    assert "report.pdf" not in names and len(warnings) == 1
    assert warnings[0].startswith("report.pdf not produced: latexmk not found (install: apt-get install latexmk")


@pytest.mark.skipif(not HAS_PDFLATEX, reason="pdflatex not installed")
@pytest.mark.parametrize("openin, readable", [("a", True), (None, False)])
def test_tex_may_not_read_outside_its_directory(tmp_path, openin, readable):
    secret = tmp_path / "secret.tex"
    secret.write_text("SECRETWORD\n")
    work = tmp_path / "work"
    work.mkdir()
    (work / "t.tex").write_text(f"\\documentclass{{article}}\\begin{{document}}\\input{{{secret}}}\\end{{document}}\n")
    env = render._tex_environment()
    if openin:                                   # the permissive setting shows the test can fail
        env["openin_any"] = openin
    assert env["openout_any"] == "p"
    run = render._run(["pdflatex", "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error", "t.tex"], work, env)
    assert (run.returncode == 0) is readable
    if not readable:
        assert "openin_any = p" in run.stdout


def test_an_interrupt_kills_the_whole_process_group(tmp_path):
    # a parent that starts a child, as latexmk starts pdflatex; both must go
    pidfile = tmp_path / "child.pid"
    script = (f"import subprocess, sys, time\np = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])\n"
              f"open({str(pidfile)!r}, 'w').write(str(p.pid))\ntime.sleep(60)\n")
    main_thread = threading.get_ident()

    def interrupt():
        while not pidfile.exists() or not pidfile.read_text():
            time.sleep(0.05)
        signal.pthread_kill(main_thread, signal.SIGINT)
    threading.Thread(target=interrupt, daemon=True).start()
    with pytest.raises(KeyboardInterrupt):
        render._run([sys.executable, "-c", script], tmp_path, dict(os.environ))
    child = int(pidfile.read_text())
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.kill(child, 0)
        except ProcessLookupError:
            break
        if open(f"/proc/{child}/stat").read().split()[2] == "Z":
            break
        time.sleep(0.05)
    else:
        pytest.fail("the child survived")


def test_long_words_may_break_after_dots_and_slashes():
    from derivations.report.render import latex_environment

    breakwords = latex_environment().filters["breakwords"]
    assert str(breakwords("scipy.signal.cont2discrete (zoh)")) == \
        r"scipy.\allowbreak{}signal.\allowbreak{}cont2discrete (zoh)"
    assert str(breakwords("examples/io_front_end")) == r"examples/\allowbreak{}io\_front\_end"
    assert str(breakwords("Sec. II.D; (1/T) 100% $x$")) == r"Sec. II.D; (1/T) 100\% \$x\$"   # short: escaped only


def test_breakable_identifiers_break_after_dots_and_slashes():
    # a JSBSim property path in a narrow table column (it ran into the next column)
    out = render.latex_environment().from_string("((( x|breakable )))").render(x="simulation/integrator/rate_rotational.v")
    assert out == r"simulation/\allowbreak{}integrator/\allowbreak{}rate\_rotational.\allowbreak{}v"
