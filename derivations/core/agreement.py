"""Agreement between two routes to one result: one metric, one table of tolerances, poles paired.

Every comparison of two independent routes (the residues against scipy, the translator against
the programs executed frame by frame, the transition matrix against the event-driven simulator,
...) goes through :meth:`derivations.core.ledger.Ledger.cross_check`, which measures it here.

The metric
    :func:`normwise`: ``||value - reference||_inf / ||reference||_inf`` over the whole result (a
    coefficient vector, a frequency response, a list of poles).  A coefficient formed by
    cancellation is small and carries the absolute rounding of the large ones, so comparing each
    entry relative to itself measures the last bit of one processor's BLAS kernel, not the route
    (issue 19: 1.22e-10 "relative" on one machine for a vector that agrees to 1.4e-15).
The tolerances
    :data:`TOLERANCES`, each chosen from the route's own error (conditioning, operations) and written
    with its reason; where the error depends on where a rational function is evaluated (near its
    poles), the tolerance is computed from the condition of the evaluation instead
    (:func:`evaluation_error`, :func:`product_error`, :func:`bounded`).  A value against a printed
    literal is held to half a unit of its last digit
    (:meth:`~derivations.core.ledger.Ledger.digits_check`), not to a route's tolerance.  The rule kept by ``build.py check``: on the machines
    where CI runs, every measured difference is at most :data:`MARGIN` of its tolerance, so that
    another processor, BLAS kernel or library version cannot tip a check over.
Poles
    :func:`paired`: two routes' poles matched by a minimum-cost assignment
    (:func:`scipy.optimize.linear_sum_assignment`), not by sorting: sorting puts the two halves of
    a conjugate pair in an order that depends on the last bit of the imaginary parts, and the
    "difference" is then twice the imaginary part.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Tolerance", "TOLERANCES", "MARGIN", "normwise", "evaluation_error", "product_error", "bounded", "evaluation_tolerance", "paired", "paired_poles", "ordered",
           "ratio"]

#: The largest measured/tolerance ratio accepted where CI runs (a hundredfold margin).
MARGIN = 0.01


@dataclass(frozen=True)
class Tolerance:
    """A cross-check's bound on :func:`normwise` and why it is that size."""

    name: str
    value: float
    why: str

    def __float__(self) -> float:
        return self.value


def _tolerances(*items: Tolerance) -> dict[str, Tolerance]:
    return {q.name: q for q in items}


