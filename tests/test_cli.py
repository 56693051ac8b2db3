"""derivations.cli through ``python build.py``: one line per error, exit statuses, a report that a
failed build never changes, signals, locales, and the audit and check subcommands.

Most builds use examples/pi_euler (seconds); the one seed build is marked slow.  What a
separate process adds nothing to (an early refusal, a fault injected into the build, audit's
text) runs :func:`derivations.cli.main` in this process; one end-to-end ``python build.py``
per command remains (the ``built`` fixture's build, the closed pipe's audit), with every test
that needs a real process: a terminal, a locale, a resource limit, a signal, a kill.
"""
import json
import os
import pty
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import NamedTuple

import pytest

from derivations import cli
from derivations.report.publish import MANIFEST

ROOT = Path(__file__).resolve().parent.parent
BUILD = ROOT / "build.py"
EXAMPLE = ROOT / "examples" / "pi_euler" / "system.toml"
HAS_LATEXMK = shutil.which("latexmk") is not None


def run(*args, env=None, tmp=None, timeout=600, **kwargs):
    """``python build.py ARGS`` in a process of its own (``tmp``: its $TMPDIR)."""
    environment = dict(os.environ, **(env or {}))
    if tmp is not None:
        environment["TMPDIR"] = str(tmp)
    command = [sys.executable, str(BUILD), *args]
    return subprocess.run(command, capture_output=True, text=True, env=environment, cwd=ROOT, timeout=timeout, **kwargs)


class Ran(NamedTuple):
    returncode: int
    stdout: str
    stderr: str


def call(capsys, *args) -> Ran:
    """``derivations.cli.main(ARGS)`` in this process, as ``run`` would report it (an argparse
    error's ``SystemExit`` is its exit status)."""
    capsys.readouterr()
    try:
        status = cli.main(list(args))
    except SystemExit as exc:
        status = exc.code
    out, err = capsys.readouterr()
    return Ran(status, out, err)


def one_line(result) -> str:
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert "Traceback" not in result.stderr
    return lines[0]


def snapshot(base: Path) -> dict:
    """Every path under ``base``: file bytes, or a link's target."""
    out = {}
    for path in sorted(base.rglob("*")):
        rel = path.relative_to(base).as_posix()
        if path.is_symlink():
            out[rel] = "-> " + os.readlink(path)
        elif path.is_file() and path.name != ".lock":
            out[rel] = path.read_bytes()
    return out


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A published pi_euler report (HTML only, fast): ``base/report``; a cold build, which stores
    pi_euler's sections (and no PDF) in ``base/cache``."""
    base = tmp_path_factory.mktemp("built")
    result = run("--quiet", "--config", str(EXAMPLE), "--format", "html", "--out", str(base / "report"),
                 "--cache-dir", str(base / "cache"))
    assert result.returncode == 0 and result.stderr == "", result.stderr
    return base


@pytest.fixture
def warm(built, tmp_path) -> list[str]:
    """``--cache-dir`` of a private copy of ``built``'s cache, for the builds that test what comes
    after the sections (a kill while latexmk runs, a missing latexmk, ``--only``, a quiet terminal): they
    do not derive pi_euler's sections again.  It holds no PDF, so latexmk runs (the cache itself is
    tested in tests/report/test_cache.py)."""
    shutil.copytree(built / "cache", tmp_path / "cache")
    return ["--cache-dir", str(tmp_path / "cache")]


@pytest.fixture(scope="module")
def changed_project(tmp_path_factory) -> tuple[Path, Path]:
    """examples/pi_euler with another title (a build whose report differs from ``built``'s), and
    a cache of its sections from one cold in-process build."""
    base = tmp_path_factory.mktemp("changed")
    shutil.copytree(EXAMPLE.parent, base / "project")
    config = base / "project" / "system.toml"
    config.write_text(config.read_text().replace('title = "Example:', 'title = "Changed:'))
    assert cli.main(["--quiet", "--config", str(config), "--format", "html", "--out", str(base / "report"),
                     "--cache-dir", str(base / "cache")]) == 0
    return config, base / "cache"


