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
        A_K, _, x = _lu(A, b)
    except (ZeroDivisionError, DMError) as exc:
        raise NoUniqueSolution("numeric solve", f"the equations have no unique solution: {exc!r}") from None
    return [A_K.domain.to_sympy(v).xreplace(backward) for v in x.to_list_flat()]


def _system(A: sp.Matrix, b: sp.Matrix):
    """``A`` and ``b`` as domain matrices over their polynomial ring R (the coefficients' ring)."""
    from sympy.polys.matrices import DomainMatrix

    M = DomainMatrix.from_Matrix(A.row_join(b))
    return M[:, :A.cols], M[:, A.cols:]


def _lu(A: sp.Matrix, b: sp.Matrix):
    """``(A_K, b_K, x)``: the system over the fraction field K of its ring, and x by LU over K (field
    elements are cancelled fractions)."""
    A_R, b_R = _system(A, b)
    K = A_R.domain.get_field()
    A_K, b_K = A_R.convert_to(K), b_R.convert_to(K)
    return A_K, b_K, A_K.lu_solve(b_K)


def solve_linear(ledger: Ledger, equations: list[sp.Eq], unknowns: list[sp.Symbol], show: list[sp.Symbol],
                 action: str, cite: str) -> dict[sp.Symbol, sp.Expr]:
    """Solve linear z-domain equations for ``unknowns``; record and verify the solve; return the
    signals in ``show`` (cancelled fractions).

    The system is solved once, by LU over the field K of rational functions of z, the symbols and
    the atoms held as symbols (:func:`~derivations.core.algebra.generic_atoms`).  Two ledger steps:
    the signals in ``show`` as the report shows them (factored, checked against K's cancelled
    fraction), and the substitution of the whole solution back into every equation, on the matrix
    already built: A x - b computed in K, whose elements are cancelled fractions, so that each
    residual is exactly zero.  With A square, that proves x the solution.  (A second,
    fraction-free elimination as the check, and the residuals reduced as expressions, grew as a
    high power of the number of signals: issue 22.)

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
        A_K, b_K, x = _lu(A, b)
    except (ZeroDivisionError, ValueError, DMError) as exc:   # sympy's ways of saying "singular"
        raise NoUniqueSolution(f"{ledger.title}: {action}", f"the equations have no unique solution: {exc!r}") \
            from None
    K = A_K.domain
    # only the shown signals leave the field: the others' expressions are never read
    solution = {u: K.to_sympy(q).xreplace(backward) for u, q in zip(unknowns, x.to_list_flat()) if u in show}
    # the shown signals as the report shows them (factored where short), against the solved values
    shown = {u: presented(u, solution[u]) for u in show}
    ledger.step(action + " (LU solve over the rational functions; each shown signal factored)", cite,
                [q for u in show for q in shown[u]],
                [q for u in show for q in ([sp.Eq(u, solution[u], evaluate=False)] if len(shown[u]) == 1
                                           else shown[u])])
    # in the generic field (atoms as symbols): the identities hold for every value of the atoms
    back = [K.to_sympy(q) for q in (A_K * x - b_K).to_list_flat()]
    ledger.step(f"substitute the solution back into the {len(equations)} equations: every residual is zero",
                cite, sp.zeros(1, len(back)), sp.Matrix([back]))
    return solution
