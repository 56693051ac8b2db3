"""(GM0)^T by three routes (derivations.transforms.zoh), checked against each other and against an
independent 30-digit reference.

Tolerances are derived, not picked.  The only free constant is C_SAFE = 10, applied to
first-order error estimates; over 240 generated plants of orders 1..20 the measured
errors reached 4.9 (appendix, order 3) and 1.0 (scipy) times the estimates, i.e. half
and a tenth of the tolerances:

* coefficients are compared normwise, relative, against a 30-digit reference of the
  same (float) input;
* appendix route: C_SAFE M eps for the denominator (np.poly of the Taylor Phi) and
  C_SAFE M eps * cancellation for the numerator (numerator_a10's a-posteriori size of
  the terms forming N_x over ||numz||);
* scipy route: C_SAFE M eps times the sensitivity of the characteristic polynomials
  that ss2tf subtracts to their matrix (charpoly_sensitivity), over ||numz|| and ||denz||;
* frequency responses from coefficients: the coefficient tolerances times the evaluation
  condition number kappa(z) of derivations.transforms.zoh.tf_condition, plus 2 M eps for Horner.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import mpmath as mp
import numpy as np

from derivations.core.agreement import MARGIN, TOLERANCES, evaluation_tolerance, normwise
import pytest
import scipy.linalg
import scipy.signal
import sympy as sp

from derivations.core.ledger import Ledger
from derivations.core.symbols import T, s, z
from derivations.seed.symbols import Z_dT, Z_w, a
from derivations.core.numeric import tf_eval
from derivations.transforms.zoh import (numerator_a10, state_form_a4, taylor_phi_gamma, tf_coeffs,
                                        tf_condition, tf_mismatch, zoh_appendix,
                                        zoh_partial_fractions, zoh_residues, zoh_scipy)

EPS = np.finfo(float).eps
C_SAFE = 10
#: max relative differences of the numeric routes to the residue result, by plant (for reporting)
MEASURED: dict = {}
DPS = 30


# ----------------------------------------------------------------------------- helpers

def unit_circle(n: int = 64, poles=()) -> np.ndarray:
    """n points on the upper unit circle at half-step angles (never z = 1 or -1), minus
    any within 1e-6 of a pole."""
    pts = np.exp(1j * np.pi * (np.arange(n) + 0.5) / n)
    keep = np.ones(n, bool)
    for p in poles:
        keep &= np.abs(pts - p) > 1e-6
    return pts[keep]


def rel(x, ref) -> float:
    x, ref = np.asarray(x, float), np.asarray(ref, float)
    return float(np.linalg.norm(x - ref) / np.linalg.norm(ref))


def _mpf(c):
    return mp.mpf(c.numerator) / c.denominator if isinstance(c, Fraction) else mp.mpf(c)


@dataclass
class Reference:
    num: list  # mp coefficients, highest power first, den monic
    den: list

    @property
    def numf(self):
        return np.array([float(q) for q in self.num])

    @property
    def denf(self):
        return np.array([float(q) for q in self.den])

    def mp_values(self, points) -> list:
        with mp.workdps(DPS):
            return [mp.polyval(self.num, mp.mpc(q)) / mp.polyval(self.den, mp.mpc(q))
                    for q in points]

    def __call__(self, points) -> np.ndarray:
        return np.array([complex(v) for v in self.mp_values(points)])


def mp_reference(num, den, T, dps: int = DPS) -> Reference:
    """(GM0)^T of num/den (floats or Fractions, exactly) in ``dps``-digit arithmetic.

    Built here, independently of derivations.transforms.zoh: the A-4 matrices in mpmath, Phi and
    Gamma as blocks of expm([[F, G], [0, 0]] T) (A-6, A-7; mpmath's own expm), then
    Delta(z_k) = det(z_k I - Phi) and N(z_k) = Delta(z_k)(A_M + [(z_k I - Phi)^{-1} Gamma]_1)
    at M + 1 points of the unit circle, coefficients by the inverse DFT.
    """
    with mp.workdps(dps):
        A = [_mpf(c) for c in num]
        B = [_mpf(c) for c in den]
        while B[0] == 0:
            B.pop(0)
        A = [mp.mpf(0)] * (len(B) - len(A)) + A
        A, B = [q / B[0] for q in A], [q / B[0] for q in B]
        M, Tm = len(B) - 1, _mpf(T)
        AM = A[0]
        aug = mp.zeros(M + 1, M + 1)
        for i in range(M):
            aug[i, 0] = -B[i + 1] * Tm
            if i + 1 < M:
                aug[i, i + 1] = Tm
            aug[i, M] = (A[i + 1] - B[i + 1] * AM) * Tm
        E = mp.expm(aug)
        Phi, Gam = E[:M, :M], E[:M, M]
        pts = [mp.expjpi(mp.mpf(2 * k + 1) / (M + 1)) for k in range(M + 1)]
        Nv, Dv = [], []
        for q in pts:
            Aq = q * mp.eye(M) - Phi
            d = mp.det(Aq)
            Dv.append(d)
            Nv.append(d * (AM + mp.lu_solve(Aq, Gam)[0]))

        def coeffs(vals):
            c = [sum(v * pts[k] ** (-j) for k, v in enumerate(vals)) / (M + 1)
                 for j in range(M + 1)]
            return [mp.re(q) for q in reversed(c)]

        n, d = coeffs(Nv), coeffs(Dv)
        return Reference([q / d[0] for q in n], [q / d[0] for q in d])


@dataclass
class Plant:
    num_q: list
    den_q: list
    T_q: Fraction
    G: sp.Expr
    stable: bool
    label: str

    @property
    def num(self):
        return np.array([float(c) for c in self.num_q])

    @property
    def den(self):
        return np.array([float(c) for c in self.den_q])

    @property
    def T(self):
        return float(self.T_q)

    @property
    def order(self):
        return len(self.den_q) - 1


def _polymul(p, q):
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        for j, y in enumerate(q):
            out[i + j] += x * y
    return out


def _factors(rng, n, R, stable):
    """Real and complex-pair factors with exact rational roots (to 0.01), |root| <= ~R."""
    def q(lo, hi):
        return Fraction(int(rng.integers(round(lo * 100), round(hi * 100) + 1)), 100)

    def sign():
        return -1 if stable or rng.random() < 0.6 else 1

    out = []
    while n > 0:
        if n >= 2 and rng.random() < 0.5:
            al, be = q(0.1, R) * sign(), q(0.2, R)
            out.append([Fraction(1), -2 * al, al * al + be * be])
            n -= 2
        else:
            p, m = q(0.1, R) * sign(), 2 if n >= 2 and rng.random() < 0.15 else 1
            out += [[Fraction(1), -p]] * m  # occasionally a repeated real pole
            n -= m
    return out


def random_plant(seed: int, order: int, stable: bool) -> Plant:
    """A seeded G(s) of the given order: real and complex poles (both half-planes unless
    ``stable``), 0..2 integrators (unstable plants), zeros in both half-planes,
    relative degree 0..3, |poles| up to 1, 3 or 10 rad/s, T = 0.01, 0.05 or 0.1 s."""
    rng = np.random.default_rng([seed, order, int(stable)])
    n_int = 0 if stable else int(rng.integers(0, min(2, order) + 1))
    R = float(rng.choice([1.0, 3.0, 10.0]))
    T_q = Fraction(int(rng.choice([1, 5, 10])), 100)
    r = int(rng.integers(0, min(3, order) + 1))
    den = [Fraction(1)]
    for f in _factors(rng, order - n_int, R, stable) + [[Fraction(1), Fraction(0)]] * n_int:
        den = _polymul(den, f)
    num = [Fraction(int(rng.integers(50, 501)), 100) * (1 if rng.random() < 0.5 else -1)]
    for f in _factors(rng, order - r, R, False):
        num = _polymul(num, f)
    rat = [sp.Rational(c.numerator, c.denominator) for c in num], \
        [sp.Rational(c.numerator, c.denominator) for c in den]
    G = sp.Poly(rat[0], s).as_expr() / sp.Poly(rat[1], s).as_expr()
    label = (f"M={order} {'stable' if stable else 'unstable'} int={n_int} r={r} R={R:g} "
             f"T={float(T_q):g}")
    return Plant(num, den, T_q, G, stable, label)


def appendix_tol(info, M):
    """(numerator, denominator) relative coefficient tolerance of zoh_appendix."""
    return C_SAFE * M * EPS * info["cancellation"], C_SAFE * M * EPS


def charpoly_sensitivity(X) -> float:
    """||X||_F (sum_k ||R_k||_F^2)^(1/2), R_k the Faddeev-LeVerrier matrices of X.

    adj(zI - X) = sum_k z^{M-1-k} R_k (R_0 = I, R_k = X R_{k-1} + c_k I), and
    d det(zI - X) = -tr(adj(zI - X) dX): a perturbation ||dX|| <= delta ||X|| moves the
    coefficient vector of det(zI - X) by at most delta times this number.
    """
    M = X.shape[0]
    c = np.poly(X)
    R, total = np.eye(M), float(M)
    for k in range(1, M):
        R = X @ R + c[k] * np.eye(M)
        total += np.linalg.norm(R) ** 2
    return float(np.linalg.norm(X) * np.sqrt(total))


def scipy_tol(num, den, T, numz, denz):
    """(numerator, denominator) relative coefficient tolerance of zoh_scipy.

    scipy forms Phi, Gamma of its controllable realization by expm (normwise accurate,
    no balancing), then ss2tf: Delta = det(zI - Phi), N = det(zI - Phi + Gamma C) - Delta.
    A normwise error M eps ||Phi|| in Phi moves Delta by M eps charpoly_sensitivity(Phi);
    N gets that from both determinants, relative to ||N||.
    """
    A, B, C, _ = scipy.signal.tf2ss(num, den)
    M = A.shape[0]
    aug = np.zeros((M + 1, M + 1))
    aug[:M, :M], aug[:M, M:] = A * T, B * T
    E = scipy.linalg.expm(aug)
    Phi, Gam = E[:M, :M], E[:M, M:]
    sD = charpoly_sensitivity(Phi)
    sN = sD + charpoly_sensitivity(Phi - Gam @ C)
    return (C_SAFE * M * EPS * max(1.0, sN / np.linalg.norm(numz)),
            C_SAFE * M * EPS * max(1.0, sD / np.linalg.norm(denz)))


def response_bound(numz, denz, points, tol_sum, M):
    """Allowed pointwise relative difference of two coefficient-form responses."""
    return tf_condition(numz, denz, points) * (tol_sum + 2 * M * EPS)


def check_against_reference(plant: Plant, ref: Reference | None = None):
    """Both numeric routes vs the 30-digit reference: coefficients and responses."""
    ref = mp_reference(plant.num, plant.den, plant.T) if ref is None else ref  # float input
    M, pts = plant.order, unit_circle()
    h_ref = ref(pts)
    na, da, info = zoh_appendix(plant.num, plant.den, plant.T, full_output=True)
    ns, ds = zoh_scipy(plant.num, plant.den, plant.T)
    out = {}
    tols = {"appendix": appendix_tol(info, M),
            "scipy": scipy_tol(plant.num, plant.den, plant.T, ns, ds)}
    for route, (n, d) in (("appendix", (na, da)), ("scipy", (ns, ds))):
        tn, td = tols[route]
        en, ed = rel(n, ref.numf), rel(d, ref.denf)
        assert en <= tn, f"{plant.label}: {route} numerator error {en:.1e} > {tn:.1e}"
        assert ed <= td, f"{plant.label}: {route} denominator error {ed:.1e} > {td:.1e}"
        mis = tf_mismatch(tf_eval(n, d, pts), h_ref)
        bound = response_bound(ref.numf, ref.denf, pts, tn + td, M)
        assert np.all(mis <= bound), f"{plant.label}: {route} response off by {mis.max():.1e}"
        out[route] = (en, ed, float(mis.max()))
    return out


# ----------------------------------------------------------------------------- Case 1

CASE1_G = a * (-Z_dT) / ((s + a) * s * (s - Z_w))
CASE1_VALUES = {a: 1, Z_dT: -1, Z_w: sp.Rational(-3, 10), T: sp.Rational(1, 20)}
CASE1_NUM, CASE1_DEN = [1.0], np.polymul([1.0, 1.0], [1.0, 0.3, 0.0])  # a(-Z_dT) = 1
CASE1_POLES = (1.0, np.exp(-0.05), np.exp(-0.015))


@pytest.fixture(scope="module")
def case1():
    H = zoh_residues(CASE1_G, s, z, T)
    return {"H": H, "terms": zoh_partial_fractions(CASE1_G, s, z, T),
            "residues": tf_coeffs(H.subs(CASE1_VALUES)),
            "appendix": zoh_appendix(CASE1_NUM, CASE1_DEN, 0.05),
            "scipy": zoh_scipy(CASE1_NUM, CASE1_DEN, 0.05)}


def test_case1_partial_fractions_sum_to_the_residue_result(case1):
    assert sp.cancel(sp.together(sp.Add(*case1["terms"]) - case1["H"])) == 0
    # the report's layout: constant, T/(a Z_w)/(z-1), and one (z-1)/(z-e^{pT}) per pole
    const = a * Z_dT * (a - Z_w) / (a**2 * Z_w**2)
    assert sp.simplify(case1["terms"][0] - const) == 0
    assert sp.simplify(case1["terms"][1] - a * Z_dT * (T / (a * Z_w)) / (z - 1)) == 0
    expected = {sp.exp(-a * T): a * Z_dT / (a**2 * (a + Z_w)),
                sp.exp(Z_w * T): -a * Z_dT / (Z_w**2 * (a + Z_w))}
    for term in case1["terms"][2:]:
        den = sp.fraction(sp.factor(term))[1]
        pole = next(q for q in expected if sp.simplify(den.subs(z, q)) == 0)
        assert sp.simplify(term - expected[pole] * (z - 1) / (z - pole)) == 0


def test_case1_printed_constant_a_plus_Zw_is_not_the_residue_result(case1):
    """The report prints (a + Z_w)/(a^2 Z_w^2); the residue at the double pole gives (a - Z_w)."""
    printed = a * Z_dT * (a + Z_w) / (a**2 * Z_w**2)
    assert sp.simplify(case1["terms"][0] - printed) == sp.simplify(-2 * Z_dT / (a * Z_w))
    # and numerically: the printed form is far from every route at the stated values
    printed_H = sp.Add(printed, *case1["terms"][1:]).subs(CASE1_VALUES)
    pts = unit_circle(16)
    f = sp.lambdify(z, printed_H, "numpy")
    assert tf_mismatch(f(pts), tf_eval(*case1["scipy"], pts)).min() > 1e-2


def test_case1_three_routes_agree_with_a_hundredfold_margin(case1):
    """Issue 19: compared normwise, the coefficients to the coefficient tolerance and the responses to
    the evaluation's condition times it (derivations.core.agreement), each with a hundredfold margin;
    the poles crowd z = 1 (1, 0.985, 0.951), where an entrywise comparison measures the last bit."""
    pts = unit_circle(64, CASE1_POLES)
    routes = {k: case1[k] for k in ("residues", "appendix", "scipy")}
    coefficients = TOLERANCES["coefficients"].value
    for k1 in routes:
        for k2 in routes:
            if k1 < k2:
                (n1, d1), (n2, d2) = routes[k1], routes[k2]
                assert normwise(np.r_[n1, d1], np.r_[n2, d2]) <= MARGIN * coefficients, (k1, k2)
                tol = float(evaluation_tolerance(n2, d2, pts))
                assert normwise(tf_eval(n1, d1, pts), tf_eval(n2, d2, pts)) <= MARGIN * tol, (k1, k2)
    # the poles are e^{pT} of G's poles: 1, e^{-aT}, e^{Z_w T}
    np.testing.assert_allclose(case1["residues"][1], np.poly(CASE1_POLES), rtol=0, atol=1e-15)


def test_case1_numeric_routes_against_the_reference(case1):
    ref = mp_reference(CASE1_NUM, CASE1_DEN, 0.05)
    np.testing.assert_allclose(case1["residues"][0], ref.numf, rtol=1e-14, atol=1e-20)
    plant = Plant([Fraction(1)], [Fraction(1), Fraction(13, 10), Fraction(3, 10), Fraction(0)],
                  Fraction(1, 20), CASE1_G.subs(CASE1_VALUES), False, "Case 1")
    assert plant.den.tolist() == CASE1_DEN.tolist()  # 1.3 and 0.3 round alike
    check_against_reference(plant, ref)


def test_case1_wrong_T_is_detected(case1):
    """A T off by 1e-6 relative must fail the same checks that the right T passes."""
    ref = mp_reference(CASE1_NUM, CASE1_DEN, 0.05)
    na, da, info = zoh_appendix(CASE1_NUM, CASE1_DEN, 0.05 * (1 + 1e-6), full_output=True)
    tn, td = appendix_tol(info, 3)
    assert rel(na, ref.numf) > 100 * tn and rel(da, ref.denf) > 100 * td
    pts = unit_circle()
    bound = response_bound(ref.numf, ref.denf, pts, tn + td, 3)
    assert np.any(tf_mismatch(tf_eval(na, da, pts), ref(pts)) > bound)
    assert tf_mismatch(tf_eval(na, da, pts), tf_eval(*case1["scipy"], pts)).max() > 1e-8


# ----------------------------------------------------------------------------- Appendix pieces

def test_state_form_a4_realizes_G():
    num, den = [2.0, -1.0, 3.0, 0.5], [1.0, 4.0, 2.0, 1.0]  # relative degree 0: y - A_M x
    F, G, C, D = state_form_a4(num, den)
    assert D == 2.0 and np.all(F[:, 0] == -np.array(den[1:])) and np.all(np.diag(F, 1) == 1)
    for sv in (0.3j, 1.0 + 2j, -0.7):
        direct = np.polyval(num, sv) / np.polyval(den, sv)
        assert abs(C @ np.linalg.solve(sv * np.eye(3) - F, G) + D - direct) <= 1e-14 * abs(direct)


@pytest.mark.parametrize("den,T_", [([1, 3, 2], 0.1), ([1, 0.4, 9, 0.1, 2.5], 0.05),
                                    ([1, -1, 0, 0], 0.2), ([1, 12, 40, 90], 0.1)])
def test_taylor_series_is_the_matrix_exponential(den, T_):
    F, *_ = state_form_a4([1.0], den)
    M = F.shape[0]
    aug = np.zeros((M + 1, M + 1))
    aug[:M, :M], aug[:M, M] = F * T_, np.eye(M)[0] * T_
    exact = scipy.linalg.expm(aug)  # Psi's first column = int e^{F l} dl e_1
    for squarings in (0, None):
        Phi, Psi, info = taylor_phi_gamma(np.asarray(den, float), T_, squarings=squarings)
        tol = 50 * M * EPS * info["growth"]
        np.testing.assert_allclose(Phi, scipy.linalg.expm(F * T_), rtol=0,
                                   atol=tol * np.abs(Phi).max())
        np.testing.assert_allclose(Psi[:, 0], exact[:M, M], rtol=0, atol=tol * np.abs(Psi).max())
    assert info["n_terms"] > 0


def test_loose_series_tolerance_is_detected():
    """Stopping the series at rtol=1e-6 must show in the comparison with the reference."""
    plant = random_plant(7, 6, True)
    ref = mp_reference(plant.num, plant.den, plant.T)
    na, da, info = zoh_appendix(plant.num, plant.den, plant.T, rtol=1e-6, full_output=True)
    tn, td = appendix_tol(info, plant.order)
    assert rel(na, ref.numf) > 10 * tn  # Gamma's truncation shows first


def test_numerator_methods_agree_and_auto_picks_the_better_estimate():
    plant = random_plant(3, 6, True)
    F, G, C, AM = state_form_a4(plant.num, plant.den)
    Phi, Psi, _ = taylor_phi_gamma(plant.den / plant.den[0], plant.T)
    ref = mp_reference(plant.num, plant.den, plant.T)
    got = {m: numerator_a10(Phi, Psi @ G, AM, m) for m in ("charpoly", "markov", "auto")}
    for m, (n, d, canc) in got.items():
        assert rel(n, ref.numf) <= C_SAFE * plant.order * EPS * canc, m
    assert got["auto"][2] == min(got["charpoly"][2], got["markov"][2])


def test_static_gain_and_zero_numerator():
    for fn in (zoh_appendix, zoh_scipy):
        n, d = fn([2.0], [4.0], 0.1)
        assert n.tolist() == [0.5] and d.tolist() == [1.0]
        n, d = fn([0.0], [1.0, 1.0], 0.1)
        assert not n.any() and d[0] == 1.0
    assert zoh_residues(sp.Integer(0)) == 0


# ----------------------------------------------------------------------------- generated plants

def _appendix_vs_scipy(plant: Plant):
    order = plant.order
    pts = unit_circle()
    na, da, info = zoh_appendix(plant.num, plant.den, plant.T, full_output=True)
    ns, ds = zoh_scipy(plant.num, plant.den, plant.T)
    ta, ts = appendix_tol(info, order), scipy_tol(plant.num, plant.den, plant.T, ns, ds)
    assert rel(na, ns) <= ta[0] + ts[0] and rel(da, ds) <= ta[1] + ts[1], plant.label
    mis = tf_mismatch(tf_eval(na, da, pts), tf_eval(ns, ds, pts))
    bound = response_bound(ns, ds, pts, sum(ta) + sum(ts), 2 * order)
    assert np.all(mis <= bound), plant.label


@pytest.mark.parametrize("order", range(1, 21))
def test_generated_appendix_vs_scipy(order):
    _appendix_vs_scipy(random_plant(0, order, stable=order % 2 == 0))


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(1, 6))
@pytest.mark.parametrize("stable", [True, False], ids=["stable", "unstable"])
@pytest.mark.parametrize("order", range(1, 21))
def test_generated_appendix_vs_scipy_sweep(order, stable, seed):
    _appendix_vs_scipy(random_plant(seed, order, stable))


@pytest.mark.parametrize("stable", [True, False], ids=["stable", "unstable"])
@pytest.mark.parametrize("order", [1, 2, 3, 4, 5, 6, 8, 10])
def test_generated_routes_vs_reference(order, stable):
    check_against_reference(random_plant(0, order, stable))


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(1, 4))
@pytest.mark.parametrize("stable", [True, False], ids=["stable", "unstable"])
@pytest.mark.parametrize("order", range(1, 21))
def test_generated_routes_vs_reference_sweep(order, stable, seed):
    check_against_reference(random_plant(seed, order, stable))


@pytest.mark.parametrize("seed", range(2))
@pytest.mark.parametrize("stable", [True, False], ids=["stable", "unstable"])
@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_generated_residues(order, stable, seed):
    """Residues (exact input, 30 digits) vs the reference (exact input): both exact
    methods, so they agree to the working precision; then vs the numeric routes."""
    check_residues(random_plant(seed, order, stable))


def check_residues(plant: Plant, order: int | None = None, appendix: bool = True):
    """zoh_residues of ``plant`` against the 30-digit reference and the numeric routes.

    ``appendix=False``: scipy only -- the plain Taylor series of A-11 cancels for large
    ||F T|| (growth, see taylor_phi_gamma), outside its tolerance model.
    """
    order = plant.order if order is None else order
    H = zoh_residues(plant.G, s, z, sp.Rational(plant.T_q.numerator, plant.T_q.denominator))
    pts = unit_circle()
    # the reference's expm and H's exp/cos/sin coefficient sums both cancel for large |p| T
    # and high order: 20 digits to spare, and the reference's expm a further
    # log10 ||A-4 matrix T||_1 digits (mpmath's expm loses about that many; measured 1.8e-11
    # at 50 digits for an unstable order-8 plant at T = 2 s, ||F T|| = 5e21), so that only the
    # DPS-digit evaluation of the reference's coefficients is compared below
    den_q = [c / plant.den_q[0] for c in plant.den_q]
    lost = math.ceil(math.log10(max(1.0, float(sum(abs(c) for c in den_q[1:]) * plant.T_q))))
    exact_ref = mp_reference(plant.num_q, plant.den_q, plant.T_q, dps=DPS + 20 + lost)
    with mp.workdps(DPS + 20):
        # I as an argument: lambdify would print 1j, and int * 1j is a double
        unit = sp.Dummy("i")
        f = sp.lambdify((z, unit), H.subs(sp.I, unit), "mpmath")
        h_mp = [f(mp.mpc(q), mp.mpc(0, 1)) for q in pts]
        mis = np.array([float(abs(x - y) / abs(y)) for x, y in zip(h_mp, exact_ref.mp_values(pts))])
    h_res = np.array([complex(v) for v in h_mp])
    # exact_ref's values come from coefficients: kappa(z) * 10^-DPS of rounding
    kappa = tf_condition(exact_ref.numf, exact_ref.denf, pts)
    assert np.all(mis <= 1e-25 * np.maximum(kappa, 1.0)), plant.label
    nres, dres = tf_coeffs(H, dps=DPS + 20)
    assert rel(nres, exact_ref.numf) <= EPS and rel(dres, exact_ref.denf) <= EPS
    # the numeric routes get the float-rounded G: their tolerances plus that input error
    float_ref = mp_reference(plant.num, plant.den, plant.T)
    d_in = rel(float_ref.numf, exact_ref.numf) + rel(float_ref.denf, exact_ref.denf)
    if appendix:
        na, da, info = zoh_appendix(plant.num, plant.den, plant.T, full_output=True)
    ns, ds = zoh_scipy(plant.num, plant.den, plant.T)
    routes = [((ns, ds), scipy_tol(plant.num, plant.den, plant.T, ns, ds))]
    if appendix:
        routes.append(((na, da), appendix_tol(info, order)))
    for (n, d), (tn, td) in routes:
        mis = tf_mismatch(tf_eval(n, d, pts), h_res)
        assert np.all(mis <= response_bound(nres, dres, pts, tn + td + d_in, order)), plant.label
        MEASURED.setdefault(plant.label, []).append(float(mis.max()))


# ----------------------------------------------------------------------------- errors

@pytest.mark.parametrize("fn", [zoh_appendix, zoh_scipy])
def test_numeric_errors(fn):
    with pytest.raises(ValueError, match="not proper"):
        fn([1.0, 0.0, 0.0], [1.0, 1.0], 0.1)
    for bad in (0.0, -0.05, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="frame time T must be positive"):
            fn([1.0], [1.0, 1.0], bad)
    with pytest.raises(ValueError, match="denominator of G.s. is zero"):
        fn([1.0], [0.0, 0.0], 0.1)


def test_symbolic_errors():
    with pytest.raises(ValueError, match="not proper"):
        zoh_residues(s**2 / (s + 1))
    with pytest.raises(ValueError, match="frame time T must be positive"):
        zoh_residues(1 / (s + 1), T=0)
    with pytest.raises(ValueError, match="frame time T must be positive"):
        zoh_residues(1 / (s + 1), T=sp.Rational(-1, 10))
    with pytest.raises(ValueError, match="rational function"):
        zoh_residues(sp.exp(-s) / (s + 1))
    with pytest.raises(ValueError, match="closed form"):
        zoh_residues(1 / (s**5 - s + 1))


def test_series_errors():
    with pytest.raises(ValueError, match="did not converge"):
        zoh_appendix([1.0], [1.0, 2.0, 1.0], 0.1, max_terms=3)
    with pytest.raises(ValueError, match="overflowed"):
        zoh_appendix([1.0], [1.0, 1000.0], 1.0)
    with pytest.raises(ValueError, match="cancels"):  # e^{-60}: 1e25 terms, no digit left
        zoh_appendix([1.0], [1.0, 60.0], 1.0)
    with pytest.warns(RuntimeWarning, match="cancels"):  # e^{-11}: ~1e-6 relative error
        zoh_appendix([1.0], [1.0, 11.0], 1.0)
    # scaling and squaring (optional) handles both
    for b in (11.0, 60.0):
        n, d = zoh_appendix([1.0], [1.0, b], 1.0, squarings=None)
        np.testing.assert_allclose(d, [1.0, -np.exp(-b)], rtol=1e-13)
    with pytest.raises(ValueError, match="numerator method"):
        zoh_appendix([1.0], [1.0, 1.0], 0.1, numerator="cramer")


# ----------------------------------------------------------------------------- complex pole pairs

def _plant_q(num, den, T_q, label) -> Plant:
    num, den = [Fraction(c) for c in num], [Fraction(c) for c in den]
    G = (sp.Poly([sp.Rational(c.numerator, c.denominator) for c in num], s).as_expr()
         / sp.Poly([sp.Rational(c.numerator, c.denominator) for c in den], s).as_expr())
    return Plant(num, den, T_q, G, True, label)


def damped_plant(zeta, integrator: bool, zero: bool, T_q) -> Plant:
    """G(s) = w^2 [(s/3 + 1)] / ((s^2 + 2 zeta w s + w^2) [s]), w = 2 rad/s (omega_d T > pi for T > 1.6 s).

    The zero at -3 (not at -w, where it would cancel the double pole of zeta = 1)."""
    w = Fraction(2)
    den = [Fraction(1), 2 * zeta * w, w * w] + ([Fraction(0)] if integrator else [])
    num = [w * w / 3, w * w] if zero else [w * w]
    return _plant_q(num, den, T_q, f"zeta={float(zeta):g} int={integrator} zero={zero} T={float(T_q):g}")


LARGE_T = [Fraction(1, 100), Fraction(3, 10), Fraction(2), Fraction(5), Fraction(10)]


@pytest.mark.parametrize("T_q", LARGE_T, ids=[f"T={float(t):g}" for t in LARGE_T])
@pytest.mark.parametrize("zero", [False, True], ids=["", "zero"])
@pytest.mark.parametrize("integrator", [False, True], ids=["", "integrator"])
@pytest.mark.parametrize("zeta", [Fraction(1, 20), Fraction(3, 10), Fraction(7, 10), Fraction(1)],
                         ids=["zeta=0.05", "zeta=0.3", "zeta=0.7", "zeta=1"])
def test_damped_pairs(zeta, integrator, zero, T_q):
    """Lightly damped to critically damped (the repeated pole), exact for every T: the
    residue result against the 30-digit reference and scipy, also where omega_d T > pi."""
    check_residues(damped_plant(zeta, integrator, zero, T_q), appendix=False)


@pytest.mark.parametrize("zeta", [Fraction(1, 20), Fraction(7, 10)])
def test_pair_terms_are_real_and_agree(zeta):
    """A conjugate pair is one real second-order term in e^{sigma T}, cos, sin: no i, no
    exp of a complex argument, and the partial fractions sum to zoh_residues exactly
    (the ledger step's check), for symbolic T."""
    G = damped_plant(zeta, True, True, Fraction(1)).G
    H = zoh_residues(G, s, z, T)
    terms = zoh_partial_fractions(G, s, z, T)
    assert not H.has(sp.I) and not any(q.has(sp.I) for q in terms)
    assert all(sp.im(e.args[0]) == 0 for e in H.atoms(sp.exp))
    assert H.has(sp.cos) and H.has(sp.sin)
    assert sp.cancel(sp.together(sp.Add(*terms) - H)) == 0
    # the ledger step of interconnection.plant_discrete: verified exactly, so for every T
    P = sp.Symbol("P")
    ledger = Ledger("t")
    ledger.step("zoh", "Eq. 15", sp.Eq(P, sp.Add(*terms, evaluate=False), evaluate=False),
                sp.Eq(P, H, evaluate=False))
    assert ledger.steps[-1].check == "exact"


def test_repeated_complex_pair():
    # (s^2 + 2 s + 5)^2: a double conjugate pair, T across the branch cut of the old form
    for T_q in (Fraction(1, 10), Fraction(2), Fraction(7)):
        check_residues(_plant_q([3, 1], [1, 4, 14, 20, 25], T_q, f"double pair T={float(T_q):g}"), appendix=False)


def _has_pair(plant: Plant) -> bool:
    return any(abs(r.imag) > 1e-9 for r in np.roots(plant.den))


@pytest.mark.parametrize("stable", [True, False], ids=["stable", "unstable"])
# order 8 takes about 11 s a plant: slow (orders 5-7 run in the fast suite, the same route)
@pytest.mark.parametrize("order", [5, 6, 7, pytest.param(8, marks=pytest.mark.slow)])
def test_generated_residues_with_pairs(order, stable):
    """Seeded plants of orders 5..8 that have complex pairs, at their own T and at T = 2 s."""
    seed = next(k for k in range(50) if _has_pair(random_plant(k, order, stable)))
    plant = random_plant(seed, order, stable)
    check_residues(plant, appendix=False)
    check_residues(Plant(plant.num_q, plant.den_q, Fraction(2), plant.G, stable, plant.label + " at T=2"),
                   appendix=False)
