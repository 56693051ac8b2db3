"""Frame slip, 40 ms against 39 ms (derivations.seed.frame_slip): the lifted register against the simulator."""
import numpy as np

from derivations.seed import frame_slip as F
from derivations.simulation.events import steady_state_gain, test_frequency


def test_the_slip_cycle_is_39_and_40_frames_of_1_56_s():
    cfg = F.configuration()
    assert cfg.timing.phases == {"W": 39, "R": 40} and F.computed_values() == {"frame_slip.period_s": 1.56}


def test_the_transport_delay_by_the_register_is_the_simulators():
    t, lifted = F.lifted_ages()
    ts, simulated = F.simulated_ages(periods=2)
    assert len(t) == 40 and np.allclose(ts[:40], t, atol=1e-15)
    np.testing.assert_allclose(simulated[40:], lifted, rtol=0, atol=1e-12)  # the second cycle: steady
    # 40 ms when the reads coincide, then one jump of 39 ms, then 1 ms less per reader frame
    ms = np.round(lifted * 1000, 9)
    assert ms[0] == 40 and ms[1] == 79 and np.all(np.diff(ms[1:]) == -1)


def test_the_data_path_over_the_slip_cycle_agrees_with_the_simulator():
    m = F.path_model()
    b = [test_frequency(1, 4, m.T), test_frequency(3, 4, m.T)]
    simulated = steady_state_gain(F.configuration(), b, "Z", "X", settle=5.0)
    assert np.max(np.abs(m.response(b).fundamental / simulated - 1)) < 1e-9


def test_the_printed_periods_are_pinned():
    # Sec. II.A.4's 350 msec (50/70 ms) and Sec. II.A.5's 1.56 sec (40/39 ms)
    from derivations.checks.registry import check_all, load_registry
    from derivations.seed import beyond
    from derivations.seed.pinned import load_pinned
    from derivations.seed.sources import REGISTRY_DIR

    rows = check_all(load_registry(REGISTRY_DIR / "multirate.toml"), {**F.computed_values(), **beyond.computed_values()})
    assert {r.id: str(r.status) for r in rows} == {k: v for k, v in load_pinned().items() if k.startswith("sec2a")}
    assert len(rows) == 2
