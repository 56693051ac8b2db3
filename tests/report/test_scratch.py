"""derivations.report.scratch: latexmk's scratch is removed on any exit, and stale scratch by the next build."""
import os
import subprocess
import sys
import time

import pytest

from derivations.report import scratch


@pytest.fixture
def tmpdir_(tmp_path, monkeypatch):
    monkeypatch.setattr(scratch.tempfile, "tempdir", str(tmp_path))
    return tmp_path


def _dead_pid() -> int:
    process = subprocess.Popen([sys.executable, "-c", "pass"])
    process.wait()
    return process.pid


def test_the_scratch_goes_on_an_interrupt(tmpdir_):
    with pytest.raises(KeyboardInterrupt):
        with scratch.scratch_directory() as path:
            (path / "report.tex").write_text("x")
            raise KeyboardInterrupt
    assert not path.exists() and path.name.startswith(f"delay-report-{os.getpid()}-")


def test_stale_scratch_of_finished_processes_is_removed(tmpdir_):
    dead = tmpdir_ / f"delay-report-{_dead_pid()}-abc"
    alive = tmpdir_ / f"delay-report-{os.getppid()}-abc"
    old_style = tmpdir_ / "delay-report-k2j3h4"
    recent_old_style = tmpdir_ / "delay-report-failed-x9"
    other = tmpdir_ / "delay-reports-mine"
    for path in (dead, alive, old_style, recent_old_style, other):
        path.mkdir()
        (path / "report.log").write_text("x")
    day_ago = time.time() - 2 * 86400
    os.utime(old_style, (day_ago, day_ago))
    assert sorted(scratch.clean_stale_scratch()) == sorted([dead, old_style])
    assert alive.exists() and recent_old_style.exists() and other.exists()


def test_each_failure_gets_its_own_log_in_a_private_directory(tmpdir_):
    first = scratch.write_log("build-failure", "one")
    second = scratch.write_log("build-failure", "two")
    assert first.parent == second.parent == tmpdir_ / f"delay-analysis-{os.getuid()}" and first != second
    assert (first.parent.stat().st_mode & 0o777) == 0o700 and (first.stat().st_mode & 0o777) == 0o600
    assert first.read_text() == "one" and second.read_text() == "two"


def test_only_the_newest_logs_are_kept(tmpdir_, monkeypatch):
    monkeypatch.setattr(scratch, "KEEP_LOGS", 3)
    written = []
    for k in range(5):
        written.append(scratch.write_log("build-failure", str(k)))
        os.utime(written[-1], (1000 + k, 1000 + k))
    assert sorted(p.name for p in written[0].parent.iterdir()) == sorted(p.name for p in written[-3:])


def _victim(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    return victim


def test_a_link_at_the_logs_name_is_never_written_through(tmpdir_, tmp_path, monkeypatch):
    victim = _victim(tmp_path)
    directory = scratch.log_directory()
    directory.mkdir(mode=0o700)
    monkeypatch.setattr(scratch.time, "strftime", lambda fmt: "20260101T000000")
    (directory / f"build-failure-20260101T000000-{os.getpid()}.log").symlink_to(victim)
    path = scratch.write_log("build-failure", "traceback")
    assert victim.read_text() == "precious" and not path.is_symlink() and path.read_text() == "traceback"


@pytest.mark.parametrize("how", ["mode 0755", "a link to another directory"])
def test_a_log_directory_open_to_others_is_refused(tmpdir_, tmp_path, how):
    directory = scratch.log_directory()
    if how == "mode 0755":
        directory.mkdir(mode=0o700)
        directory.chmod(0o755)
        match = r"has mode 0755, open to others"
    else:
        (tmp_path / "elsewhere").mkdir(mode=0o700)
        directory.symlink_to(tmp_path / "elsewhere")
        match = r"is a symbolic link"
    with pytest.raises(scratch.UnsafeLogDirectory, match=match):
        scratch.write_log("build-failure", "x")
    assert not any((tmp_path / "elsewhere").glob("*")) if how != "mode 0755" else True


@pytest.mark.skipif(os.geteuid() != 0, reason="making a directory another user's needs root (chown)")
def test_a_log_directory_another_user_made_first_is_refused(tmpdir_, tmp_path):
    """Issue 20, item 2: user nobody creates $TMPDIR/delay-analysis-<uid>/ holding a link."""
    victim = _victim(tmp_path)
    directory = scratch.log_directory()
    directory.mkdir(mode=0o777)
    (directory / "build-failure.log").symlink_to(victim)
    os.chown(directory, 65534, 65534)
    with pytest.raises(scratch.UnsafeLogDirectory, match=r"is owned by uid 65534, not by you"):
        scratch.write_log("build-failure", "x")
    assert victim.read_text() == "precious"
