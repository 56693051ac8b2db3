"""derivations.core.notation: the degenerate forms (issue 8, items 3 and 8)."""
import numpy as np
import pytest

from derivations.core.notation import seed_form


def test_identically_zero_function_is_the_zero_form():
    form = seed_form(np.array([0.0, 0.0]), np.array([1.0, -0.5]))
    assert form.is_zero and form.gain == 0.0
    assert form.math().tex == "0"


@pytest.mark.parametrize("p", [0.5, 0.9048374180359595, -0.3])
def test_double_real_root_prints_as_a_square_not_a_pair(p):
    form = seed_form(np.array([1.0]), np.poly([p, p]))
    assert form.pole_pairs == () and len(form.poles) == 2
    assert form.math().tex.endswith(r"\right)^{2}}")


def test_true_complex_pair_stays_a_pair():
    r = 0.95 * np.exp(0.02j)         # Im/|r| = 0.02: far from a split double root
    form = seed_form(np.array([1.0]), np.real(np.poly([r, np.conj(r)])))
    assert len(form.pole_pairs) == 1 and form.poles == ()
    assert r"\right]_z" in form.math().tex
