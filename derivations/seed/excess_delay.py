"""Why every excess delay of the simulations against Case 1 is negative (Sec. IV.A; issue 21).

The excess delay (:func:`~derivations.responses.fidelity.effective_delay` with a reference) is
minus the slope of one straight line fitted to the phase of d/d_c against Case 1's, at equally
spaced b from 0 to the first -180 deg.  That phase difference is not a straight line.  Its
equivalent delay tau(b) = -(arg F(jb) - arg F_1(jb))/b changes sign at the loop's gain
crossover omega_c (Case 1's open loop G_1 (GM_0)^T, 0.300 rad/s):

* below omega_c the feedback makes d follow d_c in both loops, whatever lies inside the loop;
  what shows is what lies outside it: the hold of the output d (the DAC's M_0, Eq. 17), a lag of
  T/2 (exactly: the phase of M_0(jb) is -bT/2);
* above omega_c the loop's elements show one by one.  SMART integrates the heave acceleration by
  second-order Adams (Delta = 3/2), which is M_0(s)/s advanced by Delta T (Eq. 9): its phase
  against 1/s is a lead of (Delta - 1/2) T, a whole frame, more than the output's hold delays it;
  in Case 2 ENGINE, called after CONTROL on the same computer, reads the delta_Tc of the same frame
  (Table 10's DELTC_{n+1}), a frame earlier than Case 1's DAC delivers it to the engine.

The fit weighs the band above omega_c most (its points are equally spaced in b), so it reads
the lead.  Each part is measured, not only predicted: the configuration rewritten mechanically
(:mod:`derivations.study.variation`) with SMART's DDOT integration trapezoidal (Delta = 1/2, no
advance), and the output taken at the frame starts (no hold), every variant and Case 1 by the
transition-matrix route (:mod:`derivations.responses.transition`); each part's predicted delay
comes from its element alone (the hold's T/2, G(z, Delta) of Eq. 9, one frame), and the test
compares the two.  The probe frequencies are stated before computing: omega_c/30 and
10 omega_c.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..core.printing import Prose
from ..core.symbols import T as _T, z as _z
from ..responses import fidelity as F
from ..responses.integration import integrator_z
from ..study.axes import apply
from ..study.measure import Comparison, compared_model
from ..study.variation import integration_delta, load_variant
from .sources import CONFIGS_DIR

__all__ = ["LOW_FACTOR", "HIGH_FACTOR", "INTEGRATION", "SAME_FRAME", "Analysis", "crossover", "probes",
           "equivalent_delay", "integration_lead", "analysis", "rows", "figure_data", "summary", "section_data"]

#: The probes, in multiples of the gain crossover omega_c: a decade and a half below it, where the
#: loop follows its command, and a decade above it, where the loop is open in effect but omega T
#: is still small (0.15 at 50 ms), so that each element's delay is its low-frequency value.
LOW_FACTOR, HIGH_FACTOR = 1 / 30, 10.0
#: The integration whose advance is measured: SMART's heave-rate statement (Table 9).
INTEGRATION = "SMART:DDOT"
#: The seed's timing that the probes measure as a remainder (the part left with the hold and the
#: lead removed): its reading, by case, and the delay it predicts in frames (None: not predicted).
SAME_FRAME = {
    "case2": ("ENGINE, called after CONTROL on the one computer, reads the $\\delta_{T_c}$ of the same frame "
              "(Table 10's $\\delta_{T_c,n+1}$), a frame before Case 1's DAC delivers it", -1),
    "case3": ("the two computers read each other's values of the previous frame, as Case 1's DAC and ADC do", 0),
    "case4": ("the two rates' data transfer (Fig. 23): each computer reads the other's latest value", None),
}
_LABELS = {"case2": "Case 2", "case3": "Case 3", "case4": "Case 4"}
_OUTPUT, _INPUT, _BAND = "D", "DC", (0.01, 3.0)


def equivalent_delay(F_model, F_reference, omega) -> np.ndarray:
    """tau(b) = -(arg F(jb) - arg F_ref(jb))/b (s), the phase continued from the lowest b to the
    branch nearest 0, as :func:`~derivations.responses.fidelity.effective_delay` continues it."""
    omega = np.asarray(omega, dtype=float)
    phase = np.unwrap(np.angle(F_model(omega) / F_reference(omega)))
    phase -= 2 * np.pi * np.round(phase[0] / (2 * np.pi))
    return -phase / omega


def integration_lead(delta, frame: float, b: float) -> float:
    """The equivalent delay (s) of Table 1's integration G(z, Delta) (Eq. 9) against 1/s at b:
    -(arg G(e^{jbT}, Delta) - arg 1/(jb))/b, (1/2 - Delta) T at low omega T."""
    G = sp.lambdify((_z, _T), integrator_z(sp.nsimplify(delta)), "numpy")
    return float(-np.angle(G(np.exp(1j * b * frame), frame) * 1j * b) / b)


@functools.lru_cache(maxsize=1)
def crossover() -> float:
    """The gain crossover (rad/s) of Case 1's declared open loop G_1 (GM_0)^T."""
    from .responses import models

    cfg, tr, _ = models()["case1"]
    (loop,) = F.loop_margins(cfg, tr)
    return float(loop.gain_crossover)


