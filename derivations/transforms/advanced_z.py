"""The advanced z-transform G(z, Δ) = Z{M0(s) G(s) e^{ΔTs}} of a rational G(s) (Sec. II.A.3, Eq. 9).

Definition used here (the one that gives the seed's Eq. 9 for every Δ of Table 1)
-------------------------------------------------------------------------------
Let f(t) be the step response of a proper rational G(s), the inverse Laplace transform of
F(s) = G(s)/s.  A sampled unit step, held by the zero-order hold M0(s) = (1 - e^{-sT})/s, is
a continuous unit step; through G(s) and advanced by ΔT it is f(t + ΔT).  Its samples at
t = nT, n >= 0, have the one-sided transform

    S(z, Δ) = sum_{n>=0} f((n + Δ)T) z^{-n} = sum_p Res_{s=p} [F(s) e^{ΔTs} z/(z - e^{sT})],

(the geometric series of e^{s(n+Δ)T} summed inside the residues, valid since every
(n + Δ)T >= 0), and G(z, Δ) = (1 - z^{-1}) S(z, Δ) is the causal pulse transfer function
whose response to a sampled step is that advanced step response (Refs. 2, 3, 5).

* 0 <= Δ < 1: the classical modified z-transform with m = Δ.  It is also the transform of
  the samples of the advanced response to one held pulse (:func:`literal_advanced_z`).
* 1 <= Δ < 2: the advance contains one whole frame, e^{ΔTs} = z e^{(Δ-1)Ts}.  On the step
  response the shift is the one-sided advance theorem Z{f(t + T)} = z [F(z) - f(0)]:
  ``S(z, Δ) = z [S(z, Δ - 1) - f((Δ - 1)T)]`` (``frames=1``); it returns the same function as
  the residue sum taken with Δ directly, so Eq. 9 is one formula on 0 <= Δ < 2.
* The literal two-sided transform of the advanced *pulse*-response samples is
  z G(z, Δ - 1) for 1 <= Δ < 2 (:func:`literal_advanced_z`).  It differs from Eq. 9: its
  n = -1 sample would need the next frame's input x_{n+1}; Eq. 9 instead extrapolates the
  last frame with the present input (for the integrator, Δ = 1.5 is the second-order Adams).

Numeric route (independent of the residues): :func:`step_samples` integrates a state-space
realization of G(s) with the matrix exponential of the augmented matrix [[A, B], [0, 0]]
(exact for a held input); :func:`numeric_impulse` samples it at the advanced instants and
:func:`z_sum` sums the sequence at points |z| > 1.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.linalg
import scipy.signal
import sympy as sp

from ..core.symbols import Delta, T, s, z

__all__ = ["t", "poles", "inverse_laplace", "step_transform", "advanced_z", "literal_advanced_z",
           "numeric_coefficients", "step_samples", "numeric_impulse", "z_sum", "z_values",
           "impulse_from_z"]

#: Continuous time, for the step response f(t).
t = sp.Symbol("t", positive=True)


def _split(G):
    """Check G(s) (rational, proper) and return F = G/s as (numerator, leading coeff., {pole: order})."""
    G = sp.sympify(G)
    num, den = sp.fraction(sp.cancel(sp.together(G)))
    try:
        pn, pd = sp.Poly(num, s), sp.Poly(den, s)
    except sp.PolynomialError as exc:
        raise ValueError(f"advanced_z: G(s) = {G} is not a rational function of s") from exc
    if pn.degree() > pd.degree():
        raise ValueError(f"advanced_z: G(s) = {G} is improper (numerator degree {pn.degree()} > "
                         f"denominator degree {pd.degree()}); the residue sum needs a proper G(s)")
    F_den = sp.Poly(den * s, s)
    return num, F_den.LC(), poles(F_den.as_expr())


def poles(den) -> dict:
    """Roots of a polynomial in s with multiplicities, ``{root: order}`` (closed form)."""
    out: dict = {}
    for factor, mult in sp.factor_list(sp.sympify(den), s)[1]:
        poly = sp.Poly(factor, s)
        if poly.degree() == 0:
            continue
        roots = sp.roots(poly)
        if sum(roots.values()) != poly.degree():
            raise ValueError(f"advanced_z: the poles of {factor} are not available in closed form")
        for root, m in roots.items():
            out[root] = out.get(root, 0) + m * mult
    return out


def _residue_sum(num, lc, pole_orders: dict, kernel) -> sp.Expr:
    """sum_p Res_{s=p} [F(s) kernel(s)], F = num/(lc prod (s - p)^k), by the derivative formula."""
    total = sp.Integer(0)
    for p, k in pole_orders.items():
        # (s - p)^k F(s) built from the other factors, so no cancellation of radicals is needed
        rest = lc * sp.Mul(*[(s - q) ** kq for q, kq in pole_orders.items() if q != p])
        regular = num / rest * kernel
        total += sp.diff(regular, s, k - 1).subs(s, p) / sp.factorial(k - 1)
    return total


def _tidy(expr) -> sp.Expr:
    """One rational function of z; factored when the coefficients are real-looking."""
    expr = sp.cancel(sp.together(sp.powsimp(sp.expand(expr))))
    return expr if expr.has(sp.I) else sp.factor(expr)


def inverse_laplace(F, time=t) -> sp.Expr:
    """f(t) = sum_p Res_{s=p} [F(s) e^{st}] for t > 0 (strictly proper rational F)."""
    num, den = sp.fraction(sp.cancel(sp.together(sp.sympify(F))))
    pd = sp.Poly(den, s)
    if sp.Poly(num, s).degree() >= pd.degree():
        raise ValueError(f"inverse_laplace: F(s) = {F} is not strictly proper")
    return sp.simplify(_residue_sum(num, pd.LC(), poles(den), sp.exp(s * time)))


def _frames(delta, frames):
    delta = sp.sympify(delta)
    if delta.is_number and delta < 0:
        raise ValueError(f"advanced_z: need Δ >= frames >= 0, got Δ = {delta} (a negative advance is a delay)")
    if frames is None:
        frames = int(sp.floor(delta)) if delta.is_number else 0
    if not (isinstance(frames, int) and frames >= 0):
        raise ValueError(f"advanced_z: frames must be a non-negative integer, got {frames!r}")
    m = delta - frames
    if delta.is_number and (delta < 0 or m < 0):
        raise ValueError(f"advanced_z: need Δ >= frames >= 0, got Δ = {delta}, frames = {frames}")
    return delta, frames, m


def step_transform(G, delta=Delta, frames: int | None = None) -> sp.Expr:
    """S(z, Δ) = sum_{n>=0} f((n + Δ)T) z^{-n}, f the step response of G(s).

    The residue sum is taken with m = Δ - ``frames``; each whole frame is then applied by
    the one-sided advance theorem S <- z [S - f(mT + iT)].  ``frames`` defaults to
    floor(Δ) for a numeric Δ and to 0 for a symbolic one.
    """
    delta, frames, m = _frames(delta, frames)
    num, lc, pole_orders = _split(G)
    S = _residue_sum(num, lc, pole_orders, sp.exp(m * T * s) * z / (z - sp.exp(s * T)))
    if frames:
        f = inverse_laplace(sp.sympify(G) / s)
        for i in range(frames):
            S = z * (S - f.subs(t, (m + i) * T))
    return S


def advanced_z(G, delta=Delta, frames: int | None = None) -> sp.Expr:
    """G(z, Δ) = (1 - z^{-1}) S(z, Δ): the advanced z-transform of M0(s) G(s) e^{ΔTs} (Eq. 9).

    Parameters
    ----------
    G : sympy expression
        Proper rational G(s); poles findable by :func:`sympy.roots` (may be symbolic).
    delta : sympy expression
        Advance ratio Δ >= 0 (symbolic by default).
    frames : int, optional
        Whole frames taken by the one-sided shift rather than inside the residues; any
        value 0 <= frames <= Δ gives the same function (a check of the definition).

    Returns
    -------
    sympy.Expr
        A rational function of z, symbolic in T and Δ.

    Examples
    --------
    >>> from derivations.core.symbols import s, Delta
    >>> advanced_z(1/s, Delta)
    T*(Delta*z - Delta + 1)/(z - 1)
    """
    return _tidy((1 - 1 / z) * step_transform(G, delta, frames))


def literal_advanced_z(G, delta=Delta, frames: int | None = None) -> sp.Expr:
    """Two-sided transform of the samples r((n + Δ)T), n in Z, of the advanced held-pulse response.

    r(t) = f(t) - f(t - T).  With k = ``frames`` whole frames (floor(Δ) by default) the
    samples start at n = -k and the transform is z^k G(z, Δ - k).  Equal to
    :func:`advanced_z` for 0 <= Δ < 1; for 1 <= Δ < 2 it is improper (needs x_{n+1}).
    """
    delta, frames, m = _frames(delta, frames)
    return _tidy(z ** frames * advanced_z(G, m, 0))


# --------------------------------------------------------------------------- numeric route

def numeric_coefficients(G, values: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Float (num, den) coefficient arrays of G(s), highest power first, after ``values``."""
    G = sp.sympify(G).subs(values or {})
    num, den = sp.fraction(sp.cancel(sp.together(G)))
    pn, pd = sp.Poly(num, s), sp.Poly(den, s)
    if (pn.free_symbols | pd.free_symbols) - {s}:
        raise ValueError(f"numeric_coefficients: G(s) = {G} has free symbols other than s")
    return (np.array([float(c) for c in pn.all_coeffs()]), np.array([float(c) for c in pd.all_coeffs()]))


