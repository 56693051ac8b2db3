"""The airframe linearized by JSBSim (program/jsbsim/jacobians.py), as JSBSim simulates it and as
the continuous plant (airframe.py), and the analog reference (analog.py).

Needs the jsbsim package; skipped, saying so, without it.
"""
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations.core.agreement import TOLERANCES
from derivations.core.errors import InputError
from derivations.program.config import configuration_from_data, load_configuration
from derivations.program.jsbsim.airframe import INTEGRATORS
from derivations.program.jsbsim.analog import analog_loop
from derivations.program.jsbsim.jacobians import PROPAGATED
from derivations.responses.jsbsim_proof import prove_airframe
from derivations.responses.transition import transition_model

from tests.jsbsim_aircraft import HERE, CASES, configuration

pytest.importorskip("jsbsim", reason="the airframe is linearized by JSBSim: needs the jsbsim package (pip install .[jsbsim])")

GLOBAL5000 = Path(__file__).resolve().parents[3] / "examples" / "jsbsim_global5000_altitude_hold" / "system.toml"


@pytest.fixture(scope="module")
def g5000():
    return load_configuration(GLOBAL5000, multirate=True)


def test_the_airframe_reads_the_surfaces_and_gives_what_the_channels_read(g5000):
    a = g5000.jsbsim.airframe
    # the drag reads |elevator-pos-norm|, written by the Pitch channel: an input as well
    assert set(a.inputs) == {"fcs/elevator-pos-rad", "fcs/elevator-pos-norm"}
    assert set(a.outputs) == {"position/h-agl-ft", "position/h-sl-ft", "velocities/h-dot-fps"}
    assert set(a.outputs) <= PROPAGATED
    (fcs,) = g5000.computers.values()
    assert [q.name for q in fcs.calls] == ["DERIVS", "PROPAGATE", "PITCH_ALTITUDE_HOLD", "PITCH"]
    assert set(fcs.reads) == {"AP_ALTITUDE_SETPOINT"}


def test_jsbsims_integrators_are_its_defaults_and_in_its_order(g5000):
    d = g5000.jsbsim.airframe.derivatives
    assert d.integrators == {"rate/rotational": 1, "rate/translational": 3, "position/rotational": 1,
                             "position/translational": 4}
    (fcs,) = g5000.computers.values()
    propagate = [a for a in fcs.calls[1].assignments]
    targets = [a.target for a in propagate]
    # attitude, rate, position, velocity (FGPropagate::Run's order), each before its derivative moves
    assert targets.index("AIRFRAME__THETA") < targets.index("AIRFRAME__Q") < targets.index("AIRFRAME__H") \
        < targets.index("AIRFRAME__VX")
    vx = next(a for a in propagate if a.target == "AIRFRAME__VX").value
    dt = sp.Rational(1, 120)
    ab2 = INTEGRATORS[3][1]
    symbols = {q.name: q for q in vx.free_symbols}
    assert sp.expand(vx.diff(symbols["AIRFRAME__AX"]) - dt * ab2[0]) == 0
    assert sp.expand(vx.diff(symbols["AIRFRAME__VX_D1"]) - dt * ab2[1]) == 0
    h = next(a for a in propagate if a.target == "AIRFRAME__H").value
    hs = {q.name: q for q in h.free_symbols}
    # the position by the velocity before its update, Adams-Bashforth 3 (23, -16, 5)/12
    assert [sp.expand(h.diff(hs[k])) for k in ("AIRFRAME__VZ", "AIRFRAME__H_D1", "AIRFRAME__H_D2")] == \
        [-dt * sp.Rational(23, 12), -dt * sp.Rational(16, 12), dt * sp.Rational(5, 12)]


