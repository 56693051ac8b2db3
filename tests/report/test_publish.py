"""derivations.report.publish: the output guard, the atomic swap, leftovers, and a crash at every step."""
import errno
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from derivations.report import publish as pub
from derivations.report.publish import MANIFEST, MARKER, OutputError, check_output, publish

OLD = {"report.html": b"<p>old</p>", "checks.json": b"[]\n", "figures/a.svg": b"<svg>old</svg>"}
NEW = {"report.html": b"<p>new</p>", "checks.json": b"[1]\n", "report.tex": b"\\new",
       "figures/a.svg": b"<svg>new</svg>", "figures/b.csv": b"1,2\n"}


def contents(out: Path) -> dict | None:
    """The report at ``out`` as {name: bytes}, without the manifest; None if absent."""
    if not out.exists():
        return None
    return {p.relative_to(out).as_posix(): p.read_bytes()
            for p in sorted(out.rglob("*")) if p.is_file() and p.name != MANIFEST}


def legacy(out: Path, files=OLD) -> None:
    """A plain report/ as the toolkit wrote it before versioned output."""
    for name, data in files.items():
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_bytes(data)


def leftovers(out: Path) -> list[str]:
    """Everything beside the report and its current version."""
    found = [p.name for p in out.parent.iterdir() if p.name not in (out.name, f".{out.name}.d")]
    versions = out.parent / f".{out.name}.d"
    current = os.readlink(out).split("/")[-1] if out.is_symlink() else None
    if versions.is_dir():
        found += [f"{versions.name}/{p.name}" for p in versions.iterdir()
                  if p.name not in (MARKER, ".lock", current)]
    return sorted(found)


# --- the guard ---------------------------------------------------------------------------

def test_refuses_root_home_and_parents_of_inputs(tmp_path, monkeypatch):
    config = tmp_path / "project" / "system.toml"
    config.parent.mkdir()
    config.write_text("title = 'x'\n")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    (tmp_path / "home").mkdir()
    for out, message in ((Path("/"), "root directory"), (tmp_path / "home", "home directory"),
                         (config.parent, "holds this build's input"), (tmp_path, "holds this build's input"),
                         (config, "holds this build's input")):
        with pytest.raises(OutputError, match=message):
            check_output(out, [config, config.parent])
    assert check_output(config.parent / "report", [config, config.parent]) == config.parent.resolve() / "report"


def test_refuses_a_directory_the_toolkit_did_not_write(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "thesis.tex").write_text("mine")
    with pytest.raises(OutputError, match=r"out: is not empty and holds files this toolkit did not write \(thesis\.tex\)"):
        check_output(out)
    (out / "thesis.tex").unlink()
    (out / "figures").mkdir()
    (out / "figures" / "photo.jpg").write_bytes(b"x")
    with pytest.raises(OutputError, match=r"figures/photo\.jpg"):
        check_output(out)
    with pytest.raises(OutputError, match="not a directory"):
        check_output(out / "figures" / "photo.jpg")
    link = tmp_path / "link"
    link.symlink_to(out)
    with pytest.raises(OutputError, match="symbolic link this toolkit did not make"):
        check_output(link)


def test_accepts_empty_absent_legacy_and_its_own(tmp_path):
    (tmp_path / "empty").mkdir()
    legacy(tmp_path / "old")
    for name in ("empty", "absent", "old"):
        check_output(tmp_path / name)
    publish(NEW, tmp_path / "new")
    check_output(tmp_path / "new")


def test_a_file_added_to_the_report_is_never_deleted(tmp_path):
    out = tmp_path / "report"
    publish(OLD, out)
    (out / "notes.txt").write_text("my notes")
    with pytest.raises(OutputError, match=r"holds files this toolkit did not write \(notes\.txt\)"):
        check_output(out)
    (out / "report.html").write_bytes(b"edited")              # a toolkit file changed by hand is kept too
    (out / "notes.txt").unlink()
    with pytest.raises(OutputError, match=r"report\.html"):
        check_output(out)
    kept = out.resolve()
    warnings = []
    with pytest.raises(OutputError):
        publish(NEW, out, warn=warnings.append)
    assert (kept / "report.html").read_bytes() == b"edited"


def test_a_versions_directory_not_made_by_the_toolkit_is_refused(tmp_path):
    (tmp_path / ".report.d").mkdir()
    (tmp_path / ".report.d" / "x").write_text("someone else's")
    with pytest.raises(OutputError, match=r"\.report\.d: exists and was not made by this toolkit"):
        check_output(tmp_path / "report")


# --- the swap ----------------------------------------------------------------------------

def test_publish_writes_a_link_to_a_complete_version(tmp_path):
    old_umask = os.umask(0o022)
    try:
        out = tmp_path / "report"
        version = publish(NEW, out)
    finally:
        os.umask(old_umask)
    assert out.is_symlink() and out.resolve() == version.resolve()
    assert not os.path.isabs(os.readlink(out))
    assert contents(out) == NEW
    assert (out.stat().st_mode & 0o777) == 0o755 and ((out / "figures").stat().st_mode & 0o777) == 0o755
    assert ((out / "report.html").stat().st_mode & 0o777) == 0o644
    assert leftovers(out) == []


