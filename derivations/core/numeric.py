"""The one symbolic-to-numeric boundary: sympy results become numbers here, and only here.

Three kinds of numbers are made from exact results:

coefficients
    :func:`coefficients` (a rational function's numerator and denominator as float arrays,
    highest power first), :func:`fraction_at` (a symbolic transfer function's at the parameter
    values, without an exact gcd there) and :func:`coefficients_at` (one polynomial's, after
    substituting parameter values); all round from ``dps``-digit values, since the coefficients
    hold exact exponentials e^{pT} whose float evaluation must not depend on sympy's order of
    operations.
values at points
    :func:`evaluate` compiles an expression once (``lambdify``) and evaluates it over a
    complex numpy array of any shape (z on the unit circle; frequencies x aliases), in
    double precision or, with ``dps``, in mpmath arithmetic (the ledgers' cross-checks
    evaluate the exact result with 30 digits so that only the other route's rounding is
    measured); :func:`tf_eval` and :func:`product_values` evaluate coefficient arrays.
impulse responses
    :func:`impulse_coefficients`, by long division in ``digits``-digit arithmetic.

Every entry point refuses an expression with free symbols left besides its variable, with
one error text (:func:`require_numeric`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import mpmath
import numpy as np
import sympy as sp

from .algebra import EXACT_LIMIT, canonical, generic_atoms, tree_size
from .symbols import z

__all__ = ["require_numeric", "number", "FactoredRational", "factored", "coefficients", "coefficients_at", "fraction_at",
           "sides_at", "compiled", "evaluate", "tf_eval",
           "product_values", "impulse_coefficients", "merged_poles"]


def require_numeric(expr, var=z, what: str = "expression") -> sp.Expr:
    """``expr`` itself if its only free symbol is ``var``; else the one refusal, naming the symbols."""
    expr = sp.sympify(expr)
    left = expr.free_symbols - {var}
    if left:
        raise ValueError(f"{what} is not numeric: free symbols {', '.join(sorted(map(str, left)))} "
                         f"left besides {var} (substitute the parameter values first)")
    return expr


#: Relative size of the imaginary parts tolerated in complex-looking coefficients: they come
#: from a common complex factor of N and D (conjugate pairs written with e^{pT}) and carry
#: the rounding of the inputs (double-precision parameter values, 1e-16); a transfer
#: function that is really complex has imaginary parts of the order of its real parts.
_IMAG_RTOL = 1e-10


def _looks_real(values: list) -> bool:
    """Whether the imaginary parts of sympy numbers are negligible (below :data:`_IMAG_RTOL`
    of the largest modulus)."""
    re = [float(sp.re(v)) for v in values]
    im = [float(sp.im(v)) for v in values]
    big = max([abs(q) for q in re + im] + [0.0])
    return all(abs(q) <= _IMAG_RTOL * big for q in im)


def _real(values: list, what: str) -> np.ndarray:
    """Float real parts of ``dps``-digit sympy numbers, refusing a non-negligible imaginary part.

    Conjugate pole pairs written with e^{pT}, p complex, give complex-looking terms whose
    sum is real: their imaginary parts are rounding, of the inputs' precision
    (:data:`_IMAG_RTOL`).
    """
    if not _looks_real(values):
        raise ValueError(f"{what} has complex coefficients")
    return np.array([float(sp.re(v)) for v in values])


def coefficients(expr, var=z, *, dps: int = 30, cancel: bool = True, monic: bool = False,
                 pad: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator coefficients (highest power first) of a numeric rational function.

    Parameters
    ----------
    expr : sympy expression, rational in ``var`` with numeric coefficients.
    dps : digits of the evaluation before rounding to float.
    cancel : cancel common factors first.  ``False`` takes N/D as written (a gcd over
        exp generators can take minutes; :func:`derivations.transforms.zoh.zoh_residues`
        returns coprime N/D) and cancels only if ``expr`` is not a fraction of polynomials.
    monic : divide both by the denominator's leading coefficient (at ``dps`` digits).
    pad : pad the numerator with leading zeros to the denominator's length.
    """
    expr = require_numeric(expr, var)
    if cancel:
        num, den = sp.fraction(sp.cancel(sp.together(expr)))
        pn, pd = sp.Poly(num, var), sp.Poly(den, var)
    else:
        try:
            num, den = sp.fraction(expr)
            pn, pd = sp.Poly(num, var), sp.Poly(den, var)
        except sp.PolynomialError:
            num, den = sp.fraction(sp.cancel(sp.together(expr)))
            pn, pd = sp.Poly(num, var), sp.Poly(den, var)
    cn = [sp.N(c, dps) for c in pn.all_coeffs()]
    cd = [sp.N(c, dps) for c in pd.all_coeffs()]
    if monic or not _looks_real(cn + cd):
        # a conjugate pair written with e^{pT}, p complex, and symbolic parameters: after
        # substitution, cancel leaves N and D with a common complex factor (issue 8)
        lead = cd[0]
        cn, cd = [c / lead for c in cn], [c / lead for c in cd]
    cn, cd = _real(cn, "the numerator"), _real(cd, "the denominator")
    if pad:
        cn = np.concatenate([np.zeros(len(cd) - len(cn)), cn])
    return cn, cd


