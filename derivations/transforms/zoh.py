"""Zero-order-hold discretization (GM0)^T = [G(s) M0(s)]^T by three independent routes.

M0(s) = (1 - e^{-sT})/s is the DAC of Case 1 (Eq. 15).  The routes:

:func:`zoh_residues`
    exact and symbolic: (GM0)^T = (1 - z^{-1}) Z{G(s)/s}, the z-transform taken as the
    sum of residues of F(s) z/(z - e^{sT}) at the poles of F = G/s (Refs. 1, 2; the
    partial-fraction result of Section III, Case 1).  :func:`zoh_partial_fractions`
    returns the same result term by term, in the report's layout.  The residues come from
    the one engine, :mod:`derivations.transforms.residues`; a complex pole pair is kept
    together as one real second-order term in e^{sigma T}, cos(omega T), sin(omega T),
    exact for every T > 0.
:func:`zoh_appendix`
    the report's Appendix algorithm (Eqs. A-1 to A-14): the state form A-4, Phi and
    Gamma by the Taylor series A-11/A-12 with F^n from the recursion A-13/A-14, and
    G(z) from A-9/A-10.
:func:`zoh_scipy`
    :func:`scipy.signal.cont2discrete` (``method='zoh'``: Pade ``expm`` of a
    controllable-form realization), an implementation independent of the two above.

The numeric routes take and return coefficient arrays, highest power first.  Results are
normalized alike: ``denz`` monic of length M + 1 (M = order of the denominator of G(s)),
``numz`` padded with leading zeros to the same length.  :func:`tf_mismatch`
and :func:`tf_condition` compare such results at points z (values by
:func:`derivations.core.numeric.tf_eval`).

Precision (measured in tests/transforms/test_zoh.py against a 30-digit reference, orders 1..20):
the appendix route's coefficients are good to ~1e-14 relative (denominator) and
1e-16..1e-10 (numerator, limited by the cancellation that forms N_x, see
:func:`numerator_a10`); scipy's numerator loses up to 1e-5 at order 20 because ss2tf
subtracts two characteristic polynomials.  Coefficient form itself is ill conditioned
when the order is high and T small: all poles e^{pT} crowd around z = 1, so H(z)
evaluated from even correctly rounded coefficients is poor near z = 1 (see
:func:`tf_condition`, kappa up to 1e18 at order 20).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.signal
import sympy as sp

from ..core.symbols import T as _T, s as _s, z as _z
from ..core.numeric import coefficients
from .residues import conjugate_pairs, real_coefficients, step_expansion

__all__ = ["zoh_residues", "zoh_partial_fractions", "zoh_appendix", "zoh_scipy",
           "state_form_a4", "taylor_phi_gamma", "numerator_a10", "tf_coeffs",
           "tf_mismatch", "tf_condition"]


# --------------------------------------------------------------------------- symbolic

def _check_symbolic_T(T):
    T = sp.sympify(T)
    if T.is_positive is False or (T.is_number and not T.is_positive):
        raise ValueError(f"frame time T must be positive, got {T}")
    return T


def _pole_terms(G, s, z, T):
    """Per pole p of F = G/s: (p, m, r, P, w) with (1 - 1/z) Res_{s=p}[F(s) z/(z - e^{sT})]
    = P(z, w)/(z - w)^m, w standing for e^{pT}; r is the residue of F at a simple pole.

    The residues come from the one engine (:mod:`derivations.transforms.residues`), the
    kernel z/(z - e^{sT}) being the advanced z-transform's at Δ = 0.  Its derivatives are
    taken in u = e^{sT} (d/ds = T u d/du), so that every intermediate is rational in z and
    w; ``cancel`` with e^{pT} as generators (complex poles) is orders of magnitude slower.
    """
    T = _check_symbolic_T(T)
    F = step_expansion(G, s)
    if F.num == 0:
        return T, []
    u = sp.Dummy("u")
    out = []
    for p, m in F.poles.items():
        taylor = F.taylor(p)
        kernel = [z / (z - u)]
        for _ in range(1, m):
            kernel.append(T * u * sp.diff(kernel[-1], u))
        res = F.residue(p, kernel, taylor)
        w = sp.Integer(1) if p == 0 else sp.Dummy("w")
        P = sp.cancel(sp.together((1 - 1 / z) * res.subs(u, w) * (z - w) ** m))
        out.append((p, m, taylor[0] if m == 1 else None, P, w))
    return T, out


@dataclass(frozen=True)
class _Group:
    """One real term P(z)/factor of (GM0)^T: a real (or symbolic) pole, or a conjugate pair.

    ``P`` and ``factor`` are written in dummies (w for e^{pT}; E, C, S for e^{sigma T},
    cos(omega T), sin(omega T)) that ``subs`` replaces.
    """

    poles: tuple
    order: int
    r: sp.Expr | None
    P: sp.Expr
    factor: sp.Expr
    subs: dict


def _groups(G, s, z, T):
    """The per-pole terms of :func:`_pole_terms`, conjugate pairs joined into real terms.

    For a pair p = sigma + i omega, q = conj p, with w_p = E (C + i S), w_q = E (C - i S):
    P_p/(z - w_p)^m + P_q/(z - w_q)^m = [P_p (z - w_q)^m + P_q (z - w_p)^m]/Q^m with
    Q = (z - w_p)(z - w_q) = z^2 - 2 E C z + E^2 (using C^2 + S^2 = 1 exactly), and the
    numerator's imaginary parts cancel exactly (:func:`~derivations.transforms.residues.real_coefficients`).
    """
    T, terms = _pole_terms(G, s, z, T)
    by_pole = {t[0]: t for t in terms}
    singles, pairs = conjugate_pairs({t[0]: t[1] for t in terms})
    out = []
    for p in singles:
        _, m, r, P, w = by_pole[p]
        if p == 0:
            out.append(_Group((p,), m, r, P, (z - 1) ** (m - 1), {}))
        else:
            out.append(_Group((p,), m, r, P, (z - w) ** m, {w: sp.exp(p * T)}))
    for p, q in pairs:
        (_, m, _, Pp, wp), (_, _, _, Pq, wq) = by_pole[p], by_pole[q]
        E, C, S = sp.Dummy("E", positive=True), sp.Dummy("C", real=True), sp.Dummy("S", real=True)
        up, uq = E * (C + sp.I * S), E * (C - sp.I * S)
        X = sp.together(Pp.subs(wp, up) * (z - uq) ** m + Pq.subs(wq, uq) * (z - up) ** m)
        num, den = sp.fraction(X)
        P = real_coefficients(num, [z, E, C, S]) / real_coefficients(den, [z, E, C, S])
        sigma, omega = sp.re(p), sp.im(p)
        out.append(_Group((p, q), m, None, P, (z**2 - 2 * E * C * z + E**2) ** m,
                          {E: sp.exp(sigma * T), C: sp.cos(omega * T), S: sp.sin(omega * T)}))
    return T, out


def zoh_residues(G, s: sp.Symbol = _s, z: sp.Symbol = _z, T=_T) -> sp.Expr:
    """(GM0)^T = (1 - z^{-1}) Z{G(s)/s} exactly, as one rational function of z.

    Z{F(s)} = sum over the poles p of F of Res_{s=p} [F(s) z/(z - e^{sT})], repeated
    poles (e.g. the double pole of G/s at s = 0 when G has an integrator) by the
    derivative formula.  The poles may be symbolic (-a, Z_w); they must be findable
    by :func:`sympy.roots` factor by factor.

    Parameters
    ----------
    G : sympy expression
        Proper rational G(s) (Eq. A-2), e.g. Case 1's a(-Z_dT)/((s+a) s (s-Z_w)).
    s, z, T : sympy symbols or numbers
        Laplace variable, z-transform variable and frame time (T > 0).

    Returns
    -------
    sympy.Expr
        N(z)/(c D(z)): N collected in powers of z, c free of z, D = (z - 1)^k
        prod (z - e^{pT})^m over the poles of G (k integrators; the factor 1 - z^{-1}
        cancels one power of z - 1).  Common factors of G itself are not cancelled.
        A complex pole pair p, conj p = sigma +- i omega gives the real factor
        (z^2 - 2 e^{sigma T} cos(omega T) z + e^{2 sigma T})^m and real coefficients in
        e^{sigma T}, cos(omega T), sin(omega T): valid for every T > 0.

    Raises
    ------
    ValueError
        G not rational in s, not proper, poles not in closed form, or T <= 0.
    """
    T, groups = _groups(G, s, z, T)
    if not groups:
        return sp.Integer(0)
    # D = prod of the factors; the s = 0 term P_0/(z - 1)^{m0} has P_0 divisible by z - 1
    N = 0
    for g in groups:
        P = sp.cancel(g.P / (z - 1)) if g.poles == (0,) else g.P
        N += P * sp.Mul(*[h.factor for h in groups if h is not g])
    subs = {k: v for g in groups for k, v in g.subs.items()}
    N, scale = sp.fraction(sp.cancel(N))  # scale: the residues' denominators, free of z, w
    N = sp.collect(sp.expand(N.subs(subs)), z)
    D = sp.Mul(*[g.factor for g in groups]).subs(subs)
    return N / (sp.factor(scale) * D)


def zoh_partial_fractions(G, s: sp.Symbol = _s, z: sp.Symbol = _z, T=_T) -> list:
    """(GM0)^T as a list of partial-fraction terms in the report's layout (Case 1).

    A simple pole p != 0 of G(s)/s with residue r gives r (z - 1)/(z - e^{pT}); the
    pole at s = 0 (of order 1 + number of integrators) gives a constant plus terms
    c_k/(z - 1)^k; other repeated poles give P(z)/(z - e^{pT})^m; a conjugate pair
    sigma +- i omega one real term P(z)/(z^2 - 2 e^{sigma T} cos(omega T) z + e^{2 sigma T})^m.  The sum of the
    list equals :func:`zoh_residues`.
    """
    T, groups = _groups(G, s, z, T)
    out = []
    for g in sorted(groups, key=lambda q: (len(q.poles), q.poles[0] != 0, sp.default_sort_key(q.poles[0]))):
        p, m, r, P = g.poles[0], g.order, g.r, g.P
        if len(g.poles) == 2:
            # a conjugate pair: one real second-order term (Im parts cancelled exactly)
            out.append(sp.factor(P).subs(g.subs) / g.factor.subs(g.subs))
        elif p == 0:
            # the report's order: constant first, then c/(z-1), c/(z-1)^2, ...
            parts = sp.Add.make_args(sp.apart(sp.cancel(P / (z - 1) ** m), z))
            parts = sorted(parts, key=lambda q: sp.degree(sp.fraction(sp.together(q))[1], z))
            out.extend(sp.factor(q) for q in parts)
        elif m == 1:
            out.append(sp.factor(r) * (z - 1) / (z - sp.exp(p * T)))
        else:
            out.append(sp.factor(P).subs(g.subs) / (z - sp.exp(p * T)) ** m)
    return out


def tf_coeffs(H: sp.Expr, z: sp.Symbol = _z, dps: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """Numeric (numz, denz) of a rational function of z with numeric coefficients.

    The routes' convention (``denz`` monic, ``numz`` padded to its length) applied by the
    numeric boundary (:func:`derivations.core.numeric.coefficients`, ``dps`` digits,
    N/D taken as :func:`zoh_residues` returns it).  Used to put :func:`zoh_residues` (with
    numbers for the parameters) beside the numeric routes.
    """
    return coefficients(H, z, dps=dps, cancel=False, monic=True, pad=True)


# --------------------------------------------------------------------------- numeric

def _check_T(T) -> float:
    T = float(T)
    if not (np.isfinite(T) and T > 0):
        raise ValueError(f"frame time T must be positive and finite, got {T}")
    return T


def _normalize(num, den) -> tuple[np.ndarray, np.ndarray]:
    """Validate a continuous (num, den) and return them with den monic (Eq. A-2)."""
    num = np.atleast_1d(np.asarray(num, dtype=float))
    den = np.atleast_1d(np.asarray(den, dtype=float))
    if num.ndim != 1 or den.ndim != 1:
        raise ValueError("num and den must be 1-D coefficient arrays (highest power first)")
    if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
        raise ValueError("num and den must be finite")
    den = np.trim_zeros(den, "f")
    if den.size == 0:
        raise ValueError("denominator of G(s) is zero")
    num = np.trim_zeros(num, "f")
    if num.size == 0:
        num = np.zeros(1)
    if num.size > den.size:
        raise ValueError(f"G(s) is not proper (numerator degree {num.size - 1} > "
                         f"denominator degree {den.size - 1}); a ZOH needs a proper G(s)")
    lead = den[0]
    return np.concatenate([np.zeros(den.size - num.size), num]) / lead, den / lead


def state_form_a4(num, den) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The report's state form, Eq. A-4: ``(F, G, C, D)`` with y = C x + D u.

    With A-2 written as G(s) = (A_M s^M + ... + A_0)/(s^M + B_{M-1} s^{M-1} + ... + B_0)
    (A_M = 0 unless the relative degree is 0), the first state is y - A_M x, F has the
    first column -B_{M-1}, ..., -B_0 and ones on the superdiagonal, and G has the
    entries A_k - B_k A_M.  (This is the observable canonical form.)
    """
    A, B = _normalize(num, den)
    M = B.size - 1
    F = np.zeros((M, M))
    if M:
        F[:, 0] = -B[1:]
    F[np.arange(M - 1), np.arange(1, M)] = 1.0
    AM = A[0]
    G = A[1:] - B[1:] * AM
    C = np.eye(M)[0] if M else np.zeros(0)
    return F, G, C, float(AM)


