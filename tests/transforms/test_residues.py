"""derivations.transforms.residues: the one validation, pole finder and residue sum."""
import pytest
import sympy as sp

from derivations.core.symbols import T, s, z

from derivations.seed.symbols import a
from derivations.transforms.residues import expansion, poles, rational_parts, step_expansion


def test_poles_with_multiplicities_symbolic_and_complex():
    assert poles(s**2 * (s + a) ** 3, s) == {0: 2, -a: 3}
    assert poles(s**2 + 1, s) == {sp.I: 1, -sp.I: 1}


def test_residue_sum_is_sympys_residue():
    # F = (s + 3)/(s^2 (s + 1)^2 (s + 2)), kernel e^{sT}: the engine's derivative formula
    # against sympy's own series residue, pole by pole
    F = (s + 3) / (s**2 * (s + 1) ** 2 * (s + 2))
    num, den = sp.fraction(F)
    E = expansion(num, den, s)
    K = sp.exp(s * T) * z / (z - sp.exp(s * T))
    for p in E.poles:
        ours = E.residue(p, E.kernel_at(p, K))
        assert sp.simplify(ours - sp.residue(F * K, s, p)) == 0


def test_taylor_first_coefficient_is_the_simple_residue():
    E = step_expansion(a / (s + a), s)   # F = a/(s (s + a))
    assert E.taylor(0) == [1] and E.taylor(-a) == [-1]


def test_one_validation():
    with pytest.raises(ValueError, match=r"G\(s\) = .* is not proper"):
        rational_parts(s**2 / (s + 1), s)
    with pytest.raises(ValueError, match="must be a rational function of s"):
        rational_parts(sp.exp(-s) / (s + 1), s)
    with pytest.raises(ValueError, match="closed form"):
        poles(s**5 - s + 1, s)
    num, den = rational_parts(2 * (s + 1) / ((s + 1) * (s + 3)), s)
    assert (num, den) == (2, s + 3)


def test_conjugate_pairs_and_real_exponentials():
    from derivations.transforms.residues import conjugate_pairs, real_coefficients, real_exponentials
    p = -sp.Rational(1, 5) + 3 * sp.sqrt(11) * sp.I / 5
    singles, pairs = conjugate_pairs({0: 1, sp.conjugate(p): 1, p: 1, -a: 2})
    assert singles == [0, -a] and pairs == [(p, sp.conjugate(p))]
    assert conjugate_pairs({p: 1})[1] == []              # no partner: left single
    e = real_exponentials(sp.exp(p * T))
    assert e == sp.exp(-T / 5) * (sp.cos(3 * sp.sqrt(11) * T / 5) + sp.I * sp.sin(3 * sp.sqrt(11) * T / 5))
    # the old failure: exp(3 sqrt(11) i T/5) != exp(sqrt(11) i T)^(3/5) once sqrt(11) T > pi
    bad = sp.exp(sp.sqrt(11) * sp.I * T) ** sp.Rational(3, 5)
    assert abs(complex((e * sp.exp(T / 5) - bad).subs(T, 2))) > 0.1
    x = sp.Symbol("x", real=True)
    assert real_coefficients(x / (3 + sp.I) + x / (3 - sp.I), [x]) == 3 * x / 5
    with pytest.raises(ValueError, match="imaginary coefficient"):
        real_coefficients(sp.I * x, [x])
