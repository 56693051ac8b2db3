"""Vector switch decomposition of a multirate loop (Sec. II.A, Eqs. 4-7; Case 4, Table 15).

A computer running at T/n inside a common period T is seen, once per period, as an
n-vector of its frame values.  With z_n = e^{sT/n} and p = e^{sT} = z_n^n (the seed's p):

:func:`delay_vector`, :func:`advance_vector`
    W_n = [1, z_n^{-1}, ..., z_n^{-(n-1)}] (a row: Eq. 4 with L = -1 in Eq. 6, the phases
    of one period) and W_{n*} = W_n'(z_n -> z_n^{-1}), the column [1, z_n, ..., z_n^{n-1}]'
    (Eqs. 5, 7);
:func:`lifted_residues`
    the lifted (polyphase) transfer matrix [W_{n*} G W_n]^T of a discrete G(z_n) at T/n, an
    n x n matrix of rational functions of p, by the method of residues of Table 15:
    C_ik(p) = sum Res f_ik(z_n), f_ik = [W_{n*} G W_n]_ik p/((p - z_n^n) z_n), the residues
    taken at the poles of [W_{n*} G W_n]_ik / z_n (G's poles and z_n = 0), of any
    multiplicity, by the one residue engine (:mod:`derivations.transforms.residues`);
:func:`lifted_polyphase`
    the same matrix by the independent route: G's impulse response g_l (partial fractions
    in z_n, each term's series in closed form) summed by phase, entry (i, k) =
    sum_{m >= 0} g_{mn+i-k} p^{-m}, each sum an exact geometric-type series;
:func:`hold_sample_matrix`, :func:`hold_sample_shifted`
    the buffer register between a computer writing at T/n_w (a zero-order hold) and one
    reading at T/n_r: from the timing (which written frame value is held at each read
    instant) and, independently, by sampling at t = mT the shifted hold
    W_{n_r*} M_{n_w} W_{n_w} of Case 4's buffer registers (1), (2), with either convention
    at an instant where a write and a read coincide.

Indices i, k run 0 .. n-1: row i is the output phase (t = mT + iT/n), column k the input
phase.  The superscript T is the seed's impulsive sampling at period T, not a transpose.
"""
from __future__ import annotations

import sympy as sp

from .residues import expansion

__all__ = ["delay_vector", "advance_vector", "switched", "lifted_residues", "lifted_polyphase",
           "hold_sample_matrix", "hold_sample_shifted", "CONVENTIONS"]

#: At an instant where a computer writes and another reads: ``"write-first"`` (issue 11 item 3,
#: Case 3's Table 13: every computer starting a frame writes, then reads) or ``"read-first"``.
CONVENTIONS = ("write-first", "read-first")


def _phases(n) -> int:
    if not isinstance(n, int) or isinstance(n, bool) or n < 1:
        raise ValueError(f"the phase count n must be a positive integer, got {n!r}")
    return n


def delay_vector(n: int, zn: sp.Symbol) -> sp.Matrix:
    """W_n = [1, z_n^{-1}, ..., z_n^{-(n-1)}], a 1 x n row (Eq. 4; Case 4's W_2, W_3)."""
    return sp.Matrix([[zn ** -k for k in range(_phases(n))]])


def advance_vector(n: int, zn: sp.Symbol) -> sp.Matrix:
    """W_{n*} = W_n'(z_n -> z_n^{-1}) = [1, z_n, ..., z_n^{n-1}]', an n x 1 column (Eqs. 5, 7)."""
    return delay_vector(n, zn).T.subs(zn, 1 / zn)


def switched(G, n: int, zn: sp.Symbol) -> sp.Matrix:
    """W_{n*} G W_n, entry (i, k) = z_n^{i-k} G(z_n), before sampling (Case 4, items (3)-(6))."""
    return advance_vector(n, zn) * sp.sympify(G) * delay_vector(n, zn)


def _proper(G, zn):
    num, den = sp.fraction(sp.cancel(sp.together(sp.sympify(G))))
    pn, pd = sp.Poly(num, zn), sp.Poly(den, zn)
    if pd.is_zero or (not pn.is_zero and pn.degree() > pd.degree()):
        raise ValueError(f"G = {G} must be a proper rational function of {zn} (a causal discrete "
                         "transfer function at T/n)")
    return num, den


def lifted_residues(G, n: int, zn: sp.Symbol, p: sp.Symbol) -> sp.Matrix:
    """[W_{n*} G W_n]^T by the method of residues (Table 15), entries rational in p.

    C_ik(p) = sum over the poles a of F_ik(z_n)/z_n, F_ik = z_n^{i-k} G, of
    Res [F_ik(z_n) p / ((p - z_n^n) z_n)]: the contour encloses G's poles and z_n = 0 and
    excludes the n roots of z_n^n = p (|p| large), so p/(p - z_n^n) is the kernel of the
    derivative formula, evaluated by :meth:`PoleExpansion.residue_sum`.
    """
    n = _phases(n)
    num, den = _proper(G, zn)
    kernel = p / (p - zn ** n)
    out = sp.zeros(n, n)
    for i in range(n):
        for k in range(n):
            f_num, f_den = sp.fraction(sp.cancel(num * zn ** (i - k) / (den * zn)))
            if f_num == 0:
                continue
            out[i, k] = sp.factor(sp.cancel(expansion(f_num, f_den, zn).residue_sum(kernel)))
    return out


