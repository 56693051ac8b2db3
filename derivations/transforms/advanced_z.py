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

The residue sums come from the one engine (:mod:`derivations.transforms.residues`): the
residues at a complex pair are added and written with real exponentials, cos and sin, so
that G(z, Δ) holds for every T (not only while omega T < pi).

Numeric route (independent of the residues): the held plant
(:class:`derivations.difference.held_plant.HeldPlant`) integrates a state-space realization
of G(s) with the matrix exponential of the augmented matrix [[A, B], [0, 0]] (exact for a
held input); :func:`numeric_impulse` samples it at the advanced instants and
:func:`z_sum` sums the sequence at points |z| > 1.
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from ..core.symbols import Delta, T, s, t, z
from ..difference.held_plant import HeldPlant
from ..core.algebra import generic_atoms
from ..core.numeric import coefficients, evaluate
from .residues import expansion, rational_parts, step_expansion

__all__ = ["t", "inverse_laplace", "step_transform", "advanced_z", "literal_advanced_z",
           "numeric_impulse", "z_sum", "z_values"]



def _in_z(p) -> tuple[sp.Expr, sp.Expr]:
    """(rational constant, rest) of a polynomial in z written as its content, its power of z
    and its primitive part: a form read off the coefficients, with no factoring."""
    (k,), poly = sp.Poly(p, z).terms_gcd()
    content, primitive = poly.primitive()
    constant, monomial = sp.factor_terms(content).as_coeff_Mul()
    return constant, monomial * z ** k * sp.expand(primitive.as_expr())


def _tidy(expr, combine: bool = True) -> sp.Expr:
    """One cancelled rational function of z, numerator and denominator each as content times
    primitive part in z.

    The exponentials are held as generic atoms while cancelling
    (:func:`~derivations.core.algebra.generic_atoms`): with a numeric Δ of a few decimals,
    e^{-0.97 T} and e^{-3.88 T} are powers of one e^{T/100}, and sympy's polynomial arithmetic
    on the collapsed polynomial (degree in the hundreds) does not return (issue 19 item 4).  The
    identities hold for every value of the atoms, so in particular for theirs.  The result is
    not factored: sympy's factor (Wang's algorithm, random evaluation points) took from 0.07 s
    to 280 s on one G(z, 0.012) of a complex pair (eleven generators), by the draw.
    ``combine=False`` leaves products of exponentials as they are (a transform already tidied,
    then substituted).
    """
    if combine:
        expr = sp.powsimp(sp.expand(expr))
    forward, backward = generic_atoms([expr])
    (cn, num), (cd, den) = map(_in_z, sp.fraction(sp.cancel(sp.together(expr.xreplace(forward)))))
    return (cn / cd * num / den).xreplace(backward)


def inverse_laplace(F, time=t) -> sp.Expr:
    """f(t) = sum_p Res_{s=p} [F(s) e^{st}] for t > 0 (strictly proper rational F)."""
    num, den = rational_parts(F, s, "F(s)")
    if sp.Poly(num, s).degree() >= sp.Poly(den, s).degree():
        raise ValueError(f"F(s) = {F} is not strictly proper: its inverse Laplace transform has an impulse")
    return sp.simplify(expansion(num, den, s).residue_sum(sp.exp(s * time)))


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
    S = step_expansion(G, s).residue_sum(sp.exp(m * T * s) * z / (z - sp.exp(s * T)))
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
    >>> G, d = s/((s + 1)*(s + 4)), sp.Rational(97, 100)     # a numeric Δ: derived at a symbolic one
    >>> gap = advanced_z(G, d) - advanced_z(G, Delta).subs(Delta, d)
    >>> abs(complex(gap.subs({T: sp.Rational(1, 10), z: 2}))) < 1e-15
    True
    """
    delta, frames, m = _frames(delta, frames)
    if m.is_number:
        # derived with a symbolic fraction of a frame and then substituted: the residues'
        # exponentials stay e^{pT} and e^{p m T}, so the cancelling and factoring are those of
        # the symbolic transform (issue 19 item 4)
        fraction = sp.Dummy("m", nonnegative=True)
        return _tidy(advanced_z(G, fraction + frames, frames).subs(fraction, m), combine=False)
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

def numeric_impulse(G, T_value: float, delta: float, count: int, values: dict | None = None,
                    literal: bool = False) -> tuple[int, np.ndarray]:
    """(first index, samples) of G(z, Δ)'s impulse response by direct simulation.

    ``literal=False`` (Eq. 9's definition): h_n = f((n + Δ)T) - f((n - 1 + Δ)T) for n >= 1,
    h_0 = f(ΔT).  ``literal=True``: the samples r((n + Δ)T) of the held-pulse response for
    n >= -floor(Δ), the two-sided sequence of :func:`literal_advanced_z`.
    """
    plant = HeldPlant(*coefficients(sp.sympify(G).subs(values or {}), s))
    if literal:
        first = -math.floor(delta)
        length = count - first
        f_now = plant.step_samples((first + delta) * T_value, T_value, length)
        f_before = plant.step_samples((first + delta - 1) * T_value, T_value, length)
        return first, f_now - f_before
    f_now = plant.step_samples(delta * T_value, T_value, count)
    return 0, np.diff(np.concatenate([[0.0], f_now]))


def z_sum(h, first: int, points) -> np.ndarray:
    """sum_k h_k z^{-(first + k)} at each point (direct summation; |z| > 1 for convergence)."""
    points = np.asarray(points, dtype=complex)
    powers = first + np.arange(len(h))
    return np.array([np.sum(np.asarray(h) * p ** (-powers)) for p in points])


def z_values(Gz, values: dict, points) -> np.ndarray:
    """Values of a symbolic G(z) at ``points`` with ``values`` substituted (numeric boundary, numpy)."""
    return evaluate(Gz, z, points, values=values)