def step_samples(num, den, start: float, step: float, count: int) -> np.ndarray:
    """Step response f(t) of num/den at t = start + k step, k = 0..count-1 (0 for t < 0).

    x' = A x + B u with u = 1 for t >= 0: the state is the last column of
    E(t) = expm([[A, B], [0, 0]] t), exact for a held input and independent of any residue
    or partial-fraction work; E(t + step) = E(t) expm(M step) walks the samples.
    """
    A, B, C, D = scipy.signal.tf2ss(num, den)
    order = A.shape[0]
    M = np.zeros((order + 1, order + 1))
    M[:order, :order], M[:order, order] = A, B[:, 0]
    out = np.zeros(count)
    first = max(0, math.ceil(-start / step - 1e-12))
    if first >= count:
        return out
    E, Phi = scipy.linalg.expm(M * (start + first * step)), scipy.linalg.expm(M * step)
    for k in range(first, count):
        out[k] = float(C[0] @ E[:order, order] + D[0, 0])
        E = E @ Phi
    return out


def numeric_impulse(G, T_value: float, delta: float, count: int, values: dict | None = None,
                    literal: bool = False) -> tuple[int, np.ndarray]:
    """(first index, samples) of G(z, Δ)'s impulse response by direct simulation.

    ``literal=False`` (Eq. 9's definition): h_n = f((n + Δ)T) - f((n - 1 + Δ)T) for n >= 1,
    h_0 = f(ΔT).  ``literal=True``: the samples r((n + Δ)T) of the held-pulse response for
    n >= -floor(Δ), the two-sided sequence of :func:`literal_advanced_z`.
    """
    num, den = numeric_coefficients(G, values)
    if literal:
        first = -math.floor(delta)
        length = count - first
        f_now = step_samples(num, den, (first + delta) * T_value, T_value, length)
        f_before = step_samples(num, den, (first + delta - 1) * T_value, T_value, length)
        return first, f_now - f_before
    f_now = step_samples(num, den, delta * T_value, T_value, count)
    return 0, np.diff(np.concatenate([[0.0], f_now]))


