"""Loop algebra: series products and closed loops, symbolically and by a numeric route.

Symbolic forms come from sympy (``cancel``).  The independent numeric route never
expands a polynomial: it evaluates each factor's own coefficients at points on the unit
circle and combines the complex values pointwise, so its accuracy is that of the
factors; the symbolic result is evaluated there with 30-digit arithmetic.  Both go
through the numeric boundary, :mod:`derivations.core.numeric`.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..core.symbols import z
from ..core.numeric import evaluate, product_values

__all__ = ["series", "closed_loop", "sensitivity", "unit_circle_points", "frequency_values",
           "factor_values"]


def series(*factors) -> sp.Expr:
    """The product of transfer functions, as one cancelled rational function."""
    return sp.cancel(sp.Mul(*factors))


def _fraction(G):
    return sp.fraction(sp.cancel(sp.together(G)))


# Built from coprime numerators and denominators rather than by cancel(G/(1 + G)):
# sympy's cancel sees e^{aT} and e^{-aT} as unrelated generators and can leave a
# spurious common factor (z - e^{-aT}) standing in both.
def closed_loop(G) -> sp.Expr:
    """G/(1 + G) = N/(D + N): unity feedback around the open loop G = N/D (Cases 2 and 3)."""
    N, D = _fraction(G)
    return N / sp.expand(D + N)


def sensitivity(G1, GM0) -> sp.Expr:
    """[1 + G_1 (GM_0)^T]^{-1} = D_1 D_0/(D_1 D_0 + N_1 N_0) (Eq. 15, Case 1)."""
    (N1, D1), (N0, D0) = _fraction(G1), _fraction(GM0)
    return sp.expand(D1 * D0) / sp.expand(D1 * D0 + N1 * N0)


def unit_circle_points(count: int = 17) -> np.ndarray:
    """Points e^{jωT} for ωT in (0, π), avoiding z = 1 where integrators have poles."""
    return np.exp(1j * np.linspace(0.05, np.pi - 0.05, count))


def frequency_values(expr, points=None) -> np.ndarray:
    """A numeric sympy expression in z evaluated at ``points`` with 30-digit arithmetic."""
    return evaluate(expr, z, unit_circle_points() if points is None else points, dps=30)


def factor_values(tfs, points=None) -> np.ndarray:
    """The product of transfer functions given as ``(num, den)`` coefficient arrays, pointwise."""
    return product_values(tfs, unit_circle_points() if points is None else points)
