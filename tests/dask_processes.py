"""A Dask cluster of real processes on 127.0.0.1, for the tests and benchmarks/sweep.py.

A scheduler and ``n`` single-threaded workers, each its own process in its own process group
(``dask scheduler`` and ``dask worker`` as ``python -m distributed.cli...``), the address read
from the scheduler file; stopped by PID (SIGTERM, then SIGKILL) however the block ends.  A
LocalCluster inside the caller's process hid a sweep that failed on every real cluster: the
caller had a default client (issue 22 item 5).
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

__all__ = ["dask_processes", "group_left"]

ROOT = Path(__file__).resolve().parents[1]


def group_left(pgid: int, zombies: bool = True) -> list[str]:
    """The processes of group ``pgid``; with ``zombies=False`` not those that have exited and wait to be
    reaped (this sandbox's PID 1 reaps no orphans, so a process that exits after its parent stays a
    zombie)."""
    out = subprocess.run(["ps", "-eo", "pid=,pgid=,stat=,args="], capture_output=True, text=True).stdout
    return [line for line in out.splitlines()
            if line.split()[1] == str(pgid) and (zombies or not line.split()[2].startswith("Z"))]


def _stop(process) -> None:
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(process.pid, sig)
            process.wait(timeout=20)
            return
        except ProcessLookupError:
            process.wait(timeout=20)
            return
        except subprocess.TimeoutExpired:
            continue


@contextmanager
def dask_processes(workers: int, timeout: float = 60.0):
    """``with dask_processes(2) as address:`` a scheduler at ``address`` with ``workers`` workers
    connected (each started with this repository on its PYTHONPATH)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))}
    started = []
    with tempfile.TemporaryDirectory(prefix="dask-processes-") as where:
        file = Path(where) / "scheduler.json"
        quiet = dict(cwd=where, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        try:
            started.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
                 "--no-dashboard", "--scheduler-file", str(file)], **quiet))
            deadline = time.monotonic() + timeout
            while not (file.is_file() and file.read_text().strip()):
                if time.monotonic() > deadline or started[0].poll() is not None:
                    raise RuntimeError("the Dask scheduler did not start")
                time.sleep(0.1)
            address = json.loads(file.read_text())["address"]
            started.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers", str(workers),
                 "--nthreads", "1", "--no-dashboard", "--local-directory", where], **quiet))
            from distributed import Client
            with Client(address, timeout=f"{timeout}s", set_as_default=False) as client:
                client.wait_for_workers(workers, timeout=timeout)
            yield address
        finally:
            for process in reversed(started):
                _stop(process)
