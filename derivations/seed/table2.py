"""Table 2 checked cell by cell: computed limits, the registry, and the non-number cells.

Number cells (``[[value]]`` of ``table2.toml``) go through :func:`derivations.checks.registry.check_all`
with :func:`computed_values`.  Cells that are not numbers as transcribed (``[[glyph]]``: OCR
glyphs, a symbol read as ∞, "> 10") and the Suitability column's "#" marks (``[[mark]]``)
are classified here with the same statuses:

``agrees``
    the printed text, taken as it stands, holds (a bound "> 10" is met);
``transcription``
    it holds under one of the entry's stated readings (tried in order);
``disagrees``
    neither.

A number reading is compared at its printed precision by :func:`derivations.checks.registry.check`;
"∞" holds when the deviation never reaches its threshold in the sought range
(0, THETA_MAX]; "> X" when the limit exceeds X.
"""
from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .sources import REGISTRY_DIR
from ..checks.registry import CheckResult, Published, check, check_all, load_registry
from ..checks.status import Status
from ..core.printing import Transcribed
from ..responses.integration import DELTA_EQ13
from ..responses.integration_response import COLUMNS, THETA_MAX, deviation_function
from .integration_tables import CASES, table2_limits

__all__ = ["REGISTRY", "SUITABILITY", "Glyph", "computed_values", "load_glyphs", "load_marks",
           "check_glyph", "check_mark", "extra_checks", "table2_checks", "latex_safe", "transcribed",
           "format_limit", "deviation_at", "source", "parse_source", "CODES"]

REGISTRY = REGISTRY_DIR / "table2.toml"
#: The Suitability column's timing for each row, as printed ("no delay", "delay", "delay or not").
SUITABILITY = {"euler": ("phase_no_delay",), "trap": ("phase_no_delay",), "eq13": ("phase_no_delay",),
               "rect": ("phase_no_delay", "phase_delay"), "adams": ("phase_delay",),
               "adams_trap": ("phase_delay",), "rect_eq13": ("phase_delay",)}
#: Short column codes of the registry ids and sources: t2.<case>.<code>.
CODES = {"amplitude": "amp", "phase_no_delay": "ph", "phase_delay": "phT", "suitability": "band"}
_BEST = {"single": ("phase_no_delay", False), "single_T": ("phase_delay", False), "double_T": ("phase_delay", True)}
# Characters the report's LaTeX preamble can typeset in prose (report.tex.j2 declarations).
_SAFE = set("Δωπδ∞≤≥−±×√≈")


def latex_safe(text: str) -> str:
    """``text`` with characters the LaTeX preamble cannot set written as [U+XXXX].

    Adjacent escapes are separated by a space, so a long OCR glyph run can break a line.
    """
    out, escaped = [], False
    for ch in text:
        if ord(ch) < 128 or ch in _SAFE:
            out.append(ch)
            escaped = False
        else:
            out.append((" " if escaped else "") + f"[U+{ord(ch):04X}]")
            escaped = True
    return "".join(out)


def transcribed(text: str) -> Transcribed:
    """The OCR text that :func:`latex_safe` wrote (checks.json keeps the [U+XXXX] form), as
    the reader sees it: the glyphs themselves, or a described placeholder where the PDF
    cannot set them (:class:`~derivations.core.printing.Transcribed`).

    >>> transcribed("[U+06F2]. S") == "\u06f2. S"
    True
    """
    joined = re.sub(r"(?<=\]) (?=\[U\+)", "", text)  # the space latex_safe put between two escapes
    return Transcribed(re.sub(r"\[U\+([0-9A-F]{4,6})\]", lambda m: chr(int(m.group(1), 16)), joined))


def format_limit(value: float) -> str:
    """A limit to three significant digits; ``inf`` (not reached in the sought range) as '> 10'."""
    return f"{value:.3g}" if math.isfinite(value) else f"> {THETA_MAX:g}"


@lru_cache(maxsize=1)
def _bands() -> dict:
    L = table2_limits()
    return {c.key: {timing: min(L[(c.key, "amplitude")].value, L[(c.key, timing)].value)
                    for timing in ("phase_no_delay", "phase_delay")} for c in CASES}


def source(case: str, column: str) -> str:
    """Registry id and source of a Table 2 cell: ``t2.<case>.<amp|ph|phT|band>``."""
    return f"t2.{case}.{CODES[column]}"


def parse_source(name: str) -> tuple[str, str] | None:
    """(case key, column) of a Table 2 cell's source, or None for other sources."""
    parts = name.split(".")
    inverse = {v: k for k, v in CODES.items()}
    if len(parts) == 3 and parts[0] == "t2" and parts[2] in inverse:
        return parts[1], inverse[parts[2]]
    return None


