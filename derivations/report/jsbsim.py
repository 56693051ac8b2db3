"""A ``[jsbsim]`` configuration's report: translation or response, and the section on JSBSim (key ``jsbsim``).

The report of a JSBSim aircraft (``build.py --config`` with a ``[jsbsim]`` table, issue 24):

* **the loop**: with the airframe frozen and one frame time, the translation (Sec. II.D,
  :mod:`derivations.report.translation`) and the hybrid response; with channels at other
  ``execrate`` s, or the airframe simulated, the transition matrix's response
  (:mod:`derivations.report.multirate`): the airframe loop's coefficients are JSBSim's measured
  derivatives, whose exact z-domain form would be a ratio of 40-digit polynomials.  Either way
  the response is measured against the **reference**, the channels' analog prototypes (and
  the continuous airframe) of :mod:`derivations.program.jsbsim.analog`, as the seed measures
  Cases 2-3 against Case 1;
* **the section ``jsbsim``** (:func:`jsbsim_section`): the channels on the path, the operating
  point, every nonlinear component linearized with the input range where that holds, the
  airframe (its states, JSBSim's integrators, its poles, its program), and the proofs by JSBSim
  as ledger cross-checks, so that they are ``checks.json`` verifications with ids ``jsbsim...``:
  the control system alone to 1e-9 where it is linear, an amplitude study where a component's
  linearization is first order in a signal, the closed loop through the airframe at two
  amplitudes or more, the airframe program against JSBSim's airframe, a hysteresis's amplitude
  range (a finding), and a FORTRAN transcription's transfer function equal to the XML route's.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import sympy as sp

from ..core.agreement import Tolerance
from ..responses.route import uses_translator
from ..core.ledger import Ledger
from ..core.printing import Prose, configured
from .checks_file import checks_artifact, section_verifications
from .output import Artifact
from .render import Section

__all__ = ["jsbsim_sections", "jsbsim_section", "FIRST_ORDER", "FINDING_TEST"]

#: How a linearization first order in a signal begins (:mod:`~derivations.program.jsbsim.components`):
#: JSBSim's output then differs from the prediction by terms of the amplitude's order, and the
#: proof is an amplitude study; so does a kink's.
FIRST_ORDER = "first order"
#: The hysteresis finding's sine: a period of 20 s at 1/120 s (theta = 2 pi/2400), at these
#: multiples of the amplitude below which the hysteresis holds its output still.
FINDING_TEST = (1, 2400)
FINDING_FACTORS = (0.3, 0.9, 1.1, 1.4)


def _reference_label(cfg) -> str:
    fe = cfg.jsbsim
    if fe.airframe is not None:
        return "the reference: the continuous airframe with the channels' analog prototypes"
    return "the reference: the channels' analog prototypes (a filter's continuous transfer, a PID's Kp + Ki/s + Kd s)"


def jsbsim_sections(cfg, progress, meta: dict) -> tuple[list[Section], list[Artifact], dict]:
    """Every section of a ``[jsbsim]`` configuration's report, its ``checks.json`` and ``results.json``."""
    from ..program.jsbsim.analog import analog_loop

    fe = cfg.jsbsim
    reference = analog_loop(cfg)
    label = _reference_label(cfg)
    artifacts: list[Artifact] = []
    if uses_translator(cfg) and fe.airframe is None:
        from ..loops.translate import translate
        from .results import results_artifact
        from .translation import translation_section

        progress(f"translating {cfg.title}")
        translation = translate(cfg)
        sections = [translation_section(translation, figures=True), _responses(cfg, translation, reference, label)]
        artifacts.append(results_artifact(translation))
    elif fe.airframe is not None:
        section, results = _transition_responses(cfg, progress, reference, label)
        sections = [section]
        artifacts.append(results)
    else:
        from .multirate import multirate_sections

        sections, extra = multirate_sections(cfg, progress, reference=reference.response, reference_label=label)
        artifacts += [a for a in extra if a.name != "checks.json"]
    progress("proving the front end by JSBSim")
    sections.append(jsbsim_section(cfg, progress, reference))
    return sections, [checks_artifact([], section_verifications(sections))] + artifacts, meta


