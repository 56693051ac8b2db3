"""Section II.A.3, Algorithmic delay: Eqs. 8-14, Tables 1-2, Figs. 2-3, and the best advance ratio.

=====================================  ==============================================
Part                                   Derived in
=====================================  ==============================================
G(z, Δ) by residues, Eq. 9             :mod:`derivations.transforms.advanced_z`
Eq. 10, Table 1's FORTRAN              :mod:`derivations.responses.integration`
Ledgers of Eqs. 9, 10, 12, 13, 14      :mod:`derivations.seed.integration_ledgers`
Frequency response, Table 2, optima    :mod:`derivations.responses.integration_response`
Table 2 against the registry           :mod:`derivations.seed.table2`
Figs. 2-3 and the band figures         :mod:`derivations.seed.integration_figures`
=====================================  ==============================================

:func:`section` assembles the report section; :func:`computed_values` and
:func:`extra_checks` feed the report's published-value checks.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import sympy as sp

from . import integration_figures as figs
from ..checks.registry import CheckResult
from ..checks.status import Status, count_statuses
from ..responses.integration import fortran_statement, integration_recursion
from .integration_ledgers import all_ledgers
from ..responses.integration_response import (AMPLITUDE_DB, PHASE_DEG, SENSITIVITY, THETA_MAX, band, band_grid,
                                   optimal_double, optimal_single)
from .integration_tables import CASES, table1_rows, table2_limits
from .table2 import (computed_values as _computed_values, deviation_at, extra_checks as _extra_checks,
                                 format_limit, latex_safe, load_glyphs, transcribed, parse_source, table2_checks)
from ..core.printing import Math, Prose
from ..report.render import Section

__all__ = ["section", "computed_values", "extra_checks", "optima", "FIGURE_STEMS"]

_COLUMN_LABELS = {"amplitude": "Amplitude", "phase_no_delay": "Phase, no delay",
                  "phase_delay": "Phase, T delay", "suitability": "Suitability"}
#: Figure file stems (figures/<stem>.pdf, .svg, .csv), in the seed's order.
FIGURE_STEMS = {"euler": "ad-fig2a", "trap": "ad-fig2b", "eq13": "ad-fig2c", "rect": "ad-fig2d",
                "adams": "ad-fig2e", "adams_trap": "ad-fig3a", "rect_eq13": "ad-fig3b"}
_DOUBLE_GRID = np.linspace(0.0, 2.0, 41)
#: Small counts as the prose spells them.
_NUMBER_WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")


def computed_values() -> dict:
    """Every ``source`` of ``table2.toml`` -> computed value (see :mod:`derivations.seed.table2`)."""
    return _computed_values()


def extra_checks() -> list[CheckResult]:
    """Check rows of Table 2's non-number cells and "#" marks, in the registry's check format."""
    return _extra_checks()


@lru_cache(maxsize=1)
def _double_grid() -> np.ndarray:
    return band_grid(_DOUBLE_GRID)


@lru_cache(maxsize=1)
def optima() -> dict:
    """The best advance ratio(s) per timing case: ``{"single_no_delay" | "single_delay" | "double_delay": Optimum}``."""
    return {"single_no_delay": optimal_single(False), "single_delay": optimal_single(True),
            "double_delay": optimal_double(coarse=(_DOUBLE_GRID, _double_grid()))}


def _num(value: float, digits: int = 4) -> str:
    return f"{value:.{digits}f}"


def _table1() -> list[dict]:
    out = []
    for row in table1_rows():
        out.append({"delta": Math.of(row["delta"]), "recursion": Math.of(row["recursion"]),
                    "statement": row["statement"], "printed": row["printed"] or "(not in Table 1; Eq. 13)",
                    "name": row["name"] or "—",
                    "check": {True: Status.AGREES, False: Status.DISAGREES, None: ""}[row["matches"]]})
    return out


def _table2_rows(checks: list[CheckResult]) -> list[dict]:
    limits, glyphs, values = table2_limits(), {g.id: g for g in load_glyphs()}, computed_values()
    cases = {c.key: c for c in CASES}
    rows = []
    for r in checks:
        parsed = parse_source(r.id)
        if parsed is None:
            continue
        key, column = parsed
        glyph = glyphs.get(r.id)
        reading = glyph.readings[0][0] if glyph and glyph.readings else ""
        value = values[r.id]
        limit = limits.get((key, column))
        try:
            printed_theta = float(reading or r.published)
        except ValueError:
            printed_theta = None
        dev = deviation_at(r.id, printed_theta) if printed_theta is not None else None
        deviation = "" if dev is None else f"{dev:.2f} dB" if column == "amplitude" else f"{dev:.1f} deg"
        rows.append({
            "id": r.id, "case": cases[key].label, "column": _COLUMN_LABELS[column], "printed": transcribed(r.published),
            "reading": transcribed(latex_safe(reading)), "computed": format_limit(value),
            "beyond_pi": "yes" if math.isfinite(value) and value > math.pi else "",
            "kind": limit.kind if limit else "", "deviation": deviation, "status": r.status,
            "order": ([c.key for c in CASES].index(key), list(_COLUMN_LABELS).index(column))})
    return [{k: v for k, v in row.items() if k != "order"} for row in sorted(rows, key=lambda q: q["order"])]


def _optima_rows() -> list[dict]:
    L = table2_limits()
    seed_single = [c for c in CASES if not c.double]
    seed_double = [c for c in CASES if c.double]

    def seed_band(case, timing):
        return min(L[(case.key, "amplitude")].value, L[(case.key, timing)].value)

    rows = []
    timings = (("single_no_delay", "phase_no_delay", "single integration, no delay", seed_single),
               ("single_delay", "phase_delay", "single integration, T delay", seed_single),
               ("double_delay", "phase_delay", "double integration, T delay (Eq. 14)", seed_double))
    for key, timing, title, pool in timings:
        opt = optima()[key]
        best_seed = max(pool, key=lambda c: seed_band(c, timing))
        if len(opt.deltas) == 1:
            statements = [fortran_statement(integration_recursion(opt.deltas[0]), digits=4)]
            delta = _num(opt.deltas[0])
            equivalent = ", ".join(_num(e[0]) for e in opt.equivalent)
        else:
            statements = [fortran_statement(integration_recursion(opt.deltas[0]), ("V", "A", "APAST"), digits=4),
                          fortran_statement(integration_recursion(opt.deltas[1]), ("Y", "V", "VPAST"), digits=4)]
            delta = ", ".join(_num(d) for d in opt.deltas)
            equivalent = "; ".join(", ".join(_num(d) for d in e) for e in opt.equivalent
                                   if [_num(d) for d in e] != [_num(d) for d in opt.deltas])
        rows.append({
            "timing": title, "delta": delta, "equivalent": equivalent, "band": f"{opt.band:.3g}",
            "limited_by": opt.limited_by, "nearby": f"{opt.nearby:.3g}",
            "beyond_pi": "yes" if opt.band > math.pi else "",
            "statements": statements,
            "seed": "; ".join(f"{c.label}: {seed_band(c, timing):.3g}" for c in pool),
            "best_seed": best_seed.label, "best_seed_band": f"{seed_band(best_seed, timing):.3g}",
            "gain": f"{opt.band / seed_band(best_seed, timing):.3f}"})
    return rows


def _figures() -> tuple[dict[str, list[dict]], list]:
    """The figures, grouped as the section shows them: ``regenerated`` (Figs. 2-3, after Table 1) and
    ``beyond`` (the band figures, after the optima); and their artifacts."""
    L = table2_limits()
    out, beyond, arts = [], [], []
    letters = {c.key: f"{'2' if not c.double else '3'}{letter}" for group in
               ([c for c in CASES if not c.double], [c for c in CASES if c.double])
               for c, letter in zip(group, "abcde")}
    for case in CASES:
        stem = FIGURE_STEMS[case.key]
        limits = {col: L[(case.key, col)].value for col in ("amplitude", "phase_no_delay", "phase_delay")}
        d = [float(v) for v in case.deltas]
        if not case.double:
            data = figs.fig2_data(d[0], limits)
            fig = figs.fig2_plot(data, f"Fig. {letters[case.key]} regenerated: {case.label}")
            header, cols = (["omegaT", "amplitude_dB", "phase_no_delay_deg", "phase_T_delay_deg"],
                            [data["omegaT"], data["amplitude_db"], data["phase_no_delay"], data["phase_delay"]])
            caption = Prose(f"{case.label}: amplitude ratio and phase "
                       r"difference of $(1/T)\,G(z, \Delta)$ at $z = e^{j\omega T}$ relative to the ideal integrator $1/(j\omega T)$; "
                       "phase without (solid) and with (dashed) the one-frame delay. "
                       f"Dotted: ±{AMPLITUDE_DB:g} dB and ±{PHASE_DEG:g} deg; "
                       "dash-dot: the folding frequency ωT = π; dots: the computed Table 2 limits. "
                       f"Regenerates Fig. {letters[case.key]} of the source.")
        else:
            data = figs.fig3_data(*d, limits)
            fig = figs.fig3_plot(data, f"Fig. {letters[case.key]} regenerated: {case.label}")
            header, cols = (["omegaT", "amplitude_dB", "phase_T_delay_deg"],
                            [data["omegaT"], data["amplitude_db"], data["phase_delay"]])
            caption = Prose(f"{case.label}: "
                       r"$(1/T)G_1\,(1/T)G_2\,e^{-j\omega T}$ (Eq. 14) relative to the ideal double integrator $1/(j\omega T)^2$. "
                       f"Dotted: ±{AMPLITUDE_DB:g} dB and ±{PHASE_DEG:g} deg; "
                       "dash-dot: ωT = π; dots: the computed Table 2 limits. "
                       f"Regenerates Fig. {letters[case.key]} of the source.")
        arts += figs.artifacts(fig, stem, header, cols)
        out.append({"pdf": f"figures/{stem}.pdf", "svg": f"figures/{stem}.svg", "csv": f"figures/{stem}.csv",
                    "caption": caption, "width": "0.62"})
    opts = optima()
    single = figs.band_single_data(lambda d, delay: band((d,), delay, 2000)[0])
    seed = {c.label: float(c.deltas[0]) for c in CASES if not c.double}
    fig = figs.band_single_plot(single, seed, {k: (opts[k].deltas[0], opts[k].band)
                                               for k in ("single_no_delay", "single_delay")})
    arts += figs.artifacts(fig, "ad-band-single", ["delta", "band_no_delay", "band_T_delay"],
                           [single["delta"], single["band_no_delay"], single["band_delay"]])
    beyond.append({"pdf": "figures/ad-band-single.pdf", "svg": "figures/ad-band-single.svg",
                   "csv": "figures/ad-band-single.csv", "width": "0.72",
                   "caption": f"Beyond the seed: the ωT band within both {AMPLITUDE_DB:g} dB and {PHASE_DEG:g} deg "
                              "against the advance ratio Δ, "
                              "single integration without (solid) and with (dashed) the one-frame delay. Dotted "
                              f"verticals: the seed's {_NUMBER_WORDS[len(seed)]} Δ; dots: the optima; "
                              "dash-dot: ωT = π."})
    B = _double_grid()
    seed_pairs = {c.label: tuple(float(v) for v in c.deltas) for c in CASES if c.double}
    fig = figs.band_double_plot(_DOUBLE_GRID, B, seed_pairs, opts["double_delay"].deltas)
    g1, g2 = np.meshgrid(_DOUBLE_GRID, _DOUBLE_GRID, indexing="ij")
    arts += figs.artifacts(fig, "ad-band-double", ["delta1", "delta2", "band_T_delay"],
                           [g1.ravel(), g2.ravel(), B.ravel()])
    beyond.append({"pdf": "figures/ad-band-double.pdf", "svg": "figures/ad-band-double.svg",
                   "csv": "figures/ad-band-double.csv", "width": "0.6",
                   "caption": "Beyond the seed: the double-integration band (with delay, Eq. 14) over (Δ1, Δ2), on a "
                              f"{_DOUBLE_GRID[1] - _DOUBLE_GRID[0]:.2g} grid. Crosses: the seed's pairs "
                              + " and ".join(_pair_text(c) for c in CASES if c.double) + "; circle: the "
                              "optimum; contour: band = π (the whole band below the folding frequency)."})
    return {"regenerated": out, "beyond": beyond}, arts


def _printed(checks: list[CheckResult]) -> dict[str, str]:
    """Each Table 2 cell as printed, or as read when the registry states a reading of its glyph."""
    glyphs = {g.id: g for g in load_glyphs()}
    return {c.id: glyphs[c.id].readings[0][0] if c.id in glyphs and glyphs[c.id].readings else c.published
            for c in checks}


def _reading(checks: list[CheckResult]) -> list[Prose]:
    P = _printed(checks)
    return [Prose(q) for q in [
        f"Amplitude: $|20 \\log_{{10}} |\\mathrm{{ratio}}||$ against {AMPLITUDE_DB:g} dB exactly "
        f"(not $20 \\log_{{10}} 2 = {20 * math.log10(2):.2f}$ dB), where ratio = "
        r"$(1/T)\,G(e^{j\omega T}, \Delta)$ divided by the ideal integrator scaled alike, $1/(j\omega T)$; the delay does not change it.",
        f"Phase: |arg ratio| (principal value) against {PHASE_DEG:g} deg. With the T delay the delay's own phase, -ωT, is "
        f"included and the reference is the undelayed ideal integrator: the printed trapezoidal {P['t2.trap.phT']} "
        f"(= π/4) and rectangular {P['t2.rect.phT']} (= π/2) both require this.",
        r"Since $G(z, 1)\, z^{-1} = G(z, 0)$, 'rectangular with T delay' is Euler without delay ("
        + (f"both {P['t2.rect.phT']}" if P['t2.rect.phT'] == P['t2.euler.ph']
           else f"printed {P['t2.rect.phT']} and {P['t2.euler.ph']}")
        + f"), while Euler with T delay lags by 3ωT/2 and reaches {PHASE_DEG:g} deg at ωT = π/6.",
        f"Each limit is the first ωT in (0, {THETA_MAX:g}] at which the deviation reaches its threshold: a scan at "
        f"spacing {THETA_MAX / 20000:g} brackets the first crossing (sampled near-threshold maxima are maximized "
        "first, so a dip that just touches the threshold is not missed) and brentq refines it. The range ends at "
        f"{THETA_MAX:g} because the seed's '{P['t2.rect_eq13.phT']}' says its curves did; beyond the folding "
        "frequency ωT = π the sampled response aliases, and the formula is evaluated there as the seed evidently "
        f"did (its {P['t2.euler.amp']}, {P['t2.eq13.amp']}, {P['t2.rect_eq13.amp']}). Limits beyond π are flagged.",
        "Double integration follows Eq. 14 with the delay; its amplitude is the same without it. Eq. 14 prints "
        r"$1/T$; comparing with $1/(j\omega T)^2$ needs $(1/T)^2$ (one $1/T$ per integrator), and either normalization gives the "
        "same ratio (ledger below).",
        "Suitability band: the smaller of the amplitude limit and the phase limit(s) of the row's printed timing "
        "('no delay', 'delay', or both for 'delay or not'). The '#' marks are checked as 'largest band in its "
        "group' among the seed's cases.",
    ]]


def _at_printed_precision(value: float, printed: str) -> str:
    """``value`` rounded to as many decimals as ``printed`` shows (what the cell would have printed)."""
    return f"{value:.{len(printed.partition('.')[2])}f}"


#: The cells the findings describe as read off plotted curves: (cell id, Table 2 limit).
_CURVE_READINGS = (("t2.euler.amp", ("euler", "amplitude")), ("t2.eq13.amp", ("eq13", "amplitude")),
                   ("t2.rect_eq13.amp", ("rect_eq13", "amplitude")), ("t2.adams.amp", ("adams", "amplitude")),
                   ("t2.adams.ph", ("adams", "phase_no_delay")))


def _digits_off(P: dict[str, str], lim) -> str:
    """How far the computed limits lie from the printed cells, in units of the last printed digit."""
    units = [(lim(*limit) - float(P[id])) * 10 ** len(P[id].partition(".")[2]) for id, limit in _CURVE_READINGS]
    size = ("about one printed digit" if all(0.5 <= abs(u) < 1.5 for u in units)
            else f"{min(map(abs, units)):.1f} to {max(map(abs, units)):.1f} printed digits")
    return size + (" either way" if min(units) < 0 < max(units) else " high" if min(units) > 0 else " low")


def _delta_text(delta: sp.Expr) -> str:
    """Δ as the section writes it: a decimal, or 0.5 + 1/π for Eq. 13's root."""
    if delta.is_Rational:
        return f"{float(delta):g}"
    rest = sp.nsimplify(delta - 1 / sp.pi)
    return f"{float(rest):g} + 1/π" if rest.is_Rational else f"{float(delta):.4f}"


