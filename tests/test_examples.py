"""The worked example of a user's own configuration (examples/pi_euler)."""
from pathlib import Path

import pytest

import sympy as sp

from derivations.program.config import load_configuration
from derivations.core.symbols import T, s, z
from derivations.loops.translate import translate
from derivations.transforms.zoh import zoh_residues

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "pi_euler" / "system.toml"


def test_pi_euler_translates():
    cfg = load_configuration(EXAMPLE)
    tr = translate(cfg)
    K_P, K_I, a_m = (cfg.parameters[q].symbol for q in ("GP", "GI", "AM"))
    # by hand from pi.f and the timing: z e = y_c - y, z x_I = x_I + T z e, z u = K_P z e + K_I z x_I
    C = (K_P + K_I * T * z / (z - 1)) / z
    P = zoh_residues(a_m / (s * (s + a_m)), s, z, T)
    tf = tr.transfer_functions
    assert sp.cancel(tf["C"] - C) == 0
    assert sp.cancel(tf["P"] - P) == 0
    assert sp.cancel(tf["L"] - C * P) == 0
    assert sp.cancel(tf["closed"] - C * P / (1 + C * P)) == 0
    assert [q.check for l in tr.ledgers for q in l.steps].count("cross-check") >= 5


#: The examples of the FORTRAN route; those naming a JSBSim aircraft ([jsbsim]) need the jsbsim
#: package and are tested in tests/report/test_jsbsim_report.py.
EXAMPLES = sorted(p.parent.name for p in (EXAMPLE.parents[1]).glob("*/system.toml")
                  if "[jsbsim]" not in p.read_text(encoding="utf-8"))
#: The examples at one frame time (the translator's); the others are multirate (tests/responses/test_transition.py).
SINGLE_RATE = [q for q in EXAMPLES
               if load_configuration(EXAMPLE.parents[1] / q / "system.toml", multirate=True).timing.synchronous]


def _example(name):
    return load_configuration(EXAMPLE.parents[1] / name / "system.toml")


def test_the_examples_are_all_here():
    assert {"pi_euler", "pid_tustin", "io_front_end", "cascade_two_plants", "adams_host", "unstable_plant",
            "double_integrator", "lightly_damped", "pid_lightly_damped", "case3_50_70", "three_computers",
            "frame_slip_40_39"} <= set(EXAMPLES)
    assert not {"case3_50_70", "three_computers", "frame_slip_40_39"} & set(SINGLE_RATE)


def test_lightly_damped_mode_against_scipy():
    # complex poles (issue 8): the exact (GM_0)^T at the parameter values is scipy's ZOH
    import numpy as np
    import scipy.signal

    from derivations.core.numeric import coefficients, evaluate

    cfg = _example("lightly_damped")
    tf = translate(cfg).transfer_functions
    # the plant is written with omega_n and zeta: exact in them (the poles' branch kept: no
    # power of an exponential), and real at the values however sympy writes the pair
    assert tf["P"].free_symbols >= {cfg.parameters["WN"].symbol, cfg.parameters["ZETA"].symbol}
    w, zeta, T_ = 2.0, 0.05, 0.05
    numz, denz, _ = scipy.signal.cont2discrete(([w * w], [1, 2 * zeta * w, w * w]), T_, method="zoh")
    points = np.exp(1j * np.linspace(0.1, 3.0, 9))
    at_values = tf["P"].subs(cfg.values)
    ours = evaluate(at_values, z, points)
    theirs = np.polyval(np.ravel(numz), points) / np.polyval(denz, points)
    assert np.max(np.abs(ours / theirs - 1)) < 1e-9
    num, den = coefficients(at_values)  # the report's display route (issue 8: it had refused)
    np.testing.assert_allclose(num / den[0], np.ravel(numz)[1:] / denz[0], rtol=1e-9)
    np.testing.assert_allclose(den / den[0], denz / denz[0], rtol=1e-12)
    # the exact form holds past the T where exp(a)**(3/5)-style rewriting would break it
    for T_far in (2.0, 5.0):
        numz, denz, _ = scipy.signal.cont2discrete(([w * w], [1, 2 * zeta * w, w * w]), T_far, method="zoh")
        far = evaluate(tf["P"].subs({**cfg.values, T: T_far}), z, points)
        assert np.max(np.abs(far / (np.polyval(np.ravel(numz), points) / np.polyval(denz, points)) - 1)) < 1e-9


@pytest.mark.slow
@pytest.mark.parametrize("name", EXAMPLES)
def test_every_example_builds_its_report(tmp_path, name):
    import build

    out = tmp_path / "report"
    assert build.main(["--config", str(EXAMPLE.parents[1] / name / "system.toml"), "--out", str(out),
                       "--format", "html", "--quiet", "--no-cache"]) == 0
    assert (out / "report.html").is_file() and (out / "results.json").is_file()


@pytest.mark.parametrize("name", SINGLE_RATE)
def test_every_example_agrees_with_the_frame_by_frame_executor(name):
    # translate() cross-checks each wanted transfer function's impulse response against the
    # programs executed frame by frame (and raises if they differ); here: that it ran for each
    tr = translate(_example(name))
    checks = [q for l in tr.ledgers for q in l.steps if q.check == "cross-check"
              and "executed frame by frame" in q.evidence]
    assert len(checks) >= len(tr.transfer_functions) + len(tr.computers)


def test_unstable_plant_by_hand():
    cfg = _example("unstable_plant")
    tf = translate(cfg).transfer_functions
    K, p = cfg.parameters["GP"].symbol, cfg.parameters["PU"].symbol
    P = zoh_residues(1 / (s - p), s, z, T)
    # u_{n+1} = K (y_c,n - y_n), written at the next frame start: u = K (y_c - y)/z
    assert sp.cancel(tf["P"] - P) == 0
    assert sp.cancel(tf["closed"] - (K * P / z) / (1 + K * P / z)) == 0


def test_double_integrator_with_a_zero_by_hand():
    cfg = _example("double_integrator")
    tf = translate(cfg).transfer_functions
    KP, KD, b = (cfg.parameters[q].symbol for q in ("GP", "GD", "B"))
    P = zoh_residues((s + b) / s**2, s, z, T)
    C = (KP + KD * (1 - 1 / z) / T) / z       # z e = y_c - y, z e_p = e, z u = K_P z e + K_D (z e - e_p)/T
    assert sp.cancel(tf["P"] - P) == 0
    assert sp.cancel(tf["L"] - C * P) == 0
    assert sp.cancel(tf["closed"] - C * P / (1 + C * P)) == 0


def test_same_frame_read_loop_closes_with_the_frame_of_the_read():
    # the host reads y_f of this frame: the cut signal stands for z y_f, so the closed loop
    # is L/(1 + z L) in terms of L = y_f/(y_c - cut)
    tf = translate(_example("io_front_end")).transfer_functions
    L = tf["L"]
    assert sp.cancel(tf["closed"] - L / (1 + z * L)) == 0
