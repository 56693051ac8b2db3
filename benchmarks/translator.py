"""The translator's cost against the size of a program, and a user's report on hard plants (issue 22,
items 0 and 3), measured in one run.

    python benchmarks/translator.py [--repeat 3] [--chain 1 2 4 8 16 24 32] [--no-plants]

1. **A chain of N first-order lags**: one computer, N statements ``Xk = Xk + DT*A*(X(k-1) - Xk)``
   (Euler lags in series, ``X0`` read from outside), the ratio X_N/X_0 wanted, with the lag's rate a
   and the frame time T symbols.  Each N is translated (:func:`derivations.loops.translate.translate`:
   rules, z-domain, the ledgered solve, the checks against the executed program) in a fresh
   process; printed: the translation's CPU seconds (min/median/max over the repetitions), their
   ratio to N = 1, and the exponent p of t ~ N^p fitted by least squares over every N and over
   N >= 8 (where the fixed costs no longer dominate).  Goal: N = 32 under 10 s.
2. **A user's report on hard plants**: ``build.py --config FILE --no-cache`` (the whole report:
   translation, figures, the hybrid responses, LaTeX and latexmk) for configurations a simulator
   engineer writes with the plant in its parameters' names: complex poles (the seed's examples
   ``lightly_damped`` and ``pid_lightly_damped``, zeta = 0.05 and 0.3), PID (``pid_tustin``), a
   lead-lag on a third-order plant and a PID on a fourth-order plant with two lightly damped modes
   (written here).  Printed: CPU seconds of the build process and its children (min/median/max)
   and their ratio to the goal of a minute.

Every run is a fresh process and the repetitions are interleaved (all items once, then again),
so that a change in the machine's load falls on every item alike; CPU seconds
(``os.times`` of the children, benchmarks/timing.py) rather than wall time, the machine being shared.
"""
from __future__ import annotations

import argparse
import math
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from timing import children_cpu

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
#: A minute: the goal for a user's report (issue 22, item 0).
PLANT_GOAL = 60.0
#: The goal for the chain of 32 lags (issue 22, item 3).
CHAIN_GOAL = 10.0

_TRANSLATE = """
import sys, time
from derivations.program.config import load_configuration
from derivations.loops.translate import translate
cfg = load_configuration(sys.argv[1])
start = time.process_time()
translate(cfg)
print(time.process_time() - start)
"""


def chain(n: int, where: Path) -> Path:
    """The configuration of a chain of ``n`` first-order lags (module docstring), written in ``where``."""
    lines = ["      SUBROUTINE CHAIN"]
    previous = "X0"
    for k in range(1, n + 1):
        lines.append(f"      X{k}=X{k}+DT*A*({previous}-X{k})")
        previous = f"X{k}"
    (where / f"chain{n}.f").write_text("\n".join(lines + ["      RETURN", "      END"]) + "\n")
    path = where / f"chain{n}.toml"
    path.write_text(f'''title = "A chain of {n} first-order lags"
[parameters]
A = {{ symbol = "a", value = "2.0", positive = true }}
DT = {{ symbol = "T", value = "0.05" }}
[computer.CPU]
frame_time = "DT"
programs = ["chain{n}.f"]
calls = ["CHAIN"]
reads = {{ X0 = "outside" }}
writes = ["{previous}"]
[transfer.H]
output = "{previous}"
input = "X0"
''')
    return path


_LEAD_LAG = """C     SUBROUTINE LEAD -- a lead-lag U/E = GC (z - ZC)/(z - PC), E = YC - Y.
      SUBROUTINE LEAD
      E=YC-Y
      U=GC*(E-ZC*EP)+PC*UP
      EP=E
      UP=U
      RETURN
      END
"""

_PID = (EXAMPLES / "pid_tustin" / "pid.f").read_text()

_COMMON = """
[names]
YC = 'y_c'
Y = 'y'
U = 'u'

[transfer.closed]
title = "closed loop $y/y_c$"
latex = '\\frac{{y}}{{y_c}}'
output = "Y"
input = "YC"
"""


def lead_lag_third(where: Path) -> Path:
    """A lead-lag on a third-order plant: a lightly damped pair (zeta = 0.4) and a real pole."""
    (where / "lead.f").write_text(_LEAD_LAG)
    path = where / "lead_lag_third.toml"
    path.write_text('''title = "A lead-lag on a third-order plant"
[parameters]
GC = { symbol = "K_c", value = "2.0" }
ZC = { symbol = "z_c", value = "0.9" }
PC = { symbol = "p_c", value = "0.5" }
DT = { symbol = "T", value = "0.05" }
WN = { symbol = "omega_n", value = "4", positive = true }
ZETA = { symbol = "zeta", value = "0.4", positive = true }
P = { symbol = "a_p", value = "3", positive = true }

[computer.CPU]
frame_time = "DT"
programs = ["lead.f"]
calls = ["LEAD"]
reads = { YC = "outside", Y = "plant" }
writes = ["U"]

[[plant]]
title = "a pair and a lag"
input = "U"
output = "Y"
numerator = ["WN*WN*P"]
denominator = [[1, "2*ZETA*WN", "WN*WN"], [1, "P"]]
''' + _COMMON)
    return path


