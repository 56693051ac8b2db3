"""The one symbolic-to-numeric boundary: sympy results become numbers here, and only here.

"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ..core.symbols import z
from ..core.algebra import generic_atoms

__all__ = ["impulse_coefficients"]


def impulse_coefficients(H, frames: int, var=z, digits: int = 40) -> np.ndarray:
    """h_0 ... h_{frames-1} of H(z) = sum h_k z^{-k} (numeric H, proper), by long division.

    The division runs in ``digits``-digit arithmetic: coefficient forms with poles crowded
    near z = 1 are ill conditioned, and double precision would lose digits here that the
    comparison with the executed programs must not be charged for.
    """
    import mpmath

    H = sp.sympify(H)
    forward, backward = generic_atoms([H])
    num, den = sp.fraction(sp.cancel(sp.together(H.xreplace(forward))))
    pn, pd = sp.Poly(num, var), sp.Poly(den, var)
    if pn.free_symbols - {var} - set(backward) or pd.free_symbols - {var} - set(backward):
        raise ValueError(f"H has symbols other than {var}: not numeric")
    if pn.is_zero:
        return np.zeros(frames)
    if pn.degree() > pd.degree():
        raise ValueError("not proper: the response would precede its input")
    with mpmath.workdps(digits):
        d = [mpmath.mpf(str(sp.N(q.xreplace(backward), digits))) for q in pd.all_coeffs()]
        c = [mpmath.mpf(str(sp.N(q.xreplace(backward), digits))) for q in pn.all_coeffs()]
        c = [mpmath.mpf(0)] * (len(d) - len(c)) + c
        h = []
        for k in range(frames):
            acc = c[k] if k < len(c) else mpmath.mpf(0)
            for i in range(1, min(k, len(d) - 1) + 1):
                acc -= d[i] * h[k - i]
            h.append(acc / d[0])
        return np.array([float(q) for q in h])
