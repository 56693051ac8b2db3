"""derivations.core.numeric: the one symbolic-to-numeric boundary."""
import numpy as np
import pytest
import sympy as sp

from derivations.core.symbols import T, s, z

from derivations.seed.symbols import a
from derivations.core.numeric import (coefficients, coefficients_at, evaluate, impulse_coefficients,
                                            product_values, require_numeric, tf_eval)


def test_one_refusal_names_the_symbols():
    for call in (lambda: coefficients(a / (z - T)), lambda: evaluate(a * z, z, [1.0]),
                 lambda: impulse_coefficients(1 / (z - a), 3), lambda: coefficients_at(a * s + 1, s)):
        with pytest.raises(ValueError, match="not numeric: free symbols .*a.* left besides"):
            call()
    assert require_numeric(2 * z) == 2 * z


def test_coefficients_monic_padded_and_complex_looking():
    num, den = coefficients(3 / (2 * z**2 + 1), monic=True, pad=True)
    np.testing.assert_array_equal(num, [0, 0, 1.5])
    np.testing.assert_array_equal(den, [1, 0, 0.5])
    # a conjugate pair written with e^{pT}: complex-looking coefficients whose values are real
    w = sp.exp((-1 + 2 * sp.I) / 10)
    num, den = coefficients(z / ((z - w) * (z - sp.conjugate(w))), monic=True)
    np.testing.assert_allclose(den, [1, -2 * np.exp(-0.1) * np.cos(0.2), np.exp(-0.2)], rtol=1e-15)
    with pytest.raises(ValueError, match="complex coefficients"):
        coefficients(1 / (z - sp.I))
    np.testing.assert_array_equal(coefficients_at(a * s**2 + 2, s, {a: sp.Rational(1, 4)}), [0.25, 0, 2])


def test_evaluate_any_shape_and_precision():
    H = (z + 0.5) / (z**2 - 0.25)
    pts = np.exp(1j * np.linspace(0.1, 3.0, 12)).reshape(3, 4)
    ref = (pts + 0.5) / (pts**2 - 0.25)
    for dps in (None, 30):
        out = evaluate(H, z, pts, dps=dps)
        assert out.shape == (3, 4)
        np.testing.assert_allclose(out, ref, rtol=1e-14)
    assert evaluate(sp.Integer(2), z, pts).shape == (3, 4)
    np.testing.assert_allclose(tf_eval([1, 0.5], [1, 0, -0.25], pts), ref, rtol=1e-14)
    np.testing.assert_allclose(product_values([([1, 0.5], [1, -0.5]), ([1], [1, 0.5])], pts.ravel()),
                               ref.ravel(), rtol=1e-14)


def test_impulse_of_complex_looking_coefficients():
    # H = z/((z - w)(z - w*)), w = r e^{j theta}: h_k = r^(k-1) sin(k theta)/sin(theta)
    r, th = np.exp(-0.1), 0.2
    w = sp.exp((-1 + 2 * sp.I) / 10)
    H = sp.expand(z * sp.I) / sp.expand(sp.I * (z - w) * (z - sp.conjugate(w)))
    h = impulse_coefficients(H, 10)
    k = np.arange(10)
    np.testing.assert_allclose(h, r ** (k - 1.0) * np.sin(k * th) / np.sin(th), rtol=1e-13, atol=1e-16)
    with pytest.raises(ValueError, match="impulse response is not real"):
        impulse_coefficients(1 / (z - sp.I), 4)


def test_fraction_at_values_without_a_gcd_there_and_the_exact_fallback():
    from derivations.core.numeric import fraction_at

    a, b = sp.symbols("a b", positive=True)
    H = 2 * (z - a) / ((z - b) * (z - sp.Rational(1, 2)))
    num, den = fraction_at(H, {a: sp.Rational(1, 5), b: sp.Rational(3, 10)})
    assert [float(q) for q in num] == [2.0, -0.4] and np.allclose([float(q) for q in den], [1, -0.8, 0.15])
    # a zero placed on a pole at these values: the exact cancel removes the common factor
    num, den = fraction_at(H, {a: sp.Rational(3, 10), b: sp.Rational(3, 10)})
    assert [float(q) for q in num] == [2.0] and [float(q) for q in den] == [1.0, -0.5]
    # vanishing at the values
    assert fraction_at(a * H, {a: 0, b: sp.Rational(3, 10)}) == ([], [1])


def test_a_large_side_is_summed_term_by_term_to_the_same_digits(monkeypatch):
    """Issue 22 item 0: beyond core.algebra.EXACT_LIMIT, sides_at expands a side over its atoms held
    as symbols (e^{x} and e^{-x} apart, square roots) and sums the monomials' values; it gives the
    coefficients that Poly(side, z) and subs give, to 30 digits."""
    import mpmath

    import derivations.core.numeric as numeric

    w, zeta, T = sp.symbols("omega zeta T", positive=True)
    d = sp.sqrt(zeta - 1) * sp.sqrt(zeta + 1)
    H = ((z - 1) * sp.exp(-zeta * w * T) * sp.cosh(d * w * T).rewrite(sp.exp) + sp.sqrt(2) * z ** 2 / w) \
        / (z ** 3 - sp.exp(-2 * zeta * w * T) * z + sp.exp(zeta * w * T) / 3)
    values = {w: 3, zeta: sp.Rational(3, 10), T: sp.Rational(1, 20)}
    with mpmath.workdps(30):
        small = numeric.sides_at(H, values)
        monkeypatch.setattr(numeric, "EXACT_LIMIT", 5)
        large = numeric.sides_at(H, values)
    for a, b in zip(small, large):
        assert len(a) == len(b) and len(a) > 1
        assert all(abs(p - q) <= mpmath.mpf("1e-28") * max(1, abs(p)) for p, q in zip(a, b))
