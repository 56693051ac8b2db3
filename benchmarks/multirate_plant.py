"""The transition matrix's response with a continuous plant: each segment length's kernel once (issue 21).

    python benchmarks/multirate_plant.py [--repeat 3]

A multirate configuration with a plant (``data/pi_two_rates``: examples/pi_euler's PI controller
every 100 ms behind a 30 ms I/O front end, common period 300 ms, 13 segments of 3 lengths) is
answered at the frequencies a report asks (the figure's 400 b with aliases -2..2, and the
effective delay's 4000-point grid): by :meth:`TransitionModel.response`, whose Van Loan block
exponential is computed once per distinct segment length, and by the same sum with the kernel
computed for every segment (as before).  Printed: seconds of each, their ratio, and the largest
difference of the two results (0 when the lengths repeat exactly).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from derivations.program.config import load_configuration  # noqa: E402
from derivations.report.response_figures import frequency_grid  # noqa: E402
from derivations.responses.hybrid import HybridResponse  # noqa: E402
from derivations.responses.transition import transition_model  # noqa: E402

CONFIG = Path(__file__).resolve().parent / "data" / "pi_two_rates" / "system.toml"


def per_segment(model, omega, aliases: int):
    """The response with each segment's kernel computed anew (the sum before issue 21)."""
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    idx = np.arange(-aliases, aliases + 1)
    walks = [model._walk(b) for b in omega]
    ws = omega[:, None] + 2 * np.pi * idx[None, :] / model.T
    out = np.zeros((len(omega), len(idx)), dtype=complex)
    for k, (start, h, _) in enumerate(walks[0]):
        out += model._integrals(start, model._kernel(h, ws), np.array([walk[k][2] for walk in walks]), ws)
    return HybridResponse(omega, idx, out / model.T, model.T, model.output, model.input, model.hold)


def timed(f, repeat: int):
    best, value = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = f()
        best = min(best, time.perf_counter() - t0)
    return best, value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    model = transition_model(load_configuration(CONFIG, multirate=True))
    segments = [q[1] for q in model._walk(1.0)]
    lengths = {round(h / model.T, 12) for h in segments}
    print(f"{CONFIG.parent.name}: period {model.T:g} s, {len(segments)} segments of {len(lengths)} lengths")
    for label, omega, aliases in (("figure: 400 b, aliases -2..2", frequency_grid(model.T), 2),
                                  ("effective delay: 4000 b", np.geomspace(1e-4 * np.pi / model.T, np.pi / model.T, 4000), 0)):
        once, a = timed(lambda: model.response(omega, aliases), args.repeat)
        every, b = timed(lambda: per_segment(model, omega, aliases), args.repeat)
        diff = float(np.max(np.abs(a.coefficients - b.coefficients)) / np.max(np.abs(b.coefficients)))
        print(f"{label}: once per length {once:.3f} s, per segment {every:.3f} s, ratio {once / every:.3f}; "
              f"largest relative difference {diff:.1e}")


if __name__ == "__main__":
    main()
