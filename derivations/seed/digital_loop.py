"""Cases 2 and 3: the simulated loop closed around a product of program transfer functions.

Both cases write the open loop as a product of the z-domain transfer functions of the
subroutines (after Tables 11 and 14), G(z) = (delta_Tc/(d_c - d)) (delta_T/delta_Tc)
(d''/delta_T) (d'/d'') (d/d'), and close it by unity feedback, d = M_0 [1 + G]^{-1} G d_c^T.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from .case_result import CaseResult
from ..core.agreement import bounded, product_error
from ..core.ledger import Ledger
from ..loops.algebra import closed_loop, frequency_values, series, unit_circle_points
from .parameters import numeric, seed_parameters
from ..core.numeric import coefficients
from ..core.symbols import z

__all__ = ["derive_unity_loop"]


def derive_unity_loop(key: str, title: str, factors: list[tuple[str, sp.Expr]], cite: str) -> CaseResult:
    """Ledger and seed-notation results of G(z) = product of ``factors`` and G/(1+G).

    ``factors`` are ``(name, transfer function)`` pairs as the report prints them; the
    numeric route multiplies their numpy coefficient arrays separately from sympy.
    """
    result = CaseResult(key)
    values = seed_parameters()
    ledger = Ledger(f"{title}: G(z) and G/(1 + G)", cite)
    ledger.given("the subroutines' z-domain transfer functions", cite,
                 [sp.Eq(sp.Symbol(name), tf) for name, tf in factors])
    G_sym = sp.Function("G")(z)
    product = sp.Mul(*[tf for _, tf in factors])
    G = ledger.step("multiply and cancel", cite, sp.Eq(G_sym, sp.factor(series(product))),
                    sp.Eq(G_sym, product)).rhs
    G_num = numeric(G, values)
    ledger.step("substitute the stated values", "Case 1 values; T_L inferred", sp.Eq(G_sym, sp.cancel(G_num)),
                sp.Eq(G_sym, numeric(product, values)))
    ledger.mark(f"{key}.G")  # G(z)'s printed gain, zeros and poles are compared with this step
    points = unit_circle_points()
    g, error = product_error([coefficients(numeric(tf, values)) for _, tf in factors], points)
    why = "each factor's coefficient evaluation bound, relative, summed over the factors"
    ledger.cross_check("frequency response of G: the factors evaluated separately, multiplied pointwise",
                       cite, G_num, g, frequency_values(G_num, points), bounded("factor evaluation", error, g, why),
                       "numpy, factor by factor")
    CL = closed_loop(G_num)
    cl_sym = sp.Symbol(r"\frac{G}{1 + G}")
    ledger.step("close the loop: G/(1 + G)", "d = M_0 [1 + G]^{-1} G d_c^T", sp.Eq(cl_sym, CL),
                sp.Eq(cl_sym, G_num / (1 + G_num)))
    ledger.mark(f"{key}.CL")
    ledger.cross_check("frequency response of G/(1 + G), pointwise from the factors", cite, CL,
                       g / (1 + g), frequency_values(CL, points),
                       bounded("factor evaluation", error / np.abs(1 + g) ** 2, g / (1 + g),
                               f"{why}, through $d(G/(1 + G)) = dG/(1 + G)^2$"), "numpy, factor by factor")
    result.ledgers.append(ledger)
    result.add_form("G", "G(z)", *coefficients(G_num))
    result.add_form("CL", "G(z)/[1 + G(z)]", *coefficients(CL), closed_loop=True)
    result.expressions.update(G=G, G_numeric=G_num, closed_loop=CL)
    return result