def _responses(cfg, translation, reference, label) -> Section:
    """The hybrid-response section (:func:`~derivations.report.response_figures.response_section`'s),
    measured against the analog reference."""
    from ..core.errors import InputError
    from ..responses.route import response_model
    from .response_figures import system_data

    data = {"intro": "The continuous response of the configuration's loop with its aliases (Eqs. 16-17), its "
                     "steady-state response to a sinusoid between samples (Eqs. 18-19) and the fidelity metrics of "
                     "Sec. IV.A, against " + label.removeprefix("the reference: ") + ".",
            "systems": [], "overlay": None, "claims": [], "notes": []}
    artifacts: list[Artifact] = []
    try:
        model = response_model(cfg, translation)
    except InputError as exc:
        data["notes"].append(f"No hybrid response: {exc}.")
    else:
        system, artifacts = system_data(cfg, model, translation, cfg.title, "responses", reference=reference.response,
                                        reference_label=label)
        data["systems"].append(system)
    return Section("responses", "Fidelity: hybrid frequency response, response between samples, metrics",
                   "Eqs. 16-19; Sec. IV.A", data, artifacts, template="responses")


def _transition_responses(cfg, progress, reference, label) -> tuple[Section, Artifact]:
    """The response of the loop through the airframe by the transition matrix, against the reference,
    and ``results.json``: the loop's poles.  Its independent route is JSBSim itself (the section
    ``jsbsim``): the event-driven simulator of :mod:`derivations.report.multirate` would need the
    loop's slowest mode (a time constant of a hundred seconds, 10^4 frames) to settle to e^-30."""
    from ..responses.transition import transition_model
    from .render import json_bytes
    from .response_figures import system_data

    progress(f"building the transition matrix of the loop through the airframe ({cfg.title})")
    model = transition_model(cfg)
    slowest = float(np.max(np.abs(model.poles))) if len(model.poles) else 0.0
    notes = [f"The loop through the airframe is one computer at the frame time {cfg.jsbsim.dt} s: its programs are the "
             "airframe's DERIVS and PROPAGATE (JSBSim's integrators) and the channels; it is solved by the transition "
             f"matrix (its largest pole |p| = {slowest:.6f} per frame) and proven by JSBSim itself (section "
             "\"JSBSim\"), not by the event-driven simulator, which would need the slowest mode to settle."]
    data = {"intro": "The continuous response of the loop with its aliases (Eqs. 16-17), its steady-state response to a "
                     "sinusoid, and the fidelity metrics of Sec. IV.A, against " + label.removeprefix("the reference: ")
                     + ".", "systems": [], "overlay": None, "claims": [], "notes": notes}
    system, artifacts = system_data(None, model, None, cfg.title, "responses", sinusoid_n=16,
                                    reference=reference.response, reference_label=label)
    data["systems"].append(system)
    results = {"multirate": {"period_s": float(cfg.timing.period), "phases": dict(cfg.timing.phases),
                             "poles": [[float(q.real), float(q.imag)] for q in
                                       sorted(model.poles, key=lambda q: (-abs(q), q.real, q.imag))],
                             "stable": model.stable}}
    section = Section("responses", "Fidelity: hybrid frequency response, response between samples, metrics",
                      "Eqs. 16-19; Sec. IV.A-B", data, artifacts, template="responses")
    return section, Artifact("results.json", json_bytes(results))


# --------------------------------------------------------------------------- the section

def _g(x, digits: int = 6) -> str:
    return f"{x:.{digits}g}"


def _front_data(cfg) -> dict:
    fe = cfg.jsbsim
    trim = {0: "full", 1: "longitudinal", 2: "ground"}.get(fe.trim, "none (the initial condition)")
    facts = [("aircraft", fe.aircraft), ("frame time", f"{fe.dt} s"), ("driven", fe.input), ("measured", fe.output),
             ("trim", trim), ("airframe", "simulated (JSBSim's integrators, below)" if fe.airframe is not None
                               else "frozen (simulation/models/FGPropagate/enabled = 0): its properties held"),
             ("operating point", f"read after {fe.settle} frames with the airframe frozen")]
    facts += [(k, _g(v)) for k, v in sorted(fe.initial.items())]
    facts += [(k, _g(v)) for k, v in sorted(fe.properties.items())]
    return {"facts": [{"key": k, "value": v} for k, v in facts],
            "channels": [{"name": n, "section": s, "execrate": r} for n, s, r in fe.channels],
            "linearized": [q.to_json() for q in fe.linearized],
            "held": [{"property": p, "value": _g(fe.operating_point[p]) if p in fe.operating_point else "—"}
                     for p in fe.held],
            "analog_notes": list(fe.analog_notes)}