@pytest.fixture
def changed(changed_project, tmp_path) -> tuple[Path, list[str]]:
    """``changed_project``'s configuration and ``--cache-dir`` of a private copy of its cache: the
    tests of a failed write do not derive the sections again before the write fails."""
    config, cache = changed_project
    shutil.copytree(cache, tmp_path / "changed-cache")
    return config, ["--cache-dir", str(tmp_path / "changed-cache")]


@pytest.fixture
def report(built, tmp_path):
    """A private copy of the published report: (out, snapshot of its directory)."""
    base = tmp_path / "base"
    shutil.copytree(built, base, symlinks=True, ignore=lambda where, names: ["cache"] if Path(where) == built else [])
    return base / "report", snapshot(base)


def test_a_quiet_build_prints_nothing_and_publishes_a_link(report):
    out, _ = report
    assert out.is_symlink() and (out / "report.html").is_file() and not (out / "report.pdf").exists()
    manifest = json.loads((out / MANIFEST).read_text())
    figures = {f for f in manifest["files"] if f.startswith("figures/")}
    responses = {f"figures/responses_{k}.{e}" for k in ("frequency", "sinusoid") for e in ("svg", "csv")}
    assert responses <= figures                                            # Eqs. 16-19
    assert all(f.endswith("_pole_zero.svg") for f in figures - responses)   # one per transfer function
    assert set(manifest["files"]) - figures == {"checks.json", "report.html", "results.json"}
    assert manifest["not_produced"] == {}


def test_bad_input_is_one_line_exit_2_and_the_report_unchanged(report, tmp_path, capsys):
    out, before = report
    bad = tmp_path / "bad.toml"
    bad.write_text('title = "x"\n[computer\n')
    result = call(capsys, "--quiet", "--config", str(bad), "--out", str(out))
    assert result.returncode == 2 and re.match(r"bad\.toml:2:10: not valid TOML: Expected '\]'", one_line(result))
    assert snapshot(out.parent) == before


@pytest.mark.parametrize("where", ["repository", "parent of the configuration", "foreign directory", "root"])
def test_a_forbidden_out_is_refused_in_one_line(tmp_path, where, capsys):
    config_dir = tmp_path / "project"
    shutil.copytree(EXAMPLE.parent, config_dir)
    foreign = tmp_path / "thesis"
    foreign.mkdir()
    (foreign / "chapter1.tex").write_text("mine")
    out = {"repository": ROOT, "parent of the configuration": tmp_path, "foreign directory": foreign,
           "root": Path("/")}[where]
    before = snapshot(tmp_path)
    result = call(capsys, "--quiet", "--config", str(config_dir / "system.toml"), "--out", str(out))
    assert result.returncode == 2
    assert re.match(rf"{re.escape(str(out))}: (refusing|is not empty)", one_line(result))
    assert snapshot(tmp_path) == before and (ROOT / ".git").exists()


def test_unknown_section_lists_the_keys(tmp_path, capsys):
    result = call(capsys, "--quiet", "--only", "case9", "--out", str(tmp_path / "r"))
    assert result.returncode == 2
    assert one_line(result) == ("--only: no section 'case9' (sections: errata, algorithmic_delay, formulation, "
                                "translation, parameters, case1, case2, case3, responses, case4, beyond, studies, "
                                "checks)")
    assert not (tmp_path / "r").exists()


def test_a_bad_option_is_one_line(tmp_path, capsys):
    result = call(capsys, "--format", "docx", "--out", str(tmp_path / "r"))
    assert result.returncode == 2 and "invalid choice: 'docx'" in one_line(result)


_FAULTS = {
    "full": "ENOSPC",
    "read-only": "EROFS",
}


@pytest.mark.parametrize("fault", sorted(_FAULTS))
def test_a_full_or_read_only_output_directory_is_one_line(report, changed, fault, capsys, monkeypatch):
    import errno

    out, before = report
    code = getattr(errno, _FAULTS[fault])
    parent = str(out.parent)
    _write, _mkdir = os.write, os.mkdir

    # the fault hits only files and directories under the output's parent (nothing else of the run)
    def under(path) -> bool:
        return os.path.abspath(os.fsdecode(path)).startswith(parent)

    def write(fd, data):
        if under(os.readlink(f"/proc/self/fd/{fd}")):
            raise OSError(code, os.strerror(code))
        return _write(fd, data)

    def mkdir(path, *args, **kwargs):
        if under(path) and code == errno.EROFS:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), path)
        return _mkdir(path, *args, **kwargs)
    monkeypatch.setattr(os, "write", write)
    monkeypatch.setattr(os, "mkdir", mkdir)
    config, cache = changed
    result = call(capsys, "--quiet", "--config", str(config), "--format", "html", "--out", str(out), *cache)
    monkeypatch.undo()
    assert result.returncode == 2 and one_line(result) == f"{out}: cannot write the report: {os.strerror(code)}"
    assert snapshot(out.parent) == before


