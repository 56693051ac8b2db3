"""derivations.transforms.advanced_z: Eq. 9 by residues, its one formula on 0 <= Δ < 2, and simulation."""
import signal
from contextlib import contextmanager
from functools import lru_cache

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st

from derivations.core.agreement import normwise

from derivations.transforms.advanced_z import (advanced_z, inverse_laplace, literal_advanced_z, numeric_impulse,
                                    step_transform, t, z_sum, z_values)
from derivations.responses.integration import from_recursion, integration_recursion, n, recursion, y
from derivations.seed.integration_ledgers import eq9_printed, eq10_printed
from derivations.core.symbols import Delta, T, s, z
from derivations.seed.symbols import a
from derivations.core.numeric import evaluate, impulse_coefficients
from derivations.transforms.zoh import zoh_residues

POINTS = [1.5, 1.5j, -1.2 + 0.9j, 2.0 - 0.5j]
T_VALUE = 0.05


def same(e1, e2) -> bool:
    return sp.simplify(sp.cancel(sp.together(e1 - e2))) == 0


def test_eq9_symbolic_in_T_and_Delta():
    G = advanced_z(1 / s, Delta)
    assert same(G, eq9_printed())
    assert G.free_symbols == {T, Delta, z}


@pytest.mark.parametrize("d", ["0", "1/4", "1/2", "3/4", "1", "5/4", "3/2", "7/4"])
def test_eq9_is_one_formula_on_0_to_2(d):
    d = sp.Rational(d)
    # numeric Δ: whole frames by the one-sided shift (frames = floor Δ), the rest in the residues
    assert same(advanced_z(1 / s, d), eq9_printed(d))
    assert same(advanced_z(1 / s, d, frames=0), eq9_printed(d))


def test_frames_do_not_change_the_transform():
    for G in (1 / s, a / (s + a), 1 / s**2):
        assert same(advanced_z(G, Delta, 0), advanced_z(G, Delta, 1))
        assert same(advanced_z(G, Delta + 1, 2), advanced_z(G, Delta + 1, 0))


def test_literal_transform_equals_eq9_only_up_to_one_frame():
    assert same(literal_advanced_z(1 / s, sp.Rational(1, 2)), eq9_printed(sp.Rational(1, 2)))
    assert same(literal_advanced_z(1 / s, 1), eq9_printed(1))
    d = sp.Rational(3, 2)
    # Δ = 1.5: the literal samples need x_{n+1}; Eq. 9 (second-order Adams) does not
    assert same(literal_advanced_z(1 / s, d) - eq9_printed(d), (d - 1) * T * (z - 1))
    assert sp.degree(sp.fraction(sp.cancel(literal_advanced_z(1 / s, d)))[0], z) == 2


def test_delta_zero_is_the_zoh_transform():
    for G in (a / (s + a), 1 / (s * (s + a)), (s + 2) / (s + 3)):
        assert same(advanced_z(G, 0), zoh_residues(G))


def test_modified_z_transform_of_first_order_lag():
    # classical modified z-transform (m = Δ) of the held lag a/(s + a)
    expected = 1 - sp.exp(-a * Delta * T) * (z - 1) / (z - sp.exp(-a * T))
    assert same(advanced_z(a / (s + a), Delta), expected)


def test_inverse_laplace_by_residues():
    assert sp.simplify(inverse_laplace(1 / (s * (s + a))) - (1 - sp.exp(-a * t)) / a) == 0
    assert inverse_laplace(1 / s**3) == t**2 / 2


CASES = [(1 / s, {}), (1 / (s + a), {a: 1}), (1 / s**2, {}), ((s + 2) / (s + 3), {}),
         (1 / (s**2 + sp.Rational(3, 5) * s + 1), {})]


@lru_cache(maxsize=None)
def _advanced(G):
    return advanced_z(G, Delta)


@pytest.mark.parametrize("G,values", CASES, ids=["1/s", "1/(s+1)", "1/s^2", "(s+2)/(s+3)", "2nd order"])
@pytest.mark.parametrize("d", [0.0, 0.3, 1.0, 1.5])
def test_simulation_agrees_with_residues(G, values, d):
    Gz = _advanced(G)
    subs = {**values, T: T_VALUE, Delta: d}
    first, h = numeric_impulse(G, T_VALUE, d, 400, values)
    direct = z_sum(h, first, POINTS)
    reference = z_values(Gz, subs, POINTS)
    assert np.max(np.abs(direct - reference) / np.abs(reference)) < 1e-9
    # and the impulse-response sequences themselves, through G(z)'s difference equation
    assert np.max(np.abs(impulse_coefficients(Gz.subs(subs), 60) - h[:60])) < 1e-9 * max(1.0, np.max(np.abs(h[:60])))


