"""Variants per second of a sweep (issue 13, item 5) against the number of workers, in one run.

    python benchmarks/sweep.py [--workers 1 2] [--cluster 1 2 4] [--dask 2] [--only CRITERION]

The sweep: Case 3 (Table 12) against Case 1, its two integrations varied over Table 1's
family (Sec. IV.B's "competing implementations: algorithms"), SMART's DDOT over euler,
trapezoidal, rectangular, adams, Eq. 13's advance ratio and Δ = 0.7 and its D over euler,
trapezoidal, rectangular and adams: 24 variants, built by :func:`derivations.study.axes.expand`
as a study's ``[[sweep.axis]]`` tables are.  Each is measured in full (every metric of
:func:`derivations.study.measure.measure`) unless ``--only`` names one criterion.

It is run by :func:`derivations.study.sweep.run` in this process (``--workers 1``), on a
spawned process pool of each other ``--workers`` count (its start-up included: a user waits
for it), on a real Dask cluster of each ``--cluster`` count of single-threaded workers (a scheduler
and workers as their own processes on 127.0.0.1, ``tests/dask_processes.py``; started before the
clock, as a standing cluster is; the sweep run twice, the first warming the workers' imports), and
on a ``distributed.LocalCluster`` of ``--dask`` single-threaded worker processes
(started before the clock, as a cluster is; its start-up printed apart), once with Dask's
default configuration and once with its statistical profiler off
(``distributed.worker.profile.enabled``; ``DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED=False``
where a cluster's workers start).  Each cluster runs the sweep twice: its workers import the
toolkit in the first, and the second shows a standing cluster's rate.

Every run's rows must be the same bytes as the first's (JSON, NaN a token; exit 1 if not).
The ratios are variants per second against the first run's.  CPU seconds a variant are those
of the processes that measured (this one; the pool's, their start included; the Dask
workers'), a number the machine's other load changes less than it does the rates.  BLAS is
held to one thread in every process, as Dask's workers hold it, so that processes, not
threads, are what is counted.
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
from timing import children_cpu  # noqa: E402

CONFIGS = ROOT / "derivations" / "seed" / "configs"
DDOT = ["euler", "trapezoidal", "rectangular", "adams", "eq13", 0.7]
D = ["euler", "trapezoidal", "rectangular", "adams"]


def candidates() -> list[Candidate]:
    base = load_variant(CONFIGS / "case3.toml", "case3", True)
    table = [axes.axis_changes({"kind": "integration", "targets": [target], "algorithms": values}, f"axis[{k}]")
             for k, (target, values) in enumerate((("SMART:DDOT", DDOT), ("SMART:D", D)))]
    return [Candidate(name, base, changes, labels) for name, changes, labels in axes.expand("case3", table)]


def _own_cpu() -> float:
    t = os.times()
    return t.user + t.system


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="process counts (1: in this process)")
    p.add_argument("--cluster", type=int, nargs="*", default=[1, 2, 4],
                   help="real Dask clusters of this many worker processes (none: skip)")
    p.add_argument("--dask", type=int, default=2, help="LocalCluster worker processes (0: none)")
    p.add_argument("--only", choices=sorted(CRITERIA), help="measure this criterion's metric alone")
    args = p.parse_args(argv)

    cands = candidates()
    reference = Reference("Case 1", load_variant(CONFIGS / "case1.toml", "case1", True))
    comparison = Comparison("D", "DC", (0.01, 3.0))
    measured = f"only {args.only}" if args.only else "every metric"
    print(f"{len(cands)} Case 3 integration variants against Case 1, {measured}; "
          f"{sweep.default_workers()} cores, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    runs = []   # (label, seconds, CPU seconds of the processes that measured, rows)

    def timed(label, measured_cpu, **how):
        before, start = measured_cpu(), time.perf_counter()
        rows = sweep.run(cands, reference, comparison, only=args.only, **how)
        runs.append((label, time.perf_counter() - start, measured_cpu() - before, rows))
        print(f"  {label:<28s} {runs[-1][1]:8.2f} s", flush=True)

    for n in args.workers:
        # in this process: its own CPU; a pool's processes are reaped when it closes, inside run()
        timed("in this process" if n == 1 else f"process pool, {n} workers", _own_cpu if n == 1 else children_cpu,
              workers=n)
    for n in args.cluster:
        sys.path.insert(0, str(ROOT / "tests"))
        from dask_processes import dask_processes

        with dask_processes(n) as address:
            from distributed import Client
            with Client(address, set_as_default=False) as client:
                workers_cpu = lambda: sum(client.run(_own_cpu).values())  # noqa: E731
                timed(f"Dask processes, {n} workers", workers_cpu, scheduler=address)
                timed("  the same, again", workers_cpu, scheduler=address)
    for profile in (True, False) if args.dask else ():
        import dask
        from distributed import Client, LocalCluster
        start = time.perf_counter()
        # Dask's statistical profiler samples each worker's stack (every 10 ms by default)
        with dask.config.set({"distributed.worker.profile.enabled": profile}), \
                LocalCluster(n_workers=args.dask, threads_per_worker=1, processes=True, dashboard_address=":0",
                             silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
            client.wait_for_workers(args.dask)
            print(f"  (LocalCluster of {args.dask}, profiler {'on' if profile else 'off'}, started in "
                  f"{time.perf_counter() - start:.2f} s)")
            workers_cpu = lambda: sum(client.run(_own_cpu).values())  # noqa: E731
            timed(f"Dask, {args.dask} workers, profiler {'on' if profile else 'off'}", workers_cpu, scheduler=client)
            # again on the same workers: their imports and caches are warm, as a standing cluster's are
            timed("  the same, again", workers_cpu, scheduler=client)

    first = json.dumps(runs[0][3], sort_keys=True)
    statuses = {r["status"] for r in runs[0][3]}
    print(f"\n{'run':<28s} {'variants/s':>10s} {'ratio':>6s} {'CPU s/variant':>13s}  rows as the first run's")
    for label, seconds, used, rows in runs:
        same = json.dumps(rows, sort_keys=True) == first
        print(f"{label:<28s} {len(cands) / seconds:10.3f} {runs[0][1] / seconds:6.2f} {used / len(cands):13.3f}  "
              f"{'identical' if same else 'DIFFERENT'}")
    print(f"statuses: {', '.join(sorted(statuses))}")
    return 0 if all(json.dumps(rows, sort_keys=True) == first for *_, rows in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
