"""Problem correction (Sec. IV.B): the advance ratio(s) Δ that make a simulated loop most faithful.

The seed's own instance is the synthesis of Δ = 0.5 + 1/π (Eq. 13) for the double integration
with a one-frame delay.  :func:`correct` finds, for one or two integration statements of a
configuration, the Δ of Table 1's family (Eq. 10) that minimises the study's criterion against
the reference (or maximises Table 2's band), each evaluation a rewritten program measured by the
transition matrix (:mod:`derivations.study.measure`):

1. a grid of :data:`GRID` points per free Δ over the bounds (a product for two);
2. from the best grid point, bounded Brent's method (one Δ) or Nelder-Mead (two), the ratios
   rounded to the statement's six decimals (the FORTRAN text carries them so);
3. the sensitivity: the criterion at each Δ moved by ±0.01 (Table 2's band has kinks where its
   amplitude and phase limits cross, so the optimum can be sharp).

Eq. 13's value is a different criterion: equal amplitude of the single integrator and 1/s at the
folding frequency (:func:`folding_match`), solved here by Brent's method from Eq. 12.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..responses.integration_response import single_ratio
from .file import Correction, Study
from .measure import CRITERIA, Candidate, measure, score

__all__ = ["Corrected", "correct", "candidate_at", "folding_match", "GRID", "GRID_2D", "MAXFEV", "SENSITIVITY", "DIGITS"]

#: Grid points per free Δ: one Δ, and each of two (a product).
GRID, GRID_2D = 21, 11
#: Nelder-Mead's evaluations at most (two free Δ).
MAXFEV = 150
#: The offset of the sensitivity (the issue's ±0.01).
SENSITIVITY = 0.01
#: Decimals of Δ in the FORTRAN statement (the seed's 0.818310).
DIGITS = 6


@dataclass(frozen=True)
class Corrected:
    """The optimum of one :class:`~derivations.study.file.Correction`."""

    name: str
    targets: tuple[str, ...]
    deltas: tuple[float, ...]
    value: float                       # the criterion at the optimum
    criterion: str
    sensitivity: tuple[dict, ...]      # {"target", "offset", "value", "worse_by"} per ±0.01 move
    statements: tuple[str, ...]        # the FORTRAN statements to use
    evaluations: int
    grid: tuple[tuple[float, ...], tuple[float, ...]]   # the grid's Δ and its values (one free Δ)
    status: str = "ok"
    at_bound: bool = False             # the optimum is a bound of the search: it may improve beyond
    T: float = math.nan                # the loop's period at the optimum (Table 2's band in omega T)

    def shown(self, value: float) -> str:
        """A value of the criterion as tables show it (Table 2's band in omega T)."""
        return f"ωT = {value * self.T:.4f}" if self.criterion == "band" else f"{value:.5g}"


def candidate_at(c: Correction, deltas) -> Candidate:
    """The correction's configuration with its free integrations at ``deltas`` (rounded to the
    statement's digits) and its fixed ones as stated."""
    changes = [("integration", f"{c.where}.fixed", (t,), (a,)) for t, a in c.fixed]
    changes += [("integration", c.where, (t,), (round(float(d), DIGITS),)) for t, d in zip(c.targets, deltas)]
    label = ", ".join(f"{t} Δ={round(float(d), DIGITS):g}" for t, d in zip(c.targets, deltas))
    return Candidate(f"{c.name}: {label}", c.base, tuple(changes))


def correct(study: Study, c: Correction, progress=lambda s: None) -> Corrected:
    """The Δ of ``c.targets`` optimising the study's criterion (module docstring)."""
    criterion = study.comparison.criterion
    larger_better = CRITERIA[criterion][1]
    calls = [0]
    cache: dict[tuple, float] = {}

    def value(deltas) -> float:
        key = tuple(round(float(min(max(d, c.bounds[0]), c.bounds[1])), DIGITS) for d in deltas)
        if key not in cache:
            calls[0] += 1
            row = measure(candidate_at(c, key), study.reference, study.comparison, only=criterion)
            v = score(row, criterion)
            cache[key] = v if row["status"] == "ok" and not math.isnan(v) else math.nan
        return cache[key]

    def cost(deltas) -> float:
        v = value(deltas)
        return math.inf if math.isnan(v) else (-v if larger_better else v)

    grid = np.linspace(c.bounds[0], c.bounds[1], GRID if len(c.targets) == 1 else GRID_2D)
    progress(f"correcting {c.name}: {len(grid) ** len(c.targets)} grid points")
    points = [(d,) for d in grid] if len(c.targets) == 1 else [(a, b) for a in grid for b in grid]
    costs = [cost(p) for p in points]
    best = points[int(np.argmin(costs))]
    step = float(grid[1] - grid[0])
    if len(c.targets) == 1:
        lo, hi = max(best[0] - step, c.bounds[0]), min(best[0] + step, c.bounds[1])
        res = scipy.optimize.minimize_scalar(lambda d: cost((d,)), bounds=(lo, hi), method="bounded",
                                             options={"xatol": 10.0 ** -DIGITS})
        found = (float(res.x),)
    else:
        res = scipy.optimize.minimize(lambda d: cost(tuple(d)), np.array(best), method="Nelder-Mead",
                                      options={"xatol": 10.0 ** -DIGITS, "fatol": 1e-10, "maxfev": MAXFEV, "initial_simplex":
                                               [best, (best[0] + step, best[1]), (best[0], best[1] + step)]})
        found = tuple(float(q) for q in res.x)
    # the refinement may not beat the grid (a plateau, a kink): keep the better
    optimum = min([tuple(best), found], key=cost)
    optimum = tuple(round(float(min(max(d, c.bounds[0]), c.bounds[1])), DIGITS) for d in optimum)
    v = value(optimum)
    sensitivity = []
    for k, t in enumerate(c.targets):
        for offset in (-SENSITIVITY, SENSITIVITY):
            moved = list(optimum)
            moved[k] = moved[k] + offset
            if not c.bounds[0] <= moved[k] <= c.bounds[1]:
                continue
            w = value(tuple(moved))
            worse = (v - w) if larger_better else (w - v)
            sensitivity.append({"target": t, "offset": offset, "value": w, "worse_by": worse})
    variant = candidate_at(c, optimum).variant()
    free = {t.split(":")[1] for t in c.targets}
    statements = tuple(q.after for q in variant.rewrites if q.axis == "integration" and q.names[0] in free)
    grid_values = tuple(value((d,)) for d in grid) if len(c.targets) == 1 else ()
    at_bound = any(math.isclose(d, b, abs_tol=10.0 ** -DIGITS) for d in optimum for b in c.bounds)
    period = measure(candidate_at(c, optimum), study.reference, study.comparison, only=criterion)["T"]
    return Corrected(c.name, c.targets, optimum, v, criterion, tuple(sensitivity), statements, calls[0],
                     (tuple(float(d) for d in grid), grid_values) if grid_values else ((), ()),
                     "ok" if not math.isnan(v) else "failed", at_bound, period)


def folding_match(delay: bool = False) -> float:
    """Δ with |(1/T) G(e^{jπ}, Δ)| equal to the ideal integrator's 1/π at the folding frequency
    (the seed's derivation of Eq. 13), by Brent's method on Eq. 12 evaluated just below θ = π."""
    theta = math.pi * (1 - 1e-12)
    f = lambda d: abs(single_ratio(theta, d, delay)) - 1.0  # noqa: E731
    return float(scipy.optimize.brentq(f, 0.5 + 1e-9, 2.0, xtol=1e-15))
