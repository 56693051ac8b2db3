"""A study's report section: the ranked candidates, the corrections, the overlay, the conclusion
(Sec. IV.B, problem detection and correction; :mod:`derivations.study`).

:func:`study_results` runs a study (its candidates through :func:`~derivations.study.sweep.run`,
its corrections); :func:`study_section` turns the results into a :class:`Section` with a table and
a figure, each with its CSV; :func:`study_json` and :func:`study_csv` are ``compare --format``.
"""
from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import asdict, dataclass

import numpy as np

from ..study.correction import Corrected, correct
from ..study.file import Study
from ..study.measure import CRITERIA
from ..study.ranking import rank
from ..study.sweep import run
from ..study.variation import spaced
from ..core.printing import Prose
from .cache_codec import register
from .output import Artifact
from .render import Section
from .response_figures import figure_with_csv, pyplot

__all__ = ["StudyResults", "study_results", "study_section", "study_json", "study_csv", "conclusion", "table_rows",
           "COLUMNS", "MARGIN_COLUMNS", "OVERLAY_MAX", "LEDGER_MAX", "columns"]

#: The table's columns: (row key, heading, format).
COLUMNS = (("amplitude_db", "amplitude (dB)", "{:+z.3f}"), ("phase_deg", "phase (deg)", "{:+z.2f}"),
           ("excess_delay_s", "excess delay (ms)", "ms"), ("alias_db", "first alias (dB down)", "{:z.1f}"),
           ("band_wT", "Table 2 band (ωT)", "{:z.3f}"), ("max_pole", "largest |p|", "{:z.5f}"))
#: With ``margins = true``, also these columns.
MARGIN_COLUMNS = (("gain_margin_db", "gain margin (dB)", "{:z.2f}"), ("phase_margin_deg", "phase margin (deg)", "{:z.1f}"))
#: Curves on the overlay figure at most: the best ones, and the worst for contrast.
OVERLAY_MAX = 6
#: A study with more candidates carries no rewrite ledgers in its section (``audit STUDY
#: --candidate NAME`` prints any one's).
LEDGER_MAX = 60


@dataclass(frozen=True)
class StudyResults:
    study: Study
    rows: list          # ranked (derivations.study.ranking.rank)
    corrections: list   # Corrected


register(Corrected)   # cached as data by ``compare`` (the study package knows nothing of the cache)


def study_results(study: Study, *, workers: int | None = 1, scheduler=None, progress=lambda s: None,
                  corrections: bool = True, yes: bool = False) -> StudyResults:
    """Every candidate measured and ranked, and every correction found (``yes``: run a sweep
    whatever its estimate, :func:`~derivations.study.sweep.run`)."""
    rows = run(study.candidates, study.reference, study.comparison, workers=workers, scheduler=scheduler,
               progress=progress, yes=yes)
    found = [correct(study, c, progress) for c in study.corrections] if corrections else []
    return StudyResults(study, rank(rows, study.comparison.criterion), found)


def _fmt(value, how: str) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if how == "ms":
        return f"{value * 1000:+z.2f}"
    return how.format(value)


def _rank(row) -> str:
    if row["rank"] is None:
        return row["status"]
    return f"{row['rank']}{'=' if row['tie'] else ''}"


def conclusion(results: StudyResults) -> str:
    """The study's finding in one paragraph, from its numbers."""
    study, rows = results.study, results.rows
    key, _, short, _ = CRITERIA[study.comparison.criterion]
    ok = [r for r in rows if r["rank"] is not None]
    bad = [r for r in rows if r["rank"] is None]
    parts = []
    if ok:
        best = ok[0]
        ties = [r["name"] for r in ok[1:] if r["rank"] == best["rank"]]
        parts.append(f"Ranked by {short} against {study.reference.name}, the most faithful of the {len(rows)} candidates "
                     f"is {best['name']} ({_score(best, key)})" + (f", tied with {', '.join(ties)}" if ties else "")
                     + (f"; the least faithful is {ok[-1]['name']} ({_score(ok[-1], key)})" if len(ok) > 1 else "") + ".")
    else:
        parts.append("No candidate could be measured.")
    unstable = [r["name"] for r in bad if r["status"] == "unstable"]
    failed = [r["name"] for r in bad if r["status"] == "failed"]
    if unstable:
        parts.append(f"Unstable (no steady state; not ranked): {_some(unstable)}.")
    if failed:
        parts.append(f"Failed (the error is in the row): {_some(failed)}.")
    for c in results.corrections:
        if c.status != "ok":
            parts.append(f"The correction of {c.name} failed.")
            continue
        moved = "; ".join(f"{q['target']} {q['offset']:+z.2f}: {c.shown(q['value'])}" for q in c.sensitivity)
        bound = (" It lies on a bound of the search: the criterion may improve beyond it." if c.at_bound else "")
        parts.append(f"Correction ({c.name}): Δ = {', '.join(f'{d:.6f}' for d in c.deltas)} for "
                     f"{', '.join(c.targets)} gives {c.shown(c.value)} ({moved}); the statement to use: "
                     f"{'; '.join(spaced(q) for q in c.statements)}.{bound}")
    return " ".join(parts)