def probes() -> tuple[float, float]:
    """(b_low, b_high) rad/s: :data:`LOW_FACTOR` and :data:`HIGH_FACTOR` times :func:`crossover`."""
    wc = crossover()
    return LOW_FACTOR * wc, HIGH_FACTOR * wc


@dataclass(frozen=True)
class Analysis:
    """One case's equivalent delays against Case 1 (seconds), and their parts."""

    case: str
    frame: float                  # the frame time of the computer writing d (s)
    delta: float                  # the advance ratio of SMART's DDOT integration, as programmed
    fit: float                    # the excess delay as the report states it (the fit)
    fit_band: tuple[float, float]
    above: float                  # the share of the fit's band above omega_c
    low: dict                     # variant -> tau at b_low
    high: dict                    # variant -> tau at b_high
    predicted: dict               # part -> predicted delay at b_high (None: not predicted)

    @property
    def measured(self) -> dict:
        """Each part as the variants measure it at b_high."""
        h = self.high
        return {"hold": h["held"] - h["sampled"], "lead": h["held"] - h["held, trapezoidal"],
                "remainder": h["sampled, trapezoidal"]}


def _variants(case: str):
    base = load_variant(CONFIGS_DIR / f"{case}.toml", case, allow_outside=True)
    trapezoidal = apply(base, (("integration", INTEGRATION, (INTEGRATION,), ("trapezoidal",)),),
                        f"{_LABELS[case]}, {INTEGRATION} trapezoidal")
    return base, trapezoidal


@functools.lru_cache(maxsize=1)
def _reference():
    held = Comparison(_OUTPUT, _INPUT, _BAND)
    model = compared_model(load_variant(CONFIGS_DIR / "case1.toml", "case1", allow_outside=True), held, "reference")
    return lambda w: model.response(w).fundamental


def _functions(case: str) -> dict:
    """variant -> its fundamental as a function of b: as programmed and SMART's DDOT trapezoidal,
    each held (the DAC's output) and sampled at the frame starts."""
    held, sampled = Comparison(_OUTPUT, _INPUT, _BAND), Comparison(_OUTPUT, _INPUT, _BAND, signal="sampled")
    out = {}
    for name, variant in zip(("", ", trapezoidal"), _variants(case)):
        for signal, cmp in (("held", held), ("sampled", sampled)):
            model = compared_model(variant, cmp, _LABELS[case])
            out[signal + name] = (lambda m: lambda w: m.response(w).fundamental)(model)
    return out


def _frames(case: str) -> tuple[float, float]:
    """(frame time of the computer writing d, frame time of the computer running SMART), s."""
    cfg = load_variant(CONFIGS_DIR / f"{case}.toml", case, allow_outside=True).configuration()
    writer = cfg.writer(_OUTPUT)
    smart = cfg.subroutine_owner(INTEGRATION.split(":")[0])
    return tuple(float(cfg.timing.schedules[c.name].value) for c in (writer, smart))


def _report_models(case: str):
    """(the case's model as the report measures it, Case 1's): the fit is the report's own number."""
    from . import case4_response
    from .responses import models

    ms = models()
    return (case4_response.model() if case == "case4" else ms[case][2]), ms["case1"][2]


