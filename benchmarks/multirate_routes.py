"""Run time of the multirate routes against the number of phases, in one run (issue 14, item 2).

    python benchmarks/multirate_routes.py [--repeat 3]

The transition-matrix route (:mod:`derivations.responses.transition`: build the one-period map
from the programs, then d/d_c at 50 frequencies with aliases -2..2) on Case 3's programs with
the two computers at T/n_1 = 50 ms and T/n_2 for several (n_1, n_2) (Case 4 is (3, 2), then
70 ms, 51.3 ms, 50.5 ms); and the residue route of Case 4 (:mod:`derivations.seed.case4_loop`: the
symbolic lifts, A^T, B^T, the poles' cross-check), which exists for (3, 2) only, cold (its
caches cleared).  Then frame slip, 40 ms against 39 ms: the lifted buffer register, the transition
matrix of the data path and the simulator.  Printed: seconds per route and their ratios.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from derivations.program.config import load_configuration  # noqa: E402
from derivations.responses.transition import transition_model  # noqa: E402
from derivations.seed.sources import CONFIGS_DIR  # noqa: E402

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


def timed(f, repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t)
    return best


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    omega = np.geomspace(0.01, 10.0, 50)
    base = None
    with tempfile.TemporaryDirectory() as where:
        for n1, n2 in PAIRS:
            cfg = configuration(n1, n2, Path(where))
            seconds = timed(lambda: transition_model(cfg).response(omega, 2), args.repeat)
            base = base or seconds
            print(f"transition matrix, phases ({n1}, {n2}): {seconds:.4f} s  ({seconds / base:.1f} x (3, 2))")

    def residue():
        from derivations.seed import case4, case4_loop, case4_response

        for f in (case4.element, case4.buffer_register, case4._translation, case4_loop.lifted_loop,
                  case4_loop.verified_loop, case4_response.model):
            f.cache_clear()
        case4_response.model().response(omega, 2)

    seconds = timed(residue, 1)
    print(f"residue route (Case 4 only), phases (3, 2): {seconds:.2f} s  ({seconds / base:.0f} x the transition matrix)")

    from derivations.seed import frame_slip

    cfg = frame_slip.configuration()
    register = timed(lambda: frame_slip.lifted_ages(cfg), args.repeat)
    path = timed(lambda: transition_model(cfg).response(omega, 2), args.repeat)
    simulated = timed(lambda: frame_slip.simulated_ages(cfg, periods=2), args.repeat)
    print(f"frame slip 40/39 ms (dimensions 39, 40): lifted buffer register {register:.3f} s, transition matrix "
          f"of the data path {path:.3f} s, simulator over two slip cycles {simulated:.3f} s "
          f"(register/simulator {register / simulated:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
