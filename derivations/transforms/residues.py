"""The one residue / partial-fraction engine for rational F(s) (Refs. 1, 2; Sec. II.A.3).

Every exact transform of the toolkit is a residue sum over the poles of a rational F(s):
the ZOH discretization (GM0)^T = (1 - z^{-1}) Z{G(s)/s} (Eq. 15,
:mod:`derivations.transforms.zoh`), the advanced z-transform G(z, Δ) of Eq. 9
(:mod:`derivations.transforms.advanced_z`; G(z, 0) is the ZOH result) and the inverse
Laplace transform.  This module holds what they share:

:func:`rational_parts`
    the one validation of G(s) (rational in s, nonzero denominator, proper), one error text;
:func:`poles`
    the one pole finder (``factor_list`` then ``roots``, factor by factor, with
    multiplicities; the poles may be symbolic);
:class:`PoleExpansion`
    F(s) = num/(lc prod (s - p)^m) with its known factorization: the Taylor coefficients of
    the regular part (s - p)^m F(s) at each pole, and the residue of F(s) K(s) by the
    derivative formula Res_{s=p} = sum_k f_k K^{(m-1-k)}(p)/(m-1-k)!.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = ["rational_parts", "poles", "conjugate_pairs", "real_exponentials", "real_coefficients",
           "PoleExpansion", "expansion", "step_expansion"]


def rational_parts(G, s: sp.Symbol, name: str = "G(s)") -> tuple[sp.Expr, sp.Expr]:
    """(numerator, denominator) of a proper rational G(s), cancelled; the one validation.

    Raises
    ------
    ValueError
        G is not rational in ``s``, its denominator is zero, or it is not proper.
    """
    G = sp.sympify(G)
    num, den = sp.fraction(sp.cancel(sp.together(G)))
    try:
        pn, pd = sp.Poly(num, s), sp.Poly(den, s)
    except sp.PolynomialError as exc:
        raise ValueError(f"{name} = {G} must be a rational function of {s}") from exc
    if pd.is_zero:
        raise ValueError(f"denominator of {name} is zero")
    if not pn.is_zero and pn.degree() > pd.degree():
        raise ValueError(f"{name} = {G} is not proper (numerator degree {pn.degree()} > denominator "
                         f"degree {pd.degree()}); a residue sum needs a proper {name}")
    return num, den


def poles(den, s: sp.Symbol) -> dict:
    """Roots of a polynomial in s with multiplicities, ``{root: order}``, in closed form.

    Raises
    ------
    ValueError
        A factor's roots are not available in closed form (e.g. a general quintic).
    """
    out: dict = {}
    for factor, mult in sp.factor_list(sp.sympify(den), s)[1]:
        poly = sp.Poly(factor, s)
        if poly.degree() == 0:
            continue
        roots = sp.roots(poly)
        if sum(roots.values()) != poly.degree():
            raise ValueError(f"cannot find the poles of {factor} in closed form; "
                             "use zoh_appendix or zoh_scipy for this G(s)")
        for root, m in roots.items():
            out[root] = out.get(root, 0) + m * mult
    return out


def conjugate_pairs(pole_orders: dict) -> tuple[list, list]:
    """Split poles into singles (real, or symbolic) and conjugate pairs ``(p, conj p)``, Im p > 0.

    A pair is two numeric poles with a nonzero imaginary part that are each other's
    conjugates, of the same order.  Keeping them together gives real second-order terms
    in e^{sigma T} cos(omega T), e^{sigma T} sin(omega T): exact for every T, where sympy's
    own handling of e^{pT} with complex p may rewrite exp(3 sqrt(11) i T/5) as
    exp(sqrt(11) i T)^(3/5), equal only while sqrt(11) T < pi.
    """
    singles, pairs, used = [], [], set()
    for p in pole_orders:
        if p in used:
            continue
        im = sp.im(p)
        if sp.sympify(p).is_number and im.is_number and im != 0:
            q = next((q for q in pole_orders if q not in used and q != p
                      and sp.expand(q - sp.conjugate(p)) == 0 and pole_orders[q] == pole_orders[p]), None)
            if q is not None:
                used |= {p, q}
                pairs.append((p, q) if im > 0 else (q, p))
                continue
        singles.append(p)
    return singles, pairs


def real_exponentials(expr) -> sp.Expr:
    """exp(a + ib) -> e^a (cos b + i sin b) for a, b real (by the symbols' assumptions).

    Afterwards every exponential has a real argument, for which exp(x)^q = exp(q x) holds,
    so no later rewriting of powers can leave the principal branch.
    """
    def rewrite(arg):
        re, im = sp.expand(arg).as_real_imag()
        if im == 0:
            return sp.exp(arg)
        return sp.exp(re) * (sp.cos(im) + sp.I * sp.sin(im))
    return sp.sympify(expr).replace(lambda e: isinstance(e, sp.exp), lambda e: rewrite(e.args[0]))


def real_coefficients(poly_expr, gens: list) -> sp.Expr:
    """A polynomial in ``gens`` whose coefficients are real algebraic numbers written with i.

    Each coefficient is rationalized (:func:`sympy.radsimp`) and expanded, so that the
    imaginary parts of a conjugate pair's sum cancel exactly; one that does not is an error.
    """
    poly = sp.Poly(sp.expand(poly_expr), *gens)
    out = sp.Integer(0)
    for monomial, c in poly.terms():
        c = sp.expand(sp.radsimp(c))
        if c.has(sp.I):
            c = sp.expand(sp.simplify(c))
        if c.has(sp.I):
            raise ValueError(f"a conjugate pair's sum kept an imaginary coefficient: {c}")
        out += c * sp.Mul(*[g**k for g, k in zip(gens, monomial)])
    return out


@dataclass(frozen=True)
class PoleExpansion:
    """F(s) = num/(lc prod_p (s - p)^m) with its poles known: ``poles = {p: m}``."""

    num: sp.Expr
    lc: sp.Expr
    poles: dict
    s: sp.Symbol

    def regular(self, p) -> sp.Expr:
        """(s - p)^m F(s), regular at p, built from the other factors (no gcd of radicals)."""
        s = self.s
        return self.num / (self.lc * sp.Mul(*[(s - q) ** k for q, k in self.poles.items() if q != p]))

    def taylor(self, p) -> list:
        """f_0 ... f_{m-1}: Taylor coefficients of :meth:`regular` at p (f_0 = residue of F at a simple pole)."""
        regular = self.regular(p)
        out = [regular.subs(self.s, p)]
        d = regular
        for k in range(1, self.poles[p]):
            d = sp.diff(d, self.s)
            out.append(d.subs(self.s, p) / sp.factorial(k))
        return out

    def residue(self, p, kernel: list, taylor: list | None = None) -> sp.Expr:
        """Res_{s=p} [F(s) K(s)] from ``kernel`` = [K(p), K'(p), ..., K^{(m-1)}(p)] (derivative formula).

        ``taylor``: :meth:`taylor` at p when the caller has it already.
        """
        m, f = self.poles[p], self.taylor(p) if taylor is None else taylor
        return sum(f[k] * kernel[m - 1 - k] / sp.factorial(m - 1 - k) for k in range(m))

    def kernel_at(self, p, K) -> list:
        """[K(p), K'(p), ..., K^{(m-1)}(p)] of an expression K(s), derivatives in s."""
        out, d = [K.subs(self.s, p)], K
        for _ in range(1, self.poles[p]):
            d = sp.diff(d, self.s)
            out.append(d.subs(self.s, p))
        return out

    def residue_sum(self, K) -> sp.Expr:
        """sum over the poles p of Res_{s=p} [F(s) K(s)], K an expression in s.

        The residues at a conjugate pair (:func:`conjugate_pairs`) are added first and
        their exponentials written with real arguments (:func:`real_exponentials`), so
        that the sum stays valid for every T however sympy later rewrites it.
        """
        singles, pairs = conjugate_pairs(self.poles)
        total = sum((self.residue(p, self.kernel_at(p, K)) for p in singles), sp.Integer(0))
        for p, q in pairs:
            total += real_exponentials(self.residue(p, self.kernel_at(p, K)) + self.residue(q, self.kernel_at(q, K)))
        return total


def expansion(F_num, F_den, s: sp.Symbol) -> PoleExpansion:
    """The :class:`PoleExpansion` of F = F_num/F_den (polynomials in s)."""
    return PoleExpansion(F_num, sp.Poly(F_den, s).LC(), poles(F_den, s), s)


def step_expansion(G, s: sp.Symbol) -> PoleExpansion:
    """The :class:`PoleExpansion` of F(s) = G(s)/s, the Laplace transform of G's step response.

    G is validated by :func:`rational_parts`; F is then strictly proper, so its residue sums
    are its z-transform (Eq. 15) and its inverse Laplace transform.
    """
    num, den = rational_parts(G, s)
    return expansion(num, den * s, s)