@functools.lru_cache(maxsize=None)
def analysis(case: str) -> Analysis:
    """The equivalent delays of ``case`` (``case2`` .. ``case4``) against Case 1 and their parts."""
    ref, fs = _reference(), _functions(case)
    lo, hi = probes()
    grid = np.geomspace(lo, hi, 400)      # the phase continued from b_low up to b_high
    tau = {name: equivalent_delay(f, ref, grid) for name, f in fs.items()}
    frame, smart_frame = _frames(case)
    delta = integration_delta(_variants(case)[0], INTEGRATION)
    _, frames = SAME_FRAME[case]
    predicted = {"hold": frame / 2, "lead": integration_lead(delta, smart_frame, hi),
                 "remainder": None if frames is None else frames * smart_frame}
    model, case1 = _report_models(case)
    fit = F.effective_delay(model, case1)
    points = np.linspace(*fit.band, 200)      # the fit's own points (effective_delay)
    return Analysis(case, frame, float(delta), fit.delay, fit.band, float(np.mean(points > crossover())),
                    {k: float(v[0]) for k, v in tau.items()}, {k: float(v[-1]) for k, v in tau.items()}, predicted)


def _ms(x: float | None) -> str:
    return "—" if x is None else f"{x * 1000:+.1f}"


def rows(cases) -> list[dict]:
    """The table of :func:`analysis` for ``cases``: each part predicted / measured, in ms."""
    out = []
    for case in cases:
        a = analysis(case)
        p, m = a.predicted, a.measured
        out.append({"case": _LABELS[case], "fit": _ms(a.fit), "above": f"{100 * a.above:.0f} %",
                    "low": _ms(a.low["held"]), "high": _ms(a.high["held"]),
                    "hold": f"{_ms(p['hold'])} / {_ms(m['hold'])}", "lead": f"{_ms(p['lead'])} / {_ms(m['lead'])}",
                    "remainder": f"{_ms(p['remainder'])} / {_ms(m['remainder'])}",
                    "sum": (f"{_ms(sum(p.values()))} / {_ms(a.high['held'])}" if None not in p.values()
                            else f"— / {_ms(a.high['held'])}"),
                    "reading": Prose(SAME_FRAME[case][0])})
    return out


def _dominant(poles, period: float) -> complex:
    """The slowest oscillatory closed-loop pole, in s = ln(z)/T (rad/s)."""
    q = max((complex(p) for p in poles if complex(p).imag > 1e-9), key=abs)
    return complex(np.log(q)) / period


def _s(value: complex) -> str:
    return f"{value.real:.4f} ± {abs(value.imag):.4f}j"


def summary(cases) -> list[Prose]:
    """The explanation as sentences, every number from :func:`analysis` (module docstring)."""
    an = dict(zip(cases, (analysis(c) for c in cases)))
    lo, hi = probes()

    def each(f, unit=" ms"):
        if len(an) == 1:
            return f(next(iter(an.values()))) + unit
        return ", ".join(f"{_LABELS[c]}: {f(a)}{unit}" for c, a in an.items())

    # the hold alone shows below the crossover where the low-b delay is the hold's T/2 (within a
    # tenth of the frame); elsewhere the closed loops themselves differ there
    hold_only = [c for c, a in an.items() if abs(a.low["held"] - a.predicted["hold"]) < 0.1 * a.frame]
    others = [c for c in cases if c not in hold_only]
    delta = sp.nsimplify(next(iter(an.values())).delta)
    out = [Prose(
        f"Against Case 1 the phase of {' and '.join(_LABELS[c] for c in cases)} is not a straight line in $b$: "
        f"the equivalent delay $\\tau(b) = -\\Delta\\varphi(b)/b$ is {each(lambda a: _ms(a.low['held']))} at "
        f"$b$ = {lo:.3g} rad/s and {each(lambda a: _ms(a.high['held']))} at $b$ = {hi:.3g} rad/s "
        f"($\\omega_c/30$ and $10\\omega_c$, stated before computing; $\\omega_c$ = {crossover():.3f} rad/s is the gain "
        "crossover of Case 1's loop $G_1 (GM_0)^T$).")]
    if hold_only:
        holds = ", ".join(f"{_LABELS[c]}: {_ms(an[c].predicted['hold'])} ms" for c in hold_only)
        out.append(Prose(
            "Below $\\omega_c$ the feedback makes $d$ follow $d_c$ whatever lies inside the loop, so what shows is what "
            "lies outside it: the DAC's hold of the output $d$, $M_0(s)$, whose phase is exactly $-bT/2$ "
            f"({holds}; "
            f"taking the output at the frame starts instead, without the hold, moves $\\tau$ by "
            f"{each(lambda a: _ms(-a.measured['hold']))} at {hi:.3g} rad/s)."))
    for c in others:
        a = an[c]
        model, case1 = _report_models(c)
        out.append(Prose(
            f"In {_LABELS[c]} the low-$b$ delay, {_ms(a.low['held'])} ms ({np.degrees(a.low['held'] * lo):.2f} deg at "
            f"{lo:.3g} rad/s), is not its output's hold alone ({_ms(a.predicted['hold'])} ms): its closed loop is not "
            f"Case 1's (slowest oscillatory poles $s$ = {_s(_dominant(model.poles, model.T))} rad/s against Case 1's "
            f"{_s(_dominant(case1.poles, case1.T))})."))
    lead = (f"Above $\\omega_c$ the loop's elements show. SMART integrates $\\ddot{{d}}$ by second-order Adams "
            f"($\\Delta = {sp.latex(delta)}$, as programmed), which is $M_0(s)/s$ advanced by $\\Delta T$ (Eq. 9): "
            "against $1/s$ an equivalent delay of $(1/2 - \\Delta)T$, a lead, "
            f"{each(lambda a: _ms(a.predicted['lead']))} at {hi:.3g} rad/s by $G(z, \\Delta)$; rewritten with the "
            f"trapezoidal rule ($\\Delta = 1/2$, no advance), SMART moves $\\tau$ by "
            f"{each(lambda a: _ms(-a.measured['lead']))}. The lead outweighs the output's hold.")
    for c, a in an.items():
        if a.predicted["remainder"]:
            lead += (f" In {_LABELS[c]} {SAME_FRAME[c][0]}: predicted {_ms(a.predicted['remainder'])} ms, measured "
                     f"{_ms(a.measured['remainder'])} ms with the hold and the lead removed.")
        elif a.predicted["remainder"] is None:
            lead += (f" In {_LABELS[c]}, with the hold and the lead removed, {_ms(a.measured['remainder'])} ms remain: "
                     f"{SAME_FRAME[c][0]}, a part not predicted here.")
    out.append(Prose(lead))
    out.append(Prose(
        "The excess delay is one straight line through 200 equally spaced $b$ up to the first $-180^\\circ$, "
        f"{'most' if min(a.above for a in an.values()) > 0.5 else 'some'} of them above $\\omega_c$ ({each(lambda a: f'{100 * a.above:.0f}', ' %')}): it reads the lead "
        f"({each(lambda a: _ms(a.fit))}). A negative excess delay is a lead, not a pass: above the crossover the "
        "simulated loop responds ahead of the system it simulates. A transport-delay limit bounds a lag and does not "
        "judge a lead; the phase mismatch does."))
    return out


