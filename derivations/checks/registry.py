"""Published-value registry and checks: every number the report prints, compared.

Each registry entry (``derivations/data/published/*.toml``) records a number as the
transcription prints it, where it is printed, and which computed quantity (``source``)
it is to be compared with.  The comparison is made at the printed precision: half a
unit in the last printed digit.  The status is

``agrees``
    within half a unit of the last printed digit;
``transcription``
    disagrees as printed, but agrees under one plausible misreading of the printed text:
    a lost sign, one OCR-confusable digit, one dropped interior digit, or a reading stated
    in the registry (an OCR glyph such as ``ተ•ተ`` for ``4.4``);
``disagrees``
    neither; the difference is stated in units of the last printed digit.

The misreadings are one fixed list applied to every entry alike; no tolerance is ever
widened and no parameter is changed to make a number agree.
"""
from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass
from decimal import Decimal
from pathlib import Path

from ..core.errors import InputError
from .status import Status

__all__ = ["Published", "CheckResult", "load_registry", "check", "check_all", "check_formula", "parse_printed",
           "misreadings"]

KINDS = ("number", "factor", "pair")

# Digits OCR mistakes for one another in this transcription's typeface.
_CONFUSABLE = {"0": "689", "1": "7", "3": "8", "5": "6", "6": "058", "7": "1", "8": "0369", "9": "08"}
_NUMBER = re.compile(r"[+-]?\d+(?:\.\d+)?(?:e[+-]?\d+)?")


@dataclass(frozen=True)
class Published:
    """One printed number: ``printed`` as the transcription gives it (see :func:`parse_printed`)."""

    id: str
    where: str
    quantity: str
    printed: str
    kind: str
    source: str
    readings: tuple[tuple[str, str], ...] = ()
    note: str = ""


@dataclass(frozen=True)
class CheckResult:
    id: str
    where: str
    quantity: str
    published: str
    computed: str
    status: Status
    note: str
    #: for formula checks, the (printed, derived) sympy objects, for the report to typeset
    formulas: tuple | None = None

    def __post_init__(self):
        object.__setattr__(self, "status", Status(self.status))  # a word outside Status is refused here

    def to_json(self) -> dict:
        return {k: str(getattr(self, k)) if k == "status" else getattr(self, k)
                for k in ("id", "where", "quantity", "published", "computed", "status", "note")}