#: Two roots closer than this (relative, at ``dps`` digits) are taken as a common factor of N and D
#: at the parameter values: a simple root is accurate to 10^-dps there, a triple one to 10^(-dps/3).
_COMMON_ROOT = 1e-8


def fraction_at(expr, values: dict, var=z, *, dps: int = 30) -> tuple[list, list]:
    """Numerator and denominator coefficients (highest power first, ``dps``-digit mpmath numbers, the
    denominator monic) of a symbolic rational function in ``var`` at the parameter ``values``.

    ``expr`` is cancelled symbolically (:func:`~derivations.core.algebra.canonical`: one fraction,
    its atoms generic, fast) and each coefficient of its N and D is substituted and evaluated: no
    gcd at the values, where the exponentials of complex poles, written with symbolic parameters,
    become e^{(-zeta omega_n + j omega_d) T} and an exact cancel is a multivariate gcd over the
    Gaussian integers (minutes for a PID on a second-order plant, issue 22).  A factor common to N
    and D only at these values (a zero placed on a pole) is what the exact cancel would remove:
    when two roots coincide (:data:`_COMMON_ROOT`), the exact cancel at the values is the fallback.
    An identically zero function gives ``([], [1])``.  Beyond
    :data:`~derivations.core.algebra.EXACT_LIMIT` ``expr`` is brought to one fraction without a gcd
    (``together``) and a large side's coefficients are summed term by term (:func:`sides_at`): the
    common-root test is then what stands for the symbolic cancel.
    """
    expr = canonical(expr) if tree_size(expr, EXACT_LIMIT) <= EXACT_LIMIT else sp.together(expr)
    with mpmath.workdps(dps):
        sides = sides_at(expr, values, var, dps)
        if sides is not None and not _common_roots(*sides):
            return sides
        at_values = canonical(sp.sympify(expr).subs(values))   # the exact fallback
        return sides_at(at_values, {}, var, dps) or ([], [mpmath.mpf(1)])


def sides_at(expr, values: dict, var=z, dps: int = 30):
    """(N, D) coefficients of the fraction ``expr`` at ``values`` as it is written, not cancelled
    (mpmath, D monic, real where the imaginary parts are rounding); ``([], [1])`` when N vanishes
    there, ``None`` when D's leading coefficient does (an exact cancel must decide).  The
    arithmetic is mpmath's current precision: call it within ``mpmath.workdps(dps)``."""
    num, den = sp.fraction(sp.sympify(expr))
    sides = []
    for side in (num, den):
        if tree_size(side, EXACT_LIMIT) > EXACT_LIMIT:
            sides.append(_coefficients_by_terms(side, values, var, dps))
            continue
        coeffs = [require_numeric(sp.sympify(c).subs(values), var, "a coefficient at the parameter values")
                  for c in sp.Poly(side, var).all_coeffs()]
        sides.append([_mp(c, dps) for c in coeffs])
    cn, cd = sides
    while cn and cn[0] == 0:
        cn = cn[1:]
    if not cn:
        return [], [mpmath.mpf(1)]
    if cd[0] == 0:
        return None     # D's leading coefficient vanishes at the values: let the exact cancel decide
    lead = cd[0]
    cn, cd = [c / lead for c in cn], [c / lead for c in cd]
    if any(isinstance(q, mpmath.mpc) for q in cn + cd):
        big = max(abs(q) for q in cn + cd)
        if any(abs(mpmath.im(q)) > _IMAG_RTOL * big for q in cn + cd):
            raise ValueError("the transfer function has complex coefficients at the parameter values")
        cn, cd = [mpmath.re(q) for q in cn], [mpmath.re(q) for q in cd]
    return cn, cd


