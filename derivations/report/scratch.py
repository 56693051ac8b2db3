"""Temporary files of a build: latexmk's scratch directory and the failure logs.

A scratch directory is ``$TMPDIR/delay-report-<pid>-*``: removed when the build ends,
however it ends (a context manager; Ctrl-C and SIGTERM unwind through it), and, if the
process was killed outright, by the next build, which removes the scratch of every
process of this user that no longer runs.

Failure logs go to ``$TMPDIR/delay-analysis-<uid>/`` (issue 20, item 2): a directory in a
shared ``/tmp`` that anyone could have created first, holding links to anyone's files.  It is
created with mode 0700 and refused (:class:`UnsafeLogDirectory`) when it is a link, another
user owns it, or its mode is wider; it is checked on its open descriptor, and each log is
created in it through that descriptor with ``O_CREAT | O_EXCL | O_NOFOLLOW`` under a new name,
one per run (``build-failure-<time>-<pid>.log``), so that nothing is ever written through a
link or over a file.  The newest :data:`KEEP_LOGS` are kept.
"""
from __future__ import annotations

import os
import re
import shutil
import stat
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

__all__ = ["scratch_directory", "clean_stale_scratch", "write_log", "log_directory", "UnsafeLogDirectory",
           "SCRATCH_PREFIX", "KEEP_LOGS"]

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


#: How many failure logs are kept (the oldest beyond are removed when a new one is written).
KEEP_LOGS = 20
_LOG = re.compile(r"[a-z]+-failure-\d{8}T\d{6}-\d+(-\d+)?\.log")


class UnsafeLogDirectory(OSError):
    """The log directory is a link, another user's, or open to others: nothing is written there."""


def log_directory() -> Path:
    """``$TMPDIR/delay-analysis-<uid>/``."""
    return Path(tempfile.gettempdir()) / f"delay-analysis-{os.getuid()}"


def _open_private(directory: Path) -> int:
    """A descriptor of ``directory``, created mode 0700 if absent, if it is this user's and closed to others."""
    try:
        os.mkdir(directory, 0o700)
    except FileExistsError:
        pass
    try:
        fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        if os.path.islink(directory):
            raise UnsafeLogDirectory(f"{directory} is a symbolic link, not the directory this toolkit makes") from None
        raise exc
    info = os.fstat(fd)
    why = (f"is owned by uid {info.st_uid}, not by you (uid {os.getuid()})" if info.st_uid != os.getuid() else
           f"has mode {stat.S_IMODE(info.st_mode):04o}, open to others (0700 expected)"
           if info.st_mode & 0o077 else None)
    if why:
        os.close(fd)
        raise UnsafeLogDirectory(f"{directory} {why}: remove it, or set TMPDIR to a directory of your own")
    return fd


def write_log(kind: str, text: str) -> Path:
    """Write ``text`` to a new log ``<kind>-<time>-<pid>.log`` in :func:`log_directory`; its path.

    Raises :class:`UnsafeLogDirectory` (the directory is not safe to write in) or the
    :class:`OSError` of a failed write (a full disk); a link or a file already at the new name is
    never written through (``O_EXCL | O_NOFOLLOW``)."""
    directory = log_directory()
    dir_fd = _open_private(directory)
    try:
        stamp = time.strftime("%Y%m%dT%H%M%S")
        for attempt in range(100):
            name = f"{kind}-{stamp}-{os.getpid()}{f'-{attempt}' if attempt else ''}.log"
            try:
                fd = os.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | getattr(os, "O_CLOEXEC", 0),
                             0o600, dir_fd=dir_fd)
                break
            except FileExistsError:
                continue
        else:
            raise FileExistsError(f"{directory}: no free log name")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
        except OSError:
            os.unlink(name, dir_fd=dir_fd)
            raise
        _prune(dir_fd)
        return directory / name
    finally:
        os.close(dir_fd)


def _prune(dir_fd: int) -> None:
    """Remove the oldest of this toolkit's logs beyond :data:`KEEP_LOGS` (regular files only)."""
    logs = []
    for name in os.listdir(dir_fd):
        if _LOG.fullmatch(name):
            info = os.stat(name, dir_fd=dir_fd, follow_symlinks=False)
            if stat.S_ISREG(info.st_mode):
                logs.append((info.st_mtime, name))
    for _, name in sorted(logs)[:-KEEP_LOGS]:
        os.unlink(name, dir_fd=dir_fd)
