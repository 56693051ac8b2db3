"""The errata's "likely cause" column: each check's note as a short classified phrase (issue 12).

A check's note (``checks.json``) says in full why a printed value does not agree: the
misreading under which it agrees, or by how many units of the last printed digit it differs
and what relative error in the polynomial's coefficients would move a root that far.  The
errata table that opens the report has one page (Sec. 1), so each row prints the class of
the cause instead; the whole note stays in the section's check table, the HTML row's title
and ``checks.json``.  The classes are a fixed list of the phrasings the checks write
(:mod:`derivations.checks.registry`, :mod:`derivations.seed.table2`,
:mod:`derivations.seed.case4`), tried in order; a note none of them matches is cut to its
first clause.
"""
from __future__ import annotations

import re

__all__ = ["likely_cause", "grouped", "CAUSE_CHARS", "SINGLE_PRECISION"]

#: The longest phrase the errata print (characters); a longer first clause is cut at a word.
CAUSE_CHARS = 26
#: The relative precision of the PDP-10's single-precision floating point (27-bit mantissa),
#: as the registry's notes state it: a root that moves by less than this takes is rounding.
SINGLE_PRECISION = 1.5e-8


def _ocr(m: re.Match) -> str:
    return f"OCR: {m['was']} as {m['as']}" + (", or rounding" if m["last"] else "")


def _root(m: re.Match) -> str:
    needed = float(m["needed"])
    if needed <= 10 * SINGLE_PRECISION:
        # the cause of a disagreement, never a verdict: the printed root disagrees, and 1980's
        # single-precision arithmetic could move it that far (issue 21: not "within rounding")
        return f"1980 float rounding ({needed:.0e})"
    return f"{float(m['units']):.2g} off; not 1980 rounding"


#: (pattern on the note, the phrase or a function of the match), in order.
_CLASSES = (
    (r"agrees if read as '[^']*' \(sign lost\)", "sign lost in print"),
    (r"agrees if read as '[^']*' \(OCR digit confusion \((?P<was>\d) printed as (?P<as>\d)\)(?P<last>; in the last)?",
     _ocr),
    (r"agrees if read as '[^']*' \(one digit dropped\)", "one digit dropped in print"),
    (r"agrees if read as '(?P<text>[^']*)' \(", lambda m: f"damaged glyph, read as {m['text']}"),
    (r"if read so: .*sign lost", "sign lost in print"),
    (r"if read so: the factor (?P<factor>\S+) before (?P<what>\S+) lost",
     lambda m: f"factor {m['factor']} before {m['what']} lost"),
    (r"differs by (?P<units>[0-9.e+-]+) units of the last printed digit; moving the root that far takes a "
     r"relative error of (?P<needed>[0-9.e+-]+)", _root),
    (r"holds neither as printed nor under the stated readings", "glyphs: no reading holds"),
    (r"differs by (?P<units>[0-9.e+-]+) units of the last printed digit",
     lambda m: f"{float(m['units']):.2g} off in the last digit"),
    (r"not identical to the derived one; .*?(?P<how>differs (?:in|by) (?:a|the) (?:power|prefactor))",
     lambda m: m["how"]),
    (r"not identical to the derived one", "not identical to the derived formula"),
)


def _first_clause(note: str) -> str:
    clause = note.split(";")[0].strip()
    if len(clause) <= CAUSE_CHARS:
        return clause
    return clause[:CAUSE_CHARS].rsplit(" ", 1)[0] + " …"


def likely_cause(note: str) -> str:
    """The class of the cause a check's ``note`` states.

    >>> likely_cause("agrees if read as '(z + 0.0076133)' (sign lost)")
    'sign lost in print'
    >>> likely_cause("differs by 1.25 units of the last printed digit; moving the root that far takes a "
    ...              "relative error of 2.0e-05 in the polynomial's coefficients")
    '1.2 off; not 1980 rounding'
    """
    for pattern, phrase in _CLASSES:
        m = re.search(pattern, note)
        if m:
            return phrase(m) if callable(phrase) else phrase
    return _first_clause(note)


_ENTRY = re.compile(r"(?P<head>.*) entry (?P<entry>\(\d+,\d+\))")


def _merged(rows: list[dict]) -> dict:
    stem = rows[0]["id"].rsplit(".", 1)[0]
    entries = [_ENTRY.fullmatch(str(r["quantity"])) for r in rows]
    # the ids say which entries: the quantity names the matrix and counts them
    quantity = (f"{entries[0]['head']}, {len(rows)} entries"
                if all(entries) and len({m["head"] for m in entries}) == 1
                else f"{rows[0]['quantity']} and {len(rows) - 1} more")
    return {**rows[0], "id": f"{stem}.{{{','.join(r['id'].rsplit('.', 1)[1] for r in rows)}}}", "quantity": quantity}


def grouped(rows: list[dict]) -> list[dict]:
    """Consecutive errata rows of one matrix (ids ``stem.00``, ``stem.01``, ...) with one
    status and one cause as a single row ``stem.{00,01}``, its quantity naming the entries:
    the one-page errata print a matrix's shared finding once (the HTML keeps every row).

    >>> [r["id"] for r in grouped([{"id": "m.G.00", "status": "x", "cause": "c", "quantity": "M entry (1,1)"},
    ...                             {"id": "m.G.01", "status": "x", "cause": "c", "quantity": "M entry (1,2)"},
    ...                             {"id": "m.H", "status": "x", "cause": "c", "quantity": "H"}])]
    ['m.G.{00,01}', 'm.H']
    """
    out: list[list[dict]] = []
    for row in rows:
        last = out[-1][-1] if out else None
        if last is not None and "." in row["id"] and last["id"].rsplit(".", 1)[0] == row["id"].rsplit(".", 1)[0] \
                and (last["status"], last["cause"]) == (row["status"], row["cause"]):
            out[-1].append(row)
        else:
            out.append([row])
    return [group[0] if len(group) == 1 else _merged(group) for group in out]
