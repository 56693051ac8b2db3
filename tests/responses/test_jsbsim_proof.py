"""The JSBSim front end proven by JSBSim itself (issue 24, item 3: the control system alone).

Every linear component type, and a chain with a channel at execrate 4, is driven in JSBSim
with its airframe frozen; the fundamental of its output at six frequencies up to 10/11 of the
Nyquist frequency must agree with the toolkit's prediction of the sampled loop to 1e-9
relative.  Needs the jsbsim package; skipped, saying so, without it.
"""
import numpy as np
import pytest

from derivations.program.config import load_configuration
from derivations.responses.jsbsim_proof import RTOL, predict, prove
from derivations.simulation.jsbsim_run import SineTest, measure

from tests.jsbsim_aircraft import CASES, HERE, ORDER, configuration

pytest.importorskip("jsbsim", reason="the proof runs JSBSim: needs the jsbsim package (pip install .[jsbsim])")

def _agrees(proof):
    step = proof.ledger.steps[-1]
    assert step.check == "cross-check" and step.tolerance == RTOL
    assert step.measured / step.tolerance <= 0.01, step.evidence     # a margin, not a hairline
    assert len(proof.rows) >= 6 and all(r["id"].startswith("jsbsim.") and r["status"] == "agrees" for r in proof.rows)
    top = max(2 * t.cycles / t.period * proof.prediction.modulus for t in (m.test for m in proof.measurements))
    assert top > 0.9                                                 # up to near the Nyquist frequency


@pytest.mark.parametrize("name", CASES)
def test_every_component_type_agrees_with_jsbsim(name):
    _agrees(prove(configuration(*CASES[name]), name))


def test_an_aerosurface_scale_agrees_on_its_side_of_zero():
    # nonlinear (two slopes), linear while the input (0.2 at the operating point) stays above 0
    cfg = configuration("test/scale-in", "test/scale-out")
    assert any(q.part == "aerosurface_scale" for q in cfg.jsbsim.linearized)
    _agrees(prove(cfg, "aerosurface_scale", amplitude=0.1))


def test_sections_run_in_jsbsims_order():
    _agrees(prove(configuration("test/in", "test/fcs-out", aircraft=ORDER), "order"))


def test_the_shipped_c172x_altitude_hold_agrees():
    # lag, a table gain frozen at trim, a switch, the default (ab2) PID with kd, a gain
    cfg = load_configuration(HERE / "c172x_altitude_hold" / "xml.toml")
    _agrees(prove(cfg, "c172x_altitude_hold"))


def test_the_comparison_sees_one_frame_and_the_wrong_integrator():
    """The route can fail: JSBSim's default PID against trapezoidal integration's prediction,
    and a prediction one frame late, both disagree by far more than the tolerance."""
    tests = [SineTest(1, 60), SineTest(1, 8)]
    default = configuration("test/pid-in", "test/pid-default")
    trap = configuration("test/pid-in", "test/pid-trap")
    fe = default.jsbsim
    measured = np.array([q.ratio for q in measure(fe.source, fe.dt, fe.input, fe.output, tests, amplitude=1.0,
                                                   settle=20)])
    assert np.max(np.abs(predict(default, tests).values - measured) / np.abs(measured)) < RTOL
    late = predict(default, tests).values * np.exp(-1j * np.array([t.theta for t in tests]))
    assert np.min(np.abs(late - measured) / np.abs(measured)) > 1e3 * RTOL
    assert np.min(np.abs(predict(trap, tests).values - measured) / np.abs(measured)) > 1e3 * RTOL


def test_the_multirate_timing_is_resolved_residue_by_residue():
    """At execrate 4 only frames k = 2 (mod 4) are the transition matrix's sampled view: the
    other residues of the same run differ from it."""
    cfg = configuration("test/mr-in", "test/mr-out")
    tests = [SineTest(1, 96), SineTest(1, 16)]
    p = predict(cfg, tests)
    assert (p.modulus, p.residue) == (4, 2)
    fe = cfg.jsbsim
    for r in range(4):
        got = np.array([q.ratio for q in measure(fe.source, fe.dt, fe.input, fe.output, tests, amplitude=1.0,
                                                  settle=p.settle, modulus=4, residue=r)])
        relative = np.max(np.abs(p.values - got) / np.abs(got))
        assert (relative < RTOL) == (r == 2), (r, relative)


def test_the_c172x_elevator_hysteresis_swallows_the_altitude_hold():
    """The finding of issue 24's trial, with the airframe frozen: the altitude hold's command
    to the elevator actuator moves less than its 0.05 rad hysteresis width, and the elevator
    does not move at all, where the linearization (listed, with that range) predicts it would."""
    from derivations.program.config import configuration_from_data

    cfg = configuration_from_data({"jsbsim": {
        "aircraft": "c172x", "input": "ap/altitude_setpoint", "output": "fcs/elevator-pos-rad",
        "trim": {"altitude_ft": 4000, "speed_kts": 100},
        "properties": {"ap/altitude_hold": 1, "ap/altitude_setpoint": 4000}}}, "c172x.toml", HERE)
    (hysteresis,) = [q for q in cfg.jsbsim.linearized if q.part == "hysteresis_width"]
    assert "0.025" in hysteresis.holds
    tests = [SineTest(1, 240)]
    p = predict(cfg, tests)
    assert 10 * abs(p.values[0]) < 0.025          # 10 ft of setpoint: a command far inside the band
    fe = cfg.jsbsim
    (run,) = measure(fe.source, fe.dt, fe.input, fe.output, tests, amplitude=10.0, settle=p.settle,
                     initial=fe.initial, trim=fe.trim, properties=fe.properties)
    assert abs(run.ratio) < 1e-12 * abs(p.values[0])   # the elevator stood still


def test_the_shipped_global5000_altitude_hold_to_the_elevator_agrees():
    """A shipped autopilot and flight control channel linear over their range (no actuator):
    the altitude hold to the elevator position.  Read one frame after the autopilot is
    engaged, its PID is saturated by the derivative's kick, and the list says so."""
    from derivations.program.config import configuration_from_data

    table = {"aircraft": "global5000", "input": "ap/altitude_setpoint", "output": "fcs/elevator-pos-rad",
             "trim": {"altitude_ft": 20000, "speed_kts": 400},
             "properties": {"ap/altitude_hold": 1, "ap/altitude_setpoint": 20000}}
    kicked = configuration_from_data({"jsbsim": {**table, "settle": 0}}, "g.toml", HERE)
    (clip,) = [q for q in kicked.jsbsim.linearized if q.component == "fcs/altitude-hold-pid" and q.part == "clipto"]
    assert clip.slope.startswith("0: saturated")
    cfg = configuration_from_data({"jsbsim": table}, "g.toml", HERE)
    assert cfg.jsbsim.channels == (("Pitch altitude hold", "autopilot", 1), ("Pitch", "flight_control", 1))
    _agrees(prove(cfg, "global5000_altitude_hold"))
