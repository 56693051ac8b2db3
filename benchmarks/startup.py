"""How fast the command line answers what needs no derivation (issue 20, item 5), in one run.

    python benchmarks/startup.py [--runs N]

Times, as fresh processes, ``python -c pass`` (the interpreter's own start: the unit) and
``python build.py`` with ``--help``, a bad option, and inputs refused before any derivation
(``--config /dev/null``, ``compare`` on a directory), interleaved so that a load on the shared
machine falls on all of them alike; prints each one's min/median/max seconds and its median
as a ratio to ``python -c pass`` (goal: ``--help`` well under a second).
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _commands(scratch: Path) -> dict[str, list[str]]:
    build = [sys.executable, str(ROOT / "build.py")]
    return {
        "python -c pass": [sys.executable, "-c", "pass"],
        "build.py --help": [*build, "--help"],
        "build.py --format docx": [*build, "--format", "docx"],
        "build.py --config /dev/null": [*build, "--config", "/dev/null", "--out", str(scratch / "out")],
        "build.py compare DIR": [*build, "compare", str(scratch)],
    }


def _time(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   env={**os.environ, "PYTHONPATH": str(ROOT)})
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15, help="runs of each command (default 15)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="startup-bench-") as scratch:
        commands = _commands(Path(scratch))
        times: dict[str, list[float]] = {name: [] for name in commands}
        for _ in range(args.runs):          # interleaved: one of each, then again
            for name, command in commands.items():
                times[name].append(_time(command))
    unit = statistics.median(times["python -c pass"])
    print(f"{args.runs} interleaved runs each; seconds min / median / max, and the median over python -c pass's")
    for name, seconds in times.items():
        print(f"  {name:30s} {min(seconds):6.3f} / {statistics.median(seconds):6.3f} / {max(seconds):6.3f} s"
              f"   ratio {statistics.median(seconds) / unit:5.2f}")


if __name__ == "__main__":
    main()