def _pair_text(case) -> str:
    return "(" + ", ".join(_delta_text(d) for d in case.deltas) + ")"


def _findings(checks: list[CheckResult]) -> list[str]:
    L, opts = table2_limits(), optima()
    lim = lambda key, col: L[(key, col)].value  # noqa: E731
    P, status = _printed(checks), {c.id: c.status for c in checks}
    disagree = [c for c in checks if c.status is Status.DISAGREES]
    euler_phT = lim('euler', 'phase_delay')
    euler_verdict = (f"which no single OCR confusion turns into {_at_printed_precision(euler_phT, P['t2.euler.phT'])}"
                     if status["t2.euler.phT"] is Status.DISAGREES else f"which the checks classify as {status['t2.euler.phT']}")
    damaged = next(g for g in load_glyphs() if g.id == "t2.adams_trap.phT").readings
    damaged_verdict = ("is close" if status["t2.adams_trap.phT"] is Status.DISAGREES
                       else f"fails ({status['t2.adams_trap.phT']})")
    return [
        "Eq. 9 is the advanced z-transform in the literal sense (samples of the advanced held-pulse response) only "
        "for 0 ≤ Δ ≤ 1. For 1 < Δ < 2 the literal transform is z G(z, Δ - 1) = Tz/(z - 1) + (Δ - 1)Tz, which needs "
        "the next input; Eq. 9's value there (Δ = 1.5: second-order Adams) is the one-sided advance of the step "
        "response, which extrapolates the last frame with the present input. Both are derived above.",
        f"Table 2 as printed: {len(disagree)} of the section's check rows disagree with the regenerated limits "
        f"({', '.join(c.id for c in disagree)}). The amplitude limits beyond π "
        f"(Euler and rectangular {lim('euler', 'amplitude'):.3g}, printed {P['t2.euler.amp']}; Δ = 0.5 + 1/π "
        f"{lim('eq13', 'amplitude'):.3g}, read {P['t2.eq13.amp']}; double {lim('rect_eq13', 'amplitude'):.3g}, printed "
        f"{P['t2.rect_eq13.amp']}) and Adams' {P['t2.adams.amp']} and {P['t2.adams.ph']} deviate by "
        f"{_digits_off(P, lim)}, as if read off plotted curves; the deviation at the printed ωT is listed for each cell.",
        f"Euler with T delay: computed π/6 = {euler_phT:.3g}; the transcription prints {P['t2.euler.phT']}, "
        f"{euler_verdict}.",
        f"Trapezoidal, phase without delay: the phase difference is exactly 0 below π, but the amplitude passes "
        f"through zero at ωT = π and the phase jumps by 180 deg; the first {PHASE_DEG:g} deg limit is therefore π "
        f"({lim('trap', 'phase_no_delay'):.3g}). The printed '{next(c.published for c in checks if c.id == 't2.trap.ph')}' "
        f"read as {P['t2.trap.ph']} holds only if the search stops at "
        "the folding frequency, which the seed's amplitude limits beyond π say it did not.",
        f"Adams plus trapezoidal, phase with T delay: the trapezoidal factor adds no phase below π, so the limit "
        f"equals single Adams' {lim('adams_trap', 'phase_delay'):.3g}; neither reading of the damaged cell "
        f"({damaged[0][0]}, or {damaged[1][0]} from the row's Suitability) {damaged_verdict}.",
        f"Beyond the seed: without delay the best single advance is Δ = {opts['single_no_delay'].deltas[0]:.4f} "
        f"(or its mirror {opts['single_no_delay'].equivalent[0][0]:.4f}), band {opts['single_no_delay'].band:.3g} "
        f"against trapezoidal's {min(lim('trap', 'amplitude'), lim('trap', 'phase_no_delay')):.3g}; "
        f"with the delay Δ = {opts['single_delay'].deltas[0]:.4f}, band {opts['single_delay'].band:.3g} against "
        f"Adams' {min(lim('adams', 'amplitude'), lim('adams', 'phase_delay')):.3g}.",
        f"Double integration: the band is largest, {opts['double_delay'].band:.3g}, at Δ1 = Δ2 = "
        f"{opts['double_delay'].deltas[0]:.4f}, on the edge where the amplitude dip below π just touches -{AMPLITUDE_DB:g} dB; "
        f"moving either ratio by {SENSITIVITY:g} can cut the band to {opts['double_delay'].nearby:.3g}. The band "
        f"beyond π is aliased; the seed's {_pair_text(next(c for c in CASES if c.key == 'rect_eq13'))}, band "
        f"{lim('rect_eq13', 'amplitude'):.3g}, already "
        "meets both criteria over the whole band below the folding frequency.",
    ]


