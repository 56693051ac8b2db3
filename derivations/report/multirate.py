"""A user's report for computers at different frame times or with data skew (``build.py --config``).

The single-rate translator (Sec. II.D's difference equations and z-domain) does not apply;
the loop is solved by the transition matrix over the common period
(:mod:`derivations.responses.transition`, Sec. IV.B), and the solution is checked against
the event-driven simulator (:mod:`derivations.simulation.events`) at test frequencies near
the loop's bandwidth (:mod:`derivations.checks.routes`): the fundamentals must agree to the
simulator's tolerance (:data:`derivations.core.agreement.TOLERANCES`), or the build fails.
"""
from __future__ import annotations

import math

import numpy as np

from ..checks.routes import simulator_ledger, vector_switch_ledger
from ..core.ledger import Ledger
from ..program.config import Configuration
from ..responses.transition import TransitionModel, transition_model
from ..simulation.events import test_frequency
from .output import Artifact
from .render import Section, json_bytes
from .checks_file import checks_artifact, section_verifications
from .response_figures import bandwidth, system_data

__all__ = ["multirate_sections", "multirate_results", "simulator_checks", "route_checks", "RESPONSE_POINTS"]

#: The settling time: e^{-30} of the slowest pole, at most this many periods.
_MAX_PERIODS = 4000


def _test_frequencies(model: TransitionModel) -> list[float]:
    """b = 2 pi/(qT) near a tenth of, and at, the loop's bandwidth (q >= 3: b below pi/T)."""
    out = []
    for b in (bandwidth(model) / 10, bandwidth(model)):
        q = max(3, round(2 * math.pi / (b * model.T)))
        out.append(test_frequency(1, q, model.T))
    return sorted(set(out))


def simulator_checks(cfg: Configuration, model: TransitionModel) -> Ledger:
    """The fundamental at :func:`_test_frequencies` by the transition matrix and by the event-driven
    simulator: a ledger cross-check (:func:`~derivations.checks.routes.simulator_ledger`).

    Raises
    ------
    DerivationError
        a disagreement beyond the simulator's tolerance (:data:`~derivations.core.agreement.TOLERANCES`).
    """
    slowest = float(np.max(np.abs(model.poles))) if len(model.poles) else 0.0
    periods = _MAX_PERIODS if slowest <= 0 else min(_MAX_PERIODS, math.ceil(30 / -math.log(max(slowest, 1e-300))))
    return simulator_ledger("transition matrix against the event-driven simulator", cfg, model,
                            _test_frequencies(model), periods * model.T)[0]


def route_checks(cfg: Configuration, model: TransitionModel, transfers=None) -> Ledger:
    """The closed-loop poles and the fundamental at the test frequencies by vector switch decomposition
    (each computer translated alone, lifted, joined by its buffer registers): a ledger of cross-checks
    (:func:`~derivations.checks.routes.vector_switch_ledger`)."""
    return vector_switch_ledger(cfg, model, _test_frequencies(model), transfers)


#: Frequencies of ``results.json``'s response: geometric from 1e-3 pi/T to pi/T (T the common period).
RESPONSE_POINTS = 60