def load_registry(path: Path) -> list[Published]:
    """Read one registry file; malformed entries name the file and the key."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(path.name, f"not valid TOML: {exc}") from None
    entries = []
    for k, raw in enumerate(data.get("value", [])):
        key = f"value[{k}]"
        for name in ("id", "where", "quantity", "printed", "kind", "source"):
            if not isinstance(raw.get(name), str):
                raise InputError(f"{path.name}: {key}.{name}", "missing or not a string")
        if raw["kind"] not in KINDS:
            raise InputError(f"{path.name}: {key}.kind", f"must be one of {', '.join(KINDS)}")
        readings = tuple((r["text"], r["why"]) for r in raw.get("readings", []))
        entry = Published(raw["id"], raw["where"], raw["quantity"], raw["printed"], raw["kind"],
                          raw["source"], readings, raw.get("note", ""))
        try:
            parse_printed(entry.printed, entry.kind)
        except ValueError as exc:
            raise InputError(f"{path.name}: {key}.printed", str(exc)) from None
        entries.append(entry)
    return entries


def _number(text: str) -> tuple[Decimal, Decimal]:
    """A printed number and half a unit of its last printed digit."""
    mantissa, _, exponent = text.lower().partition("e")
    digits = mantissa.split(".")[1] if "." in mantissa else ""
    scale = Decimal(10) ** (int(exponent) if exponent else 0)
    return Decimal(mantissa) * scale, Decimal(5) * Decimal(10) ** (-len(digits) - 1) * scale


def parse_printed(printed: str, kind: str) -> list[tuple[Decimal, Decimal]]:
    """Parse a printed value into ``[(value, half_unit), ...]``.

    ``number``: ``"1.2345e-4"`` (the seed's ``1.2345 × 10^-4``); ``factor``: ``"(z + 1.2340)"``,
    a real root (here -1.2340); ``pair``: ``"[-0.51234; 0.87654]"``, the seed's
    ``[a; b]_z = z^2 + 2ab z + b^2``.

    Examples
    --------
    >>> parse_printed("1.2345e-4", "number")
    [(Decimal('0.00012345'), Decimal('5E-9'))]
    >>> parse_printed("(z + 1.2340)", "factor")
    [(Decimal('-1.2340'), Decimal('0.00005'))]
    """
    text = printed.replace(" ", "")
    if kind == "number" and _NUMBER.fullmatch(text):
        return [_number(text)]
    m = re.fullmatch(r"\(z([+-])(\d+(?:\.\d+)?(?:e[+-]?\d+)?)\)", text)
    if kind == "factor" and m:
        value, half = _number(m.group(2))
        return [(-value if m.group(1) == "+" else value, half)]
    m = re.fullmatch(r"\[([^;]+);([^;]+)\]", text)
    if kind == "pair" and m and all(_NUMBER.fullmatch(g) for g in m.groups()):
        return [_number(g) for g in m.groups()]
    raise ValueError(f"cannot read {printed!r} as a {kind}")


def misreadings(printed: str) -> list[tuple[str, str]]:
    """The fixed list of plausible misreadings of a printed text, in a fixed order.

    Examples
    --------
    >>> misreadings("(z - 0.5)")[0]
    ('(z + 0.5)', 'sign lost')
    >>> [text for text, why in misreadings("1.6") if why.startswith("OCR")]
    ['7.6', '1.0', '1.5', '1.8']
    """
    out = []
    signs = [m.start() for m in re.finditer(r"[+-]", printed) if not printed[max(m.start() - 1, 0)] == "e"]
    for i in signs:
        out.append((printed[:i] + ("-" if printed[i] == "+" else "+") + printed[i + 1:], "sign lost"))
    for m in re.finditer(r"(?<=[\[;]) ?(?=\d)", printed):  # an unsigned pair component may have lost '-'
        out.append((printed[:m.end()] + "-" + printed[m.end():], "sign lost"))
    mantissas = [m for m in re.finditer(r"\d+\.\d+|\d+", printed)]
    exponent_spans = [m.span() for m in re.finditer(r"e[+-]?\d+", printed)]
    def in_exponent(i):
        return any(a <= i < b for a, b in exponent_spans)
    for m in mantissas:
        for i in range(m.start(), m.end()):
            ch = printed[i]
            if ch.isdigit() and not in_exponent(i):
                for alt in _CONFUSABLE.get(ch, ""):
                    last = i == m.end() - 1
                    out.append((printed[:i] + alt + printed[i + 1:],
                                f"OCR digit confusion ({alt} printed as {ch})"
                                + ("; in the last digit, so a rounding difference would also explain it" if last else "")))
    for m in mantissas:
        if in_exponent(m.start()) or "." not in m.group():
            continue
        first = m.start() + m.group().index(".") + 1
        for i in range(first, m.end()):  # interior positions only: a dropped last digit is rounding, not OCR
            for d in "0123456789":
                out.append((printed[:i] + d + printed[i:], "one digit dropped"))
    return out


def _format(value) -> str:
    if isinstance(value, tuple):
        return "[" + "; ".join(_format(v) for v in value) + "]"
    return f"{float(value):.8g}"


def _nearest(values: list[Decimal], candidates):
    """The computed candidate nearest to the printed values."""
    def distance(c):
        c = c if isinstance(c, tuple) else (c,)
        return sum(abs(Decimal(repr(float(x))) - v) for x, v in zip(c, values))
    return min(candidates, key=distance)


def _agreement(printed: str, kind: str, candidates) -> tuple[bool, object, Decimal]:
    """(agrees, nearest candidate, worst difference in units of the last printed digit)."""
    parsed = parse_printed(printed, kind)
    best = _nearest([v for v, _ in parsed], candidates)
    comps = best if isinstance(best, tuple) else (best,)
    units = max(abs(Decimal(repr(float(c))) - v) / (2 * h) for c, (v, h) in zip(comps, parsed))
    return units <= Decimal("0.5"), best, units


def check(entry: Published, computed: dict) -> CheckResult:
    """Compare one published value with ``computed[entry.source]``.

    ``computed[source]`` is a number (``number``), a list of real roots (``factor``) or a list
    of ``(a, b)`` pairs (``pair``); factors and pairs are matched to the nearest candidate.

    Examples
    --------
    >>> entry = Published("x", "Case 2: G(z)", "zero of G(z)", "(z - 0.61234)", "factor", "zeros")
    >>> check(entry, {"zeros": [0.5, 0.612341]}).status
    <Status.AGREES: 'agrees'>
    >>> check(entry, {"zeros": [0.9]}).note
    'differs by 2.88e+04 units of the last printed digit'
    """
    if entry.source not in computed:
        raise KeyError(f"{entry.id}: no computed quantity {entry.source!r}")
    value = computed[entry.source]
    candidates = [value] if entry.kind == "number" else list(value)
    ok, best, units = _agreement(entry.printed, entry.kind, candidates)
    base = dict(id=entry.id, where=entry.where, quantity=entry.quantity, published=entry.printed)
    if ok:
        return CheckResult(**base, computed=_format(best), status=Status.AGREES, note=entry.note)
    for text, why in [*entry.readings, *misreadings(entry.printed)]:
        try:
            ok_alt, best_alt, _ = _agreement(text, entry.kind, candidates)
        except ValueError:
            continue
        if ok_alt:
            note = f"agrees if read as {text!r} ({why})"
            return CheckResult(**base, computed=_format(best_alt), status=Status.TRANSCRIPTION,
                               note="; ".join(filter(None, [note, entry.note])))
    note = f"differs by {float(units):.3g} units of the last printed digit"
    polynomial = computed.get(f"{entry.source}:polynomial")
    if entry.kind == "factor" and polynomial is not None:
        needed = _coefficient_error(polynomial, float(best), float(parse_printed(entry.printed, "factor")[0][0]))
        note += (f"; moving the root that far takes a relative error of {needed:.1e} in the polynomial's "
                 f"coefficients (single precision on the PDP-10 is about 1.5e-08)")
    return CheckResult(**base, computed=_format(best), status=Status.DISAGREES,
                       note="; ".join(filter(None, [note, entry.note])))


def _coefficient_error(coeffs, root: float, printed: float) -> float:
    """Relative coefficient perturbation that moves ``root`` to ``printed`` (first order).

    |dr| ~ eps * sum |c_i| |r|^i / |p'(r)|: a measure of how ill-conditioned the root is,
    shown beside a disagreement so a reader can judge whether 1980 arithmetic explains it.
    """
    import numpy as np

    c = np.asarray(coeffs, dtype=float)
    powers = np.abs(root) ** np.arange(len(c) - 1, -1, -1)
    return abs(printed - root) * abs(np.polyval(np.polyder(c), root)) / float(np.sum(np.abs(c) * powers))


def check_all(entries: list[Published], computed: dict) -> list[CheckResult]:
    """Check every entry, in registry order; duplicate ids are an error."""
    seen = set()
    for e in entries:
        if e.id in seen:
            raise InputError(e.id, "duplicate published-value id")
        seen.add(e.id)
    return [check(e, computed) for e in entries]


def check_formula(id: str, where: str, quantity: str, printed, derived,
                  readings: tuple = ()) -> CheckResult:
    """Compare a printed formula with the derived one (identity, not appearance).

    ``readings`` are stated misreadings ``(expr, why)`` of the printed formula; if the
    printed form is not identical but a reading is, the status is ``transcription``.
    """
    from ..core.ledger import identical  # the ledger's identity test, one definition of "equal"

    base = dict(id=id, where=where, quantity=quantity, published=_sstr(printed), computed=_sstr(derived),
                formulas=(printed, derived))
    if identical(printed, derived, seed=id):
        return CheckResult(**base, status=Status.AGREES, note="")
    for expr, why in readings:
        if identical(expr, derived, seed=id):
            return CheckResult(**base, status=Status.TRANSCRIPTION, note=f"identical to the derived formula if read so: {why}")
    return CheckResult(**base, status=Status.DISAGREES, note="the printed formula is not identical to the derived one")


def _sstr(expr) -> str:
    import sympy as sp

    return sp.sstr(expr)
