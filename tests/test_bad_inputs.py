"""The bad-input corpus (issues 9 and 20): one clean line, exit 2, the previous report untouched.

The cases are data, in ``tests/bad_inputs/cases.toml``: each one changes the worked example
``examples/pi_euler`` and states the message it must produce.  ``tests/bad_inputs/commands.toml``
holds hostile command lines (files that are no files, a cluster that is no cluster, work beyond
any sitting), each run as a fresh process under a time bound.
"""
import collections
import os
import re
import shutil
import socket
import subprocess
import sys
import threading
import tomllib
from contextlib import contextmanager
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import pytest

from derivations import cli

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "pi_euler"
CASES = tomllib.loads((Path(__file__).parent / "bad_inputs" / "cases.toml").read_text())["case"]
COMMANDS = tomllib.loads((Path(__file__).parent / "bad_inputs" / "commands.toml").read_text())["command"]
# placeholders for inputs too large to write out in the corpus
_DEEP = "(" * 300 + "Y" + ")" * 300
PLACEHOLDERS = {"{long}": "x" * 250_000,
                "{deep}": "\n     1".join(_DEEP[k:k + 60] for k in range(0, len(_DEEP), 60)),
                "{paren5000}": "(" * 5000 + "1.5" + ")" * 5000,
                "{sum100k}": ("1.5+" * 25_000)[:99_996] + "1.50",
                "{statements5000}": "\n".join(f"      X{k}=ERR+1." for k in range(5000)),
                "{nested5000}": "[" * 5000 + "]" * 5000,
                "{megabytes9}": "x" * (9 << 20),
                "{frames20000}": "[" + ", ".join(f"{0.05 + k * 1e-6:.6f}" for k in range(20_000)) + "]"}


def _fill(text: str) -> str:
    for key, value in PLACEHOLDERS.items():
        text = text.replace(key, value)
    return text


def _patch(path: Path, pairs):
    text = path.read_text()
    for old, new in pairs:
        assert old in text, f"corpus error: {old!r} is not in {path.name}"
        text = text.replace(old, _fill(new), 1)
    path.write_text(text)


def make_case(case: dict, where: Path) -> Path:
    """The example with the case's changes, in ``where``; returns the configuration's path."""
    shutil.copytree(EXAMPLE, where)
    _patch(where / "system.toml", case.get("replace", []))
    _patch(where / "pi.f", case.get("program", []))
    if "prepend" in case:  # a top-level key: `append` would land in the last TOML table
        text = (where / "system.toml").read_text()
        (where / "system.toml").write_text(_fill(case["prepend"]) + "\n" + text)
    if "append" in case:
        with open(where / "system.toml", "a") as f:
            f.write("\n" + _fill(case["append"]) + "\n")
    for name, text in case.get("files", {}).items():
        (where / name).parent.mkdir(parents=True, exist_ok=True)
        (where / name).write_text(_fill(text))
    for name, hexed in case.get("bytes", {}).items():
        (where / name).write_bytes(bytes.fromhex(hexed))
    return where / "system.toml"


