"""The status of a check against a printed value: one type, in the report's order.

A printed number or formula is ``agrees`` (within half a unit of its last printed digit,
or identical), ``transcription`` (agrees only under one plausible misreading of the OCR
text) or ``disagrees`` (see :mod:`derivations.checks.registry`).  Members are strings, so
a status prints, compares and serializes as its word.

Examples
--------
>>> [str(s) for s in Status]
['agrees', 'transcription', 'disagrees']
>>> Status("agrees") is Status.AGREES, Status.DISAGREES == "disagrees"
(True, True)
>>> count_statuses(["agrees", "disagrees", "agrees"])
{'agrees': 2, 'transcription': 0, 'disagrees': 1}
"""
from __future__ import annotations

from collections.abc import Iterable
from enum import StrEnum

__all__ = ["Status", "count_statuses"]


class Status(StrEnum):
    """A check's verdict; iteration order is the order the report counts them in."""

    AGREES = "agrees"
    TRANSCRIPTION = "transcription"
    DISAGREES = "disagrees"


def count_statuses(statuses: Iterable[str]) -> dict[str, int]:
    """How many of each status, keyed by the status word, every status present (zeros included)."""
    statuses = [Status(s) for s in statuses]
    return {s.value: statuses.count(s) for s in Status}
