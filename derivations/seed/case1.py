"""Case 1: the system to be simulated, a digitally controlled continuous plant (Sec. III).

Table 8 / Fig. 13: CONTROL (G_1) in the flight control computer, a DAC (M_0) and the
continuous engine and airframe G(s).  Derived here: G(s) from the equations of motion,
(GM_0)^T by residues (checked against the Appendix algorithm and scipy), and
[1 + G_1 (GM_0)^T]^{-1} of Eq. 15, symbolic and then numeric in the seed's notation.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..transforms import zoh
from .case_result import CaseResult
from ..checks.registry import check_formula
from .hand_equations import controller_G1
from ..core.agreement import bounded, evaluation_error
from ..core.ledger import Ledger
from ..loops.algebra import factor_values, frequency_values, sensitivity, unit_circle_points
from .parameters import numeric, seed_parameters
from ..core.numeric import coefficients
from ..core.symbols import T, s, t, z
from .symbols import Z_dT, Z_w, a

__all__ = ["derive", "plant_G"]

_dT, _dTc, _d = sp.symbols(r"\delta_T \delta_{T_c} d")


def plant_G() -> sp.Expr:
    """G(s) = d/delta_Tc of the engine and airframe (Fig. 13, item 3)."""
    return a * (-Z_dT) / ((s + a) * s * (s - Z_w))


def _plant_ledger(result: CaseResult) -> sp.Expr:
    ledger = Ledger("Engine and airframe: $G(s) = d/\\delta_{T_c}$", "Fig. 13 item 3; Case 1 text")
    dT, dTc, d = (sp.Function(n)(t) for n in (r"\delta_T", r"\delta_{T_c}", "d"))
    ledger.given("equations of motion", "Fig. 6, Fig. 13", [
        sp.Eq(dT.diff(t), -a * dT + a * dTc), sp.Eq(d.diff(t, 2), Z_w * d.diff(t) - Z_dT * dT)])
    laplace = [sp.Eq(s * _dT, -a * _dT + a * _dTc), sp.Eq(s**2 * _d, Z_w * s * _d - Z_dT * _dT)]
    ledger.given("Laplace transform, zero initial conditions", "Case 1 text", laplace)
    ledger.mark("case1.plant")  # the printed s-domain equations are compared with this step
    sol = sp.solve(laplace, [_dT, _d], dict=True)[0]
    ledger.step("eliminate $\\delta_T$: $G(s) = d/\\delta_{T_c}$", "Case 1 text",
                sp.Eq(sp.Function("G")(s), plant_G()), sp.Eq(sp.Function("G")(s), sol[_d] / _dTc))
    result.ledgers.append(ledger)
    where = "Sec. III, Case 1: s-domain equations of the plant"
    result.formula_checks += [
        check_formula("case1.plant.engine", where, "engine equation in s",
                      sp.Eq(s * _dT, -a * _dT + _dTc), laplace[0],
                      readings=((sp.Eq(s * _dT, -a * _dT + a * _dTc), "the factor a before delta_Tc lost"),)),
        check_formula("case1.plant.airframe", where, "airframe equation in s",
                      sp.Eq(s**2 * _d, Z_w * _d - Z_dT * _dT), laplace[1],
                      readings=((sp.Eq(s**2 * _d, Z_w * s * _d - Z_dT * _dT), "the factor s before d lost"),)),
    ]
    return plant_G()


def _printed_gm0(sign_of_constant: int) -> sp.Expr:
    """The report's partial fractions of (GM_0)^T; it prints (a + Z_w) in the constant."""
    return a * Z_dT * ((a + sign_of_constant * Z_w) / (a**2 * Z_w**2) + (T / (a * Z_w)) / (z - 1)
                       + ((z - 1) / (a**2 * (a + Z_w))) / (z - sp.exp(-a * T))
                       - ((z - 1) / (Z_w**2 * (a + Z_w))) / (z - sp.exp(Z_w * T)))