def computed_values() -> dict:
    """Every registry ``source`` of ``table2.toml`` -> its computed value.

    Limits are floats (``inf`` when not reached in (0, THETA_MAX]); the Suitability band is
    the smaller of the amplitude limit and the phase limit(s) of the row's printed timing;
    the "#" marks are case keys.
    """
    L, bands = table2_limits(), _bands()
    out = {source(key, col): lim.value for (key, col), lim in L.items()}
    out.update({source(key, "suitability"): min(bands[key][t] for t in timings)
                for key, timings in SUITABILITY.items()})
    for name, (timing, double) in _BEST.items():
        pool = [c for c in CASES if c.double == double]
        out[f"t2.best.{name}"] = max(pool, key=lambda c: bands[c.key][timing]).key
    out["eq13.delta"] = float(DELTA_EQ13)
    return out


@dataclass(frozen=True)
class Glyph:
    """A Table 2 cell that is not a number as transcribed, or a "#" mark."""

    id: str
    where: str
    quantity: str
    printed: str
    source: str
    readings: tuple = ()
    note: str = ""


def _load(path: Path, table: str) -> list[Glyph]:
    data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    return [Glyph(g["id"], g["where"], g["quantity"], g["printed"], g["source"],
                  tuple((r["text"], r["why"]) for r in g.get("readings", [])), g.get("note", ""))
            for g in data.get(table, [])]


def load_glyphs(path: Path = REGISTRY) -> list[Glyph]:
    """The ``[[glyph]]`` entries of the registry, in file order."""
    return _load(path, "glyph")


def load_marks(path: Path = REGISTRY) -> list[Glyph]:
    """The ``[[mark]]`` entries (Suitability's "#"), in file order."""
    return _load(path, "mark")


def _holds(text: str, value: float, entry: Glyph) -> tuple[bool | None, str]:
    """Does the reading ``text`` hold for ``value``?  ``None`` when ``text`` is no reading at all."""
    text = text.strip()
    if text == "∞":
        return math.isinf(value), ""
    m = re.fullmatch(r">\s*(\d+(?:\.\d+)?)", text)
    if m:
        return value > float(m.group(1)), ""
    try:
        res = check(Published(entry.id, entry.where, entry.quantity, text, "number", entry.source),
                    {entry.source: value})
    except ValueError:
        return None, ""
    return res.status is Status.AGREES, res.note


def check_glyph(entry: Glyph, computed: dict) -> CheckResult:
    """Classify one non-number cell (see the module docstring)."""
    value = computed[entry.source]
    base = dict(id=entry.id, where=entry.where, quantity=entry.quantity,
                published=latex_safe(entry.printed), computed=format_limit(value) if math.isinf(value)
                else f"{value:.8g}")
    ok, detail = _holds(entry.printed, value, entry)
    if ok:
        return CheckResult(**base, status=Status.AGREES, note=latex_safe(entry.note))
    for text, why in entry.readings:
        if _holds(text, value, entry)[0]:
            note = f"agrees if read as '{text}' ({why})"
            return CheckResult(**base, status=Status.TRANSCRIPTION,
                               note=latex_safe("; ".join(filter(None, [note, entry.note]))))
    tried = ", ".join(f"'{t}'" for t, _ in entry.readings) or "none stated"
    why = f"holds neither as printed nor under the stated readings ({tried})"
    if entry.readings:
        _, detail = _holds(entry.readings[0][0], value, entry)
    parsed = parse_source(entry.source)
    limit = table2_limits().get(parsed) if parsed else None
    jump = (f"the computed limit {value:.4g} is a jump of the deviation past its threshold, not a crossing"
            if limit is not None and limit.kind == "jump" else "")
    return CheckResult(**base, status=Status.DISAGREES,
                       note=latex_safe("; ".join(filter(None, [why, detail, jump, entry.note]))))


def check_mark(entry: Glyph, computed: dict) -> CheckResult:
    """A "#" mark: the printed case is the computed best of its group."""
    value = computed[entry.source]
    ok = value == entry.printed
    return CheckResult(entry.id, entry.where, entry.quantity, entry.printed, value,
                       Status.AGREES if ok else Status.DISAGREES,
                       "" if ok else "another case of the same group has the larger computed band")


def extra_checks(path: Path = REGISTRY) -> list[CheckResult]:
    """Check rows of the non-number cells and the "#" marks (not read by load_registry)."""
    computed = computed_values()
    return ([check_glyph(g, computed) for g in load_glyphs(path)]
            + [check_mark(m, computed) for m in load_marks(path)])


def table2_checks(path: Path = REGISTRY) -> list[CheckResult]:
    """All check rows of the registry: number cells, then non-number cells and marks."""
    return check_all(load_registry(path), computed_values()) + extra_checks(path)


def deviation_at(name: str, theta: float) -> float | None:
    """The deviation a limit cell measures, at ωT = ``theta`` (None for non-limit sources)."""
    parsed = parse_source(name)
    if parsed is None or parsed[1] not in COLUMNS:
        return None
    case = next(c for c in CASES if c.key == parsed[0])
    return float(deviation_function(tuple(float(d) for d in case.deltas), parsed[1])(np.array([theta]))[0])