def _some(names: list[str], most: int = 8) -> str:
    """Names, the first ``most`` of a long list (a sweep of thousands)."""
    return ", ".join(names[:most]) + (f" and {len(names) - most} more" if len(names) > most else "")


def _score(row, key: str) -> str:
    if key == "band_rad_s":
        return f"band ωT {'≥ ' if row['band_capped'] else '= '}{row['band_wT']:.3f}"
    unit = {"fidelity": "", "amplitude_db": " dB", "phase_deg": " deg", "excess_delay_s": " s"}[key]
    return f"{row[key]:.4g}{unit}"


def columns(study: Study) -> tuple:
    """The table's columns for ``study``: :data:`COLUMNS`, and the margins when it asks for them."""
    return COLUMNS + (MARGIN_COLUMNS if study.comparison.margins else ())


def table_rows(rows, shown=COLUMNS) -> list[dict]:
    """The ranked rows as the table shows them (formatted cells of the columns ``shown``)."""
    return [{"rank": _rank(r), "name": Prose(r["name"]),
             "cells": [("≥ " if k == "band_wT" and r.get("band_capped") else "") + _fmt(r[k], f) for k, _, f in shown],
             "status": r["status"], "error": r["error"], "rewrites": r["rewrites"],
             "score": _fmt(r["score"], "{:.4g}")} for r in rows]


def _overlay(results: StudyResults, stem: str):
    ok = [r for r in results.rows if r["rank"] is not None and r["curves"]]
    if not ok:
        return None, []
    shown = ok[:OVERLAY_MAX - 1] + ([ok[-1]] if len(ok) >= OVERLAY_MAX else [])
    plt = pyplot()
    fig, (amp, ph) = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
    header, columns = ["omega_rad_s"], [np.asarray(shown[0]["curves"]["omega"])]
    for n, r in enumerate(shown):
        w = np.asarray(r["curves"]["omega"])
        amp.semilogx(w, r["curves"]["amplitude_db"], color=f"C{n}", lw=1.1, label=f"{_rank(r)}. {r['name']}"[:60])
        ph.semilogx(w, r["curves"]["phase_deg"], color=f"C{n}", lw=1.1)
        header += [f"rank{_rank(r)}_amplitude_db", f"rank{_rank(r)}_phase_deg"]
        columns += [np.asarray(r["curves"]["amplitude_db"]), np.asarray(r["curves"]["phase_deg"])]
    amp.set_ylabel("amplitude mismatch (dB)")
    ph.set_ylabel("phase mismatch (deg)")
    ph.set_xlabel("ω (rad/s)")
    amp.legend(fontsize=7, loc="best")
    for a in (amp, ph):
        a.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    caption = (f"{results.study.title}: the mismatch against {results.study.reference.name} over the band, "
               f"the best {min(len(ok), OVERLAY_MAX - 1)} candidates" + (" and the worst" if len(ok) >= OVERLAY_MAX else ""))
    return figure_with_csv(fig, stem, header, columns, Prose(caption))


def _compared(study) -> Prose:
    """The compared ratio under the report names of the first configuration the study names (the
    reference's, else a candidate's), with its program variables: never ASCII ``D/DC``."""
    from .response_figures import signal_latex

    variant = study.reference.variant or (study.candidates[0].base if study.candidates else None)
    names = variant.configuration().names if variant is not None else {}
    out, inp = study.comparison.output, study.comparison.input
    return Prose(f"${signal_latex(names, out)}/{signal_latex(names, inp)}$ (the programs' {out} against {inp})")