def taylor_phi_gamma(B, T, *, rtol: float = np.finfo(float).eps, max_terms: int = 500,
                     squarings: int | None = 0):
    """Phi = e^{FT} and Psi = int_0^T e^{F l} dl by the Taylor series A-11/A-12.

    F is the A-4 matrix of the monic denominator coefficients ``B`` = [1, B_{M-1}, ...,
    B_0].  The terms E_n = F^n T^n/n! are built by the report's recursion: the first
    column of E_{n+1} from A-13, the others pushed down one column from E_n (A-14),
    both scaled by T/(n+1) (the same recursion carried out on FT/(n+1), so that neither
    F^n nor n! overflows); O(M^2) per term, no general matrix product.  Then
    Phi = sum E_n (A-11) and Psi = sum E_n T/(n+1), so that Gamma = Psi G (A-12).

    Convergence: in the matrix 1-norm, stop once two consecutive terms satisfy
    ||E_n|| <= rtol ||Phi_n|| and ||E_n T/(n+1)|| <= rtol ||Psi_n|| (two, so that a
    single accidentally small term of a non-normal F does not end the sum).

    Scaling caveat: for large ||FT|| the terms grow to about e^{||FT||}/sqrt(||FT||)
    before they decay, so the series needs more than ||FT|| terms and, when Phi is small
    (stable poles), cancels: the relative rounding error is about eps times
    ``growth`` = sum_n ||E_n|| / ||Phi|| (e.g. 1e17 for FT = -40).  A
    ``RuntimeWarning`` is issued when eps * growth > 1e-8, a ``ValueError`` raised when
    it exceeds 1e-3.

    ``squarings=k`` evaluates the series at T/2^k and squares k times
    (Phi(2h) = Phi(h)^2, Psi(2h) = Psi(h)(I + Phi(h))); ``None`` picks k so that
    ||FT/2^k||_1 <= 1/2.  The default 0 is the report's plain algorithm, kept because
    for the companion-type F of A-4 the 1-norm is dominated by |B_0| T (up to 1e14 at
    order 20, while growth stays below 1e3 for |pT| <= 1): ``None`` then squares up
    to 22 times and was measured 1e-11 accurate where the plain sum gave 1e-15.

    Returns
    -------
    Phi, Psi : ndarray
    info : dict
        ``n_terms`` (series terms summed), ``growth`` (as above), ``squarings``.

    Raises
    ------
    ValueError
        ``max_terms`` terms did not meet the criterion, the terms overflowed, or the
        sum cancelled to fewer than about three correct digits.
    """
    B = np.asarray(B, dtype=float)
    M = B.size - 1
    T = _check_T(T)
    if M == 0:
        return np.zeros((0, 0)), np.zeros((0, 0)), {"n_terms": 0, "growth": 1.0, "squarings": 0}
    col = -B[1:]  # first column of F: -B_{M-1}, ..., -B_0
    normFT = T * max(np.abs(col).sum(), 1.0 if M > 1 else 0.0)
    if squarings is None:
        squarings = max(0, math.ceil(math.log2(normFT / 0.5))) if normFT > 0.5 else 0
    if squarings < 0:
        raise ValueError(f"squarings must be >= 0 or None, got {squarings}")
    h = T / 2.0 ** squarings
    hint = (f"||F T||_1 = {normFT:.3g}; use squarings=None (scaling and squaring) "
            "or zoh_scipy")

    E = np.eye(M)
    Phi, Psi = E.copy(), E * h
    total, small = 1.0, 0
    with np.errstate(over="ignore", invalid="ignore"):
        for n in range(max_terms):
            nxt = np.empty_like(E)
            nxt[:, 0] = E @ col          # f^{n+1}_{i,1} = sum_j f^n_{i,j} (-B_{M-j})
            nxt[:, 1:] = E[:, :-1]       # f^{n+1}_{i,j+1} = f^n_{i,j}
            E = nxt * (h / (n + 1))
            Phi += E
            Psi += E * (h / (n + 2))
            e1 = np.abs(E).sum(axis=0).max()
            if not np.isfinite(e1) or not np.all(np.isfinite(Phi)):
                raise ValueError(f"Taylor series A-11/A-12 overflowed at term {n + 1} ({hint})")
            total += e1
            converged = (e1 <= rtol * np.abs(Phi).sum(axis=0).max()
                         and e1 * h / (n + 2) <= rtol * np.abs(Psi).sum(axis=0).max())
            small = small + 1 if converged else 0
            if small == 2:
                break
        else:
            raise ValueError(f"Taylor series A-11/A-12 did not converge to rtol={rtol:.1e} "
                             f"in {max_terms} terms ({hint})")
    growth = total / np.abs(Phi).sum(axis=0).max()
    lost = np.finfo(float).eps * growth
    message = (f"Taylor series A-11/A-12 cancels: terms {growth:.1e} times the sum, "
               f"about {lost:.0e} relative error ({hint})")
    if lost > 1e-3:
        raise ValueError(message)
    if lost > 1e-8:
        warnings.warn(message, RuntimeWarning, stacklevel=2)
    for _ in range(squarings):
        Psi = Psi + Psi @ Phi
        Phi = Phi @ Phi
    return Phi, Psi, {"n_terms": n + 2, "growth": growth, "squarings": squarings}