def _airframe_data(cfg) -> tuple[dict, Ledger]:
    from ..program.jsbsim.airframe import INTEGRATED
    from ..program.jsbsim.front import airframe_listing
    from ..program.jsbsim.jacobians import PROPAGATED, STATES

    fe = cfg.jsbsim
    a = fe.airframe
    d = a.derivatives
    meaning = {"VX": "velocity along the trimmed heading (ft/s)", "VZ": "velocity down (ft/s)",
               "Q": "pitch rate (rad/s)", "THETA": "pitch attitude (rad)", "H": "altitude (ft)"}
    states = [{"name": q, "meaning": meaning[q], "trim": _g(d.trim[q])} for q in STATES]
    integrators = []
    for key, target, (derivative,) in INTEGRATED:
        label, weights = a.integrator(key)
        integrators.append({"property": f"simulation/integrator/{key}", "setting": str(d.integrators[key]),
                            "state": target, "by": derivative, "method": label,
                            "weights": ", ".join(str(w) for w in weights)})
    poles = [{"pole": f"{p.real:.6g} {'+' if p.imag >= 0 else '−'} {abs(p.imag):.6g}j", "omega": _g(abs(p), 4),
              "zeta": _g(-p.real / abs(p), 4) if abs(p) else "—"} for p in a.poles()]
    outputs = [{"property": q, "read": "this frame's (FGPropagate computes it before the FCS runs)" if q in PROPAGATED
                else "the frame before's (computed after the FCS)"} for q in d.outputs]
    ledger = Ledger(f"JSBSim's airframe at the operating point: {cfg.title}",
                    "issue 24 item 2; FGAuxiliary.cpp, FGAerodynamics.cpp")
    tolerance = Tolerance("jsbsim carried values", 1e-7,
                          "a JSBSim formula re-evaluated on JSBSim's own values, linearized about the operating point: "
                          "the kicks change the values by 1e-6 to 1e-5 of quantities of order 1 to 1e5, known to about "
                          "1e-16/1e-5 = 1e-11 of the change, and their second-order terms left by the central "
                          "difference are about the kicks' relative size squared (1 ft of altitude: (3e-5)^2 = 1e-9); "
                          "the bound is a hundred times the larger")
    for text, predicted, observed in d.checks:
        ledger.cross_check(text, "FGAuxiliary::Run; FGAerodynamics::Run", sp.Symbol("carried"), [predicted],
                           [observed], tolerance, "the formula on the kicked frame's values against JSBSim's next frame")
    data = {"states": states, "integrators": integrators, "poles": poles, "outputs": outputs,
            "inputs": list(a.inputs),
            "residual": [{"name": k, "value": f"{v:.3g}"} for k, v in d.residual.items()],
            "lateral": f"{d.lateral:.2g}", "frames": d.frames,
            "carried": [{"row": r, "adot": _g(k[0], 4), "clsq": _g(k[1], 4)}
                        for r, k in zip(d.rows, d.carried) if np.any(k != 0) and r not in ("aero/alphadot-rad_sec",
                                                                                      "aero/cl-squared")],
            "listing": airframe_listing(cfg).splitlines()}
    return data, ledger


def _first_order(cfg) -> list:
    return [q for q in cfg.jsbsim.linearized if q.part == "kink" or q.slope.startswith(FIRST_ORDER)]


def _sub_configuration(cfg, output: str, **more):
    """The configuration of the same aircraft and operating point measured at ``output``."""
    from ..program.jsbsim.table import jsbsim_configuration

    p = cfg.jsbsim.proof
    data = dict(p["data"])
    data["jsbsim"] = {**data["jsbsim"], "output": output, **more}
    data["jsbsim"].pop("transcription", None)
    return jsbsim_configuration(data, p["name"], None, p["base"], p.get("allow_outside", False))


def _proof_rows(proof, dt) -> list[dict]:
    return [{"omega": f"{m.test.theta / float(dt):.4g}", "predicted": f"{abs(complex(*r['predicted'])):.6g}",
             "jsbsim": f"{abs(complex(*r['jsbsim'])):.6g}", "difference": f"{r['measured']:.1e}"}
            for r, m in zip(proof.rows, proof.measurements)]