def test_a_file_size_limit_is_a_real_write_failure(report, changed):
    import resource

    out, before = report
    limit = 20000                           # report.html is larger; the kernel refuses the write (EFBIG)
    config, cache = changed
    result = run("--quiet", "--config", str(config), "--format", "html", "--out", str(out), *cache,
                 preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit)))
    assert result.returncode == 2 and one_line(result) == f"{out}: cannot write the report: File too large"
    assert snapshot(out.parent) == before


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_a_read_only_directory_is_one_line(report, changed):
    out, before = report
    os.chmod(out.parent, 0o555)
    try:
        result = run("--quiet", "--config", str(changed[0]), "--format", "html", "--out", str(out), *changed[1])
    finally:
        os.chmod(out.parent, 0o755)
    assert result.returncode == 2 and "permission denied" in one_line(result).lower()
    assert snapshot(out.parent) == before


def _fault(monkeypatch, tmp_path, error):
    """The translator raises ``error`` in this process; failure logs go under ``tmp_path`` ($TMPDIR)."""
    import tempfile

    import derivations.loops.translate as t

    def boom(cfg):
        raise error
    monkeypatch.setattr(t, "translate", boom)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))


def test_an_unexpected_exception_is_one_line_and_a_log(report, tmp_path, capsys, monkeypatch):
    out, before = report
    _fault(monkeypatch, tmp_path, RecursionError("maximum recursion depth exceeded"))
    result = call(capsys, "--quiet", "--config", str(EXAMPLE), "--out", str(out))
    line = one_line(result)
    assert result.returncode == 1
    match = re.fullmatch(rf"build failed, {re.escape(str(out))} left untouched: RecursionError: "
                         r"maximum recursion depth exceeded \(traceback: (.+)\)", line)
    assert match, line
    log = Path(match.group(1))
    assert log.is_relative_to(tmp_path) and "Traceback" in log.read_text() and "boom" in log.read_text()
    assert snapshot(out.parent) == before


def test_without_latexmk_one_line_names_the_missing_pdf(report, warm, tmp_path, capsys, monkeypatch):
    out, _ = report
    empty = tmp_path / "bin"
    empty.mkdir()
    monkeypatch.setenv("PATH", str(empty))
    result = call(capsys, "--quiet", "--config", str(EXAMPLE), "--out", str(out), *warm)
    assert result.returncode == 0
    assert one_line(result).startswith("report.pdf not produced: latexmk not found (install: apt-get install latexmk")
    assert json.loads((out / MANIFEST).read_text())["not_produced"] == {"report.pdf": "latexmk not found"}
    assert (out / "report.tex").exists() and not (out / "report.pdf").exists()
    result = call(capsys, "--quiet", "--config", str(EXAMPLE), "--format", "pdf", "--out", str(out))
    assert result.returncode == 2 and one_line(result).startswith("--format pdf: latexmk not found")


def test_format_html_only_section(warm, tmp_path, capsys):
    out = tmp_path / "r"
    result = call(capsys, "--quiet", "--config", str(EXAMPLE), "--only", "translation", "--format", "html",
                  "--out", str(out), *warm)
    assert result.returncode == 0 and result.stderr == ""
    assert {p.name for p in out.iterdir()} == {"report.html", "checks.json", "results.json", "figures", MANIFEST}
    result = call(capsys, "--quiet", "--config", str(EXAMPLE), "--only", "case1", "--out", str(out))
    assert result.returncode == 2 and one_line(result) == "--only: no section 'case1' (sections: translation, responses)"


