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

__all__ = ["AGREEMENT_RTOL", "ROUTES_RTOL", "multirate_sections", "simulator_checks", "route_checks"]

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


#: The transition matrix against vector switch decomposition: poles and fundamentals (issue 14 item 2).
ROUTES_RTOL = 1e-9


def route_checks(cfg: Configuration, model: TransitionModel) -> list[dict]:
    """The closed-loop poles and the fundamental at the test frequencies by vector switch decomposition
    (each computer translated alone, lifted, joined by its buffer registers), as ``checks.json`` rows.

    Raises
    ------
    DerivationError
        a disagreement beyond :data:`ROUTES_RTOL`.
    """
    from ..responses.lifted import vector_switch_model

    other = vector_switch_model(cfg)
    big = lambda q: np.sort_complex(np.asarray(q)[np.abs(q) > 1e-3])
    mine, theirs = big(model.poles), big(other.poles)
    poles = float(np.max(np.abs(mine - theirs))) if len(mine) == len(theirs) and len(mine) else math.inf
    omega = _test_frequencies(model)
    a, b = model.response(omega).fundamental, other.response(omega).fundamental
    response = float(np.max(np.abs(a / b - 1)))
    if not (poles <= ROUTES_RTOL and response <= ROUTES_RTOL) and len(mine):
        raise DerivationError(f"{cfg.name}: the transition matrix and vector switch decomposition disagree: "
                              f"poles by {poles:.2e}, the fundamental by {response:.2e} relative")
    ledger = "transition matrix against vector switch decomposition"
    return [{"ledger": ledger, "step": 1, "action": f"closed-loop poles with |p| > 1e-3 ({len(mine)})",
             "cite": "Sec. II.A; Sec. IV.B", "kind": "cross-check", "evidence": "largest difference",
             "measured": poles, "tolerance": ROUTES_RTOL},
            {"ledger": ledger, "step": 2, "action": f"fundamental of {model.output}/{model.input} at "
             + ", ".join(f"{w:.6g}" for w in omega) + " rad/s", "cite": "Eq. 16; Case 4", "kind": "cross-check",
             "evidence": "largest relative difference", "measured": response, "tolerance": ROUTES_RTOL}]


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
        if not cfg.plant and not cfg.skewed:
            progress("checking the transition matrix against vector switch decomposition")
            routes = route_checks(cfg, model)
            rows += routes
            notes.append("Checked against vector switch decomposition (each computer translated alone at its "
                         f"frame time, lifted, joined by its buffer registers): poles {routes[0]['measured']:.1e}, "
                         f"the fundamental {routes[1]['measured']:.1e} relative.")
    results = {"multirate": {"period_s": float(cfg.timing.period), "phases": dict(cfg.timing.phases),
                             "poles": [[float(q.real), float(q.imag)] for q in
                                       sorted(model.poles, key=lambda q: (-abs(q), q.real, q.imag))],
                             "stable": model.stable}}
    section = Section("responses", "Fidelity: hybrid frequency response, response between samples, metrics",
                      "Eqs. 16-19; Sec. IV.A-B", data, artifacts, template="responses")
    return [section], [Artifact("checks.json", json_bytes(rows)), Artifact("results.json", json_bytes(results))]
