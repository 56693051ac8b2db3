"""The seed's hybrid responses: Figs. 14, 15, 17, 18, 21, 22 regenerated, the Sec. IV.A metrics, and its claim.

Figures (captions as the transcription prints them; the figures themselves are lost):

======  =====================================================  ==============================
Figure  Caption                                                Here
======  =====================================================  ==============================
14      Case 1 Frequency Response of d/d_c                     Eqs. 16-17, aliases i = +-1, +-2
15      Case 1 Response of d to Sinusoidal Inputs of d_c       Eqs. 18-19 at b = SINUSOID_B
17, 18  the same for Case 2                                    d held by the DAC (M_0)
21, 22  the same for Case 3                                    d held by the DAC (M_0)
======  =====================================================  ==============================

In Cases 2-3 d is a computer's variable: the continuous d is the computer's output d^T (the
value computed in the previous frame, written at frame start) held by a zero-order hold,
M_0(s) in Eq. 17 -- what a display or motion base receives.

The claim of Sec. IV.A ("the first alias was down more than 120 db" for Case 1, "down 50 to
60 db" for Cases 2 and 3) gives no frequency; it is checked at :data:`ALIAS_B`, stated
before computing: 0.3 rad/s, the frequency the design is built around (K = 0.3^2 sqrt 2 with
Z_w = -0.3; the closed loop's dominant pole pair lies near 0.32 rad/s and the loops' gain
crossovers at 0.300 rad/s).  The table shows the attenuation at :data:`ALIAS_TABLE_B` too,
for the reader to see how strongly it depends on b.
"""
from __future__ import annotations

import functools
import re

import numpy as np
import tomllib
from decimal import Decimal
from pathlib import Path

from ..checks.registry import CheckResult
from ..checks.status import Status
from ..core.ledger import Ledger
from ..core.printing import Prose
from ..report.render import Section
from ..report.response_figures import (figure_with_csv, frequency_grid, overlay_columns, overlay_data, overlay_plot,
                                       system_data)
from ..responses.hybrid import hybrid_model
from ..responses import fidelity as F
from . import excess_delay
from .sources import BUILTIN, REGISTRY_DIR, builtin_configuration
from .translation import seed_translations

__all__ = ["ALIAS_B", "ALIAS_TABLE_B", "SINUSOID_B", "FIGURES", "CLAIMS_FILE", "models", "computed_values",
           "claim_checks", "check_claim", "section"]

#: The b (rad/s) at which the printed first-alias claim is checked (module docstring).
ALIAS_B = 0.3
#: The frequencies of the attenuation table (ALIAS_B among them).
ALIAS_TABLE_B = (0.1, ALIAS_B, 1.0, 3.0)
#: The sinusoids of Figs. 15, 18, 22 ("Sinusoidal Inputs", rad/s): 1 rad/s, above the resonance
#: near 0.3 rad/s and within a decade of it, where a held output's step is about bT = 5 % of its
#: amplitude; and 10 rad/s (bT = 0.5 at 50 ms: about 13 samples a period), where the digital effects
#: the seed calls prominent -- the hold's steps -- can be seen.
SINUSOID_B = (1.0, 10.0)
#: Case -> (frequency-response figure, sinusoid figure), the seed's numbers.
FIGURES = {"case1": (14, 15), "case2": (17, 18), "case3": (21, 22)}
CLAIMS_FILE = REGISTRY_DIR / "responses.toml"
_LABELS = {"case1": "Case 1", "case2": "Case 2", "case3": "Case 3"}


@functools.lru_cache(maxsize=1)
def models() -> dict:
    """Case key -> (configuration, translation, HybridModel), compiled once per process."""
    out = {}
    for key, tr in zip(BUILTIN, seed_translations()):
        cfg = builtin_configuration(key)
        out[key] = (cfg, tr, hybrid_model(cfg, translation=tr))
    return out


def computed_values() -> dict:
    """``responses.<case>.first_alias_db``: the nearer first alias's attenuation at ALIAS_B."""
    return {f"responses.{key}.first_alias_db": float(F.alias_attenuation(m, [ALIAS_B]).attenuation_db[0])
            for key, (_, _, m) in models().items()}