def _hysteresis_findings(cfg, progress) -> tuple[list[dict], list[Ledger]]:
    """For each actuator hysteresis on the path: the setpoint amplitude below which its input moves
    less than half the width (so the output does not move), and JSBSim's output measured at
    amplitudes around it (the airframe frozen)."""
    from ..responses.jsbsim_proof import predict
    from ..responses.transition import transition_model
    from ..simulation.jsbsim_run import SineTest, measure

    fe = cfg.jsbsim
    findings, ledgers = [], []
    names = {v: k for k, v in fe.variables.items()}
    for q in fe.linearized:
        if q.part != "hysteresis_width" or not q.signal or q.signal not in names:
            continue
        progress(f"measuring the hysteresis of {q.component}")
        test = SineTest(*FINDING_TEST)
        omega = test.theta / float(fe.dt)
        model = transition_model(cfg, names[q.signal], fe.input_name)
        import dataclasses

        model = dataclasses.replace(model, marginal=True)
        gain = float(abs(model.sampled([omega])[0]))
        threshold = (q.width / 2) / gain
        prediction = predict(cfg, [test])
        rows, ratios = [], []
        for factor in FINDING_FACTORS:
            amplitude = threshold * factor
            (run,) = measure(fe.source, fe.dt, fe.input, fe.output, [test], amplitude=amplitude,
                             settle=min(prediction.settle, 24000), initial=fe.initial, trim=fe.trim,
                             properties=fe.properties)
            ratio = abs(run.ratio) / abs(prediction.values[0])
            ratios.append(ratio)
            rows.append({"amplitude": f"{amplitude:.4g}", "input": f"{amplitude * gain:.3g}",
                         "ratio": f"{ratio:.3g}"})
        ledger = Ledger(f"Finding: the hysteresis of {q.component} ({q.where})", "issue 24 item 3; FGActuator.cpp")
        swallowed = Tolerance("standing still", 1e-9, "a surface that does not move: its fundamental is rounding, "
                              "below 1e-9 of the predicted one")
        ledger.cross_check(f"below the threshold ({0.3 * threshold:.3g}, 0.3 of it) JSBSim's {fe.output} does not move: "
                           "its fundamental over the prediction, against 0", "FGActuator::Hysteresis",
                           sp.Symbol("hysteresis"), [ratios[0]], [0.0], swallowed,
                           f"JSBSim {_version()}, the airframe frozen, a sine of period {test.period * float(fe.dt):g} s")
        findings.append({"component": q.component, "where": q.where, "width": _g(q.width), "signal": q.signal,
                         "omega": f"{omega:.4g}", "gain": f"{gain:.4g}", "threshold": f"{threshold:.4g}",
                         "rows": rows})
        ledgers.append(ledger)
    return findings, ledgers


def _transcription(cfg, progress) -> tuple[dict | None, Ledger | None]:
    """A FORTRAN transcription's transfer function against the XML route's, exactly."""
    from ..loops.translate import translate
    from ..program.config import load_configuration

    spec = cfg.jsbsim.proof.get("transcription")
    if not spec:
        return None, None
    base = cfg.jsbsim.proof["base"]
    path = (Path(base) / spec["file"]).resolve()
    progress(f"translating the transcription {spec['file']}")
    fortran = load_configuration(path, allow_outside=cfg.jsbsim.proof.get("allow_outside", False))
    xml = _sub_configuration(cfg, spec["output"])
    H_f = sp.cancel(list(translate(fortran).transfer_functions.values())[0].subs(fortran.values))
    H_x = sp.cancel(translate(xml).transfer_functions["H"].subs(xml.values))
    ledger = Ledger(f"The FORTRAN transcription {spec['file']} against the XML route", "issue 24 item 4")
    ledger.given(f"the XML route: {xml.jsbsim.output} over {xml.jsbsim.input}, translated from the channels",
                 "derivations.program.jsbsim", H_x)
    ledger.step(f"the transcription {spec['file']}, translated by the FORTRAN front end, is the same transfer function",
                "derivations.program.fortran", H_f, H_x)
    return {"file": spec["file"], "output": spec["output"], "H": configured(f"${sp.latex(H_x)}$")
            if len(sp.latex(H_x)) < 600 else ""}, ledger


def _version() -> str:
    import jsbsim

    return jsbsim.__version__


