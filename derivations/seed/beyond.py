"""Beyond the seed: any commensurate rates, the transition-matrix route, frame slip (issue 14).

* 50 ms against 70 ms (Sec. II.A.4's "large difference in frame times"): Case 3's programs,
  common period 350 ms, switch dimensions 7 and 5 (``configs/case3_50_70.toml``), solved by the
  transition matrix (:mod:`derivations.responses.transition`), compared with Case 3 (both at
  50 ms) and checked against the event-driven simulator.
* The transition-matrix route against the residue route on Case 4 (poles and responses).
* Frame slip, 40 ms against 39 ms (Sec. II.A.5, :mod:`derivations.seed.frame_slip`): the
  transport delay over the 1.56 s slip cycle by the lifted buffer register and by the
  simulator, with its figure and CSV.

* Data skew (Sec. II.C; Table 4: the 1819 inputs its analog variables one after another, 224 µs
  each): Case 1 with CONTROL's d read as the k-th variable, skew (k - 1) x 224 µs, by the
  transition matrix, against the unskewed Case 1 and checked against the simulator.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import sympy as sp

from ..checks.routes import fundamental_rows, simulator_ledger
from ..core.agreement import TOLERANCES, paired_poles
from ..core.errors import DerivationError
from ..core.ledger import Ledger
from ..program.config import Configuration, load_configuration
from ..report.output import Artifact
from ..report.render import Section
from ..report.response_figures import figure_with_csv, pyplot, system_data
from ..responses import fidelity as F
from ..responses.transition import transition_model
from ..simulation.events import test_frequency
from . import case4_response, frame_slip
from .responses import SINUSOID_B, models
from .sources import CONFIGS_DIR, builtin_configuration

__all__ = ["FIFTY_SEVENTY", "SKEW_PER_VARIABLE", "SKEW_PLACES", "skewed_case1", "computed_values",
           "section"]

FIFTY_SEVENTY = CONFIGS_DIR / "case3_50_70.toml"


#: Table 4: "Input 64 analog variables ... (224 µs per analog variable)" on the Sperry 1819B.
SKEW_PER_VARIABLE = sp.Rational(224, 10**6)
#: Places of CONTROL's d in the 1819's input queue (d_c first): next to d_c, mid-queue, last of 64.
SKEW_PLACES = (2, 32, 64)


def skewed_case1(place: int) -> Configuration:
    """Case 1 with CONTROL's d read as the ``place``-th analog input, (place - 1) x 224 µs after d_c."""
    cfg = builtin_configuration("case1")
    fcc = cfg.computers["FCC"]
    reads = {**fcc.reads, "D": replace(fcc.reads["D"], skew=(place - 1) * SKEW_PER_VARIABLE)}
    return replace(cfg, computers={**cfg.computers, "FCC": replace(fcc, reads=reads)})


def computed_values() -> dict:
    """``sec2a4.period_ms``: the 50/70 ms common period, for the printed "350 msec"."""
    cfg = load_configuration(FIFTY_SEVENTY, allow_outside=True, multirate=True)
    return {"sec2a4.period_ms": float(cfg.timing.period) * 1000}


def _against_simulator(cfg: Configuration, model, qs, settle: float, what: str) -> tuple[dict, Ledger]:
    """The fundamental of ``model``'s output/input at b = 2 pi/(q T) by ``model`` and by the simulator,
    a ledger cross-check (:func:`~derivations.checks.routes.simulator_ledger`): the table rows, the
    measured normwise difference, and the ledger."""
    omega = [test_frequency(1, q, model.T) for q in qs]
    ledger, ours, simulated = simulator_ledger(f"{what}: the transition matrix against the event-driven simulator",
                                               cfg, model, omega, settle)
    return {"rows": fundamental_rows(omega, ours, simulated), "worst": f"{ledger.steps[-1].measured:.1e}"}, ledger


def _fifty_seventy() -> tuple[dict, list[Artifact], Ledger]:
    cfg = load_configuration(FIFTY_SEVENTY, allow_outside=True, multirate=True)
    model = transition_model(cfg)
    agreement, ledger = _against_simulator(cfg, model, (60, 17, 5), 200.0, "50/70 ms")
    system, artifacts = system_data(
        None, model, None, "Case 3's programs at 50 ms and 70 ms", ("beyond_50_70_frequency", "beyond_50_70_sinusoid"),
        sinusoid_b=SINUSOID_B, reference=models()["case3"][2], reference_label="Case 3 (both computers at 50 ms)",
        frequency_caption="50 ms against 70 ms: d/d_c with aliases (T = 350 ms, the common period)",
        sinusoid_caption=f"50 ms against 70 ms: d for d_c = sin({SINUSOID_B:g} t), steady state, exact at every t",
        sinusoid_n=70)
    return {"phases": ", ".join(f"{k} {v}" for k, v in cfg.timing.phases.items()),
            "period_ms": f"{float(cfg.timing.period) * 1000:g}", "system": system,
            "agreement": agreement["rows"], "worst": agreement["worst"]}, artifacts, ledger


