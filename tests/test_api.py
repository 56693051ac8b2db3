"""The Python interface (derivations/api.py): load, analyse, transfer functions, responses, transforms."""
import sys

import numpy as np
import pytest
import sympy as sp

import derivations as da
from derivations.api import EXAMPLE, EXAMPLE_PROGRAM, Analysis, response_table
from derivations.core.errors import InputError
from derivations.core.symbols import Delta as _Delta, T as _T, s as _s, z as _z
from derivations.responses.hybrid import HybridModel
from derivations.responses.transition import TransitionModel, transition_model
from derivations.study.measure import SampledView
from derivations.transforms.advanced_z import advanced_z as core_advanced_z
from derivations.transforms.zoh import zoh_residues

from tests.hybrid_cache import EXAMPLE as PI_EULER, EXAMPLES

OMEGA = np.geomspace(0.05, 30.0, 17)    # rad/s, up to omega T = 3 (below pi) at T = 0.1 s


@pytest.fixture(scope="module")
def lag():
    return da.analyse(da.load_text(EXAMPLE, programs={"gain.f": EXAMPLE_PROGRAM}))


@pytest.fixture(scope="module")
def pi_euler():
    return da.analyse(da.load(PI_EULER))


def test_the_package_names_the_interface_lazily():
    assert da.analyse is da.api.analyse and da.load is da.api.load
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        da.nothing  # noqa: B018


def test_transfer_functions_are_the_translation_at_the_parameter_values(pi_euler):
    cfg = pi_euler.system
    assert list(pi_euler.transfer_functions) == list(cfg.transfer)
    for name, tf in pi_euler.transfer_functions.items():
        assert tf.title == cfg.transfer[name].title and tf.dt == pytest.approx(0.1, abs=0)
        assert tf.den[0] == 1.0                                   # monic, highest power first
        assert np.allclose(np.sort_complex(np.roots(tf.den)), np.sort_complex(tf.poles), atol=1e-10)
        exact = tf.expression.subs(cfg.values)
        points = np.exp(1j * OMEGA * tf.dt)
        # the exact result in 30 digits: float evaluation of it loses digits near z = 1
        reference = np.array([complex(exact.subs(_z, sp.Float(q.real, 30) + sp.I * sp.Float(q.imag, 30)).evalf(30))
                              for q in points])
        # the factored form to rounding; coefficient form loses digits where poles crowd at z = 1
        assert np.max(np.abs(tf(points) - reference) / np.abs(reference)) < 1e-12
        coefficient_form = np.polyval(tf.num, points) / np.polyval(tf.den, points)
        assert np.max(np.abs(coefficient_form - reference) / np.abs(reference)) < 1e-7


def test_the_analysis_keeps_what_it_derived(pi_euler, monkeypatch):
    pi_euler.model  # noqa: B018 - derived once
    import derivations.loops.translate as T
    monkeypatch.setattr(T, "translate", lambda cfg: pytest.fail("translated again"))
    assert isinstance(pi_euler.model, HybridModel) and pi_euler.translation is pi_euler.translation


def _hold_over_T(omega, T):
    """M_0(j omega)/T = (1 - e^{-j omega T})/(j omega T), written out here (not hybrid.hold_response)."""
    return (1 - np.exp(-1j * omega * T)) / (1j * omega * T)


def test_to_control_agrees_with_the_response_of_a_held_computer_variable(lag):
    """Eq. 17 for a computer's variable held by the DAC: A_0 + jB_0 = [M_0(j omega)/T] H(e^{j omega T})."""
    control = pytest.importorskip("control")
    tf = lag.transfer_functions["closed"]
    G = tf.to_control()
    assert isinstance(G, control.TransferFunction) and G.dt == tf.dt
    r = lag.response(OMEGA)
    ours = r.value
    theirs = G(np.exp(1j * OMEGA * tf.dt)) * _hold_over_T(OMEGA, tf.dt)
    gap = np.max(np.abs(ours - theirs) / np.abs(theirs))
    assert gap <= 1e-12, gap


