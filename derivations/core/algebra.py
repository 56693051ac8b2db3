"""Exact algebra shared by every stage: rational functions with transcendental atoms.

The transfer functions of a simulator are rational in z with coefficients in e^{-aT},
sqrt(2) ...; :func:`generic_atoms` holds those atoms as symbols so that sympy's polynomial
arithmetic stays exact and fast, :func:`canonical` reduces a function to one cancelled
fraction that way, and :func:`presented` is the one form in which the report shows it.
"""
from __future__ import annotations

import functools

import sympy as sp

__all__ = ["generic_atoms", "canonical", "factored", "vanishes", "presented", "tree_size", "EXACT_LIMIT", "LONG"]


def generic_atoms(exprs):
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


#: The size (nodes of the expression tree, :func:`tree_size`) up to which an exact reduction is
#: attempted: a ledger's exact check (:mod:`derivations.core.ledger`), a joined loop's cancel in
#: the symbols (:func:`derivations.loops.interconnection.joined`), a symbolic fraction's cancel
#: before its evaluation (:func:`derivations.core.numeric.fraction_at`).  Beyond it the cost of
#: ``cancel`` grows with the product of the polynomials' terms over the generic atoms: the
#: (GM_0)^T of a fourth-order plant with two symbolic damping ratios has 38,393 nodes over twelve
#: exponentials of omega sqrt(zeta - 1) sqrt(zeta + 1), and its exact comparison with its partial
#: fractions (38,909 nodes) did not finish in ten minutes (issue 22, item 0), where the largest
#: such expression of the seed and the examples has fewer than 3,000.  A node count rather than a
#: time limit, so that the same inputs give the same ledger, the same report.
EXACT_LIMIT = 20_000


def tree_size(expr, limit: int = EXACT_LIMIT) -> int:
    """The nodes of ``expr``'s expression tree, counted up to ``limit + 1`` (enough to say that it
    is larger than ``limit``): a deterministic measure of what an exact reduction would face."""
    count = 0
    for _ in sp.preorder_traversal(sp.sympify(expr)):
        count += 1
        if count > limit:
            break
    return count


class _NotRational(Exception):
    pass


def vanishes(expr) -> bool | None:
    """Whether ``expr`` is zero as a rational function, its non-rational atoms held as symbols
    (:func:`generic_atoms`).

    ``True``: zero (an identity for every value of the atoms, so in particular for theirs);
    ``False``: a nonzero rational function of its symbols (no atoms); ``None``: undecided, either
    not a rational function (``I``, a symbolic power) or nonzero only generically (a relation among
    the atoms, cos^2 + sin^2 = 1, may still make it vanish).  The expression is brought to one
    fraction N/D over the polynomial ring of its symbols without a gcd, and N = 0 is the test:
    a product of sparse polynomials, where ``cancel(together(...))`` of the expression tree
    builds the same fraction as expressions and then reduces it by multivariate gcds.

    >>> from derivations.core.symbols import z
    >>> vanishes((z**2 - 1)/(z - 1) - (z + 1)), vanishes(1/(z - 1) - 1/z), vanishes(sp.sin(z)**2 + sp.cos(z)**2 - 1)
    (True, False, None)
    """
    expr = sp.sympify(expr)
    forward, _ = generic_atoms([expr])
    e = expr.xreplace(forward)
    gens = sorted(e.free_symbols, key=sp.default_sort_key)
    R = sp.QQ[tuple(gens)] if gens else sp.QQ

    def fraction(q):
        if q.is_Rational or q.is_Symbol:
            return R.from_sympy(q), R.one
        if q.is_Add:
            num, den = R.zero, R.one
            for term in q.args:
                n, d = fraction(term)
                num, den = (num + n, den) if d == den else (num * d + n * den, den * d)
            return num, den
        if q.is_Mul:
            num, den = R.one, R.one
            for factor in q.args:
                n, d = fraction(factor)
                num, den = num * n, den * d
            return num, den
        if q.is_Pow and q.exp.is_Integer:
            n, d = fraction(q.base)
            k = int(q.exp)
            return (n ** k, d ** k) if k >= 0 else (d ** -k, n ** -k)
        raise _NotRational

    try:
        num, den = fraction(e)
    except _NotRational:
        return None
    if den == R.zero:   # a division by zero in the expression itself
        return None
    if num == R.zero:
        return True
    return False if not forward else None


def canonical(expr) -> sp.Expr:
    """``expr`` as one cancelled fraction, reduced with its non-rational atoms held as symbols."""
    return _canonical(sp.sympify(expr))


@functools.lru_cache(maxsize=1024)
def _canonical(expr):
    forward, backward = generic_atoms([expr])
    return sp.cancel(sp.together(expr.xreplace(forward))).xreplace(backward)


def factored(expr) -> sp.Expr:
    """``sp.factor(expr)``, computed once per expression: a derivation factors the same transfer
    function for its step, its check and its display, and factoring a high-degree polynomial
    (its square-free part, a multivariate gcd) is the costliest step of a translation."""
    return _factored(sp.sympify(expr))


@functools.lru_cache(maxsize=1024)
def _factored(expr):
    return sp.factor(expr)


@functools.lru_cache(maxsize=1024)
def _shown(c):
    """The factored form of a cancelled fraction and whether it is short enough to print."""
    f = factored(c)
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
