"""Running a study's candidates: in this process, on a local process pool, or on a Dask cluster
(issue 13, item 5: "sweeps that outgrow one machine"; the seed's Sec. IV.B comparison of
competing implementations, thousands of them).

The same function (:func:`~derivations.study.measure.measure`) runs everywhere, and the rows
come back in the study's order whatever finishes first, so the three give identical rows.
A candidate that fails reports it in its row (the measure never raises for it); the sweep goes on.

* ``workers=1`` (or one candidate): in this process, nothing pickled.
* ``workers=N``: :class:`concurrent.futures.ProcessPoolExecutor` with N *spawned* processes
  (never forked: the parent may hold threads, and a Dask client always does).
* ``scheduler="tcp://host:8786"``: a ``dask.distributed`` cluster (``pip install distributed``);
  a :class:`distributed.Client` is accepted too (the tests pass a ``LocalCluster``'s).  The
  reference, the comparison and each distinct base configuration go to the cluster once (as
  tasks' results, which a cluster can compute again), not with every candidate.  Every wait
  on the cluster before the candidates run is bounded by ``connect_timeout``: reaching it, its
  handshake (a listener that is not a Dask scheduler, an HTTP server, never sends one:
  :func:`_probe`), its first worker, the workers' check.

Before a sweep starts, its work is estimated (:func:`_estimate`: the first candidates are measured
here, their seconds each times the candidates left, over the workers); a sweep estimated beyond
:data:`MAX_ESTIMATE_S` is refused unless ``yes`` (``--yes``).  Progress lines give the count
and the time left at the rate so far.

A worker process that dies measuring a candidate (killed, out of memory) fails that candidate's
row too: the pool finds which one it was by measuring the candidates it may have held again, one
at a time (:func:`_on_pool`); Dask retries a task on other workers until it has killed
``distributed.scheduler.allowed-failures`` + 1 of them (a task queued on a worker that dies counts
too), then gives it up (``KilledWorker``), and that is its failed row.

Every worker, a spawned process or a Dask worker on another machine, checks that it runs the
same toolkit as the caller (:func:`fingerprint`: the package's files, hashed) before it
measures, and a sweep does not start on workers that cannot import it: a spawned process
started from a work tree finds ``derivations`` on the caller's ``sys.path`` (``multiprocessing``
hands it over, PYTHONPATH or a script's own ``sys.path.insert`` alike; the pool checks that it
is the caller's directory), but a cluster's workers import whatever is installed there, and
rows measured by other code would not be the caller's.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib.util
import multiprocessing
import os
import socket
import struct
import threading
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Callable, Sequence

from ..core.errors import DerivationError, InputError
from .measure import Candidate, Comparison, Reference, measure

__all__ = ["run", "default_workers", "fingerprint", "CONNECT_TIMEOUT_S", "MAX_ESTIMATE_S"]

#: How long to try to reach a Dask scheduler, for its handshake, for its first worker and for
#: the workers' check, seconds (each).
CONNECT_TIMEOUT_S = 10.0
#: A sweep estimated to take longer than this (seconds) runs only with ``yes`` (``--yes``).
MAX_ESTIMATE_S = 3600.0
#: Sweeps of at most this many candidates are not estimated: they start at once.
_SMALL = 24
_PACKAGE = Path(__file__).resolve().parents[1]
_FINGERPRINTED = {".py", ".toml", ".f"}


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def fingerprint() -> str:
    """SHA-256 of the ``derivations`` package's code and data (its ``.py``, ``.toml`` and ``.f``
    files: paths and bytes) as this process finds them on disk: two processes with equal
    fingerprints measure with the same code.  (Other files, such as the templates a wheel
    carries inside the package, do not change a row.)"""
    digest = hashlib.sha256()
    for path in sorted(p for p in _PACKAGE.rglob("*") if p.suffix in _FINGERPRINTED and p.is_file()
                       and "__pycache__" not in p.parts):
        digest.update(path.relative_to(_PACKAGE).as_posix().encode() + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


class _OtherToolkit(Exception):
    """A worker runs another copy of the toolkit (one plain message, so that it pickles back)."""


@functools.lru_cache(maxsize=1)
def _worker_fingerprint() -> str:
    # a worker's own, once: its files do not change under a sweep it runs
    return fingerprint()


def _measure(candidate: Candidate, base, reference: Reference, comparison: Comparison, only, expected: str) -> dict:
    """One row, in a worker: ``base`` travels apart from the candidate (scattered once on Dask)."""
    if _worker_fingerprint() != expected:
        raise _OtherToolkit(f"a worker imports derivations from {_PACKAGE} on {os.uname().nodename}, "
                            f"whose files differ from the caller's: install the same toolkit there")
    return measure(dataclasses.replace(candidate, base=base), reference, comparison, only)


def _bounded(call: Callable, timeout: float, what: str):
    """``call()``, or an :class:`InputError` naming ``--scheduler`` when it has not returned in
    ``timeout`` seconds (it goes on in a daemon thread, which ends with the process)."""
    box: dict = {}

    def target():
        try:
            box["value"] = call()
        except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
            box["error"] = exc
    thread = threading.Thread(target=target, name=f"bounded: {what}", daemon=True)
    thread.start()
    thread.join(timeout)
    if thread.is_alive():
        raise InputError("--scheduler", f"{what}: no answer within {timeout:g} s")
    if "error" in box:
        raise box["error"]
    return box["value"]


def _probe(address: str, timeout: float) -> None:
    """Refuse a ``tcp://`` listener that is not a Dask scheduler before a client waits on it.

    A Dask server speaks first: it sends its handshake as soon as it accepts (``distributed.comm``:
    a frame whose first 8 bytes are its length, a little-endian unsigned integer); an HTTP server
    waits for a request and sends nothing, another service sends a banner that is no such length.
    """
    scheme, _, rest = address.rpartition("://")
    host, _, port = rest.rpartition(":")
    if scheme not in ("", "tcp") or not port.isdigit():
        return   # another transport (tls, ucx): the bounded client is the only check
    deadline = time.monotonic() + timeout
    try:
        with socket.create_connection((host.strip("[]") or "127.0.0.1", int(port)), timeout=timeout) as s:
            head = b""
            while len(head) < 8:
                s.settimeout(max(deadline - time.monotonic(), 0.001))
                chunk = s.recv(8 - len(head))
                if not chunk:
                    break
                head += chunk
    except socket.timeout:
        raise InputError("--scheduler", f"{address} is not a Dask scheduler: it sent no handshake within "
                                        f"{timeout:g} s") from None
    except OSError as exc:
        raise InputError("--scheduler", f"cannot reach the Dask scheduler at {address}: {exc}") from None
    if len(head) < 8 or not 0 < struct.unpack("<Q", head)[0] <= 1 << 20:
        raise InputError("--scheduler", f"{address} is not a Dask scheduler: what it sent is no Dask handshake")


def _dask_client(scheduler, timeout: float):
    try:
        from distributed import Client
    except ImportError:
        raise InputError("--scheduler", "dask.distributed is not installed (pip install distributed)") from None
    if isinstance(scheduler, Client):
        return scheduler, False
    if not isinstance(scheduler, str) or not scheduler.strip():
        raise InputError("--scheduler", f"expected a scheduler address such as tcp://host:8786, got {scheduler!r}")
    _probe(scheduler, timeout)
    try:
        client = _bounded(lambda: Client(scheduler, timeout=f"{timeout}s", set_as_default=False), 2 * timeout,
                          f"the Dask scheduler at {scheduler}")
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise InputError("--scheduler", f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
    return client, True


def _itself(x):
    return x


def _check_workers(client, timeout: float = CONNECT_TIMEOUT_S) -> None:
    """Every worker imports the caller's toolkit, or the sweep does not start.  (A worker that
    joins later is checked by its first task, as a pool's processes are, for its fingerprint.)"""
    def probe():
        # a local function, so pickled by value: it runs where derivations cannot be imported
        try:
            from derivations.study import sweep
        except ImportError as exc:
            return f"cannot import derivations ({exc})"
        return sweep._worker_fingerprint()

    expected = fingerprint()
    found_on = _bounded(lambda: client.run(probe), timeout, f"the Dask workers of {client.scheduler.address}")
    bad = sorted((address, found) for address, found in found_on.items() if found != expected)
    if bad:
        address, found = bad[0]
        what = found if found.startswith("cannot import") else "runs another copy of the toolkit (its files differ)"
        raise InputError("--scheduler", f"the Dask worker {address} {what}: install the caller's toolkit on "
                                        f"every worker ({len(bad)} of {len(found_on)} differ)")


