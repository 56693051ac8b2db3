"""The z-domain: the index labels become powers of z, and the equations are solved.

Section II.D, step 2: "write the z-transform equations using the index labels to
determine the exponent of z" -- n+1 -> z, n -> z^0, n-1 -> z^{-1} (zero initial
values).  The results are Tables 11 and 14.  The equations are then linear in the
signals with coefficients rational in z (and in e^{-aT} ...), so a sympy linear solve
gives each computed signal in terms of the processor's inputs; the solve is verified by
substituting it back.

Terms free of signals (the frame clock's ``TIME=TIME+DT`` gives zt = t + T) set an
operating point, not a signal path: the transfer functions use the equations' linear part,
recorded as its own step.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import sympy as sp

from .difference_equations import ComputerEquations, DifferenceEquation
from .ledger import Ledger
from .printing import Math
from .signals import n
from .symbols import z

__all__ = ["ZEquation", "to_z", "z_display", "z_equations", "linear_part", "solve_linear",
           "solve_numeric", "canonical", "presented", "impulse_coefficients", "LONG"]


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


def linear_part(eq: sp.Eq, signals) -> sp.Eq:
    """The equation without its signal-free terms (the operating point)."""
    zero = {q: 0 for q in signals}
    return sp.Eq(eq.lhs - eq.lhs.xreplace(zero), eq.rhs - eq.rhs.xreplace(zero), evaluate=False)


def _generic(exprs):
    """Replace non-rational atoms (e^{aT}, sqrt(2) ...) by dummy symbols.

    With them the coefficients live in a field of rational functions over the integers,
    where sympy's polynomial matrices solve and reduce quickly and exactly; the identities
    proved there hold for every value of the atoms, so in particular for theirs.  An
    exponential is split by the terms of its exponent and each term's sign is taken out
    (e^{-aT + Z_w T} -> q_1^{-1} q_2), so that e^{-aT} and e^{aT} share one symbol.
    Returns ``(forward, backward)``: atom -> expression in the dummies, dummy -> atom.
    """
    atoms = set()
    for e in exprs:
        e = sp.sympify(e)
        atoms |= e.atoms(sp.Function) | e.atoms(sp.NumberSymbol)
        atoms |= {q for q in e.atoms(sp.Pow) if not q.exp.is_Integer}
    backward, by_atom = {}, {}

    def dummy(atom):
        if atom not in by_atom:
            by_atom[atom] = sp.Dummy(f"c{len(by_atom)}")
            backward[by_atom[atom]] = atom
        return by_atom[atom]

    forward = {}
    for atom in sorted(atoms, key=sp.default_sort_key):
        if isinstance(atom, sp.exp):
            value = sp.Integer(1)
            for term in sp.Add.make_args(sp.expand(atom.args[0])):
                if term.could_extract_minus_sign():
                    value /= dummy(sp.exp(-term))
                else:
                    value *= dummy(sp.exp(term))
            forward[atom] = value
        else:
            forward[atom] = dummy(atom)
    return forward, backward


def canonical(expr) -> sp.Expr:
    """``expr`` as one cancelled fraction, reduced with its non-rational atoms held as symbols."""
    return _canonical(sp.sympify(expr))


@functools.lru_cache(maxsize=1024)
def _canonical(expr):
    forward, backward = _generic([expr])
    return sp.cancel(sp.together(expr.xreplace(forward))).xreplace(backward)


@functools.lru_cache(maxsize=1024)
def _shown(c):
    """The factored form of a cancelled fraction and whether it is short enough to print."""
    f = sp.factor(c)
    return f, len(sp.latex(f)) <= LONG


#: Longer formulas (LaTeX characters, cancelled) are shown as N(z)/D(z) with N and D
#: written out, so that the printed sums can break across lines.
LONG = 420


def presented(label, expr) -> list[sp.Eq]:
    """``label = expr`` as the report shows it: factored, or as N(z)/D(z) when that is long.

    A long rational function is shown as ``label = N(z)/D(z)``, ``N(z) = ...``,
    ``D(z) = ...`` from its cancelled form, so that the printed sums can break across
    lines.  The form depends only on the function, so two equal expressions are
    presented alike and a ledger step can compare them.
    """
    c = canonical(expr)
    f, short = _shown(c)
    if short:
        return [sp.Eq(label, f, evaluate=False)]
    num, den = sp.fraction(c)
    N, D = sp.Symbol("N(z)"), sp.Symbol("D(z)")
    return [sp.Eq(label, N / D, evaluate=False), sp.Eq(N, num, evaluate=False), sp.Eq(D, den, evaluate=False)]


def solve_numeric(equations: list[sp.Eq], unknowns: list[sp.Symbol]) -> list[sp.Expr]:
    """Solve linear equations (no ledger): cancelled fractions, for numeric routes."""
    residuals = [sp.sympify(q.lhs - q.rhs) for q in equations]
    forward, backward = _generic(residuals)
    A, b = sp.linear_eq_to_matrix([r.xreplace(forward) for r in residuals], unknowns)
    from sympy.polys.matrices.exceptions import DMError

    try:
        solved = _domain_solve(A, b, "lu")
    except (ZeroDivisionError, DMError) as exc:
        raise ValueError(f"the equations have no unique solution: {exc!r}") from None
    return [sp.cancel(v).xreplace(backward) for v in solved]


def _domain_solve(A: sp.Matrix, b: sp.Matrix, method: str):
    from sympy.polys.matrices import DomainMatrix

    M = DomainMatrix.from_Matrix(A.row_join(b))
    if method == "lu":
        M = M.convert_to(M.domain.get_field())
        return list(M[:, :A.cols].lu_solve(M[:, A.cols:]).to_Matrix())
    num, den = M[:, :A.cols].solve_den(M[:, A.cols:], method="rref")   # fraction-free
    return [q / M.domain.to_sympy(den) for q in num.to_Matrix()]


def solve_linear(ledger: Ledger, equations: list[sp.Eq], unknowns: list[sp.Symbol], show: list[sp.Symbol],
                 action: str, cite: str) -> dict[sp.Symbol, sp.Expr]:
    """Solve linear z-domain equations for ``unknowns``; record and verify the solve.

    Two ledger steps: the solution for the signals in ``show`` (LU solve over the field of
    rational functions, checked against fraction-free Gauss-Jordan elimination), and the
    substitution of the whole solution back into every equation, each residual reducing
    to zero.

    Raises
    ------
    ValueError
        The equations have no unique solution.
    """
    residuals = [q.lhs - q.rhs for q in equations]
    forward, backward = _generic(residuals)
    generic = [sp.sympify(r).xreplace(forward) for r in residuals]
    A, b = sp.linear_eq_to_matrix(generic, unknowns)
    from sympy.polys.matrices.exceptions import DMError

    try:
        by_lu = _domain_solve(A, b, "lu")
        by_rref = _domain_solve(A, b, "rref")
    except (ZeroDivisionError, ValueError, DMError) as exc:
        raise ValueError(f"the equations have no unique solution: {exc!r}") from None
    # factored only where shown (factoring is for the reader, and costs)
    solution = {u: (sp.factor(v) if u in show else v).xreplace(backward) for u, v in zip(unknowns, by_lu)}
    check = {u: sp.cancel(v).xreplace(backward) for u, v in zip(unknowns, by_rref) if u in show}
    ledger.step(action + " (LU solve over the rational functions; fraction-free Gauss-Jordan as the check)",
                cite, [q for u in show for q in presented(u, solution[u])],
                [q for u in show for q in presented(u, check[u])])
    # in the generic field (atoms as symbols): the identities hold for every value of the atoms
    generic_solution = dict(zip(unknowns, by_lu))
    back = [r.xreplace(generic_solution) for r in generic]
    ledger.step(f"substitute the solution back into the {len(equations)} equations: every residual is zero",
                cite, sp.zeros(1, len(back)), sp.Matrix([back]))
    return solution


def impulse_coefficients(H, frames: int, var=z, digits: int = 40) -> np.ndarray:
    """h_0 ... h_{frames-1} of H(z) = sum h_k z^{-k} (numeric H, proper), by long division.

    The division runs in ``digits``-digit arithmetic: coefficient forms with poles crowded
    near z = 1 are ill conditioned, and double precision would lose digits here that the
    comparison with the executed programs must not be charged for.
    """
    import mpmath

    H = sp.sympify(H)
    forward, backward = _generic([H])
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