def _read_pty(fd) -> str:
    chunks = []
    while True:
        try:
            data = os.read(fd, 4096)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    return b"".join(chunks).decode()


@pytest.mark.parametrize("quiet", [False, True])
def test_progress_lines_on_a_terminal_unless_quiet(tmp_path, quiet, warm):
    # the lines of a cold build; --quiet from the warm cache (that the sections say nothing under
    # --quiet is the ``built`` fixture's cold build, stderr empty; here it is the terminal that must not)
    master, slave = os.openpty()
    args = ["--config", str(EXAMPLE), "--format", "html", "--out", str(tmp_path / "r")] + (
        ["--quiet", *warm] if quiet else [])
    process = subprocess.Popen([sys.executable, str(BUILD), *args], stderr=slave, stdout=subprocess.DEVNULL, cwd=ROOT)
    os.close(slave)
    text = _read_pty(master)
    os.close(master)
    assert process.wait(timeout=300) == 0
    lines = [l for l in text.splitlines() if l.strip()]
    assert (lines == []) if quiet else (len(lines) >= 3 and all(re.match(r"\[ *\d+\.\d s\] ", l) for l in lines))


def test_a_non_utf8_locale_does_not_crash(report, tmp_path):
    out, _ = report
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONIOENCODING", "LANG", "LC_CTYPE")}
    env.update(LC_ALL="C", PYTHONUTF8="0", PYTHONCOERCECLOCALE="0")
    ascii_env = dict(env, PYTHONIOENCODING="")
    result = subprocess.run([sys.executable, str(BUILD), "--quiet", "--config", str(EXAMPLE), "--format", "html",
                             "--out", str(out)], capture_output=True, env=ascii_env, cwd=ROOT, timeout=300)
    assert result.returncode == 0 and result.stderr == b""
    missing = tmp_path / "système.toml"
    result = subprocess.run([sys.executable, str(BUILD), "--quiet", "--config", str(missing), "--out", str(out)],
                            capture_output=True, env=ascii_env, cwd=ROOT, timeout=300)
    assert result.returncode == 2 and len(result.stderr.splitlines()) == 1 and b"Traceback" not in result.stderr
    result = subprocess.run([sys.executable, str(BUILD), "audit", str(EXAMPLE)], capture_output=True, env=ascii_env,
                            cwd=ROOT, timeout=300)
    assert result.returncode == 0 and b"Ledger 1/" in result.stdout and result.stderr == b""


def _wait_for_scratch(tmp: Path, pid: int, timeout: float = 120) -> Path:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        found = list(tmp.glob(f"delay-report-{pid}-*"))
        if found and (found[0] / "report.tex").exists():
            return found[0]
        time.sleep(0.05)
    raise AssertionError("latexmk never started")


def _processes_in(directory: Path) -> list[int]:
    pids = []
    for proc in Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and Path(os.readlink(proc / "cwd")).is_relative_to(directory):
                pids.append(int(proc.name))
        except OSError:
            continue
    return pids


@pytest.mark.skipif(not HAS_LATEXMK, reason="latexmk not installed")
@pytest.mark.parametrize("signum, status, name", [(signal.SIGTERM, 143, "SIGTERM"), (signal.SIGINT, 130, "SIGINT")])
def test_a_signal_during_latexmk_is_one_line_and_cleans_up(report, tmp_path, signum, status, name):
    # cold, as before: started from the warm cache, the SIGINT build once exited 0 under -n 2 (not understood)
    out, before = report
    scratch_root = tmp_path / "tmp"
    scratch_root.mkdir()
    process = subprocess.Popen([sys.executable, str(BUILD), "--quiet", "--config", str(EXAMPLE), "--out", str(out)],
                               stderr=subprocess.PIPE, text=True, cwd=ROOT,
                               env=dict(os.environ, TMPDIR=str(scratch_root)))
    scratch = _wait_for_scratch(scratch_root, process.pid)
    time.sleep(0.3)
    process.send_signal(signum)
    _, err = process.communicate(timeout=120)
    assert process.returncode == status
    assert err.splitlines() == [f"interrupted ({name}): build stopped, {out} left untouched"]
    assert not scratch.exists() and _processes_in(scratch) == []
    assert snapshot(out.parent) == before