def _ready(client, timeout) -> int:
    """Wait (bounded) for a worker and check every worker; the number of threads they have."""
    try:
        client.wait_for_workers(1, timeout=timeout)
    except TimeoutError:
        raise InputError("--scheduler", f"the Dask scheduler at {client.scheduler.address} has no workers "
                                        f"(waited {timeout:g} s)") from None
    _check_workers(client, timeout)
    return max(sum(client.nthreads().values()), 1)


def _on_dask(candidates, reference, comparison, only, client, meter, progress) -> list[dict]:
    from distributed import KilledWorker, as_completed as dask_completed, wait as distributed_wait
    n = len(candidates)
    progress(f"measuring {n} candidates on the Dask cluster {client.scheduler.address}")
    # one copy of each, held by tasks rather than scattered: a worker that dies holding it (a
    # candidate killed it) loses scattered data for good, a task's result is computed again
    shared = [client.submit(_itself, x, pure=False) for x in (reference, comparison)]
    bases = {}
    for c in candidates:
        bases.setdefault(id(c.base), c.base)
    scattered = {key: client.submit(_itself, base, pure=False) for key, base in bases.items()}
    args = (shared[0], shared[1], only, fingerprint())
    futures = client.map(_measure, [dataclasses.replace(c, base=None) for c in candidates],
                         [scattered[id(c.base)] for c in candidates], *[[a] * n for a in args], pure=False)
    try:
        for _ in dask_completed(futures):
            meter()
        killed = [i for i, f in enumerate(futures) if f.status == "error" and _killed(f, KilledWorker)]
        ok = sorted(set(range(n)) - set(killed))
        rows = dict(zip(ok, client.gather([futures[i] for i in ok])))
        # a task given up on may have been queued on the workers another one killed: each alone again
        for i in killed:
            c = candidates[i]
            again = client.submit(_measure, dataclasses.replace(c, base=None), scattered[id(c.base)], *args,
                                  pure=False)
            distributed_wait(again)
            rows[i] = (_died(candidates[i], reference, comparison, "Dask worker")
                       if _killed(again, KilledWorker) else again.result())
        return [rows[i] for i in range(n)]
    finally:
        client.cancel(futures + shared + list(scattered.values()))


