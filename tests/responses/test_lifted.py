"""The mixed-domain response of a lifted loop (derivations.responses.lifted), against single-rate Eq. 17."""
import numpy as np
import pytest
import sympy as sp

from derivations.core.numeric import factored
from derivations.core.symbols import p
from derivations.responses.hybrid import HybridModel, UnstableLoopError
from derivations.responses.lifted import lifted_model
from derivations.transforms.vector_switch import lifted_residues

zn = sp.Symbol("z_n")
# a discrete loop at one rate, u^T/d_c^T: lightly damped, with a frame delay
H = sp.Rational(3, 10) * (zn + sp.Rational(1, 2)) / (zn * (zn**2 - sp.Rational(8, 5) * zn + sp.Rational(4, 5)))
B = np.array([0.05, 0.4, 2.0, 9.0])


def _single_rate(frame: float) -> HybridModel:
    """Eq. 17 for H held by a zero-order hold at ``frame``: the route the lifted model must reproduce."""
    Hf = factored(H.subs(zn, sp.Symbol("z")), sp.Symbol("z"))
    return HybridModel(frame, Hf, None, "D", "DC", "zoh", Hf.poles, "single rate")


def _lifted(n: int, T: float):
    """H at T/n lifted to the period T: A^T = I, B^T = [W_n* H W_n]^T (the residue route)."""
    BT = lifted_residues(H, n, zn, p)
    poles = np.roots([1, -1.6, 0.8]) ** n  # each pole q of H is q^n in p
    return lifted_model(sp.eye(n), BT, p, T, np.append(poles, 0.0))


def test_one_phase_is_eq17():
    T = 0.1
    ours, theirs = _lifted(1, T).response(B, 3), _single_rate(T).response(B, 3)
    np.testing.assert_allclose(ours.coefficients, theirs.coefficients, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("n", [2, 3])
def test_a_single_rate_loop_lifted_has_only_its_own_aliases(n):
    # H at T/n seen once per T: the aliases b + 2 pi i/T with n | i are the single-rate ones
    # (b + 2 pi k/(T/n)); the others vanish, since nothing in the loop runs at T
    T = 0.3
    lifted, single = _lifted(n, T).response(B, 2 * n), _single_rate(T / n).response(B, 2)
    for i in range(-2 * n, 2 * n + 1):
        if i % n == 0:
            np.testing.assert_allclose(lifted.alias(i), single.alias(i // n), rtol=1e-11)
        else:
            assert np.max(np.abs(lifted.alias(i))) < 1e-12 * np.max(np.abs(lifted.fundamental))


def test_held_steady_state_is_the_sampled_sinusoid():
    # d_c = sin(bt) sampled at T/2, d = its image through H held at T/2: Im(H(e^{jbh}) e^{jbkh}) on [kh, (k+1)h)
    T, b = 0.3, 1.7
    h = T / 2
    t = np.linspace(0.0, 3.0, 301)
    k = np.floor(np.round(t / h, 9))
    Hb = complex(H.subs(zn, sp.exp(sp.I * b * h)).evalf(30))
    np.testing.assert_allclose(_lifted(2, T).sinusoid(b, t), np.imag(Hb * np.exp(1j * b * k * h)), atol=1e-13)


def test_refusals():
    with pytest.raises(UnstableLoopError, match="unstable"):
        lifted_model(sp.eye(1), sp.Matrix([[1 / p]]), p, 0.1, [1.5]).response([1.0])
    with pytest.raises(ValueError, match="aliases must be >= 0"):
        _lifted(1, 0.1).response([1.0], -1)
    with pytest.raises(ValueError, match="A\\^T must be square"):
        lifted_model(sp.ones(1, 2), sp.ones(1, 1), p, 0.1, [])
