"""How long the JSBSim proofs take: JSBSim's own runs against the toolkit's prediction, in one run
(issue 24, item 5: running JSBSim for the proofs takes seconds, not minutes).

    python benchmarks/jsbsim_proof.py [--repeat 1]

For every proof case of tests/test_jsbsim_proof.py (one channel per linear component type of
tests/jsbsim/aircraft/fcs_proof, the execrate-4 chain, the section order, the shipped c172x
altitude hold): the configuration read (XML, and the operating point from JSBSim), the
toolkit's prediction (the translator's transfer function, or the transition matrix, on the
unit circle), and JSBSim's runs (six frequencies, each from a freshly loaded aircraft).
Printed: seconds per case, the ratio JSBSim run / prediction (min, median, max), and the
totals.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from derivations.program.config import load_configuration  # noqa: E402
from derivations.responses.jsbsim_proof import default_tests, predict  # noqa: E402
from derivations.simulation.jsbsim_run import measure  # noqa: E402
from jsbsim_aircraft import CASES, HERE, ORDER, configuration  # noqa: E402


def cases():
    for name, (i, o) in CASES.items():
        yield name, lambda i=i, o=o: configuration(i, o)
    yield "order", lambda: configuration("test/in", "test/fcs-out", aircraft=ORDER)
    yield "c172x_altitude_hold", lambda: load_configuration(HERE / "c172x_altitude_hold" / "xml.toml")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1, help="runs of JSBSim per case (the fastest is kept)")
    args = parser.parse_args(argv)
    ratios, totals = [], {"read": 0.0, "predict": 0.0, "jsbsim": 0.0}
    print(f"{'case':22s} {'read s':>8s} {'predict s':>10s} {'JSBSim s':>9s} {'frames':>8s} {'JSBSim/predict':>15s}")
    for name, make in cases():
        t = time.perf_counter()
        cfg = make()
        read = time.perf_counter() - t
        fe = cfg.jsbsim
        tests = default_tests(int(cfg.timing.period / cfg.parameters["DT"].value))
        t = time.perf_counter()
        p = predict(cfg, tests)
        predicted = time.perf_counter() - t
        best, frames = float("inf"), 0
        for _ in range(args.repeat):
            t = time.perf_counter()
            runs = measure(fe.source, fe.dt, fe.input, fe.output, tests, amplitude=0.1, settle=p.settle,
                           modulus=p.modulus, residue=p.residue, initial=fe.initial, trim=fe.trim,
                           properties=fe.properties)
            best = min(best, time.perf_counter() - t)
            frames = sum(q.frames for q in runs)
        ratios.append(best / predicted)
        for k, v in (("read", read), ("predict", predicted), ("jsbsim", best)):
            totals[k] += v
        print(f"{name:22s} {read:8.3f} {predicted:10.3f} {best:9.3f} {frames:8d} {best / predicted:15.3f}")
    print(f"JSBSim run / toolkit prediction over {len(ratios)} cases: min {min(ratios):.3f}, median "
          f"{statistics.median(ratios):.3f}, max {max(ratios):.3f}")
    print(f"totals: reading {totals['read']:.2f} s, predictions {totals['predict']:.2f} s, JSBSim runs "
          f"{totals['jsbsim']:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