def numerator_a10(Phi, Gamma, AM: float = 0.0, method: str = "auto"):
    """G(z) = (A_M Delta + N_x)/Delta from A-9/A-10 for the A-4 output y = x_1 + A_M x.

    Delta = det(zI - Phi) (:func:`numpy.poly`, from the eigenvalues of Phi) and
    N_x = C adj(zI - Phi) Gamma, C = (1, 0, ..., 0), by one of

    ``"charpoly"``
        the matrix determinant lemma N_x = det(zI - Phi + Gamma C) - Delta, which is
        what :func:`scipy.signal.ss2tf` does.  It subtracts two monic polynomials of
        size ||Delta|| to get N_x of size ~ ||Gamma||, so it loses the factor
        ||Delta||/||N_x|| (up to 1e7 for small T and relative degree 3).
    ``"markov"``
        adj(zI - Phi) = sum_k z^{M-1-k} R_k with R_0 = I, R_k = Phi R_{k-1} + d_k I
        (Faddeev-LeVerrier), so the coefficients of N_x are n_k = sum_{j<=k} d_j h_{k-j}
        with the Markov parameters h_i = C Phi^i Gamma: no difference of large
        polynomials, but terms of size |d_j| (|Phi|^i |Gamma|)_1.
    ``"auto"``
        whichever of the two has the smaller a-posteriori rounding estimate.

    Returns
    -------
    numz, denz : ndarray
        ``denz`` = Delta (monic), ``numz`` = A_M Delta + N_x, both of length M + 1.
    cancellation : float
        The chosen method's estimate (size of the rounded terms)/||numz||: the
        relative error of ``numz`` is about M eps times this (measured, see the tests).
    """
    M = Phi.shape[0]
    delta = np.poly(Phi)
    nc = np.poly(Phi - np.outer(Gamma, np.eye(M)[0])) - delta
    nc[0] = 0.0  # both polynomials are monic: the difference is exactly zero there
    h, hb = np.empty(M), np.empty(M)
    v, vb = np.array(Gamma, dtype=float), np.abs(Gamma)
    for i in range(M):
        h[i], hb[i] = v[0], vb[0]
        v, vb = Phi @ v, np.abs(Phi) @ vb
    nm = np.concatenate([[0.0], np.convolve(delta, h)[:M]])
    dnorm = np.linalg.norm(delta)
    scale = {"charpoly": dnorm, "markov": np.linalg.norm(np.convolve(np.abs(delta), hb)[:M])}
    if method == "auto":
        method = min(scale, key=scale.get)
    if method not in scale:
        raise ValueError(f"numerator method must be 'auto', 'charpoly' or 'markov', got {method!r}")
    numz = AM * delta + (nc if method == "charpoly" else nm)
    size = np.linalg.norm(numz)
    cancellation = (scale[method] + abs(AM) * dnorm) / size if size else 1.0
    return numz, delta, max(cancellation, 1.0)


