"""Solving the z-domain equations: exact linear algebra over the rational functions of z.

The equations of Tables 11 and 14 are linear in the signals with coefficients rational in
z (and in e^{-aT} ...), so a sympy linear solve gives each computed signal in terms of the
processor's inputs; the solve is verified by substituting it back (Sec. II.D, step 2).

Terms free of signals (the frame clock's ``TIME=TIME+DT`` gives zt = t + T) set an
operating point, not a signal path: the transfer functions use the equations' linear part,
recorded as its own step.
"""
from __future__ import annotations

import sympy as sp

from ..core.errors import NoUniqueSolution
from ..core.algebra import generic_atoms, presented
from ..core.ledger import Ledger

__all__ = ["linear_part", "solve_linear", "solve_numeric"]


def linear_part(eq: sp.Eq, signals) -> sp.Eq:
    """The equation without its signal-free terms (the operating point)."""
    zero = {q: 0 for q in signals}
    return sp.Eq(eq.lhs - eq.lhs.xreplace(zero), eq.rhs - eq.rhs.xreplace(zero), evaluate=False)


def solve_numeric(equations: list[sp.Eq], unknowns: list[sp.Symbol]) -> list[sp.Expr]:
    """Solve linear equations (no ledger): cancelled fractions, for numeric routes."""
    residuals = [sp.sympify(q.lhs - q.rhs) for q in equations]
    forward, backward = generic_atoms(residuals)
    A, b = sp.linear_eq_to_matrix([r.xreplace(forward) for r in residuals], unknowns)
    from sympy.polys.matrices.exceptions import DMError

    try:
        solved = _domain_solve(A, b, "lu")
    except (ZeroDivisionError, DMError) as exc:
        raise NoUniqueSolution("numeric solve", f"the equations have no unique solution: {exc!r}") from None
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
    NoUniqueSolution
        ``ledger title: action: the equations have no unique solution`` (a singular system).
    """
    residuals = [q.lhs - q.rhs for q in equations]
    forward, backward = generic_atoms(residuals)
    generic = [sp.sympify(r).xreplace(forward) for r in residuals]
    A, b = sp.linear_eq_to_matrix(generic, unknowns)
    from sympy.polys.matrices.exceptions import DMError

    try:
        by_lu = _domain_solve(A, b, "lu")
        by_rref = _domain_solve(A, b, "rref")
    except (ZeroDivisionError, ValueError, DMError) as exc:   # sympy's ways of saying "singular"
        raise NoUniqueSolution(f"{ledger.title}: {action}", f"the equations have no unique solution: {exc!r}") \
            from None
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


