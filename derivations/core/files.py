"""Reading a user's file: only a regular file, only up to a size, TOML errors at ``file:line:col``.

Every file the toolkit reads because a user named it (a configuration, a study, a program, the
pinned statuses) is read here, so that no path can make it wait or fill the memory:
``/dev/zero`` never ends, a FIFO blocks until someone writes to it, a directory is no file.
The file is opened without waiting (``O_NONBLOCK``: a FIFO opens at once, and is then refused),
checked on the open descriptor (``fstat``: the file that was opened is the one checked), and
read up to :data:`MAX_INPUT_BYTES`.

This module imports nothing heavy: the command line rejects such paths before it loads sympy.

>>> import tempfile, os
>>> d = tempfile.mkdtemp()
>>> read_input(d, "study.toml", "study")
Traceback (most recent call last):
    ...
derivations.core.errors.InputError: study.toml: is a directory, not a study file
>>> toml_error_where("a = 1\\nb = = 2", "Invalid value (at line 2, column 5)")
(2, 5, 'Invalid value')
"""
from __future__ import annotations

import os
import re
import stat
import tomllib

from .errors import InputError

__all__ = ["MAX_INPUT_BYTES", "read_input", "read_text", "read_toml", "toml_error_where", "check_input", "parse_toml"]

#: The largest configuration, study or program accepted: the seed's largest is 5 kB, and a
#: 100 000-character expression is 0.1 MB; past this a file is surely not one of them.
MAX_INPUT_BYTES = 8 * 1024 * 1024

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _open_regular(path, where: str, what: str, limit: int) -> int:
    """An open descriptor of the regular file ``path`` no larger than ``limit`` bytes."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise InputError(where, f"cannot read {what}: {exc.strerror or exc}") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            kind = _kind(info.st_mode)
            raise InputError(where, f"is {kind}, not a {what} file" if kind.startswith("a ") else
                             f"{kind}: a {what} is read from a regular file")
        if info.st_size > limit:
            raise InputError(where, f"{info.st_size} bytes: larger than the {limit} bytes a {what} file may have")
    except BaseException:
        os.close(fd)
        raise
    return fd


def check_input(path, where: str, what: str, limit: int = MAX_INPUT_BYTES) -> None:
    """Refuse ``path`` unless it is a regular file of at most ``limit`` bytes (nothing is read)."""
    os.close(_open_regular(path, where, what, limit))


def read_input(path, where: str, what: str, limit: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of the regular file ``path``; an :class:`InputError` at ``where`` for anything
    else (missing, unreadable, a directory, a FIFO, a device, larger than ``limit``)."""
    fd = _open_regular(path, where, what, limit)
    try:
        with os.fdopen(fd, "rb") as f:
            os.set_blocking(f.fileno(), True)
            data = f.read(limit + 1)   # a file that grew while it was read is still capped
    except OSError as exc:
        raise InputError(where, f"cannot read {what}: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise InputError(where, f"larger than the {limit} bytes a {what} file may have")
    return data


def read_text(path, where: str, what: str, limit: int = MAX_INPUT_BYTES) -> str:
    """:func:`read_input` decoded as UTF-8 (an error names the line of the first bad byte)."""
    raw = read_input(path, where, what, limit)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise InputError(where, f"not UTF-8 text (byte 0x{raw[exc.start]:02x} on line {line}); "
                                "TOML files are UTF-8") from None


def toml_error_where(text: str, message: str) -> tuple[int, int, str]:
    """``(line, column, what)`` of a :class:`tomllib.TOMLDecodeError` message (Python 3.11's
    carries them only in its text: ``... (at line 3, column 9)`` or ``(at end of document)``)."""
    found = re.search(r"\s*\(at line (\d+), column (\d+)\)$", message)
    if found:
        return int(found[1]), int(found[2]), message[:found.start()]
    found = re.search(r"\s*\(at end of document\)$", message)
    lines = text.split("\n")
    return len(lines), len(lines[-1]) + 1, message[:found.start()] if found else message


def read_toml(path, name: str, what: str, where: str | None = None,
              limit: int = MAX_INPUT_BYTES) -> tuple[dict, str]:
    """The TOML tree of the file ``path`` and its text.  A syntax error is at ``name:line:col``
    (``name`` its file name), as compilers give it; a file that cannot be read is at ``where``
    (default ``name``: a study names its key)."""
    text = read_text(path, where or name, what, limit)
    return parse_toml(text, name), text


def parse_toml(text: str, name: str) -> dict:
    """The TOML tree of ``text``; a syntax error is at ``name:line:col``."""
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        line, column, why = toml_error_where(text, str(exc))
        raise InputError(f"{name}:{line}:{column}", f"not valid TOML: {why}") from None
    except RecursionError:   # arrays nested thousands deep
        raise InputError(name, "not valid TOML: nested too deeply") from None
