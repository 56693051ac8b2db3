"""Time the three (GM0)^T routes of derivations.transforms.zoh in one run and print ratios.

    python benchmarks/zoh_routes.py [--repeat N]

Plants: G(s) = 1/(s (s^2 + 2 s + 5) prod_k (s + k/2)) truncated to the order (an
integrator, a complex pair, then real poles), T = 0.05 s.  The routes are warmed up and their
``--repeat`` runs interleaved (benchmarks/timing.py); ratios are min / median / max over the
repetitions; the residue route (exact sympy, numeric rational parameters) is timed including
the conversion to coefficients (tf_coeffs) and only up to order 4.
Ratios, not absolute times, are the point: they hold across machines.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
from pathlib import Path

# Small matrices: a multi-threaded BLAS spends more time waking threads than computing
# (10 ms instead of 0.2 ms per scipy expm on a loaded machine), which would swamp the
# ratios; one thread unless the caller says otherwise.  Must precede the numpy import.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import sympy as sp  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from timing import interleaved, spread  # noqa: E402
from derivations.transforms.zoh import tf_coeffs, zoh_appendix, zoh_residues, zoh_scipy  # noqa: E402

T = sp.Rational(1, 20)
s = sp.Symbol("s")


def plant(order: int) -> sp.Expr:
    factors = [s, s**2 + 2 * s + 5] + [s + sp.Rational(k, 2) for k in range(1, order)]
    den, n = sp.Integer(1), 0
    for f in factors:
        d = sp.degree(f, s)
        if n + d <= order:
            den, n = den * f, n + d
    return 1 / sp.expand(den)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    print(f"{'order':>5} {'scipy [ms], median':>19}  {'appendix/scipy (min / median / max)':<36} residues/scipy")
    for order in (1, 2, 3, 4, 8, 12, 16, 20):
        G = plant(order)
        num, den = (sp.Poly(q, s).all_coeffs() for q in sp.fraction(G))
        num, den = [float(c) for c in num], [float(c) for c in den]
        routes = {"scipy": lambda: zoh_scipy(num, den, float(T)), "appendix": lambda: zoh_appendix(num, den, float(T))}
        if order <= 4:
            routes["residues"] = lambda: tf_coeffs(zoh_residues(G, s, sp.Symbol("z"), T))
        t = interleaved(routes, args.repeat if order > 4 else 2)
        ratio = lambda name: [a / b for a, b in zip(t[name], t["scipy"])]  # noqa: E731
        res = spread(ratio("residues")) if "residues" in t else "-"
        print(f"{order:5d} {1e3 * statistics.median(t['scipy']):19.3f}  {spread(ratio('appendix')):<36} {res}")


if __name__ == "__main__":
    main()