def test_simulation_of_literal_samples():
    first, h = numeric_impulse(1 / s, T_VALUE, 1.5, 400, literal=True)
    assert first == -1 and h[0] == pytest.approx(0.5 * T_VALUE)
    ref = z_values(literal_advanced_z(1 / s, Delta, 1), {T: T_VALUE, Delta: 1.5}, POINTS)
    assert np.max(np.abs(z_sum(h, first, POINTS) - ref) / np.abs(ref)) < 1e-9


def test_cross_check_can_fail():
    # a slightly wrong advance ratio must be caught by the direct sum
    first, h = numeric_impulse(1 / s, T_VALUE, 0.5, 400)
    wrong = z_values(eq9_printed(), {T: T_VALUE, Delta: 0.51}, POINTS)
    assert np.max(np.abs(z_sum(h, first, POINTS) - wrong) / np.abs(wrong)) > 1e-4


def test_step_transform_is_the_advanced_step_sum():
    S = step_transform(1 / s, Delta, 0)  # f(t) = t
    direct = sum((k + 0.3) * T_VALUE * 1.5 ** (-k) for k in range(400))
    assert complex(S.subs({T: T_VALUE, Delta: 0.3, z: 1.5})) == pytest.approx(direct, rel=1e-12)


def test_eq10_recursion_read_from_coefficients():
    rec = recursion(eq9_printed())
    assert rec.a == (-1, 1)
    assert sp.expand(rec.equation().rhs - eq10_printed().rhs) == 0
    assert rec.equation().lhs == y[n + 1]
    assert same(from_recursion(rec), eq9_printed())
    # y_{n+1} = y_n + T[Δ x_{n+1} + (1 - Δ) x_n]: coefficients by index
    assert sp.expand(rec.b[1] - T * Delta) == 0 and sp.expand(rec.b[0] - T * (1 - Delta)) == 0


def test_recursion_impulse_equals_simulation():
    rec = integration_recursion(1.5)
    x_in = np.zeros(30)
    x_in[0] = 1.0
    out, prev_x, acc = [], 0.0, 0.0
    b1, b0 = (float(c.subs(T, T_VALUE)) for c in (rec.b[1], rec.b[0]))
    for xn in x_in:  # y_{n+1} = y_n + b1 x_{n+1} + b0 x_n, run forward
        acc = acc + b1 * xn + b0 * prev_x
        out.append(acc)
        prev_x = xn
    _, h = numeric_impulse(1 / s, T_VALUE, 1.5, 30)
    assert np.allclose(out, h, atol=1e-14)


def test_errors_name_the_operation_and_reason():
    with pytest.raises(ValueError, match="not proper"):
        advanced_z(s**2 / (s + 1), Delta)
    with pytest.raises(ValueError, match="need Δ >= frames"):
        advanced_z(1 / s, sp.Rational(1, 2), frames=1)
    with pytest.raises(ValueError, match="need Δ >= frames"):
        advanced_z(1 / s, -1)
    with pytest.raises(ValueError, match="recursion: .* improper"):
        recursion(literal_advanced_z(1 / s, sp.Rational(3, 2)))
    with pytest.raises(ValueError, match="not proper"):
        impulse_coefficients(z**2 / (z - 1), 5)


@pytest.mark.parametrize("T_value", [0.05, 2.0, 6.0])
def test_complex_pair_valid_for_every_T(T_value):
    """A lightly damped pair (omega_d = 3 sqrt(11)/5 ~ 2 rad/s): G(z, Δ) kept in real
    exponentials, cos and sin, so it holds where omega_d T > pi as well (T = 2, 6 s)."""
    G = 1 / (s**2 + sp.Rational(2, 5) * s + 4)
    Gz = _advanced(G)
    assert all(sp.im(e.args[0]) == 0 for e in Gz.atoms(sp.exp))
    for d in (0.0, 0.3, 1.5):
        first, h = numeric_impulse(G, T_value, d, 400)
        reference = z_values(Gz, {T: T_value, Delta: d}, POINTS)
        assert np.max(np.abs(z_sum(h, first, POINTS) - reference) / np.abs(reference)) < 1e-9
    f = inverse_laplace(G / s)
    assert not f.has(sp.I)
    assert float(f.subs(t, 2 * np.pi)) == pytest.approx(
        numeric_impulse(G, 2 * np.pi, 1.0, 1)[1][0], rel=1e-12)


# --------------------------------------------------------------------------- issue 19 item 4
# advanced_z must answer any numeric Δ in [0, 1) at once; checked against the modified
# z-transform table (m = Δ), term by term over the partial fractions of F(s) = G(s)/s.

