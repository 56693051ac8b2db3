"""Eqs. 18-19: the phantom sampler and the step response (derivations.responses.intersample)."""
import math
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.core.symbols import s, z
from derivations.responses.hybrid import UnstableLoopError
from derivations.responses.intersample import intersample_model, sinusoid_response
from derivations.simulation.events import simulate
from derivations.transforms.zoh import zoh_residues

from tests.hybrid_cache import configuration, model, scaled, translation

N = 8


def _model(name, n=N):
    return intersample_model(configuration(name), n, hybrid=model(name))


@pytest.mark.parametrize("name,b", [("case1", 1.0), ("case2", 2.0), ("case3", 9.0), ("pi_euler", 1.5)])
def test_phantom_sampler_agrees_with_the_simulated_output(name, b):
    """d(kT/N) of Eq. 18 equals the simulator's d(t) at the instants kT/N after the transient."""
    m = _model(name)
    T = Fraction(m.T).limit_denominator(1000)
    t0 = Fraction(400)
    instants = [float(t0 + k * T / N) for k in range(4 * N + 1)]
    res = simulate(configuration(name), instants[-1], {m.hybrid.input: lambda t: math.sin(b * t)},
                   record=[m.hybrid.output], instants=instants)
    simulated = res.samples[m.hybrid.output]
    derived = m.sinusoid(b, np.array(instants))
    assert np.max(np.abs(simulated - derived)) < 1e-8 * np.max(np.abs(derived)), name


@pytest.mark.parametrize("name", ["case1", "case2"])
def test_step_response_agrees_with_the_simulator(name):
    m = _model(name, 5)
    t, d = m.step(300)
    t = t[:1201]
    res = simulate(configuration(name), t[-1], {m.hybrid.input: lambda t: 1.0}, record=[m.hybrid.output],
                   instants=t)
    assert np.max(np.abs(res.samples[m.hybrid.output] - d[:1201])) < 1e-8 * np.max(np.abs(d))


def test_phantom_sampler_with_one_sample_per_frame_is_the_sampled_output():
    # N = 1: d(kT) = sum of all aliases' samples = the sampled loop (GM_0)^T: the closed loop d^T/d_c^T
    m = _model("case1", 1)
    b = 0.9
    t = np.arange(5) * m.T
    closed = sp.sympify(translation("case1").transfer_functions["closed"]).subs(configuration("case1").values)
    Hd = complex(sp.N(closed.subs(z, sp.exp(sp.I * b * sp.Rational(1, 20))), 30))
    assert np.allclose(m.sinusoid(b, t), np.imag(Hd * np.exp(1j * b * t)), rtol=1e-9, atol=1e-12)


def test_fast_path_is_the_residue_zoh_at_t_over_n():
    # (GM_0)^{T/N} = (1 - z_N^{-N}) Z_{T/N}{G/s}: check against zoh_residues(G, T/N) x the sum
    cfg = configuration("case1")
    m = _model("case1", 4)
    Gs = cfg.plant[0].G.subs(cfg.values)
    exact = zoh_residues(Gs, s, z, sp.Rational(1, 80)) * sum(z ** (-k) for k in range(4))
    pts = np.exp(1j * np.array([0.01, 0.3, 2.0]))
    expected = [complex(sp.N(exact.subs(z, sp.nsimplify(p.real) + sp.I * sp.nsimplify(p.imag)), 30)) for p in pts]
    assert np.allclose(m.fast_path(pts), expected, rtol=1e-9)


def test_held_output_is_constant_within_a_frame():
    m = _model("case2")
    t, d = sinusoid_response(configuration("case2"), 2.0, N, periods=1, hybrid=model("case2"))
    frames = d[: (len(d) // N) * N].reshape(-1, N)
    assert np.allclose(frames, frames[:, :1], rtol=1e-12, atol=1e-14)


def test_bad_n_and_unheld_output():
    with pytest.raises(InputError, match="integer N >= 1"):
        intersample_model(configuration("case2"), 0, hybrid=model("case2"))
    with pytest.raises(InputError, match="no value between samples"):
        intersample_model(configuration("case2"), 4, hybrid=model("case2", hold="impulse"))


def test_unstable_loop_has_no_steady_sinusoid():
    cfg, tr = scaled("case3", 100)
    m = intersample_model(cfg, 4, translation=tr)
    with pytest.raises(UnstableLoopError, match="unstable"):
        m.sinusoid(1.0, [0.0])
