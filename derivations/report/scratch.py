"""Temporary files of a build: latexmk's scratch directory and the failure logs.

A scratch directory is ``$TMPDIR/delay-report-<pid>-*``: removed when the build ends,
however it ends (a context manager; Ctrl-C and SIGTERM unwind through it), and, if the
process was killed outright, by the next build, which removes the scratch of every
process of this user that no longer runs.  Failure logs go to one fixed directory,
``$TMPDIR/delay-analysis-<uid>/``, one file per kind, overwritten by the next failure,
so they never pile up.
"""
from __future__ import annotations

import os
import re
import shutil
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

__all__ = ["scratch_directory", "clean_stale_scratch", "log_path", "SCRATCH_PREFIX"]

SCRATCH_PREFIX = "delay-report-"
_OURS = re.compile(re.escape(SCRATCH_PREFIX) + r"(?P<pid>\d+)-\w+$")
# The toolkit before pid-named scratch wrote delay-report-<random> and
# delay-report-failed-<random>; those older than a day are certainly finished.
_OLD = re.compile(re.escape(SCRATCH_PREFIX) + r"(failed-)?\w+$")
_OLD_AGE = 86400.0


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def clean_stale_scratch(directory: Path | None = None) -> list[Path]:
    """Remove scratch directories this user's finished builds left; return them."""
    directory = Path(directory or tempfile.gettempdir())
    removed = []
    try:
        entries = list(directory.iterdir())
    except OSError:
        return removed
    for entry in entries:
        try:
            info = entry.lstat()
        except OSError:
            continue
        if not entry.is_dir() or entry.is_symlink() or info.st_uid != os.getuid():
            continue
        ours = _OURS.match(entry.name)
        if ours:
            stale = int(ours["pid"]) != os.getpid() and not _running(int(ours["pid"]))
        else:
            stale = bool(_OLD.match(entry.name)) and time.time() - info.st_mtime > _OLD_AGE
        if stale:
            shutil.rmtree(entry, ignore_errors=True)
            removed.append(entry)
    return removed


@contextmanager
def scratch_directory():
    """A private scratch directory for one LaTeX run, removed on any exit."""
    clean_stale_scratch()
    path = Path(tempfile.mkdtemp(prefix=f"{SCRATCH_PREFIX}{os.getpid()}-"))
    try:
        yield path
    finally:
        shutil.rmtree(path, ignore_errors=True)


def log_path(kind: str) -> Path:
    """``$TMPDIR/delay-analysis-<uid>/<kind>.log`` (the directory is created, mode 0700)."""
    directory = Path(tempfile.gettempdir()) / f"delay-analysis-{os.getuid()}"
    directory.mkdir(mode=0o700, exist_ok=True)
    return directory / f"{kind}.log"
