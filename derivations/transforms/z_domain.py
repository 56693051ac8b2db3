"""The z-domain: the index labels become powers of z, and the equations are solved.

Section II.D, step 2: "write the z-transform equations using the index labels to
determine the exponent of z" -- n+1 -> z, n -> z^0, n-1 -> z^{-1} (zero initial
values).  The results are Tables 11 and 14; :mod:`derivations.loops.solve` solves them.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..difference.rules import ComputerEquations, DifferenceEquation
from ..core.printing import Math
from ..difference.signals import n
from ..core.symbols import z

__all__ = ["ZEquation", "to_z", "z_display", "z_equations"]


class _Shifted(sp.Function):
    """Display only: z^k x, printed with z first as the seed writes it (``ze = d_c - d``)."""

    nargs = 2

    def _latex(self, printer):
        x, k = self.args
        power = "z" if k == 1 else "z^{%s}" % printer._print(k)
        return f"{power} {printer._print(x)}"


def _offset(idx: sp.Indexed) -> int:
    k = sp.simplify(idx.indices[0] - n)
    if not k.is_integer:
        raise ValueError(f"index {idx.indices[0]} is not n + integer")
    return int(k)


def to_z(expr):
    """x_{n+k} -> z^k X(z), the seed's index-to-power mapping (zero initial values)."""
    return expr.xreplace({q: z ** _offset(q) * q.base.label for q in expr.atoms(sp.Indexed)})


def z_display(expr) -> Math:
    """The mapped equation printed as the seed prints Tables 11 and 14 (z before the signal)."""
    shown = expr.xreplace({q: (q.base.label if _offset(q) == 0 else _Shifted(q.base.label, _offset(q)))
                           for q in expr.atoms(sp.Indexed)})
    return Math.of(shown)


@dataclass(frozen=True)
class ZEquation:
    """A difference equation mapped to the z-domain."""

    source: DifferenceEquation
    equation: sp.Eq

    @property
    def math(self) -> Math:
        return z_display(self.source.equation)


def z_equations(ce: ComputerEquations) -> list[ZEquation]:
    """Every difference equation of a processor in the z-domain (Tables 11, 14)."""
    return [ZEquation(q, sp.Eq(to_z(q.equation.lhs), to_z(q.equation.rhs), evaluate=False))
            for q in ce.equations]
