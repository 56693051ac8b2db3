"""Run time of the multirate routes against the number of phases, in one run (issue 14, item 2).

    python benchmarks/multirate_routes.py [--repeat 3]

The transition-matrix route (:mod:`derivations.responses.transition`: build the one-period map
from the programs, then d/d_c at 50 frequencies with aliases -2..2) on Case 3's programs with
the two computers at T/n_1 = 50 ms and T/n_2 for several (n_1, n_2) (Case 4 is (3, 2), then
70 ms, 51.3 ms, 50.5 ms); and the residue route of Case 4 (:mod:`derivations.seed.case4_loop`: the
symbolic lifts, A^T, B^T, the poles' cross-check), which exists for (3, 2) only, cold (its
caches cleared).  Then frame slip, 40 ms against 39 ms: the lifted buffer register, the transition
matrix of the data path and the simulator.  Every route is warmed up once and the repetitions are
interleaved (benchmarks/timing.py); printed: seconds and ratios, min / median / max, and the
exponent of the transition matrix's time against the frames in a period.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from derivations.program.config import load_configuration  # noqa: E402
from derivations.responses.transition import transition_model  # noqa: E402
from derivations.seed.sources import CONFIGS_DIR  # noqa: E402
from timing import interleaved, ratio_line  # noqa: E402

PAIRS = ((3, 2), (7, 5), (40, 39), (101, 100))


def configuration(n1: int, n2: int, where: Path):
    """Case 4's configuration with the 1819 at T/n1 = 50 ms and the 8400 at T/n2 (T = n1 x 50 ms)."""
    text = (CONFIGS_DIR / "case4.toml").read_text()
    period = n1 * 50  # ms
    text = text.replace('DT1 = { symbol = "T_3", value = "0.05" }', f'DT1 = {{ symbol = "T_3", value = "{period}.0/{n1}/1000.0" }}')
    text = text.replace('DT2 = { symbol = "T_2", value = "0.075" }', f'DT2 = {{ symbol = "T_2", value = "{period}.0/{n2}/1000.0" }}')
    text = text.replace('"../programs/', f'"{(CONFIGS_DIR.parent / "programs").as_posix()}/')
    path = where / f"rates_{n1}_{n2}.toml"
    path.write_text("max_phases = 1000\n" + text)
    return load_configuration(path, allow_outside=True, multirate=True)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    omega = np.geomspace(0.01, 10.0, 50)
    with tempfile.TemporaryDirectory() as where:
        configurations = {pair: configuration(*pair, Path(where)) for pair in PAIRS}
        routes = {pair: (lambda cfg=cfg: transition_model(cfg).response(omega, 2))
                  for pair, cfg in configurations.items()}
        samples = interleaved(routes, args.repeat)
    base = samples[PAIRS[0]]
    print(f"transition matrix (build and 50 frequencies x 5 aliases), {args.repeat} interleaved repetitions "
          "after one warm-up each; seconds and the ratio to (3, 2), min / median / max:")
    for (n1, n2), times in samples.items():
        print("  " + ratio_line(f"phases ({n1}, {n2}), {n1 + n2} frames a period", times, base))
    frames = np.log([n1 + n2 for n1, n2 in PAIRS])
    exponent = np.polyfit(frames, np.log([statistics.median(samples[q]) for q in PAIRS]), 1)[0]
    print(f"  time against frames per period: exponent {exponent:.2f} (least squares on the medians)")

    def residue():
        from derivations.seed import case4, case4_loop, case4_response

        for f in (case4.element, case4.buffer_register, case4._translation, case4_loop.lifted_loop,
                  case4_loop.verified_loop, case4_response.model):
            f.cache_clear()
        case4_response.model().response(omega, 2)

    cold = interleaved({"residue": residue, "transition": routes_32(omega)}, max(1, args.repeat // 2), warmup=0)
    print("  " + ratio_line("residue route of Case 4 (symbolic lifts, cold) against the transition matrix",
                            cold["residue"], cold["transition"]))

    from derivations.seed import frame_slip

    cfg = frame_slip.configuration()
    slip = interleaved({"register": lambda: frame_slip.lifted_ages(cfg),
                        "path": lambda: transition_model(cfg).response(omega, 2),
                        "simulator": lambda: frame_slip.simulated_ages(cfg, periods=2)}, args.repeat)
    print("frame slip 40/39 ms (dimensions 39, 40), against the simulator over two slip cycles:")
    print("  " + ratio_line("lifted buffer register", slip["register"], slip["simulator"]))
    print("  " + ratio_line("transition matrix of the data path", slip["path"], slip["simulator"]))
    return 0


def routes_32(omega):
    """Case 4's own transition matrix, (3, 2) phases, built from its configuration each call."""
    from derivations.seed import case4_response

    cfg = case4_response.simulation_configuration()
    return lambda: transition_model(cfg).response(omega, 2)


if __name__ == "__main__":
    sys.exit(main())