def snapshot(directory: Path) -> dict:
    return {str(p.relative_to(directory)): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def previous(tmp_path_factory):
    """A report built from the good example, which no bad input may change."""
    out = tmp_path_factory.mktemp("previous") / "report"
    assert cli.main(["--config", str(EXAMPLE / "system.toml"), "--out", str(out), "--quiet",
                     "--format", "html"]) == 0
    return out, snapshot(out)


def test_the_corpus_covers_every_category():
    counts = collections.Counter(c["category"] for c in CASES)
    assert len(CASES) >= 60
    assert {"structure", "reference", "path", "encoding", "text", "name", "number", "program",
            "timing", "output"} <= set(counts)
    assert len({c["name"] for c in CASES}) == len(CASES), "case names must be unique"


@pytest.mark.parametrize("case", CASES, ids=[c["name"] for c in CASES])
def test_bad_input_is_one_clean_line(case, tmp_path, previous, capfd):
    out, before = previous
    config = make_case(case, tmp_path / "case")
    capfd.readouterr()
    # a case's own arguments come last, so that its --out replaces the previous report's
    args = [a.replace("{config}", str(config)).replace("{dir}", str(config.parent)) for a in case.get("args", [])]
    fresh = tmp_path / "fresh" if case.get("status", 2) == 0 else out
    try:
        status = cli.main(["--config", str(config), "--out", str(fresh), "--quiet", "--format", "html", *args])
    except SystemExit as exc:  # argparse ends a usage error (already one line) this way
        status = exc.code
    err = capfd.readouterr().err.splitlines()
    if case.get("status", 2) == 0:   # inert: built, the text shown as text
        assert status == 0 and err == []
        html = (fresh / "report.html").read_text()
        assert case["html_has"] in html and case.get("html_lacks", "\0") not in html
        assert snapshot(out) == before
        return
    assert len(err) == 1, f"expected one line on stderr, got {len(err)}: {err[:5]}"
    assert re.search(case["expect"], err[0]), err[0]
    assert status == 2
    assert snapshot(out) == before


@contextmanager
def _listener(kind: str):
    """A TCP listener on 127.0.0.1 that is not Dask: an HTTP server, or one that sends a banner."""
    if kind == "http":
        server = ThreadingHTTPServer(("127.0.0.1", 0), BaseHTTPRequestHandler)
        thread = threading.Thread(target=server.serve_forever, daemon=True)
        thread.start()
        try:
            yield f"tcp://127.0.0.1:{server.server_address[1]}"
        finally:
            server.shutdown()
            server.server_close()
        return
    listener = socket.create_server(("127.0.0.1", 0))
    stop = threading.Event()

    def serve():
        listener.settimeout(0.2)
        while not stop.is_set():
            try:
                connection, _ = listener.accept()
            except OSError:
                continue
            with connection:
                connection.sendall(b"SSH-2.0-OpenSSH_9.2p1 Debian-2\r\n")
    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        yield f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    finally:
        stop.set()
        thread.join()
        listener.close()


def test_every_command_case_has_a_unique_name_and_a_bound():
    assert len({c["name"] for c in COMMANDS}) == len(COMMANDS) >= 20
    assert all(c.get("timeout", 60) <= 120 for c in COMMANDS)


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow) if c.get("slow") else c for c in COMMANDS],
                         ids=[c["name"] for c in COMMANDS])
def test_a_hostile_command_line_is_one_clean_line_in_bounded_time(case, tmp_path):
    where = tmp_path / "case"
    shutil.copytree(EXAMPLE, where)
    _patch(where / "study.toml", case.get("replace", []))
    for name, text in case.get("files", {}).items():
        (where / name).write_text(_fill(text))
    os.mkfifo(tmp_path / "fifo")
    with open(tmp_path / "big.toml", "wb") as big:
        big.truncate(9 << 20)
    with _listener("http") as http, _listener("banner") as banner:
        values = {"{dir}": str(where), "{fifo}": str(tmp_path / "fifo"), "{http}": http, "{banner}": banner,
                  "{big}": str(tmp_path / "big.toml")}
        args = [re.sub(r"\{\w+\}", lambda m: values[m.group()], a) for a in case["args"]]
        run = subprocess.run([sys.executable, str(ROOT / "build.py"), *args], cwd=tmp_path, capture_output=True,
                             text=True, timeout=case.get("timeout", 60), stdin=subprocess.DEVNULL,
                             env={**os.environ, "PYTHONPATH": str(ROOT)})
    err = run.stderr.splitlines()
    assert len(err) == 1, f"expected one line on stderr, got {len(err)}: {err[:5]}"
    assert re.search(case["expect"], err[0]), err[0]
    assert run.returncode == case.get("status", 2), (run.returncode, err[0])
    assert run.stdout == ""