def _coefficients_by_terms(side, values: dict, var, dps: int) -> list:
    """The coefficients of the polynomial ``side`` in ``var`` at ``values`` (mpmath, highest power
    first), summed term by term: its atoms (e^{x}, e^{-x}, square roots) held as symbols
    (:func:`~derivations.core.algebra.generic_atoms`, e^{-x} and 1/x as symbols of their own), the
    polynomial expanded over the rationals, each monomial evaluated from the atoms' values.

    For a side beyond :data:`~derivations.core.algebra.EXACT_LIMIT`, where ``Poly(side, var)``
    with symbolic coefficients and ``subs`` per coefficient took seconds per side (a
    fourth-order plant with two lightly damped modes: 5.5 s against 0.6 s).  The sum is taken
    with twice ``dps`` digits, so that the cancellation among the terms costs no digit of the
    ``dps`` returned.
    """
    forward, backward = generic_atoms([side])
    e = side.xreplace(forward)
    inverse: dict = {}

    def invert(power):
        if power.base not in inverse:
            inverse[power.base] = sp.Dummy(f"{power.base.name}_inv")
            backward[inverse[power.base]] = 1 / backward.get(power.base, power.base)
        return inverse[power.base] ** (-power.exp)

    # a negative power of an atom or a symbol (e^{-x}, 1/omega) is a generator of its own
    e = e.replace(lambda q: q.is_Pow and q.base.is_Symbol and q.exp.is_Integer and q.exp < 0, invert)
    gens = [var] + sorted(e.free_symbols - {var}, key=sp.default_sort_key)
    poly = sp.Poly(e, *gens, domain=sp.QQ)
    with mpmath.workdps(2 * dps):
        at = [_mp(require_numeric(sp.sympify(backward.get(g, g)).subs(values), var,
                                  "a coefficient at the parameter values"), 2 * dps) for g in gens[1:]]
        degree = poly.degree(var)
        out = [mpmath.mpf(0)] * (degree + 1)
        for monomial, c in poly.terms():
            term = mpmath.mpf(c.p) / c.q
            for x, k in zip(at, monomial[1:]):
                if k:
                    term *= x ** k
            out[degree - monomial[0]] += term
    with mpmath.workdps(dps):
        return [+q for q in out]


def _common_roots(cn: list, cd: list) -> bool:
    """Whether N and D (mpmath coefficients) have a root in common, to :data:`_COMMON_ROOT`."""
    if len(cn) < 2 or len(cd) < 2:
        return False
    zeros = mpmath.polyroots(cn, maxsteps=400, extraprec=200)
    poles = mpmath.polyroots(cd, maxsteps=400, extraprec=200)
    return any(abs(q - p) <= _COMMON_ROOT * max(1, abs(p)) for q in zeros for p in poles)


def number(expr, *, dps: int = 30) -> float:
    """A numeric sympy expression as a float, evaluated with ``dps`` digits before rounding.

    >>> number(sp.Rational(1, 3))
    0.3333333333333333
    """
    expr = sp.sympify(expr)
    require_numeric(expr, None, "a value")
    return float(sp.N(expr, dps))