def multirate_results(cfg: Configuration, model: TransitionModel, transfers=None) -> dict:
    """``results.json`` of a multirate configuration: what exists, and what does not, said in the file.

    ``transfer_functions``: each computer's own, translated alone at its frame time (the vector
    switch route's elements, :func:`~derivations.loops.elements.computer_transfers`; ids
    ``COMPUTER.WRITTEN_FROM_READ``), when ``transfers`` were derived; ``multirate``: the common
    period, each computer's frames and frame time, the closed-loop poles in p = e^{sT} and as
    s = ln(p)/T, the stability, the fundamental of the compared output over a grid, and
    ``not_derived``: what this route does not give, each with why."""
    from .results import transfer_results

    poles = sorted(model.poles, key=lambda q: (-abs(q), q.real, q.imag))
    T = float(cfg.timing.period)
    missing = [{"what": "the closed loop's transfer function in z",
                "why": "computers at different rates make the loop periodically time-varying: it has no single "
                       "z-domain transfer function; its lifted form over the common period is a matrix in "
                       "p = e^{sT}, whose closed-loop poles are listed"}]
    if transfers is None:
        why = ("a continuous plant between two rates needs its own lift: the vector switch route splits computers "
               "only" if cfg.plant else "data skew reads inputs between frame starts, which the translator does "
               "not model" if cfg.skewed else "same-frame reads between computers at different frame times, which "
               "the vector switch route does not model" if _same_frame_across_rates(cfg) else "not derived in this build")
        missing.append({"what": "each computer's own transfer functions (the vector switch route's elements)",
                        "why": why})
    out = {"transfer_functions": [] if transfers is None else
           [row for name, ct in transfers.items() for row in transfer_results(ct.translation, [name])]}
    out["multirate"] = {
        "period_s": T, "phases": dict(cfg.timing.phases),
        "frame_times_s": {name: float(q.value) for name, q in cfg.timing.schedules.items()},
        "poles": [[float(q.real), float(q.imag)] for q in poles],
        "poles_s": [[float(np.log(complex(q)).real / T), float(np.log(complex(q)).imag / T)]
                    for q in poles if abs(q) > 0],
        "stable": model.stable, "output": model.output, "input": model.input,
        "not_derived": missing}
    if model.stable:
        omega = np.geomspace(1e-3 * np.pi / model.T, np.pi / model.T, RESPONSE_POINTS)
        f = model.response(omega).fundamental
        out["multirate"]["response"] = {"omega_rad_s": [float(w) for w in omega],
                                        "magnitude_db": [float(v) for v in 20 * np.log10(np.abs(f))],
                                        "phase_deg": [float(v) for v in np.angle(f, deg=True)],
                                        "what": f"the fundamental of {model.output}/{model.input} "
                                                "(Eq. 16: the continuous output's component at b)"}
    return out


def _same_frame_across_rates(cfg: Configuration) -> list[str]:
    """The reads ``frame = "same"`` from a computer at another frame time: vector switch
    decomposition's buffer registers carry the value a writer wrote at its own frame start, and
    do not model them (issue 24: the JSBSim front end makes such reads)."""
    out = []
    for name, c in cfg.computers.items():
        for var, rd in c.reads.items():
            if rd.same_frame and rd.source in cfg.computers and \
                    cfg.computers[rd.source].frame_time != c.frame_time:
                out.append(f"{name} reads {var} from {rd.source}")
    return out


def multirate_sections(cfg: Configuration, progress, reference=None,
                       reference_label: str = "") -> tuple[list[Section], list[Artifact]]:
    """The response section and ``checks.json``/``results.json`` of a multirate configuration;
    ``reference`` (a function of omega, or (num, den) in s) for the Sec. IV.A mismatch."""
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
    system, artifacts = system_data(None, model, None, cfg.title, "responses", sinusoid_n=48, names=cfg.names,
                                    reference=reference, reference_label=reference_label)
    data["systems"].append(system)
    ledgers = []
    if model.stable:
        progress("checking the transition matrix against the event-driven simulator")
        ledgers.append(simulator_checks(cfg, model))
        step = ledgers[-1].steps[-1]
        notes.append(f"Checked against the event-driven simulator: {step.action}: {step.measured:.1e} "
                     "(normwise relative).")
    transfers = None
    across = _same_frame_across_rates(cfg)
    if across:
        notes.append("Not checked against vector switch decomposition: its buffer registers carry the value a "
                     "computer wrote at its own frame start, and this configuration reads values computed in the "
                     "same frame by a computer at another frame time (" + "; ".join(across) + "), which that "
                     "route does not model; the event-driven simulator above executes them.")
    elif not cfg.plant and not cfg.skewed:
        from ..loops.elements import computer_transfers

        progress("translating each computer alone at its frame time (vector switch decomposition)")
        transfers = computer_transfers(cfg)
        if model.stable:
            progress("checking the transition matrix against vector switch decomposition")
            ledgers.append(route_checks(cfg, model, transfers))
            poles, fundamental = ledgers[-1].steps
            notes.append("Checked against vector switch decomposition (each computer translated alone at its "
                         f"frame time, lifted, joined by its buffer registers): poles {poles.measured:.1e}, "
                         f"the fundamental {fundamental.measured:.1e} (normwise relative).")
    results = multirate_results(cfg, model, transfers)
    section = Section("responses", "Fidelity: hybrid frequency response, response between samples, metrics",
                      "Eqs. 16-19; Sec. IV.A-B", data, artifacts, template="responses",
                      ledgers=[L.to_data() for L in ledgers])
    return [section], [checks_artifact([], section_verifications([section])),
                       Artifact("results.json", json_bytes(results))]