def _routes() -> tuple[dict, Ledger]:
    """Case 4 by the transition matrix and by the residue route (lifted loop): poles paired by
    assignment, and d/d_c with aliases i = -3..3, each a cross-check."""
    ours, theirs = transition_model(case4_response.simulation_configuration()), case4_response.model()
    ledger = Ledger("Case 4: the transition matrix against the residue route (the lifted loop)", "Case 4; Sec. IV.B")
    try:
        a, b = paired_poles(ours.poles, theirs.poles)
    except ValueError as exc:
        raise DerivationError("Case 4: the transition matrix against the residue route", str(exc)) from None
    ledger.cross_check(f"closed-loop poles with |p| > 1e-3 ({len(a)}), paired by assignment", "Case 4; Table 15",
                       (), a, b, "routes", "the transition matrix's eigenvalues")
    omega = np.geomspace(0.01, np.pi / theirs.T, 25)
    x, y = ours.response(omega, 3).coefficients, theirs.response(omega, 3).coefficients
    ledger.cross_check(f"$d/d_c$ with aliases $i = -3 \\ldots 3$ at {len(omega)} frequencies", "Eqs. 16-17; Case 4",
                       (), x, y, "routes", "the transition matrix's response")
    poles, response = ledger.steps
    return {"poles": f"{poles.measured:.1e}", "response": f"{response.measured:.1e}", "points": len(omega),
            "state": len(ours.Phi)}, ledger


def _frame_slip() -> tuple[dict, list[Artifact], list[Ledger]]:
    t, lifted = frame_slip.lifted_ages()
    ts, simulated = frame_slip.simulated_ages(periods=2)
    n = len(t)
    steady = simulated[n:]  # the second slip cycle: the registers' start from zero has passed
    ledger = Ledger("frame slip: the lifted buffer register against the event-driven simulator", "Sec. II.A.5")
    ledger.cross_check("the age of the data the reader reads over one slip cycle", "Sec. II.A.5", (), steady, lifted,
                       "frame slip", "the event-driven simulator's time stamps")
    worst = ledger.steps[-1].measured
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 3.2))
    ax.step(t * 1000, lifted * 1000, where="post", color="k", lw=1.0, label="lifted buffer register")
    ax.plot(t * 1000, steady * 1000, "o", ms=3, mfc="none", color="C3", label="event-driven simulator")
    ax.set_xlabel("time in the slip cycle (ms)")
    ax.set_ylabel("transport delay (ms)")
    ax.set_title("Frame slip, 40 ms against 39 ms: age of the data the reader reads", fontsize=10)
    ax.grid(True, lw=0.3, color="0.85")
    ax.legend(fontsize=8)
    fig.tight_layout()
    figure, artifacts = figure_with_csv(fig, "beyond_frame_slip", ["t_s", "lifted_delay_s", "simulated_delay_s"],
                                        [t, lifted, steady], "Frame slip (Sec. II.A.5): the transport delay from "
                                        "the writer's read to the reader's read over one 1.56 s slip cycle")
    jump = float(np.max(np.diff(lifted)))
    path, path_ledger = _against_simulator(frame_slip.configuration(), frame_slip.path_model(), (4, 5), 5.0,
                                           "frame slip")
    return {"low": f"{lifted.min() * 1000:.0f}", "high": f"{lifted.max() * 1000:.0f}", "jump": f"{jump * 1000:.0f}",
            "mean": f"{lifted.mean() * 1000:.1f}", "worst": f"{worst:.1e}", "figure": figure,
            "path": path["rows"]}, artifacts, [ledger, path_ledger]


def _skew() -> dict:
    plain = models()["case1"][2]
    omega = [0.3, 1.0, 3.0]
    rows = []
    for place in SKEW_PLACES:
        cfg = skewed_case1(place)
        m = transition_model(cfg)
        shift = np.angle(m.response(omega).fundamental / plain.response(omega).fundamental, deg=True)
        rows.append({"place": place, "skew": f"{float(cfg.computers['FCC'].reads['D'].skew) * 1000:.3f}",
                     "shift": [f"{q:.3f}" for q in shift],
                     "excess": f"{F.effective_delay(m, plain).delay * 1000:.2f}"})
    cfg = skewed_case1(SKEW_PLACES[-1])
    agreement, ledger = _against_simulator(cfg, transition_model(cfg), (400, 40, 7), 150.0, "data skew")
    return {"rows": rows, "omega": [f"{w:g}" for w in omega], "agreement": agreement["rows"],
            "worst": agreement["worst"], "per_variable": f"{float(SKEW_PER_VARIABLE) * 1e6:g}"}, ledger


def section() -> Section:
    """The "Beyond the seed" section; its cross-checks are its ledgers."""
    fifty, artifacts, fifty_ledger = _fifty_seventy()
    slip, arts, slip_ledgers = _frame_slip()
    routes, routes_ledger = _routes()
    skew, skew_ledger = _skew()
    ledgers = [routes_ledger, fifty_ledger, *slip_ledgers, skew_ledger]
    return Section("beyond", "Beyond the seed: any commensurate rates, the transition matrix, frame slip, data skew",
                   "Sec. II.A.4-5; Sec. II.C; Table 4; Sec. IV.B", artifacts=artifacts + arts, template="beyond",
                   data={"fifty": fifty, "routes": routes, "slip": slip, "skew": skew,
                         "rtol": f"{TOLERANCES['simulator'].value:g}"},
                   ledgers=[L.to_data() for L in ledgers])
