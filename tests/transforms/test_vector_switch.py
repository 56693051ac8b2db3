"""derivations.transforms.vector_switch: W_n, W_{n*}, the lifted matrices (Table 15) by two
routes, and the buffer registers from the timing."""
import random

import numpy as np
import pytest
import sympy as sp

from derivations.transforms.vector_switch import (
    advance_vector, delay_vector, hold_sample_matrix, hold_sample_shifted, lifted_polyphase,
    lifted_residues, switched)

zn, p = sp.symbols("z_n p")
a0, a1, c, T, b1, b2, Zd = sp.symbols("a_0 a_1 c T b_1 b_2 Z_d")

# The seed's five elements (Case 4, items (3)-(6)) as functions of z_n, and their phase counts.
SEED_ELEMENTS = {
    "control": ((a0 * zn - a1) / zn, 3),
    "engine": ((1 - c) * zn / (zn - c), 2),
    "aero": (-Zd * zn * (zn - 1) / ((zn - b1) * (zn - b2)), 2),
    "adams": (T / 4 * (3 * zn - 1) / (zn - 1), 2),
    "trapezoidal": (T / 4 * (zn + 1) / (zn - 1), 2),
}


def _same(A, B):
    return A.shape == B.shape and all(sp.cancel(x - y) == 0 for x, y in zip(A, B))


def test_switch_vectors_general_n():
    assert delay_vector(3, zn) == sp.Matrix([[1, 1 / zn, zn**-2]])
    assert advance_vector(3, zn) == sp.Matrix([1, zn, zn**2])
    assert advance_vector(2, zn) * delay_vector(2, zn) == sp.Matrix([[1, 1 / zn], [zn, 1]])  # Case 4 (4)
    assert switched(1 / zn, 4, zn)[3, 0] == zn**2
    with pytest.raises(ValueError, match="positive integer"):
        delay_vector(0, zn)


@pytest.mark.parametrize("name", sorted(SEED_ELEMENTS))
def test_residues_and_polyphase_agree_on_the_seed_elements(name):
    G, n = SEED_ELEMENTS[name]
    assert _same(lifted_residues(G, n, zn, p), lifted_polyphase(G, n, zn, p))


def _random_G(rng):
    """A random proper G(z_n) with a repeated pole, rational coefficients."""
    poles = [sp.Rational(rng.randint(-9, 9), 10) for _ in range(rng.randint(1, 2))]
    mult = [rng.randint(1, 3) for _ in poles]
    den = sp.Mul(*[(zn - q) ** m for q, m in zip(poles, mult)])
    if len(set(poles)) == 1 and sum(mult) == 1:
        den *= zn - sp.Rational(1, 3)
    deg = sp.degree(den, zn)
    num = sum(sp.Rational(rng.randint(-5, 5), 3) * zn**j for j in range(deg + 1)) + 1
    return num / den


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("n", [2, 3, 4])
def test_residues_and_polyphase_agree_on_random_repeated_poles(seed, n):
    G = _random_G(random.Random(seed * 10 + n))
    assert _same(lifted_residues(G, n, zn, p), lifted_polyphase(G, n, zn, p))


def test_symbolic_repeated_pole():
    G = (zn + 2) / (zn - c) ** 3
    assert _same(lifted_residues(G, 3, zn, p), lifted_polyphase(G, 3, zn, p))


def _impulse(G, count):
    """g_0 .. g_{count-1} of G(z_n) by the difference equation (long division), floats."""
    num, den = sp.fraction(sp.cancel(G))
    b = [float(x) for x in sp.Poly(num, zn).all_coeffs()]
    a = [float(x) for x in sp.Poly(den, zn).all_coeffs()]
    b = [0.0] * (len(a) - len(b)) + b
    g = []
    for l in range(count):
        acc = b[l] if l < len(b) else 0.0
        acc -= sum(a[j] * g[l - j] for j in range(1, min(l, len(a) - 1) + 1))
        g.append(acc / a[0])
    return np.array(g)


def test_truncated_numeric_polyphase_sum():
    # entry (i, k) = sum_m g_{mn+i-k} p^{-m}, truncated, at |p| = 3: a third route
    G = (zn**2 - sp.Rational(1, 2)) / ((zn - sp.Rational(4, 5)) ** 2 * (zn + sp.Rational(1, 2)))
    n, point = 3, 3.0 + 0.5j
    g = _impulse(G, 400)
    L = lifted_residues(G, n, zn, p)
    for i in range(n):
        for k in range(n):
            total = sum(g[m * n + i - k] * point ** -m for m in range(120) if m * n + i - k >= 0)
            assert abs(complex(L[i, k].subs(p, point)) - total) < 1e-12


def test_improper_G_is_refused():
    with pytest.raises(ValueError, match="proper rational function"):
        lifted_residues(zn**2 / (zn - 1), 2, zn, p)


def test_engine_by_hand():
    # (1 - c)/(p - c^2) [[p, c], [c p, p]], worked by hand from g_l = (1 - c) c^l
    want = (1 - c) / (p - c**2) * sp.Matrix([[p, c], [c * p, p]])
    assert _same(lifted_residues(*SEED_ELEMENTS["engine"][:1], 2, zn, p), want)


@pytest.mark.parametrize("nw,nr", [(2, 3), (3, 2), (3, 4), (5, 2), (1, 3), (4, 4)])
@pytest.mark.parametrize("convention", ["write-first", "read-first"])
def test_buffer_register_two_routes(nw, nr, convention):
    assert hold_sample_matrix(nw, nr, p, convention) == hold_sample_shifted(nw, nr, p, convention)


def test_buffer_registers_of_case4():
    # T/2 hold read at 0, T/3, 2T/3: the values written at 0, 0, T/2
    assert hold_sample_matrix(2, 3, p) == sp.Matrix([[1, 0], [1, 0], [0, 1]])
    # T/3 hold read at 0, T/2: the values written at 0, T/3 (the seed's (2) prints this)
    assert hold_sample_matrix(3, 2, p) == sp.Matrix([[1, 0, 0], [0, 1, 0]])
    # reads before writes at t = 0: the value of the previous period's last write
    assert hold_sample_matrix(3, 2, p, "read-first") == sp.Matrix([[0, 0, 1 / p], [0, 1, 0]])
    with pytest.raises(ValueError, match="convention must be one of"):
        hold_sample_matrix(2, 3, p, "simultaneous")


def test_lifting_a_single_rate_series_is_the_product_of_the_lifts():
    # lifting is a homomorphism for a same-rate chain (used for the 8400 in Case 4)
    G, H = (zn + 1) / (zn - c), sp.Rational(1, 2) * zn / (zn - sp.Rational(1, 3)) ** 2
    for n in (2, 3):
        assert _same(lifted_residues(G * H, n, zn, p),
                     lifted_residues(G, n, zn, p) * lifted_residues(H, n, zn, p))