@pytest.mark.skipif(not HAS_LATEXMK, reason="latexmk not installed")
def test_a_killed_build_leaves_scratch_that_the_next_build_removes(report, warm, tmp_path):
    out, before = report
    scratch_root = tmp_path / "tmp"
    scratch_root.mkdir()
    env = dict(os.environ, TMPDIR=str(scratch_root))
    process = subprocess.Popen([sys.executable, str(BUILD), "--quiet", "--config", str(EXAMPLE), "--out", str(out),
                                *warm], cwd=ROOT, env=env)
    scratch = _wait_for_scratch(scratch_root, process.pid)
    process.kill()
    process.wait()
    deadline = time.monotonic() + 60
    while _processes_in(scratch) and time.monotonic() < deadline:   # the orphaned latexmk finishes
        time.sleep(0.1)
    assert scratch.exists() and snapshot(out.parent) == before
    result = run("--quiet", "--config", str(EXAMPLE), "--out", str(out), *warm, tmp=scratch_root)
    assert result.returncode == 0 and not scratch.exists()
    assert list(scratch_root.glob("delay-report-*")) == []


def test_audit_prints_every_step_and_its_verification(capsys):
    result = call(capsys, "audit", str(EXAMPLE))
    assert result.returncode == 0 and result.stderr == ""
    from derivations.loops.translate import translate
    from derivations.program.config import load_configuration

    from derivations.core.terminal import prose_text

    ledgers = translate(load_configuration(EXAMPLE)).ledgers
    text = result.stdout
    assert text.count("\nLedger ") == len(ledgers)
    for ledger in ledgers:
        assert prose_text(ledger.title) in text
        for step in ledger.steps:
            assert f"{step.check}: {prose_text(step.evidence)}" in text
    steps = sum(len(L.steps) for L in ledgers)
    assert f"{steps} steps in {len(ledgers)} ledgers" in text


@pytest.mark.slow   # the seed's translation, and Case 4's lifts and simulation
@pytest.mark.parametrize("case", ["case1", "case4"])
def test_audit_of_a_seed_case_reads_as_text(case, capsys):
    # issue 21: audit printed a mix of sympy and LaTeX, and exited 2 on Case 4
    assert cli.main(["audit", case]) == 0
    text = capsys.readouterr().out
    results = [line for line in text.split("\n") if line.startswith("        ")]
    assert results and not any("\\" in line or "{}" in line for line in results)
    assert "$" not in text
    if case == "case4":
        assert "Case 4 buffer register" in text and "the event-driven simulator" in text
    else:
        assert "δ_T_c[n + 1]" in text and "ė̂[n + 1]" in text


def test_audit_shares_the_build_cache(tmp_path, capsys, monkeypatch):
    """A warm audit (text and JSON) computes nothing and prints what the cold one printed; a changed
    program is a new key; --no-cache stores nothing."""
    from derivations.loops import translate as translate_module

    config = tmp_path / "case" / "system.toml"
    shutil.copytree(EXAMPLE.parent, config.parent)
    cache = ["--cache-dir", str(tmp_path / "cache")]
    cold = [call(capsys, "audit", str(config), *view, "--no-cache") for view in ((), ("--json",))]
    assert not (tmp_path / "cache").exists(), "--no-cache stores nothing"
    first = [call(capsys, "audit", str(config), *view, *cache) for view in ((), ("--json",))]
    from derivations.report.cache import SUFFIX
    assert {p.name.split("--")[0] for p in (tmp_path / "cache").glob(f"*{SUFFIX}")} == {"audit.configuration", "imports"}
    calls = []
    real = translate_module.translate
    monkeypatch.setattr(translate_module, "translate", lambda *a, **k: calls.append(1) or real(*a, **k))
    warm = [call(capsys, "audit", str(config), *view, *cache) for view in ((), ("--json",))]
    assert calls == [], "the warm audit translated again"
    assert all(r.returncode == 0 and r.stderr == "" for r in cold + first + warm)
    assert [r.stdout for r in warm] == [r.stdout for r in first] == [r.stdout for r in cold]
    program = config.parent / "pi.f"
    program.write_text(program.read_text().replace("U=GP*ERR+GI*XI", "U=GI*XI+GP*ERR"))
    assert call(capsys, "audit", str(config), *cache).returncode == 0 and calls == [1]


