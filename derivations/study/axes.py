"""A sweep's axes: the variations a study names, expanded into candidates (Sec. IV.B).

An axis is one ``[[sweep.axis]]`` table; the sweep's candidates are the product of its axes'
values, in the order written (the first axis varies slowest).  The kinds:

``integration``
    ``targets = ["SMART:DDOT", "SMART:D"]`` (``SUBROUTINE:VARIABLE``, the integrated variable),
    ``algorithms = ["adams", ["rectangular", "eq13"], 0.7]``: each value one algorithm for every
    target, or a list with one per target.  An algorithm is a name (euler, trapezoidal,
    rectangular, adams, eq13) or an advance ratio Δ (Table 1's family, Eq. 10).
``frame_time``
    ``values = [0.025, 0.05]`` seconds; ``computer = "SIM"`` (optional) changes that computer
    alone, the rate of a fast loop against a slow one.
``frame``
    ``read = "SIM.DELTC"``, ``values = ["previous", "same"]``: previous-frame or same-frame data.
``calls``
    ``values = [{ FCC = ["CONTROL"], SIM = ["ENGINE", "AERO", "SMART"] }, ...]``: which computer
    runs which subroutine.

A change is plain data ``(kind, where, args...)``; :func:`apply` makes the variant.
"""
from __future__ import annotations

import itertools

from ..core.errors import InputError
from .variation import Variant, advance_ratio, algorithm_label, calls, frame, frame_time, integrate

__all__ = ["KINDS", "axis_changes", "expand", "apply"]

KINDS = ("integration", "frame_time", "frame", "calls")


def _label(kind: str, value) -> str:
    if kind == "integration":
        return "+".join(algorithm_label(advance_ratio(v, "")) for v in value)
    if kind == "frame_time":
        return f"{float(value) * 1000:g} ms"
    if kind == "calls":
        return "; ".join(f"{k}: {' '.join(v)}" for k, v in value.items())
    return str(value)


def axis_changes(axis: dict, where: str) -> tuple[str, list[tuple]]:
    """The axis's name and its values as changes ``(kind, where, args...)``, each checked for its
    type (a bad name or an algorithm outside the family fails here, in one line)."""
    if not isinstance(axis, dict):
        raise InputError(where, "expected a table")
    kind = axis.get("kind")
    if kind not in KINDS:
        raise InputError(f"{where}.kind", f"unknown axis {kind!r}: expected one of {', '.join(KINDS)}")
    allowed = {"integration": {"kind", "targets", "algorithms"}, "frame_time": {"kind", "values", "computer"},
               "frame": {"kind", "read", "values"}, "calls": {"kind", "values"}}[kind]
    unknown = sorted(set(axis) - allowed)
    if unknown:
        raise InputError(f"{where}.{unknown[0]}", f"unknown key for a {kind} axis (expected {', '.join(sorted(allowed))})")
    values_key = "algorithms" if kind == "integration" else "values"
    values = axis.get(values_key)
    if not isinstance(values, list) or not values:
        raise InputError(f"{where}.{values_key}", "expected a non-empty list: an empty axis makes an empty sweep")
    changes = []
    if kind == "integration":
        targets = axis.get("targets")
        if isinstance(targets, str):
            targets = [targets]
        if not isinstance(targets, list) or not targets or not all(isinstance(t, str) and ":" in t for t in targets):
            raise InputError(f"{where}.targets", 'expected ["SUBROUTINE:VARIABLE", ...], the integrated variables')
        for j, v in enumerate(values):
            per = v if isinstance(v, list) else [v] * len(targets)
            if len(per) != len(targets):
                raise InputError(f"{where}.algorithms[{j}]", f"expected {len(targets)} algorithms, one per target")
            for a in per:
                advance_ratio(a, f"{where}.algorithms[{j}]")
            changes.append(("integration", f"{where}.algorithms[{j}]", tuple(t.upper() for t in targets), tuple(per)))
        name = "integration of " + ", ".join(t.upper() for t in targets)
    elif kind == "frame_time":
        computer = axis.get("computer")
        if computer is not None and not isinstance(computer, str):
            raise InputError(f"{where}.computer", "expected a computer's name")
        for j, v in enumerate(values):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
                raise InputError(f"{where}.values[{j}]", f"expected a frame time in seconds > 0, got {v!r}")
            changes.append(("frame_time", f"{where}.values[{j}]", computer, v))
        name = f"frame time of {computer}" if computer else "frame time"
    elif kind == "frame":
        read = axis.get("read")
        if not isinstance(read, str) or "." not in read:
            raise InputError(f"{where}.read", 'expected "COMPUTER.VARIABLE", a read from another computer')
        for j, v in enumerate(values):
            if v not in ("previous", "same"):
                raise InputError(f"{where}.values[{j}]", f'expected "previous" or "same", got {v!r}')
            changes.append(("frame", f"{where}.values[{j}]", read, v))
        name = f"frame of {read}"
    else:
        for j, v in enumerate(values):
            if not isinstance(v, dict) or not v:
                raise InputError(f"{where}.values[{j}]", "expected a table of computer = [subroutines]")
            changes.append(("calls", f"{where}.values[{j}]", v))
        name = "subroutines per computer"
    return name, changes


def _value(change: tuple):
    kind = change[0]
    return {"integration": lambda: change[3], "frame_time": lambda: change[3], "frame": lambda: change[3],
            "calls": lambda: change[2]}[kind]()


def expand(prefix: str, axes: list[tuple[str, list[tuple]]]) -> list[tuple[str, tuple, tuple]]:
    """(name, changes, labels) of every combination, the first axis slowest."""
    out = []
    for combo in itertools.product(*[changes for _, changes in axes]):
        labels = tuple((axis, _label(c[0], _value(c))) for (axis, _), c in zip(axes, combo))
        name = f"{prefix}: " + ", ".join(v for _, v in labels) if prefix else ", ".join(v for _, v in labels)
        out.append((name, tuple(combo), labels))
    return out


def apply(base: Variant, changes: tuple, name: str) -> Variant:
    """The variant ``changes`` make of ``base`` (each rewrite recorded in its ledger)."""
    variant = base.with_rewrite(name) if changes else base
    for change in changes:
        kind, where = change[0], change[1]
        if kind == "integration":
            for target, algorithm in zip(change[2], change[3]):
                variant = integrate(variant, target, algorithm, where)
        elif kind == "frame_time":
            variant = frame_time(variant, change[2], change[3], where)
        elif kind == "frame":
            variant = frame(variant, change[2], change[3], where)
        else:
            variant = calls(variant, change[2], where)
    return variant
