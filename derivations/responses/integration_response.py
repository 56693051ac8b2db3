"""Integration algorithms against the ideal integrator: Figs. 2-3, Table 2's limits, the best Δ.

Definitions (the reading of Table 2's footnotes used throughout; see the section text)
-------------------------------------------------------------------------------------
* θ = ωT.  Single integration: the ratio of (1/T) G(e^{jθ}, Δ) (Eq. 12), times e^{-jθ}
  when output follows input by one frame, to the ideal integrator normalized the same
  way, (1/T)(1/(jω)) = 1/(jθ).  Double integration: (1/T)G1 (1/T)G2 e^{-jθ} (Eq. 14) to
  1/(jθ)^2.  The ratio depends on θ and Δ only.
* Amplitude deviation |20 log10 |ratio|| in dB; phase deviation |arg ratio| in degrees,
  principal value, the delay's own phase included (the reference has no delay).
* A Table 2 limit is the first θ in the sought range (0, :data:`THETA_MAX`] at which a
  deviation reaches its threshold (6 dB, 45 deg): a dense scan brackets the first
  crossing, :func:`scipy.optimize.brentq` refines it.  Beyond the folding frequency θ = π
  the sampled response aliases; the formula is evaluated there as the seed evidently did
  (its 3.7, 4.4, 3.4 and "> 10").  A limit not reached by :data:`THETA_MAX` is ``inf``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.optimize
import sympy as sp

from .integration import integrator_z
from ..core.symbols import Delta, T, z

__all__ = ["AMPLITUDE_DB", "PHASE_DEG", "THETA_MAX", "SCAN_POINTS", "COLUMNS",
           "normalized_response", "single_ratio", "double_ratio", "amplitude_db", "phase_deg",
           "Limit", "first_limit", "deviation_function", "case_limits", "band",
           "Optimum", "SENSITIVITY",
           "optimal_single", "optimal_double", "band_grid"]

#: Table 2 footnotes: "less than 6 db amplitude deviation", "less than 45 deg phase deviation".
AMPLITUDE_DB = 6.0
PHASE_DEG = 45.0
#: Upper end of the sought range: the seed's "> 10" cell says its curves reached ωT = 10.
THETA_MAX = 10.0
#: Scan points on (0, THETA_MAX] (spacing 5e-4) before brentq.
SCAN_POINTS = 20000
#: Table 2's columns: amplitude, phase (no delay), phase (T delay).
COLUMNS = ("amplitude", "phase_no_delay", "phase_delay")


def normalized_response() -> sp.Expr:
    """(1/T) G(z, Δ) of the integrator: T cancels, a function of z and Δ alone (Eq. 12's left side)."""
    expr = sp.cancel(integrator_z(Delta) / T)
    if T in expr.free_symbols:
        raise ValueError("normalized_response: T did not cancel from (1/T) G(z, Δ)")
    return expr


@lru_cache(maxsize=1)
def _H():
    return sp.lambdify((z, Delta), normalized_response(), "numpy")


def single_ratio(theta, delta, delay: bool = False) -> np.ndarray:
    """(1/T) G(e^{jθ}, Δ) [e^{-jθ}] / (1/(jθ)): single integration vs ideal (Fig. 2)."""
    theta = np.asarray(theta, dtype=float)
    r = _H()(np.exp(1j * theta), float(delta)) * (1j * theta)
    return r * np.exp(-1j * theta) if delay else r


def double_ratio(theta, delta1, delta2, delay: bool = True) -> np.ndarray:
    """(1/T)G1 (1/T)G2 [e^{-jθ}] / (1/(jθ))^2: double integration vs ideal (Eq. 14, Fig. 3)."""
    theta = np.asarray(theta, dtype=float)
    r = single_ratio(theta, delta1) * single_ratio(theta, delta2)
    return r * np.exp(-1j * theta) if delay else r


def amplitude_db(r) -> np.ndarray:
    """20 log10 |r| (a zero of r gives -inf)."""
    with np.errstate(divide="ignore"):
        return 20 * np.log10(np.abs(r))


def phase_deg(r) -> np.ndarray:
    """arg r in degrees, principal value (-180, 180]."""
    return np.degrees(np.angle(r))


@dataclass(frozen=True)
class Limit:
    """First θ at which a deviation reaches its threshold: ``inf`` if not in (0, theta_max].

    ``kind`` is ``"crossing"`` (the deviation passes the threshold continuously),
    ``"jump"`` (it jumps past it, e.g. where the amplitude passes through zero and the
    phase flips by 180 deg) or ``"none"``.
    """

    value: float
    kind: str
    theta_max: float


def first_limit(deviation, threshold: float, theta_max: float = THETA_MAX,
                points: int = SCAN_POINTS) -> Limit:
    """The first root of deviation(θ) = threshold on (0, theta_max]: dense scan, then brentq."""
    grid = np.linspace(0.0, theta_max, points + 1)[1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        excess = deviation(grid) - threshold
    if excess[0] >= 0:
        raise ValueError(f"first_limit: deviation already at the threshold at θ = {grid[0]:.3g}")

    def f(theta):
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(deviation(np.array([theta]))[0] - threshold)

    over = np.flatnonzero(excess >= 0)
    stop = int(over[0]) if over.size else len(grid)
    bracket = (grid[stop - 1], grid[stop]) if over.size else None
    # A narrow excursion between two scan points (a dip that just touches the threshold)
    # shows as a sampled local maximum below it: maximize there before trusting the scan.
    peaks = np.flatnonzero((excess[1:stop - 1] >= excess[:stop - 2]) & (excess[1:stop - 1] >= excess[2:stop])
                           & (excess[1:stop - 1] > -0.05 * threshold)) + 1
    for k in peaks:
        top = scipy.optimize.minimize_scalar(lambda q: -f(q), bounds=(grid[k - 1], grid[k + 1]),
                                             method="bounded", options={"xatol": 1e-13})
        if -top.fun >= 0:
            bracket = (grid[k - 1], float(top.x))
            break
    if bracket is None:
        return Limit(math.inf, "none", theta_max)
    root = scipy.optimize.brentq(f, *bracket, xtol=1e-13, rtol=4 * np.finfo(float).eps)
    eps = 1e-7
    step = abs(f(root + eps) - f(root - eps))
    return Limit(float(root), "jump" if step > 0.1 * threshold else "crossing", theta_max)


def _ratio(deltas: tuple, delay: bool):
    d = [float(v) for v in deltas]
    if len(d) == 1:
        return lambda th: single_ratio(th, d[0], delay)
    return lambda th: double_ratio(th, d[0], d[1], delay)


def _amplitude_dev(ratio):
    return lambda th: np.abs(amplitude_db(ratio(th)))


def _phase_dev(ratio):
    return lambda th: np.abs(phase_deg(ratio(th)))


def deviation_function(deltas: tuple, column: str):
    """θ -> the deviation Table 2's ``column`` limits: |dB| (amplitude) or |deg| (phase)."""
    if column == "amplitude":
        return _amplitude_dev(_ratio(deltas, len(deltas) == 2))
    if column in ("phase_no_delay", "phase_delay"):
        return _phase_dev(_ratio(deltas, column == "phase_delay"))
    raise ValueError(f"deviation_function: unknown column {column!r}; one of {COLUMNS}")


def case_limits(deltas: tuple, points: int = SCAN_POINTS, theta_max: float = THETA_MAX) -> dict:
    """Table 2's three limits for one case: ``{column: Limit}``.

    The amplitude is the same with and without the delay (|e^{-jθ}| = 1); it is computed
    for the case as Table 2 uses it (single: no delay; double: with delay, Eq. 14).
    """
    thresholds = {"amplitude": AMPLITUDE_DB, "phase_no_delay": PHASE_DEG, "phase_delay": PHASE_DEG}
    return {col: first_limit(deviation_function(deltas, col), thresholds[col], theta_max, points)
            for col in COLUMNS}


def band(deltas: tuple, delay: bool, points: int = SCAN_POINTS,
         theta_max: float = THETA_MAX) -> tuple[float, str]:
    """The ωT band within both 6 dB and 45 deg, and which criterion ends it."""
    ratio = _ratio(deltas, delay)
    amp = first_limit(_amplitude_dev(ratio), AMPLITUDE_DB, theta_max, points).value
    ph = first_limit(_phase_dev(ratio), PHASE_DEG, theta_max, points).value
    if math.isclose(amp, ph, rel_tol=1e-8):
        return min(amp, ph), "both"
    return (amp, "amplitude") if amp < ph else (ph, "phase")


def _limits_gap(deltas: tuple, delay: bool, points: int) -> float:
    """Amplitude limit minus phase limit (the band's kink is a root)."""
    ratio = _ratio(deltas, delay)
    return (first_limit(_amplitude_dev(ratio), AMPLITUDE_DB, THETA_MAX, points).value
            - first_limit(_phase_dev(ratio), PHASE_DEG, THETA_MAX, points).value)


@dataclass(frozen=True)
class Optimum:
    """The advance ratio(s) maximizing :func:`band` for one timing case."""

    deltas: tuple
    band: float
    limited_by: str
    equivalent: tuple = ()   # other ratios with the same band (mirror or swap), if any
    nearby: float = math.nan  # the smallest band with each Δ moved by +/- SENSITIVITY


#: Offset of the advance ratio for :attr:`Optimum.nearby` (how sharp the optimum is).
SENSITIVITY = 0.01


def _nearby(deltas: tuple, delay: bool) -> float:
    offsets = [-SENSITIVITY, 0.0, SENSITIVITY]
    if len(deltas) == 1:
        moved = [(deltas[0] + a,) for a in offsets if a]
    else:
        moved = [(deltas[0] + a, deltas[1] + b) for a in offsets for b in offsets if a or b]
    return min(band(m, delay)[0] for m in moved)


def optimal_single(delay: bool, bounds=(0.0, 2.0), grid: int = 201, points: int = 4000) -> Optimum:
    """Δ maximizing the band of one integration: dense grid, then bounded Brent refinement.

    Without the delay the ratio at 1 - Δ is the conjugate of that at Δ, so the band is
    symmetric about Δ = 1/2; the optimum >= 1/2 is reported, its mirror in ``equivalent``.
    """
    ds = np.linspace(bounds[0], bounds[1], grid)
    values = np.array([band((d,), delay, points)[0] for d in ds])
    i = int(np.argmax(values))
    lo, hi = ds[max(i - 1, 0)], ds[min(i + 1, grid - 1)]
    res = scipy.optimize.minimize_scalar(lambda d: -band((d,), delay, points)[0], bounds=(lo, hi),
                                         method="bounded", options={"xatol": 1e-10})
    best = float(res.x) if -res.fun >= values[i] else float(ds[i])
    # The optimum is usually a kink where the amplitude and phase limits cross: solve for it.
    gap = lambda d: _limits_gap((d,), delay, points)  # noqa: E731
    lo, hi = best - 1e-6, best + 1e-6
    if bounds[0] <= lo and hi <= bounds[1] and gap(lo) * gap(hi) < 0:
        kink = scipy.optimize.brentq(gap, lo, hi, xtol=1e-14)
        if band((kink,), delay, points)[0] >= band((best,), delay, points)[0] - 1e-12:
            best = float(kink)
    equivalent = ()
    if not delay:
        best, mirror = max(best, 1 - best), min(best, 1 - best)
        equivalent = ((mirror,),)
    value, limited_by = band((best,), delay)
    return Optimum((best,), value, limited_by, equivalent, _nearby((best,), delay))


def band_grid(values: np.ndarray, points: int = 2000) -> np.ndarray:
    """Double-integration band (with delay) on the grid values x values: ``B[i, j]`` at (Δ1_i, Δ2_j)."""
    B = np.zeros((len(values), len(values)))
    for i, d1 in enumerate(values):
        for j, d2 in enumerate(values[: i + 1]):
            # the product G1 G2 is symmetric in (Δ1, Δ2)
            B[i, j] = B[j, i] = band((d1, d2), True, points)[0]
    return B


def optimal_double(bounds=(0.0, 2.0), grid: int = 41, zoom_levels: int = 8, points: int = 2000,
                   coarse: tuple | None = None) -> Optimum:
    """(Δ1, Δ2) maximizing the double-integration band with delay (Eq. 14).

    A grid on the square (or ``coarse = (values, band_grid(values))`` already computed),
    then ``zoom_levels`` 11 x 11 grids, each spanning +/- one step of the previous around
    its best point.  The pair is reported with Δ1 >= Δ2; the swap gives the same response.
    The maximum lies on an edge of the (Δ1, Δ2) plane where the amplitude dip below the
    folding frequency just touches -6 dB (:attr:`Optimum.nearby` shows how sharp it is).
    """
    values, B = coarse if coarse is not None else (np.linspace(bounds[0], bounds[1], grid), None)
    B = band_grid(values, points) if B is None else B
    i, j = np.unravel_index(int(np.argmax(B)), B.shape)
    best, best_band, step = (float(values[i]), float(values[j])), float(B[i, j]), float(values[1] - values[0])
    for _ in range(zoom_levels):
        cand = [(best[0] + a, best[1] + b) for a in np.linspace(-step, step, 11) for b in np.linspace(-step, step, 11)]
        cand = [(min(max(a, bounds[0]), bounds[1]), min(max(b, bounds[0]), bounds[1])) for a, b in cand]
        scores = [band(c, True, points)[0] for c in cand]
        k = int(np.argmax(scores))
        if scores[k] > best_band:
            best, best_band = cand[k], scores[k]
        step /= 5
    pair = tuple(float(v) for v in sorted(best, reverse=True))
    value, limited_by = band(pair, True)
    return Optimum(pair, value, limited_by, ((pair[1], pair[0]),), _nearby(pair, True))
