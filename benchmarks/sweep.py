"""Variants per second of a sweep (issue 13, item 5) against the number of workers, in one run.

    python benchmarks/sweep.py [--workers 1 2] [--dask 2] [--only CRITERION]

The sweep: Case 3 (Table 12) against Case 1, its two integrations varied over Table 1's
family (Sec. IV.B's "competing implementations: algorithms"), SMART's DDOT over euler,
trapezoidal, rectangular, adams, Eq. 13's advance ratio and Δ = 0.7 and its D over euler,
trapezoidal, rectangular and adams: 24 variants, built by :func:`derivations.study.axes.expand`
as a study's ``[[sweep.axis]]`` tables are.  Each is measured in full (every metric of
:func:`derivations.study.measure.measure`) unless ``--only`` names one criterion.

It is run by :func:`derivations.study.sweep.run` in this process (``--workers 1``), on a spawned
process pool of each other ``--workers`` count (its start-up included: a user waits for it),
and on a ``distributed.LocalCluster`` of ``--dask`` single-threaded worker processes (started
before the clock, as a cluster is; its start-up printed apart).  Every run's rows must be the
same bytes as the first's (JSON, NaN a token); the ratios are variants per second against
the first run's.  BLAS is held to one thread in every process, as Dask's workers hold it,
so that processes, not threads, are what is counted.
"""
from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from derivations.study import axes, sweep  # noqa: E402
from derivations.study.measure import CRITERIA, Candidate, Comparison, Reference  # noqa: E402
from derivations.study.variation import load_variant  # noqa: E402

CONFIGS = ROOT / "derivations" / "seed" / "configs"
DDOT = ["euler", "trapezoidal", "rectangular", "adams", "eq13", 0.7]
D = ["euler", "trapezoidal", "rectangular", "adams"]


def candidates() -> list[Candidate]:
    base = load_variant(CONFIGS / "case3.toml", "case3", True)
    table = [axes.axis_changes({"kind": "integration", "targets": [target], "algorithms": values}, f"axis[{k}]")
             for k, (target, values) in enumerate((("SMART:DDOT", DDOT), ("SMART:D", D)))]
    return [Candidate(name, base, changes, labels) for name, changes, labels in axes.expand("case3", table)]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="process counts (1: in this process)")
    p.add_argument("--dask", type=int, default=2, help="LocalCluster worker processes (0: none)")
    p.add_argument("--only", choices=sorted(CRITERIA), help="measure this criterion's metric alone")
    args = p.parse_args(argv)

    cands = candidates()
    reference = Reference("Case 1", load_variant(CONFIGS / "case1.toml", "case1", True))
    comparison = Comparison("D", "DC", (0.01, 3.0))
    print(f"{len(cands)} Case 3 integration variants against Case 1, {'only ' + args.only if args.only else 'every metric'}; "
          f"{sweep.default_workers()} cores, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    runs = []   # (label, seconds, rows)

    def timed(label, **how):
        start = time.perf_counter()
        rows = sweep.run(cands, reference, comparison, only=args.only, **how)
        runs.append((label, time.perf_counter() - start, rows))
        print(f"  {label:<28s} {runs[-1][1]:8.2f} s", flush=True)

    def cpu() -> float:
        # this process and its reaped children (a pool's processes, a LocalCluster's after it closes)
        t = os.times()
        return t.user + t.system + t.children_user + t.children_system

    cpus = []   # CPU seconds of every process a run used (contention on a shared machine aside)
    for n in args.workers:
        before = cpu()
        timed("in this process" if n == 1 else f"process pool, {n} workers", workers=n)
        cpus.append(cpu() - before)
    if args.dask:
        from distributed import Client, LocalCluster
        before = cpu()
        start = time.perf_counter()
        with LocalCluster(n_workers=args.dask, threads_per_worker=1, processes=True, dashboard_address=":0",
                          silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
            client.wait_for_workers(args.dask)
            print(f"  (LocalCluster of {args.dask} started in {time.perf_counter() - start:.2f} s)")
            timed(f"Dask LocalCluster, {args.dask} workers", scheduler=client)
        cpus.append(cpu() - before)   # the cluster's start and close included

    first = json.dumps(runs[0][2], sort_keys=True)
    statuses = {r["status"] for r in runs[0][2]}
    print(f"\n{'run':<28s} {'variants/s':>10s} {'ratio':>6s} {'CPU s':>7s}  rows as the first run's")
    for (label, seconds, rows), used in zip(runs, cpus):
        same = json.dumps(rows, sort_keys=True) == first
        print(f"{label:<28s} {len(cands) / seconds:10.3f} {runs[0][1] / seconds:6.2f} {used:7.1f}  "
              f"{'identical' if same else 'DIFFERENT'}")
    print(f"statuses: {', '.join(sorted(statuses))}")
    return 0 if all(json.dumps(rows, sort_keys=True) == first for _, _, rows in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