def _killed(future, KilledWorker) -> bool:
    """The task was given up on: the workers running it died ``allowed-failures`` + 1 times.
    (Any other error is the caller's: another toolkit, an :class:`InputError`; anything else raised.)"""
    if future.status != "error":
        return False
    exc = future.exception()
    if isinstance(exc, _OtherToolkit):
        raise InputError("--scheduler", str(exc))
    if isinstance(exc, KilledWorker):
        return True
    raise exc


def _check_processes(pool) -> None:
    """The pool's processes find ``derivations`` where this process found it (``multiprocessing``
    hands them its ``sys.path``), or the sweep does not start: otherwise a process that cannot
    import it would die on its first task, and its rows would read as candidates that killed it."""
    spec = pool.submit(importlib.util.find_spec, "derivations").result()
    theirs = Path(spec.origin).resolve() if spec is not None and spec.origin else None
    if theirs != _PACKAGE / "__init__.py":
        found = f"import derivations from {theirs.parent}" if theirs else "cannot import derivations"
        raise InputError("--workers", f"the worker processes {found}, not from the caller's {_PACKAGE}: "
                                      f"install the toolkit, or put it on PYTHONPATH")


def _pool_round(candidates, indices, args, workers, rows, done) -> list[int]:
    """Measure ``indices`` on a fresh pool, filling ``rows``; the ones left when a process died,
    in order ([] if none did)."""
    with ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        _check_processes(pool)
        # one candidate a task: their costs differ by orders (an unstable loop stops at its poles)
        futures = {pool.submit(_measure, dataclasses.replace(candidates[i], base=None), candidates[i].base,
                               *args): i for i in indices}
        try:
            for f in as_completed(futures):
                if f.exception() is None:
                    rows[futures[f]] = f.result()
                    done()
                elif isinstance(f.exception(), _OtherToolkit):
                    raise InputError("--workers", str(f.exception())) from None
                elif not isinstance(f.exception(), BrokenProcessPool):
                    raise f.exception()
        finally:
            for f in futures:
                f.cancel()
    return [i for i in indices if rows[i] is None]


def _on_pool(candidates, reference, comparison, only, workers, meter, progress) -> list[dict]:
    """The rows from ``workers`` spawned processes.  A process that dies (killed, out of memory)
    takes the pool with it: the candidates it may have been measuring, the first ``2 workers + 1``
    unfinished (those a pool hands out: one running and one queued a process, and one more), are
    measured again one at a time, and the one that kills its process alone gets a failed row; the
    rest go on on a fresh pool."""
    n = len(candidates)
    progress(f"measuring {n} candidates on {workers} worker processes")
    args = (reference, comparison, only, fingerprint())
    rows: list[dict | None] = [None] * n
    done = meter   # one call a candidate measured
    left = list(range(n))
    while left:
        left = _pool_round(candidates, left, args, workers, rows, done)
        suspects, left = left[:2 * workers + 1], left[2 * workers + 1:]
        while suspects:
            suspects = _pool_round(candidates, suspects, args, 1, rows, done)
            if suspects:    # one process, in order: the first unfinished is the one it was measuring
                rows[suspects[0]] = _died(candidates[suspects[0]], reference, comparison, "worker process")
                done()
                suspects = suspects[1:]
    return rows


