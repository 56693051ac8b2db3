"""Section II.A.3's derivations as ledgers: Eqs. 9, 10, 12, 13 and 14, every step verified."""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..transforms.advanced_z import (advanced_z, inverse_laplace, literal_advanced_z, numeric_impulse,
                         step_transform, t, z_sum, z_values)
from ..responses.integration import from_recursion, n, recursion, x, y
from ..core.ledger import Ledger
from ..core.symbols import Delta, T, omega, s, z

__all__ = ["eq9_printed", "eq10_printed", "eq12_printed", "eq9_ledger", "eq10_ledger",
           "eq12_ledger", "eq13_ledger", "eq14_ledger", "all_ledgers", "CROSS_CHECK_DELTAS",
           "CROSS_CHECK_POINTS", "CROSS_CHECK_T"]

G = sp.Function("G")
S = sp.Function("S")
f = sp.Function("f")
Y, X = sp.symbols("Y X")
Delta_1, Delta_2 = sp.symbols("Delta_1 Delta_2", real=True)
_half = sp.Rational(1, 2)
_jwT = sp.I * omega * T

#: Advance ratios and z points (|z| > 1) of the numeric cross-check; T of Case 1.
CROSS_CHECK_DELTAS = (0, 0.5, 0.5 + 1 / np.pi, 1, 1.5)
CROSS_CHECK_POINTS = (1.5, 1.5j, -1.2 + 0.9j, 2.0 - 0.5j)
CROSS_CHECK_T = 0.05


def eq9_printed(delta=Delta):
    """Eq. 9 as printed: G(z, Δ) = T[Δz + (1 - Δ)]/(z - 1)."""
    return T * (delta * z + (1 - delta)) / (z - 1)


def eq10_printed():
    """Eq. 10 as printed: y_{n+1} = y_n + T[Δ x_{n+1} + (1 - Δ) x_n]."""
    return sp.Eq(y[n + 1], y[n] + T * (Delta * x[n + 1] + (1 - Delta) * x[n]))


def eq12_printed():
    """Eq. 12 as printed (with 1/T for the transcription's 1/π): (Δ - 0.5) - j(0.5 cot(ωT/2))."""
    return (Delta - _half) - sp.I * (_half * sp.cot(omega * T / 2))


