"""Machine-readable results: ``results.json`` (every build; ``checks.json`` is :mod:`.checks_file`).

``results.json`` holds, for each transfer function a translation derived (Sec. II.D steps
2-4; for the seed, Cases 1-3: Eq. 15, Tables 11 and 14), its symbolic form (a sympy string
and LaTeX), its numerator and denominator coefficients in descending powers of z at the
parameter values, its zeros, poles and gain (the seed's factored notation: gain times
(z - zero) ... over (z - pole) ...), the frame time and its stability (every pole inside
the unit circle).

The file is deterministic bytes (:func:`~derivations.report.render.json_bytes`: sorted keys;
floats by ``repr``, which round-trips).
"""
from __future__ import annotations

import sympy as sp

from ..core.algebra import canonical
from ..core.printing import Math
from ..core.symbols import z
from ..loops.translate import Translation
from .output import Artifact
from .render import json_bytes

__all__ = ["transfer_results", "results_artifact"]


#: digits of the coefficients and roots: the exact coefficients hold exponentials, and the
#: slow poles crowd near z = 1, where double precision would blur a pole on the circle
_DIGITS = 40
#: a pole this close to the unit circle is on it (an integrator's z = 1), and an imaginary
#: part this small is rounding: the 40-digit roots of multiplicity up to 3 are accurate to
#: 1e-13, far below any physical margin
_ON_CIRCLE = 1e-12


def _polynomials(at_values) -> tuple[list, list]:
    """Numerator and denominator coefficients (descending powers of z) at ``_DIGITS`` digits,
    the denominator monic; ``([], [1])`` for an identically zero ratio."""
    import mpmath

    if at_values == 0:
        return [], [mpmath.mpf(1)]
    num, den = sp.fraction(sp.cancel(sp.together(at_values)))
    with mpmath.workdps(_DIGITS):
        # real parameter values give real coefficients: an imaginary part is rounding of I terms
        sides = [[mpmath.mpf(str(sp.re(sp.N(c, _DIGITS)))) for c in sp.Poly(side, z).all_coeffs()]
                 for side in (num, den)]
        lead = sides[1][0]
        return [c / lead for c in sides[0]], [c / lead for c in sides[1]]


def _roots(coeffs: list) -> list[complex]:
    """The roots of a polynomial (descending coefficients), at ``_DIGITS`` digits, sorted."""
    import mpmath

    if len(coeffs) < 2:
        return []
    with mpmath.workdps(_DIGITS):
        roots = mpmath.polyroots(coeffs, maxsteps=400, extraprec=4 * _DIGITS)
    roots = [complex(r) for r in roots]
    # a real root comes back with a rounding-sized imaginary part, and a root of multiplicity m
    # is only accurate to 10^(-40/m) (a double pole at z = 1 splits by 1e-20): print it as real
    roots = [complex(r.real, 0.0) if abs(r.imag) <= _ON_CIRCLE * max(1.0, abs(r)) else r for r in roots]
    return sorted(roots, key=lambda r: (r.real, r.imag))


def _pairs(roots: list[complex]) -> list[list[float]]:
    return [[float(r.real), float(r.imag)] for r in roots]


def _stability(poles: list[complex]) -> tuple[str, float | None]:
    """``stable`` (every pole inside the unit circle), ``marginal`` (the outermost on it) or
    ``unstable``, and the largest pole magnitude (``None`` without poles)."""
    if not poles:
        return "stable", None
    largest = max(abs(p) for p in poles)
    if largest < 1.0 - _ON_CIRCLE:
        return "stable", float(largest)
    return ("marginal" if largest <= 1.0 + _ON_CIRCLE else "unstable"), float(largest)


def _one(tr: Translation, name: str, key: str | None) -> dict:
    cfg = tr.configuration
    w = cfg.transfer[name]
    H = tr.transfer_functions[name]
    at_values = canonical(H.subs(cfg.values))
    num, den = _polynomials(at_values)
    zeros, poles = (_roots(num), _roots(den)) if num else ([], [])
    stability, largest = _stability(poles)
    return {
        "id": f"{key}.{name}" if key else name,
        "name": name,
        "title": w.title,
        "configuration": cfg.name,
        "symbolic": sp.sstr(H),
        "latex": Math.of(H).tex,
        "numerator": [float(c) for c in num] or [0.0],
        "denominator": [float(c) for c in den],
        "zeros": _pairs(zeros),
        "poles": _pairs(poles),
        # the denominator is monic: the leading numerator coefficient is the gain of the
        # factored form gain (z - zero)... / (z - pole)...
        "gain": float(num[0]) if num else 0.0,
        "identically_zero": not num,
        "frame_time": {"symbol": str(cfg.timing.frame_time), "value": float(sp.N(cfg.timing.frame_value, 30))},
        "stable": stability == "stable",
        "stability": stability,
        "largest_pole_magnitude": largest,
    }


def transfer_results(translations, keys=None) -> list[dict]:
    """One entry per transfer function of each translation, in the configuration's order.

    ``keys`` (one per translation, e.g. the seed's ``case1``) prefix the ids (``case1.G1``);
    without them the id is the transfer function's name in its configuration.
    """
    if isinstance(translations, Translation):
        translations = [translations]
    keys = list(keys) if keys is not None else [None] * len(translations)
    return [_one(tr, name, key) for tr, key in zip(translations, keys) for name in tr.transfer_functions]


def results_artifact(translations, keys=None) -> Artifact:
    """``results.json``: :func:`transfer_results` as deterministic bytes."""
    return Artifact("results.json", json_bytes({"transfer_functions": transfer_results(translations, keys)}))