def section() -> Section:
    """Section II.A.3 with its ledgers, Tables 1-2, figures and optimal advance ratios."""
    checks = table2_checks()
    figures, artifacts = _figures()
    counts = count_statuses(c.status for c in checks)
    data = {
        "intro": "The integrator G(s) = 1/s behind a zero-order hold, advanced by ΔT, sampled: the advanced "
                 "z-transform G(z, Δ) is derived for any proper rational G(s) by residues and checked by "
                 "simulation; Eq. 10, Table 1's FORTRAN statements, Eqs. 12-14, Figs. 2-3 and every cell of "
                 "Table 2 are regenerated from it.",
        "table1": _table1(),
        "reading": _reading(checks),
        "table2": _table2_rows(checks),
        "checks": [dict(c.to_json(), published=transcribed(c.published)) for c in checks],
        "counts": counts, "total": len(checks),
        "optima": _optima_rows(),
        "figures": figures,
        "findings": _findings(checks),
        "thresholds": f"{AMPLITUDE_DB:g} dB and {PHASE_DEG:g} deg",
        "sensitivity": f"{SENSITIVITY:g}",
        "names_note": "Common names are Table 1's conventions, looked up by Δ; Δ = 0.5 + 1/π has none.",
    }
    return Section("algorithmic_delay", "II.A.3 Algorithmic Delay", "Eqs. 8–14, Tables 1–2, Figs. 2–3",
                   data, artifacts, ledgers=[L.to_data() for L in all_ledgers()])
