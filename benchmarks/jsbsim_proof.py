"""How long the JSBSim proofs take: JSBSim's own runs against the toolkit's prediction, in one run
(issue 24, item 5: running JSBSim for the proofs takes seconds, not minutes).

    python benchmarks/jsbsim_proof.py [--repeat 1]

For every proof case of tests/responses/test_jsbsim_proof.py (one channel per linear component type of
tests/jsbsim/aircraft/fcs_proof, the execrate-4 chain, the section order, the shipped c172x
altitude hold): the configuration read (XML, and the operating point from JSBSim), the
toolkit's prediction (the translator's transfer function, or the transition matrix, on the
unit circle), and JSBSim's runs (six frequencies, each from a freshly loaded aircraft).
Printed: seconds per case, the ratio JSBSim run / prediction (min, median, max), and the
totals.

Then the proofs against amplitude (:func:`~derivations.responses.jsbsim_proof.prove_closed_loop`)
of the shipped examples: the global5000's closed loop through its airframe (reading, which
linearizes the airframe by JSBSim; prediction by the transition matrix; JSBSim's closed-loop runs
at five frequencies from 0.1 to 10 rad/s, 62.8 s to 0.6 s periods, at each amplitude), the
airframe program against JSBSim's airframe, and the X-15's amplitude study.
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
from derivations.responses.jsbsim_proof import (closed_loop_tests, default_tests, predict,  # noqa: E402
                                                prove_airframe, prove_closed_loop)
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
    print()
    print(f"{'against amplitude':32s} {'read s':>8s} {'predict s':>10s} {'JSBSim s':>9s} {'frames':>8s} "
          f"{'max |ratio - 1| per amplitude'}")
    examples = ROOT / "examples"
    for name, amplitudes in (("jsbsim_global5000_altitude_hold", (80.0, 10.0, 1.0)),
                             ("jsbsim_x15_pitch_sas", (0.01, 0.001, 0.0001))):
        t = time.perf_counter()
        cfg = load_configuration(examples / name / "system.toml", multirate=True)
        read = time.perf_counter() - t
        t = time.perf_counter()
        proof = prove_closed_loop(cfg, amplitudes)
        whole = time.perf_counter() - t
        frames = sum(q.frames for run in proof.measurements for q in run)
        differences = ", ".join(f"{a:g}: {d:.1e}" for a, d in zip(proof.amplitudes, proof.differences()))
        print(f"{name:32s} {read:8.3f} {whole - proof.jsbsim_seconds:10.3f} {proof.jsbsim_seconds:9.3f} "
              f"{frames:8d} {differences}")
        if cfg.jsbsim.airframe is not None:
            t = time.perf_counter()
            step = prove_airframe(cfg)
            print(f"{'  the airframe against JSBSim':32s} {'':8s} {time.perf_counter() - t - step.seconds:10.3f} "
                  f"{step.seconds:9.3f} {2 * len(step.jsbsim):8d} {step.ledger.steps[-1].measured:.1e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
