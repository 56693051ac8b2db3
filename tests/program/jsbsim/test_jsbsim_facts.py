"""What the JSBSim front end relies on, measured in jsbsim itself (issue 24's facts of the trial).

Each is read in JSBSim's source too (cited in derivations/program/jsbsim/session.py, front.py
and rules.py); these tests measure them in the installed jsbsim, on the test aircraft of
tests/jsbsim/aircraft.  Needs the jsbsim package; skipped, saying so, without it.
"""
import os
import subprocess
import sys

import pytest

from derivations.program.jsbsim.session import FREEZE_AIRFRAME, AircraftSource, open_fdm, require_jsbsim

from tests.jsbsim_aircraft import HERE

jsbsim = pytest.importorskip("jsbsim", reason="needs the jsbsim package (pip install .[jsbsim])")

ROOT_DIR = jsbsim.get_default_root_dir()
PROOF = AircraftSource("fcs_proof", HERE / "aircraft", __import__("pathlib").Path(ROOT_DIR))
ORDER = AircraftSource("fcs_order", HERE / "aircraft", __import__("pathlib").Path(ROOT_DIR))
DT = 1 / 120


def _slow_channel_runs(freeze):
    """The frames (from 0 after run_ic) in which the execrate-4 channel ran, under ``freeze``."""
    fdm = open_fdm(PROOF, DT)
    freeze(fdm)
    runs, last = [], fdm["test/mr-slow"]
    for k in range(9):
        fdm["test/mr-in"] = k + 1.0
        fdm.run()
        if fdm["test/mr-slow"] != last:
            runs.append(k)
        last = fdm["test/mr-slow"]
    return runs


def test_a_value_set_before_run_is_used_in_the_same_frame():
    fdm = open_fdm(PROOF, DT)
    fdm["test/gain-in"] = 0.4
    fdm.run()
    assert fdm["test/gain-out"] == 2.5 * 0.4


def test_dt_is_fixed_when_the_model_loads():
    # the lag's first step after a unit step is ca = dt C1/(2 + dt C1) at the load-time dt
    def first_step(before_load):
        require_jsbsim("test")
        fdm = jsbsim.FGFDMExec(ROOT_DIR)
        fdm.set_aircraft_path(str(HERE / "aircraft"))
        if before_load:
            fdm.set_dt(1 / 60)
        fdm.load_model("fcs_proof")
        if not before_load:
            fdm.set_dt(1 / 60)
        fdm.run_ic()
        fdm["test/lag-in"] = 1.0
        fdm.run()
        return fdm["test/lag-out"], fdm.get_delta_t()

    assert first_step(True) == (pytest.approx((5 / 60) / (2 + 5 / 60), rel=1e-15), 1 / 60)
    # set after loading: the executive runs at 1/60 s, the filter's coefficients stay at 1/120 s
    assert first_step(False) == (pytest.approx((5 / 120) / (2 + 5 / 120), rel=1e-15), 1 / 60)


def test_freezing_the_airframe_keeps_the_execrate_counter():
    def propagate_off(fdm):
        fdm[FREEZE_AIRFRAME] = 0

    assert _slow_channel_runs(lambda fdm: None) == [3, 7]
    assert _slow_channel_runs(propagate_off) == [3, 7]      # frames k = N - 1 (mod N)
    # hold() stops the flight controls; suspend_integration() stops the counter (dt = 0):
    # right after run_ic it stands at N, so the channel then runs every frame
    assert _slow_channel_runs(lambda fdm: fdm.hold()) == []
    assert _slow_channel_runs(lambda fdm: fdm.suspend_integration()) == list(range(9))


def test_the_frozen_airframe_stays_put_while_time_runs():
    fdm = open_fdm(PROOF, DT, {"ic/h-sl-ft": 1000.0})
    fdm[FREEZE_AIRFRAME] = 0
    for _ in range(240):
        fdm.run()
    assert fdm["position/h-sl-ft"] == 1000.0 and fdm["simulation/sim-time-sec"] == pytest.approx(2.0)


def test_read_only_properties_ignore_writes():
    fdm = open_fdm(PROOF, DT)
    before = fdm["aero/alpha-deg"]
    fdm["aero/alpha-deg"] = before + 5.0        # no error
    assert fdm["aero/alpha-deg"] == before


def test_sections_run_system_then_autopilot_then_flight_control():
    fdm = open_fdm(ORDER, DT)
    fdm["test/in"] = 1.0
    fdm.run()
    # one frame: the system, the autopilot (x3) and the flight control's lag all saw it
    assert (fdm["test/sys-out"], fdm["test/ap-out"]) == (1.0, 3.0)
    first = fdm["test/fcs-out"]
    assert first == pytest.approx(3.0 * (10 / 120) / (2 + 10 / 120), rel=1e-15)
    # the system read the flight control's output before this frame's: the previous frame's
    assert fdm["test/fcs-back"] == 0.0
    fdm.run()
    assert fdm["test/fcs-back"] == first / 4


def test_a_delay_of_d_frames_is_d_minus_1_frames_late():
    fdm = open_fdm(PROOF, DT)
    seen = []
    for k in range(6):
        fdm["test/delay-in"] = 1.0 if k == 1 else 0.0
        fdm.run()
        seen.append(fdm["test/delay-out"])
    assert seen == [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]     # <delay type="frames"> 3 </delay>: 2 frames


@pytest.mark.parametrize("debug, quiet", [("0", True), (None, False)])
def test_jsbsim_debug_0_silences_the_banner(debug, quiet):
    env = {k: v for k, v in os.environ.items() if k != "JSBSIM_DEBUG"}
    if debug is not None:
        env["JSBSIM_DEBUG"] = debug
    code = (f"import jsbsim; f = jsbsim.FGFDMExec({ROOT_DIR!r}); f.set_aircraft_path({str(HERE / 'aircraft')!r}); "
            "f.load_model('fcs_proof')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120).stdout
    assert (out == "") == quiet
