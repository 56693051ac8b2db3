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


def _num(x: float) -> str:
    if round(x) != 0 and abs(x - round(x)) < 1e-9:
        return str(int(round(x)))
    return f"{x:#.{_DIGITS}g}" if abs(x) >= 1e-4 else f"{x:.{_DIGITS - 1}e}"


class RealFactor(sp.Function):
    """(z − p) with p printed to the seed's five significant digits."""

    nargs = 1

    def _latex(self, printer):
        p = float(self.args[0])
        return rf"\left(z {'-' if p >= 0 else '+'} {_num(abs(p))}\right)"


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

    def _side(self, at_origin, reals, pairs):
        factors = [z**at_origin] if at_origin else []
        factors += [RealFactor(sp.Float(p, 15)) for p in reals]
        factors += [PairFactor(sp.Float(a, 15), sp.Float(b, 15)) for a, b in pairs]
        return sp.Mul(*factors, evaluate=False) if factors else sp.Integer(1)

    def math(self, show_gain: bool = True) -> Math:
        mantissa, exponent = f"{self.gain:.4e}".split("e")
        num = self._side(self.zeros_at_origin, self.zeros, self.zero_pairs)
        den = self._side(self.poles_at_origin, self.poles, self.pole_pairs)
        gain = rf"{mantissa} \times 10^{{{int(exponent)}}}" if int(exponent) else mantissa
        frac = rf"\frac{{{to_latex(num)}}}{{{to_latex(den)}}}"
        unity = abs(self.gain - 1.0) < 1e-12
        return Math(rf"{gain}\,{frac}" if show_gain and not unity else frac)


def _split(coeffs: np.ndarray):
    coeffs = np.trim_zeros(np.asarray(coeffs, dtype=float), "f")
    at_origin = 0
    while coeffs.size > 1 and coeffs[-1] == 0.0:  # exact zeros only: z^k is structural
        coeffs, at_origin = coeffs[:-1], at_origin + 1
    roots = np.roots(coeffs) if coeffs.size > 1 else np.array([])
    reals = tuple(sorted(float(r.real) for r in roots if abs(r.imag) <= 1e-9 * max(1.0, abs(r))))
    pairs = tuple(sorted(pair_of_root(complex(r)) for r in roots if r.imag > 1e-9 * max(1.0, abs(r))))
    return coeffs[0], at_origin, reals, pairs


def seed_form(num: np.ndarray, den: np.ndarray) -> SeedForm:
    """Factor ``num/den`` (coefficients, highest power first) into the seed's notation."""
    lead_n, zn, zeros, zpairs = _split(num)
    lead_d, zd, poles, ppairs = _split(den)
    common = min(zn, zd)
    return SeedForm(lead_n / lead_d, zn - common, zd - common, zeros, poles, zpairs, ppairs)
