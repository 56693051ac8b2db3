"""The seed's factored notation: gain × d.dddd×10^k, real roots (z − p), pairs [a; b]_z.

The seed writes a complex pair as ``[a; b]_z ≜ z² + 2ab z + b²`` (footnote to Case 1),
so for a root r = b e^{±jθ}: b = |r| and a = −Re(r)/|r|.  :func:`seed_form` factors a
numeric rational function into that notation; the printing goes through sympy's LaTeX
printer, extended by the two factor classes below.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from .printing import Math, to_latex
from .symbols import z

__all__ = ["SeedForm", "seed_form", "pair_of_root"]

_DIGITS = 5
#: A computed pair closer than this (relative) to the real axis is a double real root split
#: by rounding: np.roots separates a double root by about sqrt(eps) |p| ~ 1e-8 |p|.
_DOUBLE_ROOT = 1e-6


def _num(x: float) -> str:
    if round(x) != 0 and abs(x - round(x)) < 1e-9:
        return str(int(round(x)))
    return f"{x:#.{_DIGITS}g}" if abs(x) >= 1e-4 else f"{x:.{_DIGITS - 1}e}"


class RealFactor(sp.Function):
    """(z − p) with p printed to the seed's five significant digits."""

    nargs = 1

    def _latex(self, printer, exp=None):
        p = float(self.args[0])
        text = rf"\left(z {'-' if p >= 0 else '+'} {_num(abs(p))}\right)"
        return text if exp is None else f"{text}^{{{exp}}}"


class PairFactor(sp.Function):
    """[a; b]_z = z² + 2ab z + b² (the seed's shorthand for a complex pair)."""

    nargs = 2

    def _latex(self, printer):
        return rf"\left[{_num(float(self.args[0]))};\ {_num(float(self.args[1]))}\right]_z"


def pair_of_root(root: complex) -> tuple[float, float]:
    """(a, b) of the seed's [a; b]_z for a complex root."""
    b = abs(root)
    return -root.real / b, b


@dataclass(frozen=True)
class SeedForm:
    """A rational function as the seed prints it: gain, powers of z, real roots and pairs."""

    gain: float
    zeros_at_origin: int
    poles_at_origin: int
    zeros: tuple[float, ...]
    poles: tuple[float, ...]
    zero_pairs: tuple[tuple[float, float], ...]
    pole_pairs: tuple[tuple[float, float], ...]

    @property
    def is_zero(self) -> bool:
        return self.gain == 0.0

    def _side(self, at_origin, reals, pairs):
        factors = [z**at_origin] if at_origin else []
        # a repeated real root prints once with its power, (z - p)^2, as printed alike
        counts: dict[str, list] = {}
        for p in reals:
            counts.setdefault(_num(p), []).append(p)
        factors += [RealFactor(sp.Float(ps[0], 15)) ** len(ps) if len(ps) > 1 else RealFactor(sp.Float(ps[0], 15))
                    for ps in counts.values()]
        factors += [PairFactor(sp.Float(a, 15), sp.Float(b, 15)) for a, b in pairs]
        return sp.Mul(*factors, evaluate=False) if factors else sp.Integer(1)

    def math(self, show_gain: bool = True) -> Math:
        if self.is_zero:
            return Math("0")
        mantissa, exponent = f"{self.gain:.4e}".split("e")
        num = self._side(self.zeros_at_origin, self.zeros, self.zero_pairs)
        den = self._side(self.poles_at_origin, self.poles, self.pole_pairs)
        gain = rf"{mantissa} \times 10^{{{int(exponent)}}}" if int(exponent) else mantissa
        frac = rf"\frac{{{to_latex(num)}}}{{{to_latex(den)}}}"
        unity = abs(self.gain - 1.0) < 1e-12
        return Math(rf"{gain}\,{frac}" if show_gain and not unity else frac)


def _split(coeffs: np.ndarray):
    coeffs = np.trim_zeros(np.asarray(coeffs, dtype=float), "f")
    if coeffs.size == 0:
        return 0.0, 0, (), ()
    at_origin = 0
    while coeffs.size > 1 and coeffs[-1] == 0.0:  # exact zeros only: z^k is structural
        coeffs, at_origin = coeffs[:-1], at_origin + 1
    roots = np.roots(coeffs) if coeffs.size > 1 else np.array([])
    real = [abs(r.imag) <= _DOUBLE_ROOT * max(1.0, abs(r)) for r in roots]
    reals = tuple(sorted(float(r.real) for r, is_real in zip(roots, real) if is_real))
    pairs = tuple(sorted(pair_of_root(complex(r)) for r, is_real in zip(roots, real) if r.imag > 0 and not is_real))
    return coeffs[0], at_origin, reals, pairs


def seed_form(num: np.ndarray, den: np.ndarray) -> SeedForm:
    r"""Factor ``num/den`` (coefficients, highest power first) into the seed's notation.

    An identically zero ``num`` gives the zero form (gain 0, printed ``0``); a double real
    root prints as (z - p)^2.

    >>> print(seed_form(np.array([1.0, -1.0]), np.array([1.0, -1.0, 0.25])).math().tex)
    \frac{\left(z - 1\right)}{\left(z - 0.50000\right)^{2}}
    >>> print(seed_form(np.array([0.0]), np.array([1.0, 2.0])).math().tex)
    0
    """
    lead_n, zn, zeros, zpairs = _split(num)
    lead_d, zd, poles, ppairs = _split(den)
    if lead_n == 0.0:
        return SeedForm(0.0, 0, 0, (), (), (), ())
    common = min(zn, zd)
    return SeedForm(lead_n / lead_d, zn - common, zd - common, zeros, poles, zpairs, ppairs)