#: The one table of tolerances between routes (name -> :class:`Tolerance`).
TOLERANCES = _tolerances(
    Tolerance("coefficients", 1e-12,
              "a rational function's coefficients from exact residues (rounded once from 30 digits) "
              "against a double-precision route (scipy's expm of a matrix of order <= 4, or the "
              "Appendix series): a few hundred operations at eps 2.2e-16 with ||AT|| < 1, about 1e-14; "
              "the bound is 100 times that"),
    Tolerance("series", 1e-9,
              "a sequence summed directly (powers of z, |z| > 1, hundreds of terms) or iterated "
              "frame by frame (difference equations, the programs executed, 40 frames) against the "
              "exact transfer function: the sum accumulates up to ~1e3 eps per term, relative to the "
              "largest term"),
    Tolerance("eigenvalues", 1e-8,
              "poles as roots of a characteristic polynomial (50-digit) against the eigenvalues of a "
              "double-precision state map: a simple eigenvalue to eps times its condition, and a "
              "cluster of two within 1e-3 to sqrt(eps ||A||) ~ 1e-8 at worst"),
    Tolerance("routes", 1e-9,
              "two double-precision routes to a multirate loop (the transition matrix over the period, "
              "and vector switch decomposition with its buffer registers), each a few thousand "
              "operations on matrices with entries near 1: each about 1e-12, the bound 1000 times it"),
    Tolerance("simulator", 1e-6,
              "the event-driven simulator's fundamental, from a steady state reached after settling "
              "e^-30 of the slowest pole and summed over whole periods, against the transition matrix: "
              "the transient left is e^-30 = 1e-13 of the response, the sums' rounding about 1e-12; "
              "the bound is issue 11's 1e-6"),
    Tolerance("jsbsim", 1e-9,
              "the toolkit's prediction of a sampled JSBSim channel (the translator's z-domain transfer function "
              "on the unit circle, or the transition matrix's sampled view) against JSBSim's own execution: "
              "both are the same difference equations in double precision, JSBSim's over a few thousand frames, "
              "and the fundamental is a least-squares fit over whole periods (about 1e-13 in a trial); the bound "
              "is issue 24's 1e-9"),
    Tolerance("jsbsim closed loop", 1e-2,
              "JSBSim's closed loop with its airframe against the toolkit's prediction, frequency by frequency "
              "(measured over predicted, against 1): the prediction is the loop linearized at the trim, so JSBSim "
              "differs by the loop's nonlinearity over the sine's amplitude and by what the airframe model leaves "
              "out (the NED axes' rotation over the round Earth, a trim that is an equilibrium only to its residual "
              "accelerations): issue 24's bound, 1 % in magnitude and 1 degree in phase, which a complex relative "
              "difference of 1e-2 implies (1e-2 rad is 0.57 degree)"),
    Tolerance("jsbsim airframe", 1e-3,
              "the airframe program (JSBSim's integrators on its derivatives measured at the trim) against JSBSim's "
              "own response to a step of a surface of 1e-4 rad, over 2 s, relative to each output's largest value: "
              "the step's second-order terms are about its size relative to the tables' scales (1e-4), and what the "
              "longitudinal model leaves out grows over the window to about 1e-4 of the response on the global5000 "
              "(the lateral motion the Earth's rotation couples in: yaw rate 4e-5 of the pitch rate after 0.8 s; the "
              "NED axes' rotation, V/R = 3e-5 rad/s); the bound is ten times the larger"),
    Tolerance("frame slip", 1e-10,
              "the age of data by the lifted buffer register (exact rationals, rounded once) against the "
              "event-driven simulator, whose event times run to 3.1 s over two slip cycles, each within a "
              "few eps of 3 s (7e-16 s): ages of 39 to 78 ms are then known to about 1e-14 relative, at most "
              "1e-12 with a hundred such roundings; the bound is 100 times that"),
)


def normwise(value, reference, floor: float = 0.0) -> float:
    """``||value - reference||_inf / max(||reference||_inf, floor)``; the absolute norm of the
    difference when both are zero; ``inf`` when the shapes differ.

    ``floor`` is the scale below which a difference counts as absolute: the programs executed frame
    by frame round relative to their largest signal, not to the output compared.

    >>> f"{normwise([1.0, 2e-5], [1.0, 2.00001e-5]):.1e}"
    '1.0e-10'
    >>> normwise([0.0], [0.0])
    0.0
    >>> normwise([1e-3], [2e-3], floor=1.0)
    0.001
    """
    value, reference = np.asarray(value, dtype=complex), np.asarray(reference, dtype=complex)
    if value.shape != reference.shape:
        return float("inf")
    if not value.size:
        return 0.0
    difference = float(np.max(np.abs(value - reference)))
    scale = max(float(np.max(np.abs(reference))), floor)
    if not np.isfinite(difference):
        return float("inf")
    return difference / scale if scale > 0 else difference


def evaluation_error(num, den, points) -> np.ndarray:
    """A first-order bound on |dH(z)| at each point for H = N(z)/D(z) evaluated from double-precision
    coefficients ``num``, ``den`` (highest power first).

    The coefficients are accurate normwise over the pair: each within delta = the ``coefficients``
    tolerance (itself 100 times the routes' error) of the largest coefficient s = max(|n|, |d|).  A
    numerator formed by cancellation (scipy's N = det(zI - Phi + Gamma C) - det(zI - Phi), entries
    of 2e-5 against a denominator of 1 to 3) is accurate to that, not to its own size.  Then
    |dH(z)| <= delta s (sum_k |z|^k over N + |H(z)| sum_k |z|^k over D) / |D(z)|: the condition of the
    evaluation, large near a pole (Case 1's integrator at z = 1 and its poles at 0.95 and 0.985 give
    about 1e4 at omega T = 0.05).
    """
    num, den = np.atleast_1d(np.asarray(num, dtype=float)), np.atleast_1d(np.asarray(den, dtype=float))
    x = np.asarray(points, dtype=complex)
    delta = TOLERANCES["coefficients"].value
    size = max(float(np.max(np.abs(num))), float(np.max(np.abs(den))))
    H = np.polyval(num, x) / np.polyval(den, x)
    powers = lambda c: np.polyval(np.ones(len(c)), np.abs(x))
    return delta * size * (powers(num) + np.abs(H) * powers(den)) / np.abs(np.polyval(den, x))