def study_section(results: StudyResults, key: str = "study", stem: str | None = None,
                  findings: str = "") -> Section:
    """The study's section; ``findings`` (the seed's reading of the numbers) follows the conclusion."""
    study = results.study
    stem = stem or f"study_{study.name}"
    figure, artifacts = _overlay(results, stem)
    table_csv = Artifact(f"figures/{stem}_table.csv", study_csv(results).encode("utf-8"))
    comparison = study.comparison
    data = {
        "title": study.title,
        "key": key,
        "description": Prose(study.description),
        "reference": Prose(study.reference.name),
        "signal": "the continuous (held) output, the fundamental of Eq. 16" if comparison.signal == "held"
                  else "the output at the frame starts, as Eqs. 12 and 14 compare",
        "compared": _compared(study),
        "band": f"{comparison.band[0]:g} to {comparison.band[1]:g} rad/s",
        "criterion": CRITERIA[comparison.criterion][3],
        "columns": [h for _, h, _ in columns(study)],
        "rows": table_rows(results.rows, columns(study)),
        "corrections": [_correction_row(c) for c in results.corrections],
        "conclusion": Prose(conclusion(results)),
        "findings": Prose(findings),
        "figure": figure,
        "table_csv": table_csv.name,
    }
    ledgers = []
    if len(study.candidates) <= LEDGER_MAX:
        for c in study.candidates:
            if c.changes:
                ledgers.append(dict(c.variant().ledger().to_data(), group=Prose(c.name)))
    data["ledger_note"] = ("" if ledgers or not any(c.changes for c in study.candidates) else
                           f"{len(study.candidates)} candidates: more than {LEDGER_MAX}, so their rewrite ledgers are "
                           "not listed here; `build.py audit STUDY --candidate NAME` prints any one's.")
    return Section(key, study.title, "Sec. IV.B", data, artifacts + [table_csv], template="study", ledgers=ledgers)


def _correction_row(c: Corrected) -> dict:
    return {"name": Prose(c.name), "targets": ", ".join(c.targets), "deltas": ", ".join(f"{d:.6f}" for d in c.deltas),
            "value": c.shown(c.value), "statements": list(c.statements), "evaluations": c.evaluations,
            "sensitivity": "; ".join(f"{q['target']} {q['offset']:+z.2f}: {c.shown(q['value'])}" for q in c.sensitivity),
            "at_bound": c.at_bound}


def _plain(row: dict) -> dict:
    return _finite({k: v for k, v in row.items() if k != "curves"})


def _finite(obj):
    """NaN as null, recursively (JSON has no NaN)."""
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return None if isinstance(obj, float) and math.isnan(obj) else obj


def study_json(results: StudyResults) -> str:
    """``compare --format json``: the study, its ranked rows and its corrections."""
    study = results.study
    doc = {"study": study.name, "title": study.title, "reference": study.reference.name,
           "criterion": study.comparison.criterion, "signal": study.comparison.signal,
           "band_rad_s": list(study.comparison.band), "rows": [_plain(r) for r in results.rows],
           "corrections": [_finite({k: v for k, v in asdict(c).items() if k != "grid"}) for c in results.corrections],
           "conclusion": conclusion(results)}
    return json.dumps(doc, indent=1, sort_keys=True, allow_nan=False, default=float) + "\n"


CSV_FIELDS = ("rank", "name", "status", "score", "amplitude_db", "phase_deg", "fidelity", "excess_delay_s",
              "alias_db", "band_rad_s", "band_wT", "max_pole", "gain_margin_db", "phase_margin_deg", "T",
              "rewrites", "error")


def study_csv(results: StudyResults) -> str:
    """``compare --format csv``: one line per candidate, ranked."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_FIELDS)
    for r in results.rows:
        p = _plain(r)
        w.writerow(["" if p.get(k) is None else ("; ".join(p[k]) if k == "rewrites" else
                                                 (f"{p[k]:.10g}" if isinstance(p[k], float) else p[k]))
                    for k in CSV_FIELDS])
    return buf.getvalue()
