"""The pinned status of every published-value check (``data/pinned_statuses.toml``).

``python build.py check`` and the tests compare the recomputed statuses with this file; a
status that moves is a decision, made by editing the file.
"""
from __future__ import annotations

from pathlib import Path

from ..checks.registry import CheckResult
from ..checks.status import Status
from ..core.errors import InputError
from ..core.files import read_toml
from .sources import SEED_DIR

__all__ = ["PINNED_FILE", "STATUSES", "load_pinned", "status_changes"]

PINNED_FILE = SEED_DIR / "data" / "pinned_statuses.toml"
#: The statuses a check may be pinned to (the one Status type, in the report's order).
STATUSES = tuple(Status)


def load_pinned(path: Path = PINNED_FILE) -> dict[str, str]:
    """Check id -> pinned status."""
    path = Path(path)
    data, _ = read_toml(path, str(path), "pinned statuses")
    pinned = data.get("status")
    if not isinstance(pinned, dict):
        raise InputError(f"{path}: status", "missing (a table of check id = status)")
    for key, value in pinned.items():
        if value not in STATUSES:
            raise InputError(f"{path}: status.{key}", f"{value!r} is not one of {', '.join(STATUSES)}")
    return dict(pinned)


def status_changes(checks: list[CheckResult], pinned: dict[str, str]) -> list[str]:
    """One line per difference: a moved status, a check not pinned, a pinned check gone."""
    now = {c.id: c.status for c in checks}
    lines = [f"{key}: pinned {pinned[key]}, now {now[key]}" for key in now
             if key in pinned and now[key] != pinned[key]]
    lines += [f"{key}: not pinned, now {now[key]}" for key in now if key not in pinned]
    lines += [f"{key}: pinned {pinned[key]}, no longer checked" for key in pinned if key not in now]
    return lines