def pid_fourth(where: Path) -> Path:
    """The PID of ``pid_tustin`` on a fourth-order plant: two lightly damped modes (zeta 0.2 and 0.1)."""
    (where / "pid.f").write_text(_PID)
    path = where / "pid_fourth.toml"
    path.write_text('''title = "A PID on a fourth-order plant"
[parameters]
GP = { symbol = "K_P", value = "0.8" }
GI = { symbol = "K_I", value = "0.2" }
GD = { symbol = "K_D", value = "0.05" }
DT = { symbol = "T", value = "0.05" }
W1 = { symbol = "omega_1", value = "2", positive = true }
Z1 = { symbol = "zeta_1", value = "0.2", positive = true }
W2 = { symbol = "omega_2", value = "8", positive = true }
Z2 = { symbol = "zeta_2", value = "0.1", positive = true }

[computer.CPU]
frame_time = "DT"
programs = ["pid.f"]
calls = ["PID"]
reads = { YC = "outside", Y = "plant" }
writes = ["U"]

[[plant]]
title = "two lightly damped modes"
input = "U"
output = "Y"
numerator = ["W1*W1*W2*W2"]
denominator = [[1, "2*Z1*W1", "W1*W1"], [1, "2*Z2*W2", "W2*W2"]]
''' + _COMMON)
    return path


#: A build still running after ten times the goal is stopped and reported as such.
PLANT_LIMIT = 10 * PLANT_GOAL


def _run(args: list[str], limit: float | None = None) -> tuple[float, str]:
    """(CPU seconds of the process and its children, its stdout) for one fresh process; ``inf``
    when it was stopped after ``limit`` seconds."""
    before = children_cpu()
    try:
        done = subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=limit,
                              env={**__import__("os").environ, "PYTHONPATH": str(ROOT)})
    except subprocess.TimeoutExpired:
        return float("inf"), ""
    if done.returncode:
        raise SystemExit(f"{' '.join(args)} failed ({done.returncode}): {done.stderr.strip()[-500:]}")
    return children_cpu() - before, done.stdout


def _spread(values: list[float]) -> str:
    return f"{min(values):7.2f} {statistics.median(values):7.2f} {max(values):7.2f}"


def _exponent(ns: list[int], times: list[float]) -> float:
    """p of t = c N^p by least squares on the logarithms."""
    xs, ys = [math.log(n) for n in ns], [math.log(t) for t in times]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--chain", type=int, nargs="*", default=[1, 2, 4, 8, 16, 24, 32])
    parser.add_argument("--no-plants", action="store_true", help="the chain only")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        where = Path(tmp)
        chains = {n: chain(n, where) for n in args.chain}
        plants = {} if args.no_plants else {
            "lightly_damped (complex pair, zeta 0.05)": EXAMPLES / "lightly_damped" / "system.toml",
            "pid_lightly_damped (PID, zeta 0.3)": EXAMPLES / "pid_lightly_damped" / "system.toml",
            "pid_tustin (PID, servo motor)": EXAMPLES / "pid_tustin" / "system.toml",
            "lead-lag, third-order plant": lead_lag_third(where),
            "PID, fourth-order plant": pid_fourth(where)}
        translation = {n: [] for n in chains}
        process = {n: [] for n in chains}
        builds = {name: [] for name in plants}
        for rep in range(args.repeat):
            for n, path in chains.items():
                cpu, out = _run(["-c", _TRANSLATE, str(path)])
                translation[n].append(float(out.strip().splitlines()[-1]))
                process[n].append(cpu)
            for k, (name, path) in enumerate(plants.items()):
                out = where / f"report-{rep}-{k}"
                cpu, _ = _run(["build.py", "--config", str(path), "--out", str(out), "--no-cache", "--quiet",
                               "--allow-outside"], PLANT_LIMIT)
                builds[name].append(cpu)
            print(f"repetition {rep + 1}/{args.repeat} done", file=sys.stderr, flush=True)
    if chains:
        first = statistics.median(translation[min(chains)])
        print(f"chain of N first-order lags: translation CPU s (min median max), its ratio to N = {min(chains)}, "
              f"and the whole process's CPU s; {args.repeat} interleaved runs")
        for n in chains:
            t = statistics.median(translation[n])
            print(f"  N = {n:3d}: {_spread(translation[n])}   x{t / first:7.1f}   process {_spread(process[n])}")
        ns = list(chains)
        med = [statistics.median(translation[n]) for n in ns]
        print(f"  exponent p of t ~ N^p: {_exponent(ns, med):.2f} over N = {ns[0]}..{ns[-1]}"
              + (f", {_exponent([n for n in ns if n >= 8], [t for n, t in zip(ns, med) if n >= 8]):.2f} over N >= 8"
                 if sum(n >= 8 for n in ns) >= 2 else ""))
        if max(ns) == 32:
            print(f"  N = 32 against the goal of {CHAIN_GOAL:g} s: ratio {statistics.median(translation[32]) / CHAIN_GOAL:.2f}")
    if plants:
        print(f"a user's report, build.py --config --no-cache: CPU s (min median max) and ratio to {PLANT_GOAL:g} s")
        for name, cpus in builds.items():
            if math.isinf(max(cpus)):
                print(f"  {name:42s} stopped after {PLANT_LIMIT:g} s wall in {sum(map(math.isinf, cpus))} of "
                      f"{len(cpus)} runs (goal {PLANT_GOAL:g} s: not met)")
            else:
                print(f"  {name:42s} {_spread(cpus)}   ratio {statistics.median(cpus) / PLANT_GOAL:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