def _against_amplitude(proof, dt) -> dict:
    """The table of a proof against amplitude: every measurement, and the largest difference at each amplitude."""
    return {"rows": [{k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()} for r in proof.rows(dt)],
            "summary": [{"amplitude": _g(a), "difference": f"{d:.2e}"}
                        for a, d in zip(proof.amplitudes, proof.differences())],
            "modes": proof.modes}


def jsbsim_section(cfg, progress, reference=None) -> Section:
    """The section ``jsbsim`` (module docstring)."""
    from ..program.jsbsim import rules
    from ..responses.jsbsim_proof import prove, prove_airframe, prove_closed_loop

    fe = cfg.jsbsim
    data = {"intro": Prose(
        f"The {fe.aircraft}'s channels from {fe.input} to {fe.output}, read by the toolkit's JSBSim front end "
        "(derivations/program/jsbsim) as JSBSim runs them, every component turned into JSBSim's own difference "
        "equation and every nonlinear part linearized about the operating point; then proven by running JSBSim "
        f"{_version()} itself."), **_front_data(cfg), "proofs": [], "closed": None, "airframe": None,
        "findings": [], "transcription": None, "notes": []}
    ledgers: list[Ledger] = rules.rule_ledgers()
    amplitudes = fe.proof.get("amplitudes", (1.0,))
    if fe.airframe is not None:
        progress("the airframe against JSBSim's")
        data["airframe"], carried = _airframe_data(cfg)
        ledgers.append(carried)
        step = prove_airframe(cfg)
        ledgers.append(step.ledger)
        rel = np.max(np.abs(step.predicted - step.jsbsim), axis=0) / np.max(np.abs(step.jsbsim), axis=0)
        data["airframe"]["step"] = {"surface": step.surface, "size": _g(step.step),
                                    "rows": [{"property": q, "difference": f"{r:.1e}"} for q, r in zip(step.outputs, rel)]}
        progress("the closed loop in JSBSim")
        closed = prove_closed_loop(cfg, amplitudes)
        ledgers.append(closed.ledger)
        data["closed"] = _against_amplitude(closed, fe.dt)
        data["notes"].append("The loop through the airframe is solved by the transition matrix, not translated: its "
                             "coefficients are JSBSim's measured derivatives (doubles, exact as rationals of 17 digits), "
                             "and the exact z-domain transfer function of a loop of this order is a ratio of "
                             "polynomials with 40-digit coefficients (29 s to derive on the global5000).")
    else:
        hysteresis = [q for q in fe.linearized if q.part == "hysteresis_width"]
        first = _first_order(cfg)
        target = cfg
        if hysteresis and hysteresis[0].signal:
            target = _sub_configuration(cfg, hysteresis[0].signal)
            data["notes"].append(f"The strict proof is of the path up to {hysteresis[0].signal}, the input of "
                                 f"{hysteresis[0].component}: its hysteresis is a finding (below), not a linearization "
                                 "JSBSim can confirm at small amplitude.")
        if first:
            data["notes"].append("Linearized first order in a signal (so JSBSim differs from the prediction by terms "
                                 "of the amplitude's order, and the proof is an amplitude study): "
                                 + "; ".join(f"{q.component} ({q.part}: {q.slope})" for q in first) + ".")
            study = prove_closed_loop(target, amplitudes if len(amplitudes) > 1 else
                                      (amplitudes[0], amplitudes[0] / 10, amplitudes[0] / 100))
            ledgers.append(study.ledger)
            data["closed"] = _against_amplitude(study, fe.dt)
        else:
            progress("the control system alone in JSBSim")
            proof = prove(target, "fcs", amplitude=amplitudes[0])
            ledgers.append(proof.ledger)
            data["proofs"].append({"title": f"{target.jsbsim.output} over {target.jsbsim.input}, the airframe frozen, "
                                            f"amplitude {_g(amplitudes[0])}",
                                   "evidence": proof.ledger.steps[-1].evidence,
                                   "rows": _proof_rows(proof, fe.dt)})
        data["findings"], found = _hysteresis_findings(cfg, progress)
        ledgers += found
        data["transcription"], tledger = _transcription(cfg, progress)
        if tledger is not None:
            ledgers.append(tledger)
    return Section("jsbsim", f"JSBSim: the {fe.aircraft}'s channels, linearized and proven by JSBSim",
                   "issue 24; JSBSim " + _version(), data, [], template="jsbsim",
                   ledgers=[L.to_data() for L in ledgers])