@contextmanager
def _time_bound(seconds: float):
    """Raise TimeoutError if the block runs longer than ``seconds`` (a hang fails, not stalls)."""
    def fire(signum, frame):
        raise TimeoutError(f"advanced_z took over {seconds} s")
    previous = signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _table_term(term, m, Tv, x):
    """Z_m of one partial fraction of F(s), from the table (Jury): sum_n f((n + m)T) x^-(n+1)."""
    num, den = sp.fraction(sp.together(term))
    den_poly = sp.Poly(den, s)
    c = complex(sp.Poly(num, s).eval(0)) if sp.Poly(num, s).degree() == 0 else None
    roots = sp.roots(den_poly)
    lead = complex(den_poly.LC())
    if len(roots) == 1:                                   # c/(s - p)^k
        (p, k), = roots.items()
        w = np.exp(complex(p) * Tv)
        e = np.exp(complex(p) * m * Tv)
        c = c / lead
        if k == 1:
            return c * e / (x - w)
        if k == 2:
            return c * Tv * e * (m * (x - w) + w) / (x - w) ** 2
        raise AssertionError(f"multiplicity {k} not in the table used here")
    # (A s + B)/((s + a)^2 + b^2): f = e^{-at}(A cos bt + ((B - A a)/b) sin bt)
    A, B = (complex(q) / lead for q in sp.Poly(num, s).all_coeffs()) if sp.Poly(num, s).degree() == 1 \
        else (0.0, c / lead)
    p = complex(next(r for r in roots if sp.im(r) > 0))
    a, b = -p.real, p.imag
    w, e = np.exp(-a * Tv), np.exp(-a * m * Tv)
    D = x ** 2 - 2 * x * w * np.cos(b * Tv) + w ** 2
    cos_part = e * (x * np.cos(m * b * Tv) - w * np.cos((1 - m) * b * Tv)) / D
    sin_part = e * (x * np.sin(m * b * Tv) + w * np.sin((1 - m) * b * Tv)) / D
    return A * cos_part + (B - A * a) / b * sin_part


def _table(G, m, Tv, x):
    """G(z, Δ) = (z - 1) Z_m{G(s)/s} from the table, at the points x."""
    return (x - 1) * sum(_table_term(q, m, Tv, x) for q in sp.Add.make_args(sp.apart(sp.together(G / s), s)))


_rate = st.integers(2, 20).map(lambda k: sp.Rational(k, 4))
_plants = st.one_of(
    st.tuples(_rate, _rate, st.sampled_from([0, 1])).filter(lambda q: q[0] != q[1]).map(
        lambda q: ("distinct", (s if q[2] else 1) / ((s + q[0]) * (s + q[1])))),
    st.tuples(_rate, st.sampled_from([0, 1])).map(lambda q: ("repeated", (s + 3 * q[1]) / (s + q[0]) ** 2)),
    st.tuples(st.integers(1, 9), st.integers(1, 5)).map(
        lambda q: ("complex", q[1] ** 2 / (s ** 2 + 2 * sp.Rational(q[0], 10) * q[1] * s + q[1] ** 2))),
)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(plant=_plants, thousandths=st.integers(0, 999), Tv=st.sampled_from([0.05, 0.1, 0.25]))
def test_any_delta_of_three_decimals_answers_and_matches_the_table(plant, thousandths, Tv):
    kind, G = plant
    m = sp.Rational(thousandths, 1000)
    with _time_bound(10.0):
        Gz = advanced_z(G, m)
    ours = evaluate(Gz.subs(T, sp.Rational(str(Tv))), z, POINTS, dps=30)
    table = _table(G, thousandths / 1000, Tv, np.asarray(POINTS))
    # the table in double precision: its numerators cancel (sin(m b T) with m b T ~ 1e-4), ~1e-12
    assert normwise(ours, table) < 1e-10, (kind, G, m)


@pytest.mark.parametrize("G, d", [(s / ((s + 1) * (s + 4)), "0.97"), (s / ((s + 1) * (s + 4)), "0.99"),
                                  (s / ((s + 1) * (s + 4)), "0.999"), (1 / ((s + 1) * (s + 2)), "0.123"),
                                  (25 / (s**2 + 3 * s + 25), "0.012")])
def test_the_deltas_that_hung_answer(G, d):
    # issue 19: the first four never returned (sympy's factoring of e^{T/1000} raised to hundreds);
    # the last took over 60 s in one CI run, by sympy's factor drawing its evaluation points at
    # random (0.07 s to 280 s by the draw), so the tidy no longer factors
    with _time_bound(10.0):
        Gz = advanced_z(G, sp.Rational(d))
    ours = evaluate(Gz.subs(T, sp.Rational(1, 10)), z, POINTS, dps=30)
    assert normwise(ours, _table(G, float(d), 0.1, np.asarray(POINTS))) < 1e-10
    assert sp.degree(sp.fraction(sp.together(Gz))[1], z) >= 2