@pytest.mark.slow   # one cold derivation of the seed's sections
def test_check_shares_the_build_cache(tmp_path, capsys, monkeypatch):
    """``check`` and ``build`` read one cache: after a cold check, a second check and a build compute no
    unit (the seed's contents are not derived again) and the check prints the same lines."""
    from derivations.seed import contents

    cache = ["--cache-dir", str(tmp_path / "cache")]
    cold = call(capsys, "check", "--quiet", *cache)
    assert cold.returncode == 0
    monkeypatch.setattr(contents, "_derived", lambda *a: pytest.fail("a warm run derived the seed's contents"))
    warm = call(capsys, "check", "--quiet", *cache)
    assert warm.returncode == 0 and warm.stdout == cold.stdout and warm.stderr == cold.stderr
    built = call(capsys, "build", "--quiet", "--format", "html", "--out", str(tmp_path / "r"), *cache)
    assert built.returncode == 0 and json.loads((tmp_path / "r" / "checks.json").read_text())["published"]


def test_audit_into_a_closed_pipe_stops_quietly():
    read, write = os.pipe()
    os.close(read)                                  # `build.py audit ... | head` after head exits
    result = subprocess.run([sys.executable, str(BUILD), "audit", str(EXAMPLE)], stdout=write,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT, timeout=300)
    os.close(write)
    assert result.returncode == 128 + signal.SIGPIPE and result.stderr == ""