def test_to_control_agrees_with_the_sampled_view_and_the_response_of_a_plant_output(pi_euler):
    """pi_euler's closed loop y/y_c: python-control's H(e^{j omega T}) against the transition matrix's
    sampled response (an independent route); and, dividing out the plant's (GM_0)^T to get the
    DAC's sequence u/y_c, against the fundamental A_0 + jB_0 = G(j omega) M_0(j omega)/T u/y_c (Eq. 17)."""
    pytest.importorskip("control")
    tfs, T = pi_euler.transfer_functions, 0.1
    closed, plant = tfs["closed"].to_control(), tfs["P"].to_control()
    zs = np.exp(1j * OMEGA * T)
    sampled = SampledView(transition_model(pi_euler.system)).response(OMEGA).fundamental
    gap = np.max(np.abs(closed(zs) - sampled) / np.abs(sampled))
    assert gap <= 1e-9, gap
    drive = closed / plant                                           # u/y_c, by python-control's algebra
    am = 2.0
    G = am / (1j * OMEGA * (1j * OMEGA + am))
    expected = G * _hold_over_T(OMEGA, T) * drive(zs)
    ours = pi_euler.response(OMEGA, aliases=2)
    fundamental = ours.value[ours.alias == 0]
    gap = np.max(np.abs(fundamental - expected) / np.abs(expected))
    assert gap <= 1e-9, gap


def test_the_response_rows_are_the_command_lines(pi_euler):
    r = pi_euler.response([1.0, 2.0], aliases=1)
    assert r.omega.tolist() == [1.0] * 3 + [2.0] * 3 and r.alias.tolist() == [-1, 0, 1] * 2
    assert np.allclose(r.omega_alias, r.omega + 2 * np.pi * r.alias / 0.1)
    assert np.allclose(r.magnitude_db, 20 * np.log10(np.abs(r.value)))
    assert np.all((r.phase_deg > -180) & (r.phase_deg <= 180))
    assert np.array_equal(response_table(pi_euler.model, [1.0, 2.0], 1).value, r.value)


def test_to_control_without_python_control_says_how_to_install_it(lag, monkeypatch):
    monkeypatch.setitem(sys.modules, "control", None)    # import control raises ImportError
    with pytest.raises(ImportError, match="pip install control"):
        lag.transfer_functions["closed"].to_control()


def test_a_multirate_configuration_answers_by_the_transition_matrix():
    a = da.analyse(da.load(EXAMPLES / "case3_50_70" / "system.toml"))
    assert isinstance(a, Analysis) and isinstance(a.model, TransitionModel)
    with pytest.raises(InputError, match="several frame times or data skew: no single-rate translation"):
        a.transfer_functions  # noqa: B018
    assert np.all(np.isfinite(a.response([1.0, 2.0]).magnitude_db))


def test_load_text_names_its_errors():
    with pytest.raises(InputError, match=r"mine.toml:1:9: not valid TOML"):
        da.load_text("title = ", name="mine.toml")
    with pytest.raises(InputError, match="gain.f"):
        da.load_text(EXAMPLE, name="mine.toml")      # the program is neither given nor on disk


@pytest.mark.parametrize("T", [sp.Symbol("T"), sp.Symbol("T", positive=True), sp.Symbol("h", real=True)])
def test_zoh_takes_the_users_own_frame_time(T):
    s, a = sp.Symbol("s"), sp.Symbol("a", positive=True)
    G = a / (s * (s + a))
    ours = da.zoh(G, T)
    assert T in ours.free_symbols and _T not in ours.free_symbols or T == _T
    reference = zoh_residues(G.subs(s, _s)).subs(_T, T)
    at = {T: sp.Rational(1, 10), a: 2, _z: sp.Rational(3, 2)}
    assert abs(complex(ours.subs(at)) - complex(reference.subs(at))) < 1e-14


def test_zoh_with_a_number_is_the_symbolic_result_at_that_number():
    s = sp.Symbol("s")
    G = 3 / (s + 2)
    numeric = complex(da.zoh(G, 0.1).subs(_z, 2))
    symbolic = complex(zoh_residues(3 / (_s + 2)).subs({_T: sp.Rational(1, 10), _z: 2}))
    assert abs(numeric - symbolic) < 1e-14