@dataclasses.dataclass(frozen=True)
class _Died(Candidate):
    """A candidate whose worker died: measured, it fails with ``why`` (in the row :func:`measure` makes)."""

    why: str = ""

    def variant(self):
        raise DerivationError(f"candidate {self.name}", self.why)


def _died(candidate: Candidate, reference, comparison, what: str) -> dict:
    """The failed row of a candidate whose ``what`` died measuring it."""
    why = f"the {what} measuring it died (killed, or out of memory)"
    return measure(_Died(candidate.name, candidate.base, candidate.changes, candidate.labels, why),
                   reference, comparison)


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class _Meter:
    """Progress: every 10th candidate measured and the last, with the time left at the rate so far."""

    def __init__(self, progress: Callable[[str], None], n: int, done: int = 0):
        self.progress, self.n, self.k, self.first, self.start = progress, n, done, done, time.monotonic()

    def __call__(self) -> None:
        self.k += 1
        if self.k % 10 and self.k != self.n:
            return
        elapsed = time.monotonic() - self.start
        rate = (self.k - self.first) / elapsed if elapsed > 0 else 0.0
        left = f", about {_duration((self.n - self.k) / rate)} left" if rate and self.k < self.n else ""
        self.progress(f"measured {self.k}/{self.n} candidates{left}")


def _estimate(candidates, reference, comparison, only, parallel: int, where: str, yes: bool, progress):
    """The first rows, measured here to time them (up to 3 candidates, or 10 s), and the refusal
    of a sweep whose estimate (the fastest of them, times the candidates left, over ``parallel``
    workers: the first pays for warming up) is beyond :data:`MAX_ESTIMATE_S` unless ``yes``."""
    n, rows, seconds, start = len(candidates), [], [], time.monotonic()
    while len(rows) < min(3, n) and (not rows or time.monotonic() - start < 10.0):
        began = time.monotonic()
        rows.append(measure(candidates[len(rows)], reference, comparison, only))
        seconds.append(time.monotonic() - began)
    each = min(seconds)
    estimate = each * (n - len(rows)) / parallel
    said = (f"{n} candidates, about {_duration(estimate)} at {each:.2g} s each (the fastest of the first "
            f"{len(rows)}) on {parallel} worker{'s' if parallel > 1 else ''}")
    if estimate > MAX_ESTIMATE_S and not yes:
        raise InputError(where, f"{said}: more than the {_duration(MAX_ESTIMATE_S)} a sweep runs without --yes; "
                                "pass --yes to run it, or split the sweep")
    progress(said)
    return rows


def run(candidates: Sequence[Candidate], reference: Reference, comparison: Comparison, *,
        workers: int | None = None, scheduler=None, only: str | None = None,
        connect_timeout: float = CONNECT_TIMEOUT_S, progress: Callable[[str], None] = lambda s: None,
        yes: bool = False, where: str = "compare") -> list[dict]:
    """Every candidate's row (:func:`~derivations.study.measure.measure`, ``only`` passed on), in order.

    ``scheduler`` (an address or a ``distributed.Client``) runs them on a Dask cluster, else
    ``workers`` processes (default: the cores this process may use) do; an unreachable
    scheduler, a cluster without workers, or workers with another toolkit is an
    :class:`InputError` naming ``--scheduler`` (``--workers`` for the pool's).  A sweep of more
    than a few candidates is estimated first, and refused (an :class:`InputError` at ``where``)
    when the estimate is beyond :data:`MAX_ESTIMATE_S`, unless ``yes``.
    """
    candidates = list(candidates)
    n = len(candidates)
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError("--workers", f"expected a number of processes >= 1, got {workers!r}")
    client, own = _dask_client(scheduler, connect_timeout) if scheduler is not None else (None, False)
    try:
        parallel = _ready(client, connect_timeout) if client is not None else min(workers or default_workers(), n)
        head = (_estimate(candidates, reference, comparison, only, parallel, where, yes, progress)
                if n > _SMALL else [])
        rest, meter = candidates[len(head):], _Meter(progress, n, len(head))
        if not rest:
            return head
        if client is not None:
            return head + _on_dask(rest, reference, comparison, only, client, meter, progress)
        if min(parallel, len(rest)) <= 1:
            rows = list(head)
            for c in rest:
                rows.append(measure(c, reference, comparison, only))
                meter()
            return rows
        return head + _on_pool(rest, reference, comparison, only, min(parallel, len(rest)), meter, progress)
    finally:
        if own:
            client.close(timeout=connect_timeout)