def test_the_carried_values_follow_jsbsims_formulas(g5000):
    d = g5000.jsbsim.airframe.derivatives
    assert len(d.checks) == 4
    for text, predicted, observed in d.checks:
        assert abs(predicted - observed) <= 1e-7 * abs(observed), text
    # alphadot moves the pitching moment (Pitch_alphadot), cl-squared the drag (Drag_induced)
    qdot, ax = d.row("QDOT"), d.row("AX")
    assert abs(d.carried[qdot, 0]) > 0.1 and abs(d.carried[ax, 0]) < 1e-5
    assert abs(d.carried[ax, 1]) > 1 and abs(d.carried[qdot, 1]) < 0.1


def test_the_continuous_airframe_has_a_phugoid_and_a_short_period(g5000):
    poles = g5000.jsbsim.airframe.poles()
    pairs = [p for p in poles if p.imag > 0]
    assert len(pairs) == 2 and all(p.real < 0 for p in poles)
    phugoid, short = sorted(pairs, key=abs)
    assert 0.03 < abs(phugoid) < 0.2 and 1 < abs(short) < 5


def test_the_airframe_program_answers_a_step_as_jsbsims_airframe(g5000):
    proof = prove_airframe(g5000)
    step = proof.ledger.steps[-1]
    assert step.check == "cross-check" and step.tolerance == TOLERANCES["jsbsim airframe"].value
    assert step.measured < 0.2 * step.tolerance
    # the comparison sees one frame: the program one frame late disagrees by far more
    late = np.vstack([np.zeros((1, proof.predicted.shape[1])), proof.predicted[:-1]])
    scale = np.max(np.abs(proof.jsbsim), axis=0)
    assert np.max(np.abs(late - proof.jsbsim) / scale) > 20 * step.tolerance


def test_the_reference_is_the_analog_prototype():
    # the lag channel of the test aircraft: its analog equation is C1/(s + C1) times its input,
    # and the reference's response is that at s = j omega
    cfg = configuration(*CASES["lag"])
    (expr,) = cfg.jsbsim.analog.values()
    s = sp.Symbol("s")
    (x,) = expr.free_symbols - {s}
    prototype = sp.cancel(expr / x)
    c1 = -sp.solve(sp.denom(prototype), s)[0]
    assert sp.cancel(prototype - c1 / (s + c1)) == 0 and c1 > 0
    w = np.array([0.1, 1.0, 10.0])
    assert np.allclose(analog_loop(cfg).response(w), [complex(c1 / (1j * q + c1)) for q in w], rtol=1e-12)


def test_the_simulated_loop_tends_to_the_reference_at_low_frequency(g5000):
    model = transition_model(g5000)
    ref = analog_loop(g5000)
    low, high = np.array([1e-3]), np.array([10.0])
    assert abs(model.response(low).fundamental[0] / ref.response(low)[0] - 1) < 1e-4
    # at 10 rad/s JSBSim's frame delays and integrators cost phase (about 18 degrees here)
    assert abs(np.degrees(np.angle(model.response(high).fundamental[0] / ref.response(high)[0]))) > 5


def test_refusals():
    base = {"trim": {"altitude_ft": 4000, "speed_kts": 100}, "airframe": "simulated",
            "properties": {"ap/altitude_hold": 1, "ap/altitude_setpoint": 4000}}
    # the c172x's propeller keeps a state (its rpm): the frozen frames do not settle
    with pytest.raises(InputError, match="did not settle"):
        configuration_from_data({"jsbsim": {"aircraft": "c172x", "input": "ap/altitude_setpoint",
                                            "output": "position/h-sl-ft", **base}}, "c.toml", HERE)
    with pytest.raises(InputError, match="jsbsim.amplitudes: the closed loop through the airframe is proven at two"):
        configuration_from_data({"jsbsim": {"aircraft": "global5000", "input": "ap/altitude_setpoint",
                                            "output": "position/h-sl-ft", "amplitudes": [1], **base}}, "g.toml", HERE)
    with pytest.raises(InputError, match="jsbsim.airframe: expected one of frozen, simulated"):
        configuration_from_data({"jsbsim": {"aircraft": "global5000", "input": "ap/altitude_setpoint",
                                            "output": "position/h-sl-ft", **{**base, "airframe": "continuous"}}},
                                "g.toml", HERE)