def coefficients_at(poly, var, values: dict | None = None, *, dps: int = 30) -> np.ndarray:
    """Float coefficients (highest power first) of one polynomial in ``var`` at ``values``.

    Each coefficient is substituted and evaluated with ``dps`` digits before rounding, e.g.
    a plant's numerator and denominator in s at the configuration's parameter values.
    """
    values = values or {}
    coeffs = [sp.sympify(c).subs(values) for c in sp.Poly(poly, var).all_coeffs()]
    for c in coeffs:
        require_numeric(c, var, f"a coefficient of {poly}")
    return _real([sp.N(c, dps) for c in coeffs], f"{poly}")


def _compile(expr, var, dps):
    if dps is None:
        return sp.lambdify(var, expr, "numpy")
    return sp.lambdify(var, expr, "mpmath")


def compiled(expr, var, *, dps: int | None = None, values: dict | None = None) -> Callable[[np.ndarray], np.ndarray]:
    """``expr`` (after ``values``) compiled once by :func:`sympy.lambdify`: a function of complex
    points of any shape, same shape out (see :func:`evaluate`), for many evaluations."""
    expr = sp.sympify(expr)
    if values:
        expr = expr.subs(values)
    expr = require_numeric(expr, var)
    fn = _compile(expr, var, dps)

    def at(points) -> np.ndarray:
        points = np.asarray(points, dtype=complex)
        if dps is None:
            return np.asarray(fn(points), dtype=complex) * np.ones(points.shape)
        with mpmath.workdps(dps):
            flat = [complex(fn(mpmath.mpc(q.real, q.imag))) for q in points.ravel()]
        return np.array(flat, dtype=complex).reshape(points.shape)
    return at


def evaluate(expr, var, points, *, dps: int | None = None, values: dict | None = None) -> np.ndarray:
    """Values of ``expr`` (after ``values``) at complex ``points`` of any shape; same shape out.

    Compiled by :func:`sympy.lambdify`.  ``dps=None``: numpy, vectorized, double
    precision.  ``dps=k``: mpmath with k digits point by point (for the exact route of a
    cross-check, whose own rounding should not be charged to the route it checks).
    """
    return compiled(expr, var, dps=dps, values=values)(points)


def tf_eval(numz, denz, points) -> np.ndarray:
    """Values N(z)/D(z) of a transfer function given by coefficient arrays at ``points`` (Horner)."""
    points = np.asarray(points, dtype=complex)
    return np.polyval(numz, points) / np.polyval(denz, points)


def product_values(tfs, points) -> np.ndarray:
    """The product of transfer functions given as ``(num, den)`` coefficient arrays, pointwise."""
    points = np.asarray(points)
    out = np.ones_like(points)
    for num, den in tfs:
        out = out * np.polyval(num, points) / np.polyval(den, points)
    return out


def impulse_coefficients(H, frames: int, var=z, digits: int = 40) -> np.ndarray:
    """h_0 ... h_{frames-1} of H(z) = sum h_k z^{-k} (numeric H, proper), by long division.

    The division runs in ``digits``-digit arithmetic: coefficient forms with poles crowded
    near z = 1 are ill conditioned, and double precision would lose digits here that the
    comparison with the executed programs must not be charged for.
    """
    H = require_numeric(H, var)
    forward, backward = generic_atoms([H])
    # no gcd: a factor common to N and D leaves the long division's quotient unchanged, and at
    # numeric values with complex exponentials the gcd is over the Gaussian integers (issue 22)
    num, den = sp.fraction(sp.together(H.xreplace(forward)))
    pn, pd = sp.Poly(num, var), sp.Poly(den, var)
    if pn.is_zero:
        return np.zeros(frames)
    if pn.degree() > pd.degree():
        raise ValueError("not proper: the response would precede its input")
    with mpmath.workdps(digits):
        d = [_mp(q.xreplace(backward), digits) for q in pd.all_coeffs()]
        c = [_mp(q.xreplace(backward), digits) for q in pn.all_coeffs()]
        c = [mpmath.mpf(0)] * (len(d) - len(c)) + c
        if any(isinstance(q, mpmath.mpc) for q in c + d):
            c, d = _real_ratio(c, d)
        h = []
        for k in range(frames):
            acc = c[k] if k < len(c) else mpmath.mpf(0)
            for i in range(1, min(k, len(d) - 1) + 1):
                acc -= d[i] * h[k - i]
            h.append(acc / d[0])
        return np.array([float(q) for q in h])