def product_error(factors, points) -> tuple[np.ndarray, np.ndarray]:
    """(the product of N_k(z)/D_k(z), a first-order bound on its error) at each point, the factors
    given as double-precision ``(num, den)`` coefficient arrays: each factor's relative error
    (:func:`evaluation_error` over its value) adds up in the product."""
    x = np.asarray(points, dtype=complex)
    value, relative = np.ones_like(x), np.zeros(x.shape)
    for num, den in factors:
        h = np.polyval(num, x) / np.polyval(den, x)
        value, relative = value * h, relative + evaluation_error(num, den, x) / np.abs(h)
    return value, np.abs(value) * relative


def bounded(name: str, bound, reference, why: str) -> Tolerance:
    """The tolerance on :func:`normwise` of a pointwise error ``bound`` against ``reference``: the
    largest bound relative to the largest |reference|."""
    value = float(np.max(np.asarray(bound)) / np.max(np.abs(np.asarray(reference))))
    return Tolerance(name, value, f"{why}: {value:.1e}")


def evaluation_tolerance(num, den, points) -> Tolerance:
    """The bound on :func:`normwise` for N(z)/D(z) evaluated at ``points`` from double-precision
    coefficients against the exact function: :func:`evaluation_error` relative to the largest |H|.

    >>> float(evaluation_tolerance([1.0], [1.0, -0.5], [1j])) > 1e-12
    True
    """
    H = np.polyval(num, np.asarray(points, dtype=complex)) / np.polyval(den, np.asarray(points, dtype=complex))
    return bounded("coefficient evaluation", evaluation_error(num, den, points), H,
                   f"the coefficients' tolerance {TOLERANCES['coefficients'].value:.0e} (normwise over numerator and "
                   "denominator) times the condition of evaluating N(z)/D(z) at the points, relative to the largest |H|")


def ratio(measured: float | None, tolerance: float | None) -> float | None:
    """The margin used: measured/tolerance (``None`` for a check with no tolerance, 0 for exact)."""
    if measured is None or tolerance is None:
        return None
    if tolerance == 0:
        return 0.0 if measured == 0 else float("inf")
    return measured / tolerance


def paired(poles, others) -> tuple[np.ndarray, np.ndarray]:
    """``others`` reordered to face ``poles`` one to one, by the assignment of least total distance.

    >>> a, b = paired([1 + 1j, 1 - 1j, 0.5], [0.5, 1 - 1j, 1 + 1j])
    >>> bool(np.all(a == b))
    True
    """
    from scipy.optimize import linear_sum_assignment

    poles, others = np.asarray(poles, dtype=complex).ravel(), np.asarray(others, dtype=complex).ravel()
    if len(poles) != len(others):
        raise ValueError(f"paired: {len(poles)} poles against {len(others)}")
    rows, cols = linear_sum_assignment(np.abs(poles[:, None] - others[None, :]))
    return poles[rows], others[cols]


def paired_poles(poles, others, floor: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:
    """The poles of modulus above ``floor`` of two routes, :func:`paired` (a nilpotent block's zero
    poles come out of an eigensolver as eps^(1/k), so they are left out); ``ValueError`` when the
    routes have different numbers of them."""
    big = lambda q: np.asarray(q, dtype=complex).ravel()[np.abs(np.asarray(q, dtype=complex).ravel()) > floor]
    a, b = big(poles), big(others)
    if len(a) != len(b):
        raise ValueError(f"{len(a)} poles of modulus above {floor:g} against {len(b)}")
    return paired(a, b)


def ordered(poles, digits: int = 9) -> np.ndarray:
    """Poles in an order that does not depend on the eigensolver (for showing and storing them):
    by real part, then imaginary part, each rounded to ``digits`` decimals.

    >>> ordered([0.5 - 1j, 0.2, 0.5 + 1j]).tolist()
    [(0.2+0j), (0.5-1j), (0.5+1j)]
    """
    q = np.asarray(poles, dtype=complex).ravel()
    return q[np.lexsort((np.round(q.imag, digits), np.round(q.real, digits)))]
