"""The report's Case 4 section, in the seed's order (issue 11 item 7).

The block diagram in words; the timing convention; the seven elements, each its ledger with
the transcription's printed forms beside it (:mod:`derivations.seed.case4`); the 8400's chain
cross-check; A^T, B^T and the closed-loop poles (:mod:`derivations.seed.case4_loop`); the
solved response with its figures, CSVs and metrics against Case 1, and its agreement with the
event-driven simulator (:mod:`derivations.seed.case4_response`); then Case 4 beside Cases 1-3.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..checks.registry import CheckResult
from ..checks.routes import fundamental_rows
from ..core.agreement import TOLERANCES
from ..core.ledger import Ledger
from ..checks.status import count_statuses
from ..core.printing import Math, Prose
from ..core.symbols import T
from ..report.render import Section
from ..report.response_figures import (figure_with_csv, frequency_grid, overlay_columns, overlay_data, overlay_plot,
                                       system_data)
from ..responses import fidelity as F
from . import case4, case4_loop, case4_response
from .responses import ALIAS_B, ALIAS_TABLE_B, SINUSOID_B, models

__all__ = ["ELEMENT_ORDER", "COMPARISON_BAND", "comparison_rows", "section"]

#: The seven elements in the seed's order: (check-id prefix, element key or buffer (n_write, n_read),
#: title, the element's symbol as the seed writes it, in LaTeX).
ELEMENT_ORDER = (
    ("case4.buffer8400", (2, 3), "(1) Buffer register for the 8400", r"\left(W_{3*} M_2 W_2\right)^{T}"),
    ("case4.buffer1819", (3, 2), "(2) Buffer register for the 1819", r"\left(W_{2*} M_3 W_3\right)^{T}"),
    ("case4.G1", "G1", "(3) CONTROL on the 1819 at T/3", r"G_1^{T/3}"),
    ("case4.G2", "G2", "(4) ENGINE on the 8400 at T/2", r"G_2^{T/2}"),
    ("case4.G3", "G3", "(5) AERO on the 8400 at T/2", r"G_3^{T/2}"),
    ("case4.G4", "G4", "(6) Adams-Bashforth integration at T/2", r"G_4^{T/2}"),
    ("case4.G5", "G5", "(6) Trapezoidal integration at T/2", r"G_5^{T/2}"),
)
#: The band (rad/s) over which Cases 2-4 are compared with Case 1, stated before computing: a
#: decade and a half below and a decade above the closed loop's dominant pole pair near 0.32 rad/s.
COMPARISON_BAND = (0.01, 3.0)

_INTRO = Prose(
    "Case 3's programs on two computers at different rates: the Sperry 1819 runs CONTROL every "
    "$T/3$ = 50 ms, the EAI 8400 runs ENGINE, AERO and SMART every $T/2$ = 75 ms; their common period is "
    "$T$ = 150 ms. The 1819 samples the command $d_c$ and reads the 8400's $d$ from its buffer register; "
    "CONTROL's $\\delta_{T_c}$ goes to the 8400 through the other buffer register; ENGINE, AERO and the two "
    "integrations of SMART produce $d$, which the 8400 writes and holds. The seed formulates the loop by "
    "vector switch decomposition (Fig. 24, lost in the transcription) and stops there: its frequency "
    "response \"would require the aid of a digital computer\". Here every element is derived from the "
    "programs, the loop is assembled and solved, and the result is checked by simulating the two "
    "computers at 75 ms and 50 ms.")

_TIMING = [Prose("Both frame clocks start together at $t = 0$."),
           "At an instant where a computer starts a frame, it first writes its outputs: the values computed "
           "in its previous frame.",
           "Every computer that starts a frame at that instant reads its inputs after all such writes.",
           Prose("This is Case 3's convention (Table 13) extended to two rates (Fig. 23 is lost). The printed "
                 "sampled buffer matrix (2) is what this convention gives; reading before the writes would put "
                 "a factor $1/p$ in it. Both conventions' ledgers are shown for each buffer register.")]


def _structure() -> list[Math]:
    """The seed's mixed-domain expression for d/d_c (Sec. III, Case 4); A^T and B^T are in the loop's ledger."""
    M = sp.MatrixSymbol
    held = sp.Symbol("M_2") / T * M("W_2", 1, 2)
    return [Math.of(sp.Eq(sp.Symbol("d") / sp.Symbol("d_c"),
                          held * sp.Inverse(M("A^{T}", 2, 2)) * M("B^{T}", 2, 3) * M("W_{3*}", 3, 1), evaluate=False))]


def _pole(q: complex, period: float) -> str:
    """A pole in p = e^{sT} with its s = ln(p)/T."""
    s_value = complex(np.log(q)) / period
    sign = lambda x: "+" if x >= 0 else "−"
    return (f"{q.real:.6f} {sign(q.imag)} {abs(q.imag):.6f}j (|p| = {abs(q):.6f}; "
            f"s = {s_value.real:.4f} {sign(s_value.imag)} {abs(s_value.imag):.4f}j rad/s)")


def _element(prefix: str, which, title: str, symbol: str, checks: list[CheckResult], row) -> dict:
    if isinstance(which, tuple):
        ledgers = [case4.buffer_register(*which, convention=c)[0] for c in case4.CONVENTIONS]
    else:
        ledgers = [case4.element(which).ledger]
    own = [row(c) for c in checks if c.id == prefix or c.id.startswith(prefix + ".")]
    return {"title": title, "symbol": Math(symbol), "ledgers": [L.to_data() for L in ledgers], "checks": own,
            "counts": count_statuses(c["status"] for c in own), "steps": sum(len(L.steps) for L in ledgers)}


def comparison_rows() -> list[dict]:
    """Cases 2-4 against Case 1 over :data:`COMPARISON_BAND`: amplitude and phase mismatch, excess
    effective delay, first-alias attenuation and that of the strongest alias (i = +-1 .. +-3) at
    ALIAS_B, largest closed-loop pole."""
    ms = models()
    reference = ms["case1"][2]
    systems = [(f"Case {k[-1]}", m, f"|z| = {max(abs(m.poles)):.6f} per {m.T * 1000:g} ms")
               for k, (_, _, m) in ms.items() if k != "case1"]
    m4 = case4_response.model()
    systems.append(("Case 4", m4, f"|p| = {max(abs(m4.poles)):.6f} per {m4.T * 1000:g} ms"))
    rows = []
    for label, m, largest in systems:
        mm = F.mismatch(m, reference, COMPARISON_BAND)
        rel = F.effective_delay(m, reference)
        att = F.alias_attenuation(m, [ALIAS_B])
        # with T = 150 ms the first alias i = +-1 of Case 4 is not its strongest (the 8400's hold
        # gives i = +-2): the strongest of i = +-1 .. +-3 is the graininess a pilot would see
        r = m.response([ALIAS_B], 3)
        i, level = max(((int(i), abs(r.alias(int(i))[0])) for i in r.aliases if i != 0), key=lambda q: q[1])
        strongest = 20 * np.log10(abs(r.fundamental[0]) / level)
        rows.append({"case": label, "amplitude": f"{mm.max_amplitude_db:.3f}", "phase": f"{mm.max_phase_deg:.2f}",
                     "excess_delay": f"{rel.delay * 1000:.1f}", "alias": f"{att.attenuation_db[0]:.1f}",
                     "strongest": f"{strongest:.1f} (i = {i:+d})", "largest_pole": largest})
    return rows


def _agreement() -> tuple[dict, Ledger]:
    """The lifted loop against the event-driven simulator at 75/50 ms: the fundamental at the test
    frequencies and the aliases at one b, each a ledger cross-check."""
    a = case4_response.simulator_agreement()
    ledger = Ledger("Case 4: the lifted loop against the event-driven simulator at 75/50 ms", "Case 4; issue 11 item 5")
    ledger.cross_check("fundamental of $d/d_c$ at b = " + ", ".join(f"{w:.4g}" for w in a["omega"]) + " rad/s",
                       "Eq. 16; Case 4", (), a["lifted"], a["simulated"], "simulator",
                       "the event-driven simulator (configs/case4.toml)")
    fundamental = fundamental_rows(a["omega"], a["lifted"], a["simulated"])
    al = case4_response.simulator_aliases(1, 40)
    ledger.cross_check(f"aliases $i = {int(al['aliases'][0])} \\ldots {int(al['aliases'][-1])}$ at b = {al['omega']:.4g} rad/s",
                       "Eq. 17; Case 4", (), al["lifted"], al["simulated"], "simulator",
                       "the event-driven simulator's projections onto each alias")
    scale = abs(al["lifted"][len(al["aliases"]) // 2])
    aliases = [{"i": f"{int(i):+d}", "lifted": f"{abs(x):.6e}", "simulated": f"{abs(y):.6e}",
                "difference": f"{abs(x - y) / scale:.1e}"}
               for i, x, y in zip(al["aliases"], al["lifted"], al["simulated"])]
    return {"fundamental": fundamental, "aliases": aliases, "alias_b": f"{al['omega']:.4f}",
            "worst": f"{ledger.steps[0].measured:.1e}", "rtol": f"{TOLERANCES['simulator'].value:g}"}, ledger


def section(checks: list[CheckResult], row) -> Section:
    """The Case 4 section; ``checks`` are all of checks.json, ``row`` the templates' check-row maker."""
    elements = [_element(*spec, checks, row) for spec in ELEMENT_ORDER]
    loop_ledger, _, _, poles = case4_loop.verified_loop()
    agreement, agreement_ledger = _agreement()
    m4 = case4_response.model()
    reference = models()["case1"][2]
    system, artifacts = system_data(
        None, m4, None, "Case 4 (the lifted loop)", ("case4_frequency", "case4_sinusoid"), sinusoid_b=SINUSOID_B,
        alias_b=ALIAS_TABLE_B, reference=reference, reference_label="Case 1, the system to be simulated",
        frequency_caption=Prose("Case 4 frequency response of $d/d_c$, the fundamental and the aliases "
                                "$i = \\pm 1, \\pm 2, \\pm 3$ ($T$ = 150 ms, the common period): the even aliases are "
                                "the 8400's hold at $T/2$"),
        sinusoid_caption=Prose(f"Case 4 response of $d$ to the sinusoidal input $d_c = \\sin({SINUSOID_B:g} t)$, "
                               "steady state, exact at every $t$ (the 8400's held output)"),
        aliases=case4_response.ALIASES, sinusoid_n=48)
    grid = frequency_grid(reference.T)
    od = overlay_data({**{f"Case {k[-1]}": m for k, (_, _, m) in models().items()}, "Case 4": m4}, grid)
    header, columns = overlay_columns(od)
    overlay, arts = figure_with_csv(overlay_plot(od, "Cases 1-4: d/d_c, fundamental"), "case4_overlay", header,
                                    columns, Prose("Cases 1-4 together: the fundamental of $d/d_c$ (curve1..curve4 = "
                                                   "Cases 1..4 in the CSV)"))
    artifacts += arts
    big = poles[np.abs(poles) > 1e-3]
    return Section("case4", "Case 4: two computers at 75 ms and 50 ms (vector switch decomposition)",
                   "Sec. III, Case 4; Table 15; Figs. 23-24 (lost)", artifacts=artifacts, template="case4",
                   # results first: the ledgers follow (folded in HTML, an appendix in the PDF)
                   ledgers=[L for e in elements for L in e.pop("ledgers")]
                   + [case4.chain_ledger().to_data(), loop_ledger.to_data(), agreement_ledger.to_data()], data={
                       "intro": _INTRO, "timing": _TIMING, "elements": elements,
                       "structure": [m for q in loop_ledger.steps if q.action.startswith(("$A^T$", "$B^T$"))
                                     for m in q.math()] + _structure(),
                       "poles": [_pole(q, m4.T) for q in sorted(big, key=lambda q: (-abs(q), q.imag))],
                       "near_zero": int(np.sum(np.abs(poles) <= 1e-3)),
                       "system": system, "agreement": agreement, "overlay": overlay,
                       "comparison": comparison_rows(), "band": f"{COMPARISON_BAND[0]:g} to {COMPARISON_BAND[1]:g}",
                   })
