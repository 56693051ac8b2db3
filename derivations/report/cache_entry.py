"""One cache entry on disk: a small typed header, data parts, and the SHA-256 of both.

An entry file is::

    delay-analysis cache entry\\n
    sha256:<64 hex digits>\\n
    {"format": 1, "key": "...", "parts": [["json", 1234], ["bytes", 56789]], "unit": "..."}\\n
    <the parts' bytes, one after another>

The digest covers everything after its own line (the header line and the parts), so that any
changed byte, in the header or in the data, fails :func:`read_entry`; the header names the
unit and the key the entry was written for (a file renamed to another key is refused) and
each part's kind and length.  The kinds are data only: ``json`` (the value's tree, part 0),
``bytes`` (a file as it is) and ``npy`` (a numpy array, ``numpy.save(allow_pickle=False)``);
what they mean is :mod:`derivations.report.cache_codec`'s.  The entry does not know how its
key was computed (:mod:`derivations.report.cache`): the key scheme can change without
touching the format.

>>> data = entry_bytes("unit", "k1", [("json", b"[1]"), ("bytes", b"%PDF")])
>>> parse_entry(data, "unit", "k1")
[('json', b'[1]'), ('bytes', b'%PDF')]
>>> broken = data[:-1] + b"G"
>>> parse_entry(broken, "unit", "k1")
Traceback (most recent call last):
    ...
derivations.report.cache_entry.BadEntry: the entry's SHA-256 does not match its contents
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import stat

__all__ = ["entry_bytes", "parse_entry", "read_entry", "BadEntry", "FORMAT", "PART_KINDS"]

MAGIC = b"delay-analysis cache entry\n"
FORMAT = 1
PART_KINDS = ("json", "bytes", "npy")
_DIGEST = re.compile(rb"sha256:([0-9a-f]{64})\n")
#: No entry is larger (the seed's largest, a section with its figures, is under 2 MB).
MAX_ENTRY_BYTES = 1 << 30


class BadEntry(ValueError):
    """An entry that is not whole, not this format, or not the one asked for: recompute it."""


def _header(unit: str, key: str, parts) -> bytes:
    header = {"format": FORMAT, "key": key, "parts": [[kind, len(data)] for kind, data in parts], "unit": unit}
    return json.dumps(header, sort_keys=True, ensure_ascii=True, allow_nan=False).encode("ascii") + b"\n"


def entry_bytes(unit: str, key: str, parts: list[tuple[str, bytes]]) -> bytes:
    """The bytes of the entry for ``unit`` under ``key`` holding ``parts`` (``(kind, bytes)``)."""
    if any(kind not in PART_KINDS for kind, _ in parts):
        raise ValueError(f"part kinds are {PART_KINDS}")
    body = _header(unit, key, parts) + b"".join(data for _, data in parts)
    return MAGIC + b"sha256:" + hashlib.sha256(body).hexdigest().encode("ascii") + b"\n" + body


def _refuse_constant(name):
    raise BadEntry(f"{name} in the header")


def parse_entry(data: bytes, unit: str, key: str) -> list[tuple[str, bytes]]:
    """The parts of the entry ``data`` if it is whole and was written for ``unit`` and ``key``."""
    if not data.startswith(MAGIC):
        raise BadEntry("not a cache entry of this format")
    digest = _DIGEST.match(data, len(MAGIC))
    if digest is None:
        raise BadEntry("no SHA-256 line")
    body = data[digest.end():]
    if hashlib.sha256(body).hexdigest().encode("ascii") != digest[1]:
        raise BadEntry("the entry's SHA-256 does not match its contents")
    line, newline, payload = body.partition(b"\n")
    try:
        header = json.loads(line.decode("ascii"), parse_constant=_refuse_constant)
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise BadEntry(f"an unreadable header: {exc}") from None
    if not newline or type(header) is not dict or header.get("format") != FORMAT:
        raise BadEntry("not a header of this format")
    if header.get("unit") != unit or header.get("key") != key:
        raise BadEntry("written for another unit or key")
    spec = header.get("parts")
    if type(spec) is not list or not all(type(q) is list and len(q) == 2 and q[0] in PART_KINDS
                                         and type(q[1]) is int and q[1] >= 0 for q in spec):
        raise BadEntry("the parts are not [kind, length] pairs")
    if sum(n for _, n in spec) != len(payload):
        raise BadEntry("the parts' lengths do not add up to the entry's")
    parts, start = [], 0
    for kind, n in spec:
        parts.append((kind, payload[start:start + n]))
        start += n
    return parts


def read_entry(path, unit: str, key: str) -> list[tuple[str, bytes]]:
    """:func:`parse_entry` of the regular file ``path`` (a link is not followed; a missing file
    raises :class:`FileNotFoundError`)."""
    fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    with os.fdopen(fd, "rb") as f:
        info = os.fstat(f.fileno())
        if not stat.S_ISREG(info.st_mode) or info.st_size > MAX_ENTRY_BYTES:
            raise BadEntry("not a regular file of a cache entry's size")
        return parse_entry(f.read(MAX_ENTRY_BYTES + 1), unit, key)