def test_an_unchanged_rebuild_changes_nothing(tmp_path):
    out = tmp_path / "report"
    first = publish(NEW, out)
    stamp = os.lstat(out).st_mtime_ns
    assert publish(dict(NEW), out) == first and os.lstat(out).st_mtime_ns == stamp
    publish(OLD, out)
    assert contents(out) == OLD and leftovers(out) == []


def test_not_produced_outputs_are_recorded(tmp_path):
    import json

    out = tmp_path / "report"
    publish(OLD, out, {"report.pdf": "latexmk not found"})
    assert json.loads((out / MANIFEST).read_text())["not_produced"] == {"report.pdf": "latexmk not found"}


def test_a_legacy_report_is_migrated_and_its_leftovers_removed(tmp_path):
    out = tmp_path / "report"
    out.mkdir()
    legacy(out)
    legacy(tmp_path / ".report.old")                          # the old toolkit's leftovers
    legacy(tmp_path / ".report.staging-abc123", {"report.tex": b"half"})
    (tmp_path / "unrelated").write_text("keep me")
    publish(NEW, out)
    assert contents(out) == NEW and out.is_symlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == [".report.d", "report", "unrelated"]
    assert leftovers(out) == ["unrelated"]


def test_a_leftover_holding_foreign_files_is_kept_and_does_not_fail_the_build(tmp_path):
    out = tmp_path / "report"
    (tmp_path / ".report.old").mkdir()
    (tmp_path / ".report.old" / "diary.txt").write_text("mine")
    warnings = []
    publish(NEW, out, warn=warnings.append)
    assert contents(out) == NEW and (tmp_path / ".report.old" / "diary.txt").read_text() == "mine"
    assert len(warnings) == 1 and "diary.txt" in warnings[0]


@pytest.mark.parametrize("failure", [errno.ENOSPC, errno.EROFS, errno.EACCES])
def test_a_full_or_read_only_disk_leaves_the_report_untouched(tmp_path, monkeypatch, failure):
    out = tmp_path / "report"
    publish(OLD, out)
    real_write = os.write

    def write(fd, data):
        if failure == errno.ENOSPC:
            raise OSError(failure, os.strerror(failure))
        return real_write(fd, data)

    def mkdir(path, *args, **kwargs):
        raise OSError(failure, os.strerror(failure), str(path))

    monkeypatch.setattr(os, "write" if failure == errno.ENOSPC else "mkdir", write if failure == errno.ENOSPC else mkdir)
    with pytest.raises(OutputError, match=f"report: cannot write the report: {os.strerror(failure)}"):
        publish(NEW, out)
    monkeypatch.undo()
    assert contents(out) == OLD and leftovers(out) == []


# --- a crash at every filesystem call ----------------------------------------------------

class Crash(BaseException):
    """The process dies: this call and every later one fails (no cleanup code runs to completion)."""


_CALLS = [(os, "mkdir"), (os, "open"), (os, "write"), (os, "fsync"), (os, "rename"), (os, "replace"),
          (os, "symlink"), (os, "unlink"), (os, "rmdir"), (shutil, "rmtree"), (pub, "_exchange")]


def _crash_at(monkeypatch, n: int) -> list:
    calls = []
    for module, name in _CALLS:
        real = getattr(module, name)

        def patched(*args, _real=real, _name=name, **kwargs):
            calls.append(_name)
            if len(calls) >= n:
                raise Crash(_name)
            return _real(*args, **kwargs)
        monkeypatch.setattr(module, name, patched)
    return calls


@pytest.mark.parametrize("start", ["absent", "versioned", "legacy", "legacy-no-exchange"])
def test_a_crash_at_every_step_leaves_a_whole_report_and_no_leftovers(tmp_path, monkeypatch, start):
    n, completed = 0, False
    while not completed:
        n += 1
        base = tmp_path / str(n)
        base.mkdir()
        out = base / "report"
        if start == "versioned":
            publish(OLD, out)
        elif start.startswith("legacy"):
            out.mkdir()
            legacy(out)
            legacy(base / ".report.old")
        old = None if start == "absent" else OLD
        if start == "legacy-no-exchange":
            monkeypatch.setattr(pub, "_exchange", lambda a, b: False)
        calls = _crash_at(monkeypatch, n)
        try:
            publish(NEW, out)
            completed = True
        except Crash:
            pass
        monkeypatch.undo()
        seen = contents(out)
        if start == "legacy-no-exchange" and seen is None:
            # without renameat2 the one migration takes two renames; the old report is whole, aside
            (aside,) = (base / ".report.d").glob("legacy-*")
            assert contents(aside) == OLD, (n, calls)
        else:
            assert seen in (old, NEW), (n, calls)
        publish(NEW, out)                                     # the next build
        assert contents(out) == NEW and leftovers(out) == [], (n, calls)
    assert n > 10                                             # every step of a publish was a crash point


def test_the_outputs_and_leftovers_are_git_ignored_and_the_package_is_not():
    root = Path(__file__).resolve().parents[2]
    if not (root / ".git").exists() or shutil.which("git") is None:
        pytest.skip("not a git checkout")
    ignored = ["report", ".report.d/0123abcd/report.pdf", ".report.old/report.html",
               ".report.staging-x1/report.tex", ".report.link-42"]
    kept = ["derivations/report/new_module.py", "tests/report/test_new_module.py"]
    run = subprocess.run(["git", "check-ignore", "--no-index", *ignored, *kept], cwd=root,
                         capture_output=True, text=True)
    assert run.stdout.split() == ignored