def _gm0_ledger(result: CaseResult, G: sp.Expr) -> sp.Expr:
    ledger = Ledger("$(GM_0)^T$ by residues, then numerically by three routes", "Case 1 text; Appendix")
    exact = zoh.zoh_residues(G, s, z, T)
    terms = zoh.zoh_partial_fractions(G, s, z, T)
    gm0 = sp.Function(r"(GM_0)^T")(z)
    ledger.step("residues of $G(s)/s \\cdot z/(z - e^{sT})$, times $(1 - z^{-1})$: partial fractions",
                "Case 1 text; Refs. 1, 2", sp.Eq(gm0, sp.Add(*terms, evaluate=False)), sp.Eq(gm0, exact))
    ledger.mark("case1.gm0.partial_fractions")
    result.formula_checks.append(check_formula(
        "case1.gm0.partial_fractions", "Sec. III, Case 1: (GM_0)^T partial fractions",
        "(GM_0)^T in a, Z_w, Z_deltaT, T", _printed_gm0(+1), sp.Add(*terms),
        readings=((_printed_gm0(-1), "sign lost: (a - Z_w) printed as (a + Z_w)"),)))
    values = seed_parameters()
    gm0_num = numeric(exact, values)
    ledger.step("substitute the stated values (exact rationals)", "Case 1 text",
                sp.Eq(gm0, sp.cancel(gm0_num)), sp.Eq(gm0, numeric(sp.Add(*terms), values)))
    ledger.mark("case1.gm0")  # its gain, zeros and poles are the checked values
    num_s, den_s = (sp.Poly(q, s) for q in sp.fraction(sp.cancel(numeric(G, values))))
    tf_s = ([float(c) for c in num_s.all_coeffs()], [float(c) for c in den_s.all_coeffs()])
    Tf = float(values[T])
    reference = zoh.tf_coeffs(gm0_num)
    for route, fn in (("Appendix algorithm A-4, A-11 to A-14", zoh.zoh_appendix),
                      ("scipy.signal.cont2discrete", zoh.zoh_scipy)):
        coeffs = fn(*tf_s, Tf)
        ledger.cross_check(f"$(GM_0)^T$ coefficients by the {route}", "Appendix; Eq. A-10", gm0_num,
                           [*coeffs[0], *coeffs[1]], [*reference[0], *reference[1]], "coefficients", route)
    result.ledgers.append(ledger)
    result.add_form("gm0", "(GM_0)^T", *coefficients(gm0_num))
    return gm0_num


def derive() -> CaseResult:
    """All of Case 1: ledgers, seed-notation forms and the computed quantities."""
    result = CaseResult("case1")
    values = seed_parameters()
    result.computed["case1.K"] = float(values[sp.Symbol("K", positive=True)])
    G = _plant_ledger(result)
    gm0 = _gm0_ledger(result, G)
    ledger = Ledger("$\\left[1 + G_1 (GM_0)^T\\right]^{-1}$ (Eq. 15)", "Eq. 15; Case 1 text")
    G1 = numeric(controller_G1(), values)
    S = sensitivity(G1, gm0)
    sens = sp.Symbol(r"[1 + G_1^T (GM_0)^T]^{-1}")
    ledger.step("combine with $G_1$ (stated values)", "Eq. 15", sp.Eq(sens, S),
                sp.Eq(sens, 1 / (1 + G1 * gm0)))
    ledger.mark("case1.sens")
    # independent of sympy: G_1's coefficients and scipy's (GM_0)^T, combined pointwise
    Tf = float(values[T])
    num_s, den_s = (sp.Poly(q, s).all_coeffs() for q in sp.fraction(sp.cancel(numeric(G, values))))
    gm0_scipy = zoh.zoh_scipy([float(c) for c in num_s], [float(c) for c in den_s], Tf)
    points = unit_circle_points()
    g1, loop = factor_values([coefficients(G1)], points), factor_values([coefficients(G1), gm0_scipy], points)
    closed = 1 / (1 + loop)
    # dS = -S^2 G_1 d(GM_0): scipy's coefficients' error through the evaluation's condition
    tolerance = bounded("closed-loop evaluation", np.abs(closed) ** 2 * np.abs(g1) * evaluation_error(*gm0_scipy, points),
                        closed, "the coefficient evaluation's bound on $(GM_0)^T$ times $|S^2 G_1|$, relative to the "
                        "largest $|S|$")
    ledger.cross_check("frequency response: $G_1$ and scipy's $(GM_0)^T$ combined pointwise", "Eq. 15", S,
                       closed, frequency_values(S, points), tolerance, "numpy + scipy.signal.cont2discrete")
    result.ledgers.append(ledger)
    result.add_form("sens", "[1 + G_1^T (GM_0)^T]^{-1}", *coefficients(S), closed_loop=True)
    result.expressions.update(G1=G1, GM0=gm0, S=S)
    return result