@pytest.mark.parametrize("T, error, message", [
    (0, ValueError, "must be positive, got 0"),
    (sp.Symbol("T", negative=True), ValueError, "declared not positive"),
    (2 * sp.Symbol("x"), TypeError, "a number > 0 or a sympy Symbol"),
])
def test_zoh_refuses_a_frame_time_it_cannot_take(T, error, message):
    with pytest.raises(error, match=message):
        da.zoh(1 / sp.Symbol("s"), T)


def test_the_laplace_variable_must_be_findable():
    x = sp.Symbol("x")
    with pytest.raises(ValueError, match=r"name the Laplace variable"):
        da.zoh(1 / (x + 1), 0.1)
    assert sp.simplify(da.zoh(1 / (x + 1), sp.Symbol("T"), s=x) - da.zoh(1 / (sp.Symbol("s") + 1), sp.Symbol("T"))) == 0


@pytest.mark.parametrize("delta", [sp.Rational(1, 2), sp.Rational(3, 2), sp.Symbol("Delta")])
def test_advanced_z_takes_the_users_symbols(delta):
    s, T, a = sp.Symbol("s"), sp.Symbol("T"), sp.Symbol("a", positive=True)
    G = a / (s + a)
    ours = da.advanced_z(G, T, delta)
    reference = core_advanced_z(a / (_s + a), delta if delta.is_number else _Delta)
    at = {a: 2, _z: sp.Rational(5, 4)}
    for d in (sp.Rational(1, 4), sp.Rational(1, 2)):
        x = ours.subs({T: sp.Rational(1, 10), sp.Symbol("Delta"): d, **at})
        y = reference.subs({_T: sp.Rational(1, 10), _Delta: d, **at})
        assert abs(complex(x) - complex(y)) < 1e-14
    assert _T not in ours.free_symbols


def test_advanced_z_at_no_advance_is_the_zoh():
    s, T = sp.Symbol("s"), sp.Symbol("T")
    G = 1 / (s * (s + 1))
    assert sp.simplify(da.advanced_z(G, T, 0) - da.zoh(G, T)) == 0
    with pytest.raises(ValueError, match=">= 0"):
        da.advanced_z(G, T, -1)


def test_a_state_space_with_feedthrough_is_its_transfer_function():
    """(A, B, C, D) -> C (sI - A)^{-1} B + D: a lightly damped mode plus a direct feedthrough, against
    scipy's ZOH of the same state space (an independent route) at z on a circle."""
    import scipy.signal
    A, B, C, D = [[0, 1], [-4, -0.4]], [[0], [1]], [[2, 0.5]], [[0.25]]
    T = 0.1
    Gz = da.zoh((A, B, C, D), sp.Rational(1, 10))
    Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete(tuple(np.array(q, dtype=float) for q in (A, B, C, D)), T, "zoh")
    b, a = scipy.signal.ss2tf(Ad, Bd, Cd, Dd)
    points = 1.3 * np.exp(1j * np.linspace(0.2, 3.0, 9))
    ours = np.array([complex(Gz.subs(_z, complex(q)).evalf(20)) for q in points])
    theirs = np.polyval(b[0], points) / np.polyval(a, points)
    assert np.max(np.abs(ours - theirs) / np.abs(theirs)) < 1e-12    # measured 2.4e-15
    # the feedthrough is the transform's value at z -> infinity (the hold passes D at once)
    assert abs(complex(sp.limit(Gz, _z, sp.oo)) - 0.25) < 1e-12


@pytest.mark.parametrize("ss, message", [
    (([[0, 1], [-1, 0]], [[0, 1], [1, 0]], [[1, 0]], [[0, 0]]), "2 inputs and 1 outputs"),
    (([[0, 1], [-1, 0]], [[1]], [[1, 0]], [[0]]), "shapes do not agree"),
    (([[1]], [[1]], [[1]]), r"\(A, B, C, D\): got 3"),
])
def test_a_state_space_the_transforms_cannot_take_is_refused(ss, message):
    with pytest.raises(ValueError, match=message):
        da.zoh(ss, 0.1)
