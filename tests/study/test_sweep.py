"""Sweeps in this process, on a spawned process pool and on a Dask LocalCluster (derivations.study.sweep;
issue 13 item 5, the seed's Sec. IV.B comparison of competing implementations).

One small sweep of Case 3 against Case 1: two integration algorithms of Table 1's family, a frame
time that makes the loop unstable, a calls assignment that leaves a subroutine unrun (a failure),
and Case 2 as it is (a second base configuration).  The three ways of running it must give the
same bytes (the rows as JSON, where NaN is a token and compares equal) in the study's order.
"""
import dataclasses
import json
import logging
import math
import os
import re
import socket
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from tests.dask_processes import dask_processes, group_left
from derivations.core.errors import InputError
from derivations.study import sweep
from derivations.study.measure import Candidate, Comparison, Reference
from derivations.study.variation import load_variant

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "derivations" / "seed" / "configs"
# 40 points and the mismatch alone: the fast tests measure in about a second a candidate
FAST = Comparison("D", "DC", (0.01, 3.0), points=40)
EXPECTED = ["ok", "ok", "unstable", "failed", "ok"]
# the bound on the cluster's first answers, for the tests that are not about it: on a loaded
# 2-core machine the workers' first answer has taken more than the default 10 s
PATIENT = 120.0


def _candidates():
    case3 = load_variant(CONFIGS / "case3.toml", "case3", True)
    case2 = load_variant(CONFIGS / "case2.toml", "case2", True)
    integrate = lambda a: (("integration", "test", ("SMART:DDOT",), (a,)),)  # noqa: E731
    return [
        Candidate("case3 euler", case3, integrate("euler"), (("integration", "euler"),)),
        Candidate("case3 adams", case3, integrate("adams"), (("integration", "adams"),)),
        # T = 3 s: the closed loop's largest pole leaves the unit circle
        Candidate("case3 T=3 s", case3, (("frame_time", "test", None, 3.0),)),
        # SMART runs nowhere: the configuration is refused, in its row
        Candidate("case3 no SMART", case3, (("calls", "test", {"FCC": ["CONTROL"], "SIM": ["ENGINE", "AERO"]}),)),
        Candidate("case2", case2),
    ]


@pytest.fixture(scope="module")
def study():
    return _candidates(), Reference("Case 1", load_variant(CONFIGS / "case1.toml", "case1", True))


@pytest.fixture(scope="module")
def in_process(study):
    candidates, reference = study
    return sweep.run(candidates, reference, FAST, workers=1, only="fidelity")


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  silence_logs=logging.ERROR) as cluster, distributed.Client(cluster) as c:
        yield c


def _bytes(rows):
    return json.dumps(rows, sort_keys=True)


def test_in_process_rows_keep_the_order_and_the_failure(in_process, study):
    assert [r["name"] for r in in_process] == [c.name for c in study[0]]
    assert [r["status"] for r in in_process] == EXPECTED
    failed = in_process[3]
    assert "exactly one computer" in failed["error"] and math.isnan(failed["fidelity"])
    assert in_process[2]["max_pole"] > 1
    # the measured ones measured: finite, different mismatches (the algorithms differ)
    ok = [r for r in in_process if r["status"] == "ok"]
    assert all(math.isfinite(r["fidelity"]) and r["curves"]["omega"] for r in ok)
    assert len({r["fidelity"] for r in ok}) == len(ok)
    assert in_process[0]["labels"] == {"integration": "euler"}


def test_a_process_pool_gives_the_same_rows(in_process, study):
    candidates, reference = study
    said = []
    rows = sweep.run(candidates, reference, FAST, workers=2, only="fidelity", progress=said.append)
    assert _bytes(rows) == _bytes(in_process)
    assert said[0] == "measuring 5 candidates on 2 worker processes" and said[-1] == "measured 5/5 candidates"


def test_a_dask_cluster_gives_the_same_rows(in_process, study, client):
    candidates, reference = study
    said = []
    rows = sweep.run(candidates, reference, FAST, scheduler=client, only="fidelity", progress=said.append,
                     connect_timeout=PATIENT)
    assert _bytes(rows) == _bytes(in_process)
    assert said[-1] == "measured 5/5 candidates"
    # the caller's client stays open, and the sweep's tasks are released
    assert client.submit(sum, [1, 2]).result() == 3


