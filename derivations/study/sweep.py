"""Running a study's candidates: in this process, on a local process pool, or on a Dask cluster.

The same function (:func:`~derivations.study.measure.measure`) runs everywhere, and the rows
come back in the study's order whatever finishes first, so the three give identical results.
A candidate that fails reports it in its row (the measure never raises for it).

* ``workers=1``: in this process (no pickling), the default for one candidate.
* ``workers=N``: :class:`concurrent.futures.ProcessPoolExecutor` with N spawned processes.
* ``scheduler="tcp://host:8786"``: a ``dask.distributed`` cluster (``pip install distributed``);
  a :class:`distributed.Client` object is accepted too (tests pass a ``LocalCluster``'s).
"""
from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from typing import Callable, Sequence

from ..core.errors import InputError
from .measure import Candidate, Comparison, Reference, measure

__all__ = ["run", "default_workers"]


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _dask_client(scheduler):
    try:
        from distributed import Client
    except ImportError:
        raise InputError("--scheduler", "dask.distributed is not installed (pip install distributed)") from None
    if isinstance(scheduler, Client):
        return scheduler, False
    try:
        return Client(scheduler, timeout="10s", set_as_default=False), True
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError("--scheduler", f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None


def run(candidates: Sequence[Candidate], reference: Reference, comparison: Comparison, *,
        workers: int | None = None, scheduler=None, progress: Callable[[str], None] = lambda s: None) -> list[dict]:
    """Every candidate's row (:func:`~derivations.study.measure.measure`), in order."""
    n = len(candidates)
    if scheduler is not None:
        client, own = _dask_client(scheduler)
        try:
            progress(f"measuring {n} candidates on the Dask cluster {client.scheduler.address}")
            futures = client.map(measure, list(candidates), reference=reference, comparison=comparison,
                                 pure=False)
            return client.gather(futures)
        finally:
            if own:
                client.close()
    workers = min(workers or default_workers(), n)
    if workers <= 1:
        rows = []
        for k, c in enumerate(candidates, start=1):
            rows.append(measure(c, reference, comparison))
            if k % 10 == 0 or k == n:
                progress(f"measured {k}/{n} candidates")
        return rows
    progress(f"measuring {n} candidates on {workers} worker processes")
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        chunk = max(1, n // (4 * workers))
        return list(pool.map(measure, candidates, [reference] * n, [comparison] * n, chunksize=chunk))