def _holds(printed: str, value: float) -> bool:
    """The claim's reading (the registry file's header): "> X" or "A to B" at printed precision."""
    m = re.fullmatch(r">\s*(\d+(?:\.\d+)?)", printed.strip())
    if m:
        return value > float(m.group(1))
    m = re.fullmatch(r"(\d+(?:\.\d+)?)\s+to\s+(\d+(?:\.\d+)?)", printed.strip())
    if not m:
        raise ValueError(f"cannot read {printed!r} as a claim ('> X' or 'A to B')")
    lo, hi = (Decimal(g) for g in m.groups())
    # half a unit of the last printed digit, inclusive, as the registry compares a number
    half = Decimal(5) * Decimal(10) ** (min(lo.as_tuple().exponent, hi.as_tuple().exponent) - 1)
    return lo - half <= Decimal(repr(value)) <= hi + half


def check_claim(entry: dict, computed: dict) -> CheckResult:
    """One ``[[claim]]`` against ``computed[entry["source"]]``: agrees, or disagrees (no reading stated)."""
    value = computed[entry["source"]]
    ok = _holds(entry["printed"], value)
    note = f"first-alias attenuation at b = {ALIAS_B} rad/s, the frequency stated before computing (the section's notes)"
    if not ok:
        note += "; the claim does not hold there"
    return CheckResult(entry["id"], entry["where"], entry["quantity"], entry["printed"], f"{value:.4g}",
                       Status.AGREES if ok else Status.DISAGREES, note)


def claim_checks(path: Path = CLAIMS_FILE) -> list[CheckResult]:
    """The check rows of the ``[[claim]]`` entries (appended to checks.json)."""
    claims = tomllib.loads(Path(path).read_text(encoding="utf-8")).get("claim", [])
    computed = computed_values()
    return [check_claim(c, computed) for c in claims]


#: Settling of the simulator before its samples are compared (s): the slowest closed-loop pole,
#: |z| = 0.9927 per 50 ms, is a time constant of 6.9 s; e^{-30} of it has passed after 210 s.
INTERSAMPLE_SETTLE = 210.0


def intersample_ledger(ms: dict) -> Ledger:
    """Eqs. 18-19's steady state between samples against the event-driven simulator, for each case
    and each b of :data:`SINUSOID_B`: one ledger cross-check per pair (the simulator's tolerance).

    The simulator (:mod:`derivations.simulation.events`) runs each case's configuration from rest
    with d_c = sin(bt) and records d (the plant's output, or the DAC's held register) at the middle
    of each of 16 steps per frame, t = (2k + 1)T/32, over one period of the sinusoid after
    :data:`INTERSAMPLE_SETTLE`; the phantom sampler at N = 32 is exact there."""
    from ..simulation.events import simulate
    from ..responses.intersample import intersample_model

    ledger = Ledger("Figs. 15, 18, 22: the response between samples against the event-driven simulator",
                    "Eqs. 18-19; Figs. 15, 18, 22")
    for key, (cfg, _, model) in ms.items():
        inter = intersample_model(cfg, 32, hybrid=model)
        for b in SINUSOID_B:
            start = np.ceil(INTERSAMPLE_SETTLE / model.T) * model.T
            k = np.arange(1, 2 * 16 * int(np.ceil(2 * np.pi / b / model.T)), 2)
            t = start + k * model.T / 32
            run = simulate(cfg, float(t[-1]) + model.T, {model.input: lambda q, b=b: np.sin(b * q)},
                           record=[model.output], instants=t)
            ledger.cross_check(f"{_LABELS[key]}: $d(t)$ for $d_c = \\sin({b:g} t)$ at "
                               f"{len(t)} instants between the frame starts", "Eqs. 18-19",
                               (), inter.sinusoid(b, t), run.samples[model.output], "simulator",
                               f"the event-driven simulator ({cfg.path.name if cfg.path else key}), settled "
                               f"{start:g} s")
    return ledger