def eq9_ledger() -> Ledger:
    """G(z, Δ) of the ZOH integrator by residues, checked against Eq. 9 and by simulation."""
    L = Ledger("Eq. 9: the advanced z-transform of a held integrator", "Eqs. 8-9")
    L.given("the hold and integrator advanced by ΔT", "Eq. 8, text",
            (1 - sp.exp(-s * T)) * sp.exp(Delta * T * s) / s**2)
    L.step("step response of $G(s) = 1/s$: $f(t)$ = sum of the residues of $e^{st}/s^2$", "residue theorem",
           sp.Eq(f(t), inverse_laplace(1 / s**2)), sp.Eq(f(t), sp.inverse_laplace_transform(1 / s**2, s, t)))
    kernel = sp.exp(Delta * T * s) / s**2 * z / (z - sp.exp(s * T))
    L.step("$S(z, \\Delta) = \\sum_{n \\ge 0} f((n + \\Delta)T) z^{-n}$: the residue of $e^{\\Delta T s} z/(s^2 (z - e^{sT}))$ at the "
           "double pole $s = 0$ (derivative formula; checked against sympy's series residue)", "Refs. 2, 3, 5",
           sp.Eq(S(z, Delta), step_transform(1 / s, Delta, 0)), sp.Eq(S(z, Delta), sp.residue(kernel, s, 0)))
    derived = advanced_z(1 / s, Delta, 0)
    L.step("$G(z, \\Delta) = (1 - z^{-1}) S(z, \\Delta)$: the response to a held unit step, differenced", "Eq. 8",
           sp.Eq(G(z, Delta), derived), sp.Eq(G(z, Delta), (1 - 1 / z) * step_transform(1 / s, Delta, 0)))
    L.step("this is Eq. 9 as printed", "Eq. 9", sp.Eq(G(z, Delta), eq9_printed()), sp.Eq(G(z, Delta), derived))
    L.step("1 ≤ Δ < 2: one whole frame by the one-sided shift S(z, Δ) = z[S(z, Δ - 1) - f((Δ - 1)T)]; "
           "the same formula, so Eq. 9 holds on 0 ≤ Δ < 2 (Δ = 1.5 included)", "Eq. 9, Table 1",
           sp.Eq(G(z, Delta), advanced_z(1 / s, Delta, 1)), sp.Eq(G(z, Delta), eq9_printed()))
    pts, vals = list(CROSS_CHECK_POINTS), {T: CROSS_CHECK_T}
    sums, refs = [], []
    for d in CROSS_CHECK_DELTAS:
        first, h = numeric_impulse(1 / s, CROSS_CHECK_T, d, 400)
        sums.append(z_sum(h, first, pts))
        refs.append(z_values(eq9_printed(), {**vals, Delta: d}, pts))
    L.cross_check("simulation: step response by the matrix exponential, sampled at (n + Δ)T, differenced and "
                  f"summed at {len(pts)} points |z| > 1 for Δ = 0, 0.5, 0.5 + 1/π, 1, 1.5 (T = {CROSS_CHECK_T} s)",
                  "Eq. 9", sp.Eq(G(z, Delta), eq9_printed()), np.concatenate(sums), np.concatenate(refs),
                  "series", "direct summation")
    literal = literal_advanced_z(1 / s, Delta, 1)
    L.step("by contrast, the literal two-sided transform of the advanced held-pulse samples for 1 ≤ Δ < 2 is "
           "$z G(z, \\Delta - 1)$ (the shift $e^{\\Delta T s} = z e^{(\\Delta - 1)T s}$)", "Eq. 9",
           sp.Eq(G(z, Delta), literal), sp.Eq(G(z, Delta), z * eq9_printed(Delta - 1)))
    L.step("it exceeds Eq. 9 by (Δ - 1)T(z - 1): the part of the last frame that needs the next input x(n+1); "
           "Eq. 9 extrapolates it with the present input instead", "Eq. 9",
           sp.Eq(literal - eq9_printed(), (Delta - 1) * T * (z - 1)),
           sp.Eq(literal - eq9_printed(), literal - eq9_printed(), evaluate=False))
    first, h = numeric_impulse(1 / s, CROSS_CHECK_T, 1.5, 400, literal=True)
    L.cross_check("simulation of the literal samples at Δ = 1.5 (from n = -1) against z G(z, 0.5)", "Eq. 9",
                  sp.Eq(G(z, Delta), literal), z_sum(h, first, pts),
                  z_values(literal, {**vals, Delta: 1.5}, pts), "series", "direct summation")
    return L


def eq10_ledger() -> Ledger:
    """Eq. 10 read mechanically from the coefficients of G(z, Δ)."""
    L = Ledger("Eq. 10: the recursion read from G(z, Δ)", "Eqs. 9-10")
    Gz = L.given("Eq. 9 (derived above)", "Eq. 9", eq9_printed())
    num, den = sp.fraction(sp.cancel(Gz))
    L.step("Y(z) = G(z, Δ) X(z) cross-multiplied", "Eq. 10 text",
           sp.Eq(sp.expand(den * Y), sp.expand(num * X)), sp.Eq(den * Y, num * X))
    rec = recursion(Gz)
    L.step("coefficients read as index shifts ($z^k$ to $n + k$, zero initial conditions): this is Eq. 10",
           "Eq. 10", rec.equation(), eq10_printed())
    L.step("z-transform of the recursion returns G(z, Δ)", "shift theorem", from_recursion(rec), Gz)
    return L


def eq12_ledger() -> Ledger:
    """Eq. 12: (1/T) G(e^{jωT}, Δ) = (Δ - 1/2) - j (1/2) cot(ωT/2)."""
    L = Ledger("Eq. 12: frequency response of the integration family", "Eqs. 9, 11, 12")
    Gz = L.given("Eq. 9", "Eq. 9", eq9_printed())
    split = L.step("divide by T and split off the constant", "Eq. 9", Delta + 1 / (z - 1), Gz / T)
    on_circle = L.step("$z = e^{j\\omega T}$", "Eq. 11", Delta + 1 / (sp.exp(_jwT) - 1), split.subs(z, sp.exp(_jwT)))
    half = L.step("multiply numerator and denominator by $e^{-j\\omega T/2}$", "algebra",
                  Delta + sp.exp(-_jwT / 2) / (2 * sp.I * sp.sin(omega * T / 2)), on_circle)
    L.step("Euler\'s formula $e^{-j\\omega T/2} = \\cos(\\omega T/2) - j \\sin(\\omega T/2)$: Eq. 12 (the transcription's 1/π is 1/T)",
           "Eq. 12", eq12_printed(), half)
    ratio = sp.I * omega * T * eq12_printed()
    L.step("ratio to the ideal integrator normalized alike, (1/T)(1/(jω)) = 1/(jωT)", "Fig. 2",
           omega * T / 2 * sp.cot(omega * T / 2) + sp.I * omega * T * (Delta - _half), ratio)
    return L