def test_audit_json_of_a_builtin_case(capsys):
    assert cli.main(["audit", "case2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    steps = [q for L in data["ledgers"] for q in L["steps"]]
    assert sum(data["verified"].values()) == len(steps) and "cross-check" in data["verified"]
    assert {q["check"] for q in steps} <= {"exact", "numeric", "cross-check", "given"}
    assert any("hand derivation" in L["title"] for L in data["ledgers"])
    assert all(q["tex"] and q["result"] for q in steps)


def test_each_failing_run_names_its_own_log(report, tmp_path, capsys, monkeypatch):
    out, before = report
    _fault(monkeypatch, tmp_path, RuntimeError("boom"))
    logs = []
    for _ in range(2):
        line = one_line(call(capsys, "--quiet", "--config", str(EXAMPLE), "--out", str(out)))
        logs.append(Path(re.search(r"\(traceback: (.+)\)$", line).group(1)))
    assert logs[0] != logs[1] and all("RuntimeError: boom" in log.read_text() for log in logs)
    assert snapshot(out.parent) == before


@pytest.mark.skipif(os.geteuid() != 0, reason="a directory owned by another user needs root (chown)")
def test_a_log_directory_planted_by_another_user_is_not_written(report, tmp_path, capsys, monkeypatch):
    """Issue 20, item 2: nobody's $TMPDIR/delay-analysis-<uid>/ with a link at the log's old name."""
    out, before = report
    victim = tmp_path / "victim"
    victim.write_text("precious")
    shared = tmp_path / "tmp"
    planted = shared / f"delay-analysis-{os.getuid()}"
    planted.mkdir(parents=True)
    planted.chmod(0o777)
    (planted / "build-failure.log").symlink_to(victim)
    os.chown(planted, 65534, 65534)
    _fault(monkeypatch, shared, RuntimeError("boom"))
    line = one_line(call(capsys, "--quiet", "--config", str(EXAMPLE), "--out", str(out)))
    assert re.search(r"RuntimeError: boom \(traceback not saved: .*delay-analysis-0 is owned by uid 65534, not by "
                     r"you", line), line
    assert victim.read_text() == "precious" and snapshot(out.parent) == before


@pytest.mark.slow
@pytest.mark.skipif(os.geteuid() != 0 or not HAS_LATEXMK, reason="mounting a small tmpfs needs root; the PDF latexmk")
def test_a_full_tmpdir_is_exit_2_in_one_line(report, tmp_path):
    out, before = report
    full = tmp_path / "full"
    full.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16k", "tmpfs", str(full)]).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    try:
        # one page left: Python's tempfile still takes the directory (a full one it would pass over
        # for /tmp), and the build's first file larger than a page fails
        (full / "filler").write_bytes(b"\0" * 12288)
        result = run("--quiet", "--config", str(EXAMPLE), "--out", str(out), "--no-cache", tmp=full)
        line = one_line(result)
        assert result.returncode == 2 and re.search(r"No space left on device: build stopped", line), line
    finally:
        subprocess.run(["umount", str(full)])
    assert snapshot(out.parent) == before


def test_audit_of_a_missing_target_is_one_line(capsys):
    assert cli.main(["audit", "case9"]) == 2
    assert capsys.readouterr().err.splitlines() == [
        "case9: neither a built-in case (case1, case2, case3, case4) nor a configuration file"]


def test_check_with_an_unreadable_pinned_file_is_one_line(tmp_path, capsys):
    bad = tmp_path / "pinned.toml"
    bad.write_text('[status]\n"case1.K" = "maybe"\n')
    assert cli.main(["check", "--quiet", "--pinned", str(bad)]) == 2
    assert capsys.readouterr().err.splitlines() == [
        f"{bad}: status.case1.K: 'maybe' is not one of agrees, transcription, disagrees"]


def test_every_subcommand_has_a_help(capsys):
    for command in ("build", "audit", "check"):
        with pytest.raises(SystemExit, match="0"):
            cli.main([command, "--help"])
        assert "usage: build.py " + command in capsys.readouterr().out
    with pytest.raises(SystemExit, match="0"):
        cli.main(["--help"])
    top = capsys.readouterr().out
    assert all(c in top for c in ("build", "audit", "check")) and "exit status" in top


@pytest.mark.slow
def test_check_passes_and_fails_on_a_moved_status(tmp_path, capsys, monkeypatch):
    from derivations.seed.pinned import PINNED_FILE, load_pinned

    assert cli.main(["check", "--quiet"]) == 0
    out = capsys.readouterr().out
    n = len(load_pinned())     # every pinned check is recomputed, and each as pinned
    assert re.search(rf"{n} published-value checks \(\d+ agrees, \d+ transcription, \d+ disagrees\), {n} as pinned",
                     out)
    # every cross-check's margin, the worst last (issue 19 item 2)
    margins = [line for line in out.splitlines() if line.endswith(("cross-check", "printed digits"))]
    ratios = [float(line.split()[3]) for line in margins]
    assert len(margins) >= 60 and ratios == sorted(ratios)
    worst = re.search(r"worst cross-check ratio (\S+) \((\S+)\); the bound is 0.01", out)
    assert worst and float(worst.group(1)) <= 0.01
    # a margin lost is a failure (the cache is warm now)
    from derivations.checks import margins as margin_module
    monkeypatch.setattr(margin_module, "MARGIN", 1e-30)
    assert cli.main(["check", "--quiet"]) == 1
    assert "cross-check(s) within a hundredfold of their tolerance" in capsys.readouterr().err
    monkeypatch.undo()
    moved = tmp_path / "pinned.toml"
    text = PINNED_FILE.read_text(encoding="utf-8")
    moved.write_text(text.replace('"case1.K" = "agrees"', '"case1.K" = "disagrees"'), encoding="utf-8")
    assert cli.main(["check", "--quiet", "--pinned", str(moved)]) == 1
    captured = capsys.readouterr()
    assert "case1.K: pinned disagrees, now agrees" in captured.out
    assert len(captured.err.splitlines()) == 1 and "1 status(es) changed" in captured.err


@pytest.mark.slow
def test_only_one_section_of_the_seed(tmp_path, monkeypatch, capsys):
    from derivations.seed import contents

    keys = []
    real = contents.seed_sections

    def recording(progress, *rest):
        sections, extra = real(progress, *rest)
        keys.extend(s.key for s in sections)
        return sections, extra
    monkeypatch.setattr(contents, "seed_sections", recording)
    out = tmp_path / "r"
    assert cli.main(["--only", "case1", "--format", "html", "--quiet", "--out", str(out)]) == 0
    assert tuple(keys) == contents.SECTION_KEYS and capsys.readouterr().err == ""
    html = (out / "report.html").read_text()
    assert 'id="case1"' in html and 'id="case2"' not in html
    assert not (out / "report.pdf").exists() and (out / "checks.json").exists()