def test_a_dask_scheduler_given_by_address(in_process, study, client):
    candidates, reference = study
    rows = sweep.run(candidates[2:4], reference, FAST, scheduler=client.scheduler.address, only="fidelity",
                     connect_timeout=PATIENT)
    assert _bytes(rows) == _bytes(in_process[2:4])


@pytest.mark.slow
def test_every_metric_is_the_same_on_a_pool_and_on_dask(study, client):
    candidates, reference = study
    full = Comparison("D", "DC", (0.01, 3.0))
    here = sweep.run(candidates, reference, full, workers=1)
    assert [r["status"] for r in here] == EXPECTED
    assert all(math.isfinite(r["band_rad_s"]) and math.isfinite(r["excess_delay_s"])
               for r in here if r["status"] == "ok")
    assert _bytes(sweep.run(candidates, reference, full, workers=2)) == _bytes(here)
    assert _bytes(sweep.run(candidates, reference, full, scheduler=client)) == _bytes(here)


@dataclasses.dataclass(frozen=True)
class _Crash(Candidate):
    """A candidate that kills the process measuring it (as the kernel's OOM killer would)."""

    def variant(self):
        os._exit(3)


def _with_a_crash(study):
    candidates = study[0]
    return [candidates[3], _Crash("crash", candidates[0].base), candidates[2], candidates[0]]


def _check_crash_rows(rows, in_process, what):
    assert [r["name"] for r in rows] == ["case3 no SMART", "crash", "case3 T=3 s", "case3 euler"]
    assert rows[1]["status"] == "failed"
    assert rows[1]["error"] == f"candidate crash: the {what} measuring it died (killed, or out of memory)"
    assert _bytes([rows[0], rows[2], rows[3]]) == _bytes([in_process[3], in_process[2], in_process[0]])


def test_a_process_that_dies_fails_its_row_and_the_pool_goes_on(in_process, study):
    rows = sweep.run(_with_a_crash(study), study[1], FAST, workers=2, only="fidelity")
    _check_crash_rows(rows, in_process, "worker process")


def test_a_dask_worker_that_dies_fails_its_row_and_the_sweep_goes_on(in_process, study):
    distributed = pytest.importorskip("distributed")
    import dask

    # the scheduler gives up on a task at the first worker it kills (by default at the fourth)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                     silence_logs=logging.CRITICAL) as cluster, distributed.Client(cluster) as c:
        rows = sweep.run(_with_a_crash(study), study[1], FAST, scheduler=c, only="fidelity", connect_timeout=PATIENT)
    _check_crash_rows(rows, in_process, "Dask worker")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_scheduler_is_an_input_error(study):
    candidates, reference = study
    address = f"tcp://127.0.0.1:{_free_port()}"   # bound and released: nothing listens there
    with pytest.raises(InputError, match=r"^--scheduler: cannot reach the Dask scheduler at tcp://127\.0\.0\.1:"):
        sweep.run(candidates, reference, FAST, scheduler=address, connect_timeout=1.0)


def test_a_cluster_without_workers_is_an_input_error(study):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=0, processes=True, dashboard_address=":0",
                                  silence_logs=logging.ERROR) as cluster, distributed.Client(cluster) as c:
        with pytest.raises(InputError, match=r"^--scheduler: the Dask scheduler at tcp://\S+ has no workers "
                                             r"\(waited 1 s\)"):
            sweep.run(study[0], study[1], FAST, scheduler=c, connect_timeout=1.0)


def test_a_scheduler_that_is_not_an_address(study):
    with pytest.raises(InputError, match=r"^--scheduler: expected a scheduler address"):
        sweep.run(study[0], study[1], FAST, scheduler=8786)


def test_a_bad_number_of_workers(study):
    with pytest.raises(InputError, match=r"^--workers: expected a number of processes >= 1, got 0"):
        sweep.run(study[0], study[1], FAST, workers=0)


def test_workers_running_another_toolkit_are_refused(study, client, monkeypatch):
    # the caller's fingerprint differs from what the workers find on disk: another copy of the code
    monkeypatch.setattr(sweep, "fingerprint", lambda: "another toolkit")
    cheap = study[0][2:4]
    with pytest.raises(InputError, match=r"^--workers: a worker imports derivations from .* differ"):
        sweep.run(cheap, study[1], FAST, workers=2)
    with pytest.raises(InputError, match=r"^--scheduler: the Dask worker tcp://\S+ runs another copy of the "
                                         r"toolkit .*\(2 of 2 differ\)"):
        sweep.run(cheap, study[1], FAST, scheduler=client)