def section(checks: list[CheckResult]) -> Section:
    """The section after Cases 1-3: the regenerated figures, the overlay, the metrics and the claim."""
    ms = models()
    systems, artifacts = [], []
    reference = ms["case1"][2]
    for key, (cfg, tr, model) in ms.items():
        label = _LABELS[key]
        f_freq, f_sin = FIGURES[key]
        ref = None if key == "case1" else reference
        data, arts = system_data(
            cfg, model, tr, f"{label} (Figs. {f_freq}, {f_sin})", (f"fig{f_freq}_{key}_frequency", f"fig{f_sin}_{key}_sinusoid"),
            sinusoid_b=SINUSOID_B, alias_b=ALIAS_TABLE_B, reference=ref,
            reference_label="Case 1, the system to be simulated" if ref is not None else "",
            frequency_caption=Prose(f"{label} frequency response of $d/d_c$: the fundamental and the aliases "
                                    f"$i = \\pm 1, \\pm 2$ (Eqs. 16-17). Regenerates Fig. {f_freq} of the source."),
            sinusoid_caption=Prose(f"{label} response of $d$ to sinusoidal inputs $d_c = \\sin(bt)$, "
                                   f"$b$ = {' and '.join(f'{b:g}' for b in SINUSOID_B)} rad/s, steady state, exact at "
                                   f"$t = kT/16$ (Eqs. 18-19). Regenerates Fig. {f_sin} of the source."))
        if key == "case1":
            data["metrics"]["reference"] = "Case 1 is the reference itself (the system to be simulated)"
        systems.append(data)
        artifacts += arts
    od = overlay_data({_LABELS[k]: m for k, (_, _, m) in ms.items()}, frequency_grid(reference.T))
    header, columns = overlay_columns(od)
    overlay, arts = figure_with_csv(overlay_plot(od, "Cases 1-3: $d/d_c$, fundamental"), "responses_overlay",
                                    header, columns, "Cases 1-3 together: the fundamental of d/d_c "
                                    "(curve1 = Case 1, curve2 = Case 2, curve3 = Case 3 in the CSV)")
    artifacts += arts
    explanation, arts = excess_delay.section_data(
        ("case2", "case3"), "excess_delay_cases_2_3", "Cases 2 and 3 against Case 1: phase and equivalent delay",
        Prose("Cases 2 and 3 against Case 1: the phase difference (top) and the equivalent delay "
              "$\\tau(b) = -\\Delta\\varphi(b)/b$ (bottom); solid as programmed, dashed with the output sampled and "
              "SMART's $\\dot{d}$ integration trapezoidal (the hold and the lead removed); dotted horizontal: each excess "
              "delay's straight-line fit over its band; dash-dotted vertical: Case 1's gain crossover $\\omega_c$; "
              "dotted vertical: $\\omega_c/30$ and $10\\omega_c$"))
    artifacts += arts
    return Section("responses", "Fidelity of the simulations: Figs. 14-22 regenerated and the metrics of Sec. IV.A",
                   "Eqs. 16-19; Figs. 14, 15, 17, 18, 21, 22; Sec. IV.A", artifacts=artifacts, template="responses",
                   ledgers=[intersample_ledger(ms).to_data()],
                   data={"intro": "The continuous frequency response of d/d_c with its aliases (Eqs. 16-17) and the "
                                  "steady-state response to sinusoids between samples by the phantom sampler "
                                  "(Eqs. 18-19), for each case; then the fidelity metrics of Sec. IV.A.",
                         "notes": [Prose("In Case 1 $d$ is the airframe's continuous flight path. In Cases 2 and 3 $d$ is a "
                                   "computer's variable: the continuous $d$ here is the simulator computer's output "
                                   "$d^T$, the value computed in the previous frame and written at frame start, held "
                                   "by the DAC, a zero-order hold $M_0(s)$ (Eq. 17): what a display or motion base "
                                   "receives."),
                                   Prose(f"The printed claim on the first alias gives no frequency; it is checked at "
                                   f"b = {ALIAS_B} rad/s, stated before computing: the frequency the design is built "
                                   "around ($K = 0.3^2\\sqrt{2}$, $Z_w = -0.3$; dominant closed-loop poles near 0.32 "
                                   "rad/s, gain crossovers at 0.300 rad/s). The attenuation tables give other b too."),
                                   "Mismatch and excess delay of Cases 2 and 3 are measured against Case 1, the "
                                   "system the simulations imitate.",
                                   "Figs. 16, 19 and 20 of the source, between these, are diagrams: the block diagrams "
                                   "of Cases 2 and 3 and the two-computer timing diagram. They are not redrawn: what "
                                   "they show is each case's configuration (its computers, programs, reads and writes), "
                                   "set out with the case's translation, and the timing rules of Sec. II.D."],
                         "systems": systems, "overlay": overlay, "excess_delay": explanation,
                         "claims": [c.to_json() for c in checks if c.id.startswith("responses.")]})
