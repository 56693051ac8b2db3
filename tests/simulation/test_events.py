"""The event-driven simulator (derivations.simulation.events), the independent route to Eqs. 16-19."""
import math
from fractions import Fraction

import numpy as np
import pytest

from derivations.core.errors import InputError
from derivations.difference.execution import execute, parameter_floats
from derivations.program.config import load_configuration
from derivations.simulation.events import (NotSteadyError, Projection, commensurate, frame_times, simulate,
                                           steady_state_gain, test_frequency)

from tests.hybrid_cache import NAMES, configuration, model, scaled

#: b = 2 pi p/(q T): from well below the loop's bandwidth to past the Nyquist frequency
#: (p/q = 3/5 and 7/5 put b above pi/T, where the hold and the aliases dominate)
RATIOS = [(1, 1000), (1, 150), (1, 40), (1, 9), (3, 5), (7, 5)]
SETTLE = 400.0   # s: the slowest closed-loop mode of the cases decays as 0.9928^n (Case 1 text)


def _execute(cfg, frames, drive):
    """The frame executor (derivations.difference.execution) on a whole configuration."""
    return execute(cfg.computers, cfg.plant, parameter_floats(cfg.parameters), float(cfg.timing.frame_value),
                   frames, drive)


@pytest.mark.parametrize("name", NAMES)
def test_simulator_agrees_with_eqs_16_17(name):
    """The fundamental projected from a long run equals A_0 + jB_0 of Eq. 17 to 1e-6 relative."""
    m = model(name)
    b = [test_frequency(p, q, m.T) for p, q in RATIOS]
    simulated = steady_state_gain(configuration(name), b, m.output, m.input, settle=SETTLE)
    derived = m.response(b).fundamental
    rel = np.abs(simulated / derived - 1)
    assert np.all(rel < 1e-6), (name, rel)


def test_projection_separates_the_aliases():
    # A held output of Case 2 at b above the Nyquist frequency: the first alias is within
    # 3 dB of the fundamental; a window of whole q T still isolates the fundamental (above)
    # and, projected at the alias frequency, gives the alias coefficient
    m = model("case2")
    b = test_frequency(7, 5, m.T)
    r = m.response([b], 1)
    assert abs(r.alias(-1)[0]) > 0.5 * abs(r.fundamental[0])
    t0, W = 400.0, 5 * m.T * 10
    wa = b - 2 * np.pi / m.T
    res = simulate(configuration("case2"), t0 + W, {"DC": lambda t: math.cos(b * t)},
                   projections=[Projection("D", wa, t0, t0 + W)])
    assert 2 * res.integrals[0] / W == pytest.approx(r.alias(-1)[0], rel=1e-6)


def test_frame_starts_are_exact_and_per_computer():
    cfg = configuration("case3")
    assert frame_times(cfg) == {"FCC": Fraction(1, 20), "SIM": Fraction(1, 20)}
    res = simulate(cfg, 1.0)
    assert res.frames == {"FCC": 21, "SIM": 21}  # t = 0, 0.05, ..., 1.0


@pytest.mark.parametrize("name", ["case1", "case3"])
def test_frame_start_values_match_the_frame_executor(name):
    """At frame starts the simulator's held variables and plant samples are the sequences of
    the translator's frame-by-frame executor (derivations.difference.execution)."""
    cfg = configuration(name)
    T = float(frame_times(cfg)[next(iter(cfg.computers))])
    frames = 60
    u = np.sin(0.7 * np.arange(frames) * T) + 0.3
    seq = _execute(cfg, frames, {"DC": u})
    instants = [float(k * Fraction(1, 20)) for k in range(frames)]
    record = ["D", "DELTC"]
    res = simulate(cfg, instants[-1], {"DC": lambda t: float(np.sin(0.7 * t) + 0.3)}, record=record,
                   instants=instants)
    d_key = ("plant", "D") if name == "case1" else ("SIM", "D")
    assert np.allclose(res.samples["D"], seq[d_key], rtol=1e-12, atol=1e-14)
    assert np.allclose(res.samples["DELTC"], seq[("FCC", "DELTC")], rtol=1e-12, atol=1e-14)


def test_held_output_is_right_continuous_at_frame_start():
    cfg = configuration("case2")
    T = 0.05
    res = simulate(cfg, 2.0, {"DC": lambda t: 1.0}, record=["D"],
                   instants=[1.0 - 1e-9, 1.0, 1.0 + T / 2, 1.0 + T - 1e-9, 1.0 + T])
    d = res.samples["D"]
    assert d[1] != d[0] and d[1] == d[2] == d[3] and d[4] != d[3]


def test_same_frame_read_waits_for_the_writer(tmp_path):
    # Case 3 with SIM reading DELTC { frame = "same" }: the simulation computer sees this
    # frame's delta_Tc, one frame earlier than with the default timing
    text = configuration("case3").path.read_text()
    text = text.replace('reads = { DELTC = "FCC" }', 'reads = { DELTC = { from = "FCC", frame = "same" } }')
    text = text.replace('"../programs/', f'"{configuration("case3").path.parent.parent / "programs"}/')
    path = tmp_path / "same.toml"
    path.write_text(text)
    cfg = load_configuration(path, allow_outside=True)   # names the seed's programs
    inst = [k * 0.05 for k in range(30)]
    same = simulate(cfg, inst[-1], {"DC": lambda t: 1.0}, record=["SIM.DELT"], instants=inst).samples["SIM.DELT"]
    prev = simulate(configuration("case3"), inst[-1], {"DC": lambda t: 1.0}, record=["SIM.DELT"],
                    instants=inst).samples["SIM.DELT"]
    first = lambda x: int(np.argmax(np.abs(x) > 0))  # noqa: E731
    assert first(same) == first(prev) - 1
    seq = _execute(cfg, 30, {"DC": np.ones(30)})
    assert np.allclose(same, seq[("SIM", "DELT")], rtol=1e-12, atol=1e-15)


def test_commensurate_frequencies():
    T = 0.05
    assert commensurate(test_frequency(3, 7, T), T) == (3, 7)
    with pytest.raises(ValueError, match="not 2 pi p/\\(q T\\)"):
        commensurate(1.0, T)
    with pytest.raises(ValueError, match="-omega is one of its aliases"):
        commensurate(np.pi / T, T)


def test_unknown_input_and_ambiguous_variable():
    with pytest.raises(InputError, match="XX: not an outside input"):
        simulate(configuration("case2"), 0.1, {"XX": lambda t: 0.0})
    with pytest.raises(InputError, match="no computer FCC computing"):
        simulate(configuration("case2"), 0.1, record=["FCC.D"], instants=[0.0])


def test_unstable_loop_never_settles():
    cfg, _ = scaled("case3", 100)
    with pytest.raises(NotSteadyError, match="not a steady state"):
        steady_state_gain(cfg, [test_frequency(1, 40, 0.05)], "D", "DC", settle=100.0)
