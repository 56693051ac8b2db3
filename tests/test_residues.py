"""derivations.transforms.residues: the one validation, pole finder and residue sum."""
import pytest
import sympy as sp

from derivations.core.symbols import T, a, s, z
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
