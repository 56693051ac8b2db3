"""A user's report for computers at different frame times or with data skew (``build.py --config``).

The single-rate translator (Sec. II.D's difference equations and z-domain) does not apply;
the loop is solved by the transition matrix over the common period
(:mod:`derivations.responses.transition`, Sec. IV.B), and the solution is checked against
the event-driven simulator (:mod:`derivations.simulation.events`) at test frequencies near
the loop's bandwidth: the fundamentals must agree to :data:`AGREEMENT_RTOL`, or the build fails.
"""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import DerivationError
from ..program.config import Configuration
from ..responses.transition import TransitionModel, transition_model
from ..simulation.events import steady_state_gain, test_frequency
from .output import Artifact
from .render import Section, json_bytes
from .response_figures import bandwidth, system_data

__all__ = ["AGREEMENT_RTOL", "multirate_sections", "simulator_checks"]

#: The fundamental by the transition matrix against the simulator, relative (issue 11 item 5's bound).
AGREEMENT_RTOL = 1e-6
#: The settling time: e^{-30} of the slowest pole, at most this many periods.
_MAX_PERIODS = 4000


def _test_frequencies(model: TransitionModel) -> list[float]:
    """b = 2 pi/(qT) near a tenth of, and at, the loop's bandwidth (q >= 3: b below pi/T)."""
    out = []
    for b in (bandwidth(model) / 10, bandwidth(model)):
        q = max(3, round(2 * math.pi / (b * model.T)))
        out.append(test_frequency(1, q, model.T))
    return sorted(set(out))


def simulator_checks(cfg: Configuration, model: TransitionModel) -> list[dict]:
    """The fundamental at :func:`_test_frequencies` by both routes, as ``checks.json`` rows.

    Raises
    ------
    DerivationError
        a disagreement beyond :data:`AGREEMENT_RTOL`.
    """
    slowest = float(np.max(np.abs(model.poles))) if len(model.poles) else 0.0
    periods = _MAX_PERIODS if slowest <= 0 else min(_MAX_PERIODS, math.ceil(30 / -math.log(max(slowest, 1e-300))))
    omega = _test_frequencies(model)
    simulated = steady_state_gain(cfg, omega, model.output, model.input, settle=periods * model.T)
    ours = model.response(omega).fundamental
    rows = []
    for k, (b, x, y) in enumerate(zip(omega, ours, simulated)):
        rel = float(abs(x / y - 1))
        if not rel <= AGREEMENT_RTOL:
            raise DerivationError(f"{cfg.name}: the transition matrix and the event-driven simulator disagree at "
                                  f"{b:.6g} rad/s: {x:.10g} against {y:.10g} ({rel:.2e} relative)")
        rows.append({"ledger": "transition matrix against the event-driven simulator", "step": k + 1,
                     "action": f"fundamental of {model.output}/{model.input} at b = {b:.6g} rad/s",
                     "cite": "Sec. IV.B; Eq. 16", "kind": "cross-check",
                     "evidence": f"transition matrix {x:.10g}, simulator {y:.10g}", "measured": rel,
                     "tolerance": AGREEMENT_RTOL})
    return rows


def multirate_sections(cfg: Configuration, progress) -> tuple[list[Section], list[Artifact]]:
    """The response section and ``checks.json``/``results.json`` of a multirate configuration."""
    progress(f"building the transition matrix over the common period {cfg.timing.period} s")
    model = transition_model(cfg)
    timing = "; ".join(f"{name} every {float(q.value) * 1000:g} ms ({cfg.timing.phases[name]} frames)"
                       for name, q in cfg.timing.schedules.items())
    skews = "; ".join(f"{rd.key} {float(rd.skew) * 1e6:g} µs after its frame start" for rd in cfg.skewed)
    notes = [f"Frame timing: {timing} in the common period T = {float(cfg.timing.period) * 1000:g} ms"
             + (f"; data skew (Sec. II.C): {skews}" if skews else "") + ". The single-rate translation "
             "(difference equations and z-domain, Sec. II.D) does not model this timing; the loop is the "
             "transition matrix of its programs over T (Sec. IV.B), and the aliases are at multiples of 2 pi/T."]
    data = {"intro": "The continuous response of the closed loop with its aliases (Eqs. 16-17), its steady-state "
                     "response to a sinusoid, and the fidelity metrics of Sec. IV.A.",
            "systems": [], "overlay": None, "claims": [], "notes": notes}
    system, artifacts = system_data(None, model, None, cfg.title, "responses", sinusoid_n=48)
    data["systems"].append(system)
    rows = []
    if model.stable:
        progress("checking the transition matrix against the event-driven simulator")
        rows = simulator_checks(cfg, model)
        notes.append("Checked against the event-driven simulator: " + "; ".join(
            f"{r['action']}: {r['measured']:.1e} relative" for r in rows) + ".")
    results = {"multirate": {"period_s": float(cfg.timing.period), "phases": dict(cfg.timing.phases),
                             "poles": [[float(q.real), float(q.imag)] for q in
                                       sorted(model.poles, key=lambda q: (-abs(q), q.real, q.imag))],
                             "stable": model.stable}}
    section = Section("responses", "Fidelity: hybrid frequency response, response between samples, metrics",
                      "Eqs. 16-19; Sec. IV.A-B", data, artifacts, template="responses")
    return [section], [Artifact("checks.json", json_bytes(rows)), Artifact("results.json", json_bytes(results))]