def test_a_dask_worker_without_the_toolkit_is_refused(study, tmp_path):
    # a scheduler and a worker started as a cluster's are, on a machine where derivations cannot
    # be imported: the worker runs in its own process (no nanny) with the package blocked, since
    # here it is installed (pip install -e .) and a plain environment would find it
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    file = tmp_path / "scheduler.json"
    blocked = ("import sys; sys.modules['derivations'] = None; "
               "from distributed.cli.dask_worker import main; main()")
    started = []
    try:
        for command in ([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                         "--port", "0", "--no-dashboard"],
                        [sys.executable, "-c", blocked, "--no-nanny", "--nthreads", "1", "--no-dashboard"]):
            started.append(subprocess.Popen([*command, "--scheduler-file", str(file)], cwd=tmp_path, env=env,
                                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
            for _ in range(300):
                if file.exists() and file.stat().st_size:
                    break
                time.sleep(0.1)
        address = json.loads(file.read_text())["address"]
        with pytest.raises(InputError, match=r"^--scheduler: the Dask worker tcp://\S+ cannot import derivations "
                                             r"\(.*derivations.*\): install"):
            sweep.run(study[0][2:4], study[1], FAST, scheduler=address, connect_timeout=30.0)
    finally:
        for process in reversed(started):
            process.terminate()
            process.wait(timeout=30)


def test_pool_processes_finding_derivations_elsewhere_are_refused(study, monkeypatch, tmp_path):
    # as if this process had imported another copy: the processes find this work tree's
    monkeypatch.setattr(sweep, "_PACKAGE", tmp_path / "derivations")
    with pytest.raises(InputError, match=r"^--workers: the worker processes import derivations from "
                                         + re.escape(f"{ROOT / 'derivations'}, not from the caller's {tmp_path}")):
        sweep.run(study[0][2:4], study[1], FAST, workers=2)


def test_the_fingerprint_names_the_files_read():
    assert sweep.fingerprint() == sweep.fingerprint() and len(sweep.fingerprint()) == 64
    assert sweep._PACKAGE == Path(sweep.__file__).resolve().parents[1]


@pytest.mark.parametrize("found_by", ["PYTHONPATH", "sys.path"])
def test_a_spawned_pool_imports_the_callers_work_tree(tmp_path, found_by):
    # the toolkit not installed, run from elsewhere, found through PYTHONPATH or a script's own
    # sys.path.insert (as benchmarks/ do): the spawned processes must import this work tree's
    # derivations, or the fingerprint check refuses them
    script = tmp_path / "sweep_here.py"
    script.write_text(textwrap.dedent(f"""
        import json, sys
        if __name__ == "__main__":
            if {found_by == "sys.path"}:
                sys.path.insert(0, {str(ROOT)!r})
            from derivations.study import sweep
            sys.path.insert(0, {str(Path(__file__).parent)!r})
            from test_sweep import FAST, _candidates
            from derivations.study.measure import Reference
            from derivations.study.variation import load_variant
            ref = Reference("Case 1", load_variant({str(CONFIGS / "case1.toml")!r}, "case1", True))
            rows = sweep.run(_candidates()[2:4], ref, FAST, workers=2)
            print(json.dumps([sweep.__file__, [r["status"] for r in rows]]))
    """))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if found_by == "PYTHONPATH":
        env["PYTHONPATH"] = str(ROOT)
    done = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    where, statuses = json.loads(done.stdout)
    assert Path(where).resolve() == Path(sweep.__file__).resolve() and statuses == ["unstable", "failed"]


# --- issue 20: every wait on a cluster bounded, a sweep estimated before it starts ------------

def test_a_listener_that_is_not_dask_is_refused_in_bounded_time():
    import threading
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

    server = ThreadingHTTPServer(("127.0.0.1", 0), BaseHTTPRequestHandler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    address = f"tcp://127.0.0.1:{server.server_address[1]}"
    try:
        start = time.monotonic()
        with pytest.raises(InputError, match=rf"^--scheduler: {re.escape(address)} is not a Dask scheduler: it sent "
                                             r"no handshake within 0\.5 s$"):
            sweep._dask_client(address, 0.5)
        assert time.monotonic() - start < 5
    finally:
        server.shutdown()
        server.server_close()


def test_a_call_that_never_returns_is_bounded():
    start = time.monotonic()
    with pytest.raises(InputError, match=r"^--scheduler: the Dask workers: no answer within 0\.2 s$"):
        sweep._bounded(lambda: time.sleep(30), 0.2, "the Dask workers")
    assert time.monotonic() - start < 2
    assert sweep._bounded(lambda: 7, 1.0, "x") == 7
    with pytest.raises(ZeroDivisionError):
        sweep._bounded(lambda: 1 / 0, 1.0, "x")


def _fake_measure(seconds: float):
    def measure(candidate, reference, comparison, only=None):
        time.sleep(seconds)
        return {"name": candidate}
    return measure


def test_a_sweep_beyond_the_bound_is_refused_unless_yes(monkeypatch):
    monkeypatch.setattr(sweep, "measure", _fake_measure(0.01))
    monkeypatch.setattr(sweep, "MAX_ESTIMATE_S", 0.1)
    candidates = list(range(100))
    # sleep(0.01) measures 0.01 s, or 0.011-0.019 s on a loaded machine (two significant digits)
    with pytest.raises(InputError, match=r"^study\.toml: 100 candidates, about \d s at 0\.01\d? s each \(the fastest "
                                         r"of the first 3\) on 1 worker: more than the 0 s a sweep runs without --yes"):
        sweep.run(candidates, None, None, workers=1, where="study.toml")
    said = []
    rows = sweep.run(candidates, None, None, workers=1, yes=True, progress=said.append)
    assert [r["name"] for r in rows] == candidates, "the timed first rows are kept, in order"
    assert re.match(r"100 candidates, about [12] s at 0\.01\d? s each", said[0]), said[0]
    assert re.fullmatch(r"measured 10/100 candidates, about \d s left", said[1]) and said[-1] == "measured 100/100 candidates"
    assert len(said) == 1 + 10


def test_a_small_sweep_is_not_estimated(monkeypatch):
    monkeypatch.setattr(sweep, "measure", _fake_measure(0.0))
    monkeypatch.setattr(sweep, "MAX_ESTIMATE_S", 0.0)
    said = []
    assert len(sweep.run(list(range(sweep._SMALL)), None, None, workers=1, progress=said.append)) == sweep._SMALL
    assert said[-1] == f"measured {sweep._SMALL}/{sweep._SMALL} candidates"


# --------------------------------------------------------------------------- real processes (issue 22 item 5)
# A LocalCluster inside the test process hid a sweep that failed on every real cluster: the
# process that ran it had a default client.  These start a scheduler and two workers as their
# own processes on 127.0.0.1, run the sweep from a third process that has no client but the
# sweep's, and stop them by PID.

_SWEEP = """
import json, sys
sys.path.insert(0, {tests!r})
from derivations.study import sweep
from test_sweep import FAST, _candidates, Reference, CONFIGS, load_variant
reference = Reference("Case 1", load_variant(CONFIGS / "case1.toml", "case1", True))
kwargs = json.loads(sys.argv[1])
rows = sweep.run(_candidates(), reference, FAST, only="fidelity", **kwargs)
print(json.dumps(rows, sort_keys=True))
"""


@pytest.fixture(scope="module")
def real_cluster():
    pytest.importorskip("distributed")
    with dask_processes(2) as address:
        yield address


def _sweep_elsewhere(**kwargs):
    """The sweep run by a fresh process (no default Dask client), in its own process group."""
    run = subprocess.Popen([sys.executable, "-c", _SWEEP.format(tests=str(Path(__file__).parent)), json.dumps(kwargs)],
                           cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           start_new_session=True)
    out, err = run.communicate(timeout=600)
    assert run.returncode == 0, err
    return json.loads(out), run.pid


@pytest.mark.slow
def test_a_real_cluster_of_processes_gives_the_same_rows(in_process, real_cluster):
    rows, _ = _sweep_elsewhere(scheduler=real_cluster)
    assert _bytes(rows) == _bytes(in_process)


@pytest.mark.slow
def test_a_process_pool_leaves_no_process_in_its_group(in_process):
    rows, pgid = _sweep_elsewhere(workers=2)
    assert _bytes(rows) == _bytes(in_process)
    time.sleep(0.5)
    assert group_left(pgid) == []