def _real_ratio(c: list, d: list) -> tuple[list, list]:
    """N/D with complex-looking coefficients made monic in D; its real coefficients, checked."""
    lead = d[0]
    c, d = [q / lead for q in c], [q / lead for q in d]
    big = max(abs(q) for q in c + d)
    if any(abs(mpmath.im(q)) > _IMAG_RTOL * big for q in c + d):
        raise ValueError("H has complex coefficients: its impulse response is not real")
    return [mpmath.re(q) for q in c], [mpmath.re(q) for q in d]


def _mp(q, digits: int):
    """A sympy number as an mpmath number of ``digits`` digits (mpc only if it has an imaginary part)."""
    re, im = sp.N(q, digits).as_real_imag()
    if im == 0:
        return mpmath.mpf(str(re))
    return mpmath.mpc(str(re), str(im))


def merged_poles(pole_lists) -> list[complex]:
    """The poles of several transfer functions as one list: a pole within 1e-9 (relative) of one
    already listed is counted once per list's multiplicity, not once per list."""
    merged: list[complex] = []
    for poles in pole_lists:
        poles = list(poles)
        for p in merged:
            near = [q for q in poles if abs(q - p) < 1e-9 * max(1.0, abs(p))]
            if near:
                poles.remove(near[0])
        merged += poles
    return merged


@dataclass(frozen=True)
class FactoredRational:
    """A numeric rational function k prod(x - zeros)/prod(x - poles), with its coefficient arrays
    N(x), D(x) (highest power first, D monic) for time-domain filtering."""

    num: np.ndarray
    den: np.ndarray
    zeros: np.ndarray
    poles: np.ndarray
    gain: complex

    def __call__(self, points) -> np.ndarray:
        # the factored form: coefficient form loses digits near z = 1, where poles crowd
        # (tests/responses/test_hybrid.py: 3e-10 at b = 0.1 rad/s for Case 1); the factors do not
        x = np.asarray(points, dtype=complex)
        out = np.full(x.shape, self.gain, dtype=complex)
        for q in self.zeros:     # one factor at a time, in place: the cost of Horner's rule
            out *= x - q
        for q in self.poles:
            out /= x - q
        return out


def factored(expr, var) -> FactoredRational:
    """A numeric rational sympy expression in ``var`` (parameter values substituted) as zeros,
    poles and gain: the roots of the exact coefficients taken in 50-digit arithmetic
    (:func:`mpmath.polyroots`), evaluated over numpy arrays of any shape.  The factored form
    keeps the digits that coefficient form loses near z = 1, where poles crowd; the hybrid
    response of Eqs. 16-17 and the stability margins evaluate through it."""
    import mpmath

    num, den = sp.fraction(sp.together(sp.sympify(expr)))
    pn, pd = sp.Poly(sp.expand(num), var), sp.Poly(sp.expand(den), var)
    require_numeric(pn.as_expr() / pd.as_expr(), var, "a transfer function")
    with mpmath.workdps(50):
        cn = [mpmath.mpmathify(sp.N(c, 50)) for c in pn.all_coeffs()]
        cd = [mpmath.mpmathify(sp.N(c, 50)) for c in pd.all_coeffs()]

        def roots(c):
            # strip trailing zeros (roots at 0) first: polyroots converges slowly on multiple roots
            k = 0
            while len(c) - k > 1 and c[len(c) - 1 - k] == 0:
                k += 1
            head = c[:len(c) - k]
            found = mpmath.polyroots(head, maxsteps=500, extraprec=200) if len(head) > 1 else []
            return np.array([complex(q) for q in found] + [0j] * k, dtype=complex)

        zeros, poles = roots(cn), roots(cd)
        gain = complex(cn[0] / cd[0])
        lead = cd[0]
        an = np.array([complex(q / lead) for q in cn])
        ad = np.array([complex(q / lead) for q in cd])
    if not (np.any(an.imag) or np.any(ad.imag)):
        an, ad = an.real, ad.real
    return FactoredRational(an, ad, zeros, poles, gain)