def z_sum(h, first: int, points) -> np.ndarray:
    """sum_k h_k z^{-(first + k)} at each point (direct summation; |z| > 1 for convergence)."""
    points = np.asarray(points, dtype=complex)
    powers = first + np.arange(len(h))
    return np.array([np.sum(np.asarray(h) * p ** (-powers)) for p in points])


def z_values(Gz, values: dict, points) -> np.ndarray:
    """Values of a symbolic G(z) at ``points`` with ``values`` substituted (lambdify)."""
    expr = sp.sympify(Gz).subs(values)
    if expr.free_symbols - {z}:
        raise ValueError(f"z_values: free symbols left: {sorted(map(str, expr.free_symbols - {z}))}")
    fn = sp.lambdify(z, expr, "numpy")
    return np.asarray(fn(np.asarray(points, dtype=complex)), dtype=complex) * np.ones(len(points))


def impulse_from_z(Gz, values: dict, count: int) -> np.ndarray:
    """Impulse response of a causal G(z) (numeric after ``values``) by its difference equation."""
    # numbers first: a common factor left uncancelled does not change the impulse response
    num, den = sp.fraction(sp.together(sp.N(sp.sympify(Gz).subs(values), 30)))
    pn, pd = sp.Poly(sp.expand(num), z), sp.Poly(sp.expand(den), z)
    if pn.degree() > pd.degree():
        raise ValueError("impulse_from_z: G(z) is improper (not causal)")
    b = np.array([complex(sp.N(c, 30)) for c in pn.all_coeffs()])
    a = np.array([complex(sp.N(c, 30)) for c in pd.all_coeffs()])
    b = np.concatenate([np.zeros(len(a) - len(b)), b])
    impulse = np.zeros(count)
    impulse[0] = 1.0
    return scipy.signal.lfilter(b, a, impulse.astype(complex)).real