def eq13_ledger() -> Ledger:
    """Eq. 13: Δ = 1/2 + 1/π from the amplitude condition at the folding frequency."""
    L = Ledger("Eq. 13: equal amplitude at the folding frequency", "Eqs. 12-13")
    ideal = L.step("ideal integrator 1/s at s = jω, scaled by 1/T like (1/T) G(z, Δ)", "Eq. 12 text",
                   1 / (sp.I * omega * T), (1 / T) * (1 / s).subs(s, sp.I * omega))
    at_pi = L.step("Eq. 12 at ωT = π, where cot(π/2) = 0", "Eq. 12", Delta - _half,
                   eq12_printed().subs(omega, sp.pi / T))
    ideal_pi = L.step("ideal amplitude at ωT = π", "Eq. 13 text", 1 / sp.pi, sp.Abs(ideal.subs(omega, sp.pi / T)))
    roots = sorted(sp.solve(sp.Eq(sp.Abs(at_pi), ideal_pi), Delta), key=lambda r: float(r))
    L.step("equate the amplitudes, |Δ - 1/2| = 1/π, and solve", "Eq. 13",
           [_half - 1 / sp.pi, _half + 1 / sp.pi], roots)
    chosen = _half + 1 / sp.pi
    L.digits_check("the seed takes the root above 1/2 (the larger advance); printed 0.818310", "Eq. 13",
                   chosen, float(chosen), "0.818310")
    L.mark("eq13.delta", "t2.rect_eq13.delta2")  # the printed Δ of Eq. 13 and of Table 2's double row
    return L


def eq14_ledger() -> Ledger:
    """Eq. 14's normalization: the ratio to the ideal double integrator."""
    L = Ledger("Eq. 14: double integration against the ideal double integrator", "Eq. 14; Fig. 3")
    G1, G2 = sp.symbols("G_1 G_2")
    printed = L.given("Eq. 14 as printed, on the unit circle: $G_i = G(e^{j\\omega T}, \\Delta_i)$, $z^{-1} = e^{-j\\omega T}$", "Eq. 14",
                      (1 / T) * G1 * G2 * sp.exp(-_jwT))
    H1, H2 = (eq12_printed().subs(Delta, d) for d in (Delta_1, Delta_2))
    on_circle = L.step("$G(e^{j\\omega T}, \\Delta_i)$ = $T$ times Eq. 12's right side (verified above for any Δ): the printed 1/T "
                       "leaves one factor T", "Eqs. 12, 14",
                       T * H1 * H2 * sp.exp(-_jwT), printed.subs({G1: T * H1, G2: T * H2}))
    per_unit = L.step("normalized per integrator, $(1/T)G_1 (1/T)G_2 e^{-j\\omega T}$, against the ideal $1/(j\\omega T)^2$ "
                      "(each integrator scaled like Eq. 12)", "Fig. 3",
                      (sp.I * omega * T) ** 2 * H1 * H2 * sp.exp(-_jwT),
                      (on_circle / T) / (1 / (sp.I * omega * T) ** 2))
    L.step("the same ratio as the printed $(1/T) G_1 G_2 z^{-1}$ against the ideal scaled alike, $(1/T)/(j\\omega)^2$: "
           "the normalization does not change the comparison", "Eq. 14",
           per_unit, on_circle / ((1 / T) / (sp.I * omega) ** 2))
    return L


def all_ledgers() -> list[Ledger]:
    """The section's ledgers in the seed's order."""
    return [eq9_ledger(), eq10_ledger(), eq12_ledger(), eq13_ledger(), eq14_ledger()]
