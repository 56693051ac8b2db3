"""derivations.core.notation: the report's [a; b]_z shorthand and factored forms."""
import numpy as np
import pytest

from derivations.core.notation import pair_of_root, seed_form


def test_pair_reproduces_the_quadratic():
    root = 0.9924 + 0.0160j
    a, b = pair_of_root(root)
    # [a; b]_z = z^2 + 2ab z + b^2 must have the roots r, r*
    assert np.allclose(np.roots([1, 2 * a * b, b**2]), [root, root.conjugate()]) or \
        np.allclose(np.roots([1, 2 * a * b, b**2]), [root.conjugate(), root])


def test_seed_form_splits_origin_real_and_pairs():
    # 3 (z - 0.5) z^2 / ((z + 0.25)(z^2 - z + 0.5) z)
    num = 3 * np.poly([0.5, 0, 0])
    den = np.polymul(np.poly([-0.25, 0]), [1, -1, 0.5])
    f = seed_form(num, den)
    assert f.gain == pytest.approx(3)
    assert (f.zeros_at_origin, f.poles_at_origin) == (1, 0)
    assert f.zeros == pytest.approx((0.5,)) and f.poles == pytest.approx((-0.25,))
    (a, b), = f.pole_pairs
    assert (2 * a * b, b**2) == pytest.approx((-1, 0.5))
    tex = f.math().tex
    assert r"\left(z - 0.50000\right)" in tex and r"\left(z + 0.25000\right)" in tex and "]_z" in tex
