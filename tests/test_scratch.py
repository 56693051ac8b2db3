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


def test_the_log_directory_is_private_and_fixed(tmpdir_):
    path = scratch.log_path("build-failure")
    assert path.parent == tmpdir_ / f"delay-analysis-{os.getuid()}"
    assert (path.parent.stat().st_mode & 0o777) == 0o700 and scratch.log_path("build-failure") == path