def figure_data(cases, points: int = 400) -> dict:
    """tau(b) (ms) of each case as programmed and with the hold and the lead removed, from b_low/3 to
    pi/T of the fastest frame; and each fit (its value over its band)."""
    lo, hi = probes()
    # to three times b_high: beyond it omega T is no longer small and the ratio nears the zeros at pi/T
    ref, top = _reference(), min(np.pi / min(_frames(c)[0] for c in cases), 3 * hi)
    omega = np.geomspace(lo / 3, top, points)
    curves = {}
    for c in cases:
        fs = _functions(c)
        curves[_LABELS[c]] = (1000 * equivalent_delay(fs["held"], ref, omega), False)
        curves[f"{_LABELS[c]} sampled, {INTEGRATION} trapezoidal"] = \
            (1000 * equivalent_delay(fs["sampled, trapezoidal"], ref, omega), True)
    fits = {_LABELS[c]: (1000 * analysis(c).fit, analysis(c).fit_band) for c in cases}
    return {"omega": omega, "curves": curves, "fits": fits, "crossover": crossover(), "probes": (lo, hi)}


def section_data(cases, stem: str, title: str, caption: Prose) -> tuple[dict, list]:
    """The template's data (macro ``delay_parts``) and the figure's artifacts (PDF, SVG, CSV)."""
    from ..report.response_figures import equivalent_delay_plot, figure_with_csv

    d = figure_data(cases)
    names = list(d["curves"])
    header = ["omega_rad_s"] + [f"curve{k}_ms" for k in range(1, len(names) + 1)]
    figure, artifacts = figure_with_csv(equivalent_delay_plot(d, title), stem, header,
                                        [d["omega"]] + [d["curves"][n][0] for n in names],
                                        Prose(f"{caption.source} (" + "; ".join(f"curve{k} = {Prose.quote(n)}"
                                                                        for k, n in enumerate(names, 1)) + " in the CSV)"))
    lo, hi = probes()
    return {"text": summary(cases), "rows": rows(cases), "figure": figure, "low": f"{lo:.3g}", "high": f"{hi:.3g}"}, artifacts
