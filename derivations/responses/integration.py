"""Numerical integration as an advanced z-transform: Eq. 10's recursion, Table 1's FORTRAN.

G(z, Δ) of the integrator G(s) = 1/s (:func:`integrator_z`, Eq. 9) is read back as a
recursion by its coefficients (:func:`recursion`, Eq. 10), and the recursion printed as a
FORTRAN statement (:func:`fortran_statement`, Table 1).  Table 1's printed statements and
names are the seed's (:mod:`derivations.seed.integration_tables`).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from ..transforms.advanced_z import advanced_z
from ..core.symbols import Delta, T, n, s, z

__all__ = ["n", "x", "y", "integrator_z", "Recursion", "recursion", "integration_recursion", "from_recursion",
           "fortran_statement", "DELTA_EQ13", "TABLE1_DELTAS"]

#: Frame index and the input/output sequences of Eq. 10.
x, y = sp.IndexedBase("x"), sp.IndexedBase("y")

#: Eq. 13's advance ratio, exact.
DELTA_EQ13 = sp.Rational(1, 2) + 1 / sp.pi
#: Table 1's advance ratios, then Eq. 13's fifth value (not a row of Table 1).
TABLE1_DELTAS = (sp.Integer(0), sp.Rational(1, 2), sp.Integer(1), sp.Rational(3, 2), DELTA_EQ13)
def integrator_z(delta=Delta) -> sp.Expr:
    """G(z, Δ) of the ZOH integrator, M0(s)/s advanced by ΔT (Eqs. 8-9)."""
    return advanced_z(1 / s, delta)


@dataclass(frozen=True)
class Recursion:
    """sum_i a_i y_{n+i} = sum_i b_i x_{n+i}, with a_d = 1 (d = order)."""

    a: tuple
    b: tuple

    @property
    def order(self) -> int:
        return len(self.a) - 1

    def equation(self) -> sp.Eq:
        """y_{n+d} = -sum_{i<d} a_i y_{n+i} + sum_i b_i x_{n+i} (Eq. 10 for the integrator)."""
        d = self.order
        rhs = (-sp.Add(*[self.a[i] * y[n + i] for i in range(d)])
               + sp.Add(*[self.b[i] * x[n + i] for i in range(len(self.b))]))
        return sp.Eq(y[n + d], rhs)


def recursion(Gz) -> Recursion:
    """The recursion of Y(z) = G(z) X(z), read from the coefficients of G(z) (Eq. 10).

    D(z) Y = N(z) X with z^i read as the index shift n -> n + i (zero initial conditions).
    """
    num, den = sp.fraction(sp.cancel(sp.together(sp.sympify(Gz))))
    pn, pd = sp.Poly(num, z), sp.Poly(den, z)
    if pn.degree() > pd.degree():
        raise ValueError(f"recursion: G(z) = {Gz} is improper; its recursion would need future inputs")
    lead = pd.LC()
    a = tuple(sp.factor(pd.coeff_monomial(z ** i) / lead) for i in range(pd.degree() + 1))
    b = tuple(sp.factor(pn.coeff_monomial(z ** i) / lead) for i in range(pd.degree() + 1))
    return Recursion(a, b)


def integration_recursion(delta) -> Recursion:
    """Eq. 10 for one advance ratio: read from the symbolic G(z, Δ), then Δ substituted.

    Substituting after the reading keeps float advance ratios (an optimizer's Δ) from
    spoiling the exact cancellation of G(z, Δ)'s common factors.
    """
    rec = _symbolic_recursion()
    value = sp.sympify(delta)
    return Recursion(tuple(c.subs(Delta, value) for c in rec.a), tuple(c.subs(Delta, value) for c in rec.b))


@lru_cache(maxsize=1)
def _symbolic_recursion() -> Recursion:
    """Eq. 10 read from G(z, Δ) with Δ a symbol: the same for every advance ratio, so read once
    (a correction's optimizer asks for dozens of ratios; sympy expressions are immutable)."""
    return recursion(integrator_z(Delta))


def from_recursion(rec: Recursion) -> sp.Expr:
    """G(z) = sum b_i z^i / sum a_i z^i: the z-transform of the recursion (shift theorem)."""
    return sp.cancel(sp.Add(*[c * z ** i for i, c in enumerate(rec.b)])
                     / sp.Add(*[c * z ** i for i, c in enumerate(rec.a)]))


def _term(coeff, name: str, digits: int) -> str:
    """|coeff| * name in FORTRAN: 'X', '3*X', 'X/2', '3*X/2' or '0.635700*X'."""
    c = abs(coeff)
    if c.is_Rational:
        p, q = int(c.p), int(c.q)
        head = name if p == 1 else f"{p}*{name}"
        return head if q == 1 else f"{head}/{q}"
    return f"{float(c):.{digits}f}*{name}"


def fortran_statement(rec: Recursion, names: tuple[str, str, str] = ("Y", "X", "XPAST"),
                      digits: int = 6, step=T) -> str:
    """Table 1's FORTRAN statement for a first-order integration recursion.

    ``rec`` must read y_{n+1} = y_n + step (c1 x_{n+1} + c0 x_n) with numeric c1, c0; X is
    the present integrand x_{n+1}, XPAST its first past value x_n (Table 1 footnote).
    Rational coefficients print as fractions, others with ``digits`` decimals.

    Examples
    --------
    >>> from sympy import Rational
    >>> fortran_statement(integration_recursion(Rational(3, 2)))
    'Y = Y + T * (3*X/2 - XPAST/2)'
    """
    if rec.order != 1 or rec.a != (-1, 1):
        raise ValueError(f"fortran_statement: not an integration y_(n+1) = y_n + ...: a = {rec.a}")
    coeffs = [sp.simplify(rec.b[1] / step), sp.simplify(rec.b[0] / step)]
    if any(not c.is_number for c in coeffs):
        raise ValueError(f"fortran_statement: coefficients {coeffs} are not numbers (Δ symbolic?)")
    out, yname = [], names[0]
    for c, name in zip(coeffs, names[1:]):
        if c == 0:
            continue
        text, negative = _term(c, name, digits), bool(c < 0)
        if out:
            out.append(f"{'-' if negative else '+'} {text}")
        else:
            out.append(f"-{text}" if negative else text)
    if not out:
        return f"{yname} = {yname}"
    body = out[0] if len(out) == 1 and coeffs.count(1) == 1 else "(" + " ".join(out) + ")"
    return f"{yname} = {yname} + {sp.sstr(step)} * {body}"
