"""Case 4 solved (derivations.seed.case4_response): the lifted loop against the event-driven simulator."""
import math

import numpy as np
import pytest

from derivations.core.agreement import MARGIN, TOLERANCES
from derivations.seed import case4_response as C
from derivations.simulation.events import simulate


def test_fundamental_agrees_with_the_simulator_at_75_and_50_ms():
    # issue 11 item 5: two computers at 75 ms and 50 ms, the stated convention, six frequencies
    a = C.simulator_agreement()
    assert len(a["omega"]) >= 5 and a["omega"].min() < 0.2 and a["omega"].max() > 10.0
    assert np.all(a["relative"] < MARGIN * TOLERANCES["simulator"].value), a["relative"]
    # the gain is not trivially small or one: the comparison measures something
    assert np.all(np.abs(a["simulated"]) > 1e-4) and np.ptp(np.abs(a["simulated"])) > 0.5


def test_held_steady_state_agrees_with_the_simulator():
    # d_ss for d_c = sin(bt): the held output, exact at any t, against the simulator's record
    b = 2 * math.pi / (40 * C.PERIOD)  # 1.05 rad/s, near the loop's bandwidth
    t = C.SETTLE + np.arange(0, 2 * 40 * C.PERIOD, C.PERIOD / 12) + C.PERIOD / 24  # between switching instants
    res = simulate(C.simulation_configuration(), float(t[-1]) + 0.2, {"DC": lambda q: math.sin(b * q)},
                   record=["D"], instants=t)
    ours = C.model().sinusoid(b, t)
    assert np.max(np.abs(res.samples["D"] - ours)) < 1e-6 * np.max(np.abs(ours))
    assert np.max(np.abs(ours)) > 0.1


def test_the_loop_is_stable_and_the_poles_are_the_period_maps():
    m = C.model()
    assert m.stable and abs(max(abs(m.poles)) - 0.97175) < 1e-5


def test_aliases_agree_with_the_simulator_and_follow_the_two_rates():
    # every alias i = -3..3 of the held d by projection of the simulator's d(t) onto e^{j omega_i t}
    a = C.simulator_aliases(1, 40)
    fundamental = abs(a["lifted"][3])
    np.testing.assert_allclose(a["lifted"], a["simulated"], rtol=0, atol=1e-9 * fundamental)
    # the 8400 holds d for T/2: the even aliases are those of one rate; the odd ones, which exist
    # only because CONTROL runs at T/3, are found eight orders of magnitude down (1.05 rad/s)
    level = {int(i): abs(v) / fundamental for i, v in zip(a["aliases"], a["simulated"])}
    assert min(level[2], level[-2]) > 1e-3 and max(level[i] for i in (-3, -1, 1, 3)) < 1e-6


@pytest.mark.parametrize("key", ["DT1", "DT2"])
def test_each_computer_reads_its_own_frame_time(key):
    # bind = { DT = ... }: CONTROL's DT is 50 ms, ENGINE's and SMART's 75 ms
    cfg = C.simulation_configuration()
    computer = {"DT1": "FCC", "DT2": "SIM"}[key]
    reads = {n for q in cfg.computers[computer].assignments for n in q.reads}
    assert key in reads and "DT" not in reads
