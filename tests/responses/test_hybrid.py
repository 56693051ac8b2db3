"""Eqs. 16-17: the hybrid frequency response with aliases (derivations.responses.hybrid)."""
import mpmath
import numpy as np
import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.core.symbols import s
from derivations.loops.algebra import frequency_values
from derivations.program.config import load_configuration
from derivations.responses.hybrid import (UnstableLoopError, closed_loop_wanted, driving_transfer, hold_response,
                                          hybrid_model)

from tests.hybrid_cache import configuration, model, scaled, translation

B = np.array([0.1, 0.7, 3.0, 20.0, 55.0])


def test_output_path_follows_the_configuration():
    # Case 1's d is the plant output behind the DAC (Eq. 17: G M_0); Cases 2-3 output d^T held
    assert (model("case1").hold, model("case1").output, model("case1").input) == ("plant", "D", "DC")
    for name in ("case2", "case3"):
        assert (model(name).hold, model(name).output) == ("zoh", "D")
    assert (model("pi_euler").hold, model("pi_euler").output) == ("plant", "Y")
    # the example has no U/YC wanted: a driving transfer function is added for the DAC's sequence
    cfg, name, hold = driving_transfer(configuration("pi_euler"))
    assert name not in configuration("pi_euler").transfer and cfg.transfer[name].output == "U"


def _mp_path(expr, w):
    f = sp.lambdify(s, expr, "mpmath")
    with mpmath.workdps(30):
        return np.array([complex(f(mpmath.mpc(0, q))) for q in w])


@pytest.mark.parametrize("name", ["case1", "case2", "pi_euler"])
def test_eq17_against_30_digit_evaluation(name):
    """A_i + jB_i = [P(s)/T]_{s = j omega_i} H(e^{jbT}), each factor evaluated by mpmath."""
    cfg, m = configuration(name), model(name)
    r = m.response(B, 2)
    work, tname, hold = driving_transfer(cfg)
    tr = translation(name) if tname in translation(name).transfer_functions else None
    if tr is None:
        from derivations.loops.translate import translate
        tr = translate(work)
    Hexpr = sp.sympify(tr.transfer_functions[tname]).subs(cfg.values)
    H = frequency_values(Hexpr, np.exp(1j * B * m.T))
    T = cfg.timing.frame_value
    P = (1 - sp.exp(-s * T)) / s
    if hold == "plant":
        P = P * next(p for p in cfg.plant if p.output == m.output).G.subs(cfg.values)
    for i in range(-2, 3):
        wi = B + 2 * np.pi * i / m.T
        expected = _mp_path(P, wi) / m.T * H
        assert np.allclose(r.alias(i), expected, rtol=1e-10, atol=0), (name, i)


@pytest.mark.parametrize("name", ["case1", "case3"])
def test_alias_is_the_fundamental_of_the_shifted_frequency(name):
    # H(e^{jbT}) is 2 pi/T periodic in b, so alias i at b is alias 0 at b + 2 pi i/T
    m = model(name)
    r = m.response(B, 1)
    assert np.allclose(r.alias(1), m.response(B + 2 * np.pi / m.T).fundamental, rtol=1e-9)
    assert np.allclose(r.frequencies[:, 2], B + 2 * np.pi / m.T)


def test_real_system_conjugate_symmetry():
    m = model("case2")
    a, b = m.response(B, 3), m.response(-B, 3)
    assert np.allclose(b.coefficients[:, ::-1], np.conj(a.coefficients), rtol=1e-12)


def test_impulse_output_has_flat_aliases():
    m = model("case2", hold="impulse")
    r = m.response(B, 2)
    assert np.allclose(r.coefficients, r.fundamental[:, None], rtol=1e-14)
    assert np.allclose(r.fundamental * m.T, model("case2").discrete(B), rtol=1e-14)


def test_hold_response_limits():
    assert hold_response(0.0, 0.05) == pytest.approx(0.05)
    w = np.array([1.0, 30.0])
    assert np.allclose(hold_response(w, 0.05), (1 - np.exp(-1j * w * 0.05)) / (1j * w), rtol=1e-14)
    # the hold has zeros at the frame frequency's multiples: a held d^T has no component there
    assert abs(hold_response(2 * np.pi / 0.05, 0.05)) < 1e-16


def test_impulse_hold_refused_for_a_plant_output():
    with pytest.raises(InputError, match="D is a plant output"):
        driving_transfer(configuration("case1"), hold="impulse")


def test_bad_output_and_input_name_the_problem():
    with pytest.raises(InputError, match="EP is not an outside input"):
        driving_transfer(configuration("case2"), output="D", input="EP")
    with pytest.raises(InputError, match="hold 'sampled'"):
        driving_transfer(configuration("case2"), hold="sampled")
    with pytest.raises(ValueError, match="aliases must be >= 0"):
        model("case2").response(B, -1)


def test_closed_loop_prefers_the_fed_back_output():
    assert closed_loop_wanted(configuration("case1")).name == "closed"   # not S = delta_Tc/d_c
    assert closed_loop_wanted(configuration("case3")).name == "closed"


def test_no_closed_loop_is_an_input_error(tmp_path):
    text = (configuration("case2").path).read_text()
    text = text.replace('[transfer.closed]\ntitle = "closed loop d/d_c = G/(1 + G)"\nlatex = \'\\frac{d}{d_c}\'\n'
                        'output = "D"\ninput = "DC"\n', "")
    text = text.replace('"../programs/', f'"{configuration("case2").path.parent.parent / "programs"}/')
    path = tmp_path / "open_only.toml"
    path.write_text(text)
    cfg = load_configuration(path, allow_outside=True)   # names the seed's programs
    assert all(w.cut is not None for w in cfg.transfer.values())
    with pytest.raises(InputError, match="open_only.toml: transfer: no closed loop"):
        closed_loop_wanted(cfg)


@pytest.mark.parametrize("case,factor", [("case3", 100), ("case2", 1000)])
def test_unstable_configuration_gets_no_steady_state(case, factor):
    cfg, tr = scaled(case, factor)
    m = hybrid_model(cfg, translation=tr)
    assert not m.stable
    with pytest.raises(UnstableLoopError, match="unstable, poles on or outside the unit circle") as err:
        m.response(B)
    assert len(err.value.outside) >= 1 and np.all(np.abs(err.value.outside) >= 1.0)
    assert np.all(np.abs(err.value.poles[np.abs(err.value.poles) < 1]) < 1)


def test_case2_gain_x100_is_still_stable():
    # Case 2's gain margin is 58 dB (tests/responses/test_fidelity.py): K x 100 (40 dB) keeps it stable
    cfg, tr = scaled("case2", 100)
    m = hybrid_model(cfg, translation=tr)
    assert m.stable and np.max(np.abs(m.poles)) == pytest.approx(0.99190, abs=1e-4)
