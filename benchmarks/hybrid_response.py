"""Points per second of the hybrid response (Eqs. 16-17) against plain numpy, in one run.

    python benchmarks/hybrid_response.py [--case case1] [--frequencies 2000] [--aliases 10] [--repeat 20]

A point is one (frequency, alias) pair: A_i + jB_i = [G(s) M_0(s)/T]_{s = j omega_i} H(e^{jbT}).
The hybrid route is :meth:`derivations.responses.hybrid.HybridModel.response`, compiled
once (zeros, poles and gain).  The baseline evaluates the same rational functions with
``np.polyval`` of their coefficient arrays (Horner's rule) and the hold in closed form,
with nothing else: no checks, no result object.  Both are warmed up and their ``--repeat``
runs interleaved (benchmarks/timing.py); the ratio hybrid/numpy (points per second, min / median
/ max over the repetitions) is the number to compare (goal: >= 0.5).
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from derivations.responses.hybrid import hybrid_model  # noqa: E402
from timing import interleaved, spread  # noqa: E402
from derivations.seed.sources import builtin_configuration  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="case1")
    ap.add_argument("--frequencies", type=int, default=2000)
    ap.add_argument("--aliases", type=int, default=10)
    ap.add_argument("--repeat", type=int, default=20)
    args = ap.parse_args(argv)
    m = hybrid_model(builtin_configuration(args.case))
    omega = np.geomspace(0.01, np.pi / m.T, args.frequencies)
    N, T = args.aliases, m.T
    idx = np.arange(-N, N + 1)
    Hn, Hd = m.H.num, m.H.den
    Gn, Gd = (m.G.num, m.G.den) if m.G is not None else (np.array([1.0]), np.array([1.0]))

    def numpy_route():
        wi = omega[:, None] + 2 * np.pi * idx[None, :] / T
        sj = 1j * wi
        P = np.polyval(Gn, sj) / np.polyval(Gd, sj) * (1 - np.exp(-sj * T)) / sj
        zb = np.exp(1j * omega * T)
        return P / T * (np.polyval(Hn, zb) / np.polyval(Hd, zb))[:, None]

    def hybrid_route():
        return m.response(omega, N).coefficients

    a, b = hybrid_route(), numpy_route()
    agree = float(np.max(np.abs(a - b) / np.abs(b)))
    points = omega.size * idx.size
    samples = interleaved({"hybrid": hybrid_route, "numpy": numpy_route}, args.repeat)
    print(f"{args.case}: {args.frequencies} frequencies x {idx.size} aliases = {points} points "
          f"(hold {m.hold}, H of degree {len(Hd) - 1}, G of degree {len(Gd) - 1}); min / median / max of "
          f"{args.repeat} interleaved repetitions")
    for name in ("hybrid", "numpy"):
        print(f"{name:>7}: {spread(points / t for t in samples[name])} points/s")
    ratios = [n / h for h, n in zip(samples["hybrid"], samples["numpy"])]
    print(f"ratio hybrid/numpy (points per second): {spread(ratios)}  (goal >= 0.5); "
          f"largest relative difference {agree:.2e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