def zoh_appendix(num, den, T, *, rtol: float = np.finfo(float).eps, max_terms: int = 500,
                 squarings: int | None = 0, numerator: str = "auto",
                 full_output: bool = False):
    """(GM0)^T by the report's Appendix algorithm (Eqs. A-1 to A-14).

    G(s) in the form A-2 -> state form A-4 (:func:`state_form_a4`) -> Phi, Gamma of the
    ZOH discretization A-5..A-7 by the Taylor series A-11..A-14
    (:func:`taylor_phi_gamma`) -> G(z) = (A_M Delta + N_x)/Delta, A-9/A-10
    (:func:`numerator_a10`).

    Parameters
    ----------
    num, den : array_like
        Coefficients of G(s), highest power first; G must be proper.
    T : float
        Frame time, > 0.
    rtol, max_terms, squarings
        Series control, see :func:`taylor_phi_gamma`.
    numerator : {"auto", "charpoly", "markov"}
        How N_x of A-10 is formed, see :func:`numerator_a10`.
    full_output : bool
        Also return a dict: ``n_terms``, ``growth``, ``squarings`` (see
        :func:`taylor_phi_gamma`) and ``cancellation`` (see :func:`numerator_a10`).

    Returns
    -------
    numz, denz : ndarray
        Coefficients of G(z), highest power first, ``denz`` monic, equal lengths.
    """
    T = _check_T(T)
    F, G, C, AM = state_form_a4(num, den)
    if F.size == 0:
        out = np.array([AM]), np.ones(1)
        info = {"n_terms": 0, "growth": 1.0, "squarings": 0, "cancellation": 1.0}
        return (*out, info) if full_output else out
    _, B = _normalize(num, den)
    Phi, Psi, info = taylor_phi_gamma(B, T, rtol=rtol, max_terms=max_terms,
                                      squarings=squarings)
    numz, denz, cancellation = numerator_a10(Phi, Psi @ G, AM, numerator)
    if full_output:
        return numz, denz, {**info, "cancellation": cancellation}
    return numz, denz


