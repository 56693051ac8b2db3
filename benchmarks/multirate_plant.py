"""A newcomer's PI loop on two computers against the same loop on one (issue 21), measured in one run.

    python benchmarks/multirate_plant.py [--repeat 3]

``examples/pi_euler`` (the PI controller and the plant at one frame time: the translator) and
``data/pi_two_rates`` (the same controller every 100 ms behind a 30 ms I/O front end, common
period 300 ms: the transition matrix, its plant readout integrated segment by segment) each build
their whole report (``build.py --config FILE --no-cache``: figures, checks, LaTeX and latexmk) in a
fresh process, the two interleaved.  Printed: CPU seconds of each build and its children
(min / median / max) and the two-computer build's ratio to the one-computer build, repetition by
repetition (the issue's bound: a few times).
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from timing import children_cpu, ratio_line, spread

ROOT = Path(__file__).resolve().parents[1]
BUILDS = {"one computer (examples/pi_euler)": ROOT / "examples" / "pi_euler" / "system.toml",
          "two computers (data/pi_two_rates)": Path(__file__).resolve().parent / "data" / "pi_two_rates" / "system.toml"}


def build(config: Path, out: Path) -> float:
    """CPU seconds of one cold report build of ``config``."""
    start = children_cpu()
    subprocess.run([sys.executable, "build.py", "--config", str(config), "--out", str(out), "--no-cache", "--quiet"],
                   cwd=ROOT, check=True)
    return children_cpu() - start


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    cpu = {name: [] for name in BUILDS}
    with tempfile.TemporaryDirectory() as scratch:
        for rep in range(args.repeat):
            for k, (name, config) in enumerate(BUILDS.items()):
                cpu[name].append(build(config, Path(scratch) / f"out-{rep}-{k}"))
            print(f"repetition {rep + 1}/{args.repeat} done", file=sys.stderr, flush=True)
    one, two = cpu.values()
    print(f"{list(BUILDS)[0]}: {spread(one)} s CPU")
    print(ratio_line(list(BUILDS)[1], two, one, "s CPU"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