def _series_terms(G, zn):
    """G = d0 + sum c (z_n - q)^{-r}: [(c, q, r)] and d0, from ``apart`` (full partial fractions)."""
    terms, direct = [], sp.Integer(0)
    for term in sp.Add.make_args(sp.apart(sp.cancel(sp.sympify(G)), zn, full=True).doit()):
        num, den = sp.fraction(sp.factor(term))
        if not den.has(zn):
            direct += term
            continue
        (base, r), = [(b, e) for b, e in (f.as_base_exp() for f in sp.Mul.make_args(den)) if b.has(zn)]
        coeff = sp.cancel(num / (den / base ** r))
        q = sp.solve(base, zn)[0]
        lead = sp.Poly(base, zn).LC()
        terms.append((coeff / lead ** r, q, int(r)))
    return terms, direct


def lifted_polyphase(G, n: int, zn: sp.Symbol, p: sp.Symbol) -> sp.Matrix:
    """[W_{n*} G W_n]^T by direct polyphase summation of G's impulse response.

    A term c (z_n - q)^{-r} has g_l = c binom(l-1, r-1) q^{l-r} for l >= r (its series in
    z_n^{-1}); entry (i, k) sums g_{mn+d}, d = i - k, over m >= m0 (the first m with
    mn + d >= r) as sum P(m) x^m = P(x d/dx) [x^{m0}/(1 - x)], x = q^n/p, P a polynomial
    in m: an exact series sum, no residues.  A direct term d0 is g_0, in entry (i, i).
    """
    n = _phases(n)
    _proper(G, zn)
    terms, direct = _series_terms(G, zn)
    m, x = sp.Symbol("m", integer=True), sp.Dummy("x")
    out = sp.zeros(n, n)
    for i in range(n):
        for k in range(n):
            d, total = i - k, (direct if i == k else sp.Integer(0))
            for c, q, r in terms:
                if q == 0:  # c z_n^{-r}: the single sample g_r = c
                    if (r - d) % n == 0 and r - d >= 0:
                        total += c * p ** (-((r - d) // n))
                    continue
                m0 = max(0, -((d - r) // n))  # smallest m >= 0 with m n + d >= r
                poly = sp.Poly(sp.expand_func(sp.binomial(m * n + d - 1, r - 1)) * q ** (d - r), m)
                series, power = sp.Integer(0), x ** m0 / (1 - x)
                for j in range(poly.degree() + 1):  # (x d/dx)^j applied to x^{m0}/(1-x)
                    series += poly.coeff_monomial(m ** j) * power
                    power = x * sp.diff(power, x)
                total += c * series.subs(x, q ** n / p)
            out[i, k] = sp.factor(sp.cancel(sp.together(total)))
    return out


def hold_sample_matrix(n_write: int, n_read: int, p: sp.Symbol, convention: str = "write-first") -> sp.Matrix:
    """The buffer register from the timing: entry (i, k) = p^{-j} if, at the read instant
    iT/n_read of a period, the value held is the one written at kT/n_write, j periods back.

    Both frame clocks start at t = 0.  ``write-first``: a value written at the read instant
    is the one read (issue 11 item 3); ``read-first``: the reader sees the previous write.
    """
    if convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {', '.join(CONVENTIONS)}, got {convention!r}")
    n_write, n_read = _phases(n_write), _phases(n_read)
    out = sp.zeros(n_read, n_write)
    for i in range(n_read):
        t = sp.Rational(i, n_read)  # read instant, in periods
        writes = [sp.Rational(k, n_write) + j for j in (-1, 0) for k in range(n_write)]
        held = max(w for w in writes if (w <= t if convention == "write-first" else w < t))
        j, k = (0, held * n_write) if held >= 0 else (1, (held + 1) * n_write)
        out[i, int(k)] += p ** -j
    return out


def hold_sample_shifted(n_write: int, n_read: int, p: sp.Symbol, convention: str = "write-first") -> sp.Matrix:
    """(W_{n_r*} M_{n_w} W_{n_w})^T by sampling: entry (i, k) is the impulse response of
    e^{siT/n_r} (1 - e^{-sT/n_w})/s e^{-skT/n_w}, a unit pulse on [a, a + T/n_w) with
    a = kT/n_w - iT/n_r, sampled at t = mT (m >= 0): sum of p^{-m} over the m inside.

    The pulse's ends are where the convention matters: ``write-first`` closes it on the
    left (a sample at the write instant sees the new value), ``read-first`` on the right.
    """
    if convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {', '.join(CONVENTIONS)}, got {convention!r}")
    n_write, n_read = _phases(n_write), _phases(n_read)
    out = sp.zeros(n_read, n_write)
    width = sp.Rational(1, n_write)
    for i in range(n_read):
        for k in range(n_write):
            a = sp.Rational(k, n_write) - sp.Rational(i, n_read)
            for mm in range(0, 3):  # the pulse is shorter than T and starts after -T
                inside = (a <= mm < a + width) if convention == "write-first" else (a < mm <= a + width)
                if inside:
                    out[i, k] += p ** -mm
    return out