def zoh_scipy(num, den, T) -> tuple[np.ndarray, np.ndarray]:
    """(GM0)^T by :func:`scipy.signal.cont2discrete` (``method='zoh'``), normalized.

    Same validation and output convention as :func:`zoh_appendix`.
    """
    T = _check_T(T)
    A, B = _normalize(num, den)
    if B.size == 1:
        return A.copy(), np.ones(1)
    with warnings.catch_warnings():
        # scipy's normalize warns on the leading zeros that ss2tf itself produces
        warnings.simplefilter("ignore", scipy.signal.BadCoefficients)
        numz, denz, _ = scipy.signal.cont2discrete((A, B), T, method="zoh")
    numz, denz = np.ravel(numz), np.ravel(denz)
    numz = np.concatenate([np.zeros(denz.size - numz.size), numz])
    return numz / denz[0], denz / denz[0]


# --------------------------------------------------------------------------- comparison

def tf_condition(numz, denz, points) -> np.ndarray:
    """Relative condition number of evaluating N(z)/D(z) from its coefficients.

    kappa(z) = sum|n_i||z|^i / |N(z)| + sum|d_i||z|^i / |D(z)|: a normwise relative
    perturbation delta of the coefficients changes H(z) by at most about
    kappa(z) delta relative.  With the poles e^{pT} crowded at z = 1 (small T, high
    order) kappa near z = 1 reaches 1e10 and more.
    """
    points = np.asarray(points, dtype=complex)
    r = np.abs(points)
    return (np.polyval(np.abs(numz), r) / np.abs(np.polyval(numz, points))
            + np.polyval(np.abs(denz), r) / np.abs(np.polyval(denz, points)))


def tf_mismatch(h, reference) -> np.ndarray:
    """Pointwise relative difference |h - reference|/|reference| of two responses."""
    h, reference = np.asarray(h, dtype=complex), np.asarray(reference, dtype=complex)
    return np.abs(h - reference) / np.maximum(np.abs(reference), np.finfo(float).tiny)
