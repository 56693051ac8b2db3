"""derivations.program.timing: frame schedules, the common period, synchronous or multirate."""
import pytest
import sympy as sp

from derivations.program.timing import Schedule, Timing

T1, T2 = sp.symbols("T_1 T_2", positive=True)


def timing(*frames):
    """Schedules from (computer, parameter, symbol, value) tuples."""
    return Timing.of([Schedule(c, p, sym, sp.nsimplify(v), f"computer.{c}") for c, p, sym, v in frames])


def test_case4_75_and_50_ms_repeat_every_150_ms_in_2_and_3_frames():
    # Sec. III, Case 4: T_1 = 75 ms, T_2 = 50 ms; lcm = 150 ms = 2 x 75 = 3 x 50
    t = timing(("FCC", "DT1", T1, "0.075"), ("SIM", "DT2", T2, "0.05"))
    assert t.period == sp.Rational(150, 1000)
    assert t.phases == {"FCC": 2, "SIM": 3}
    assert not t.synchronous
    assert t.parameters == ["DT1", "DT2"]


def test_50_and_70_ms_repeat_every_350_ms_in_7_and_5_frames():
    t = timing(("A", "DA", T1, "0.05"), ("B", "DB", T2, "0.07"))
    assert t.period == sp.Rational(35, 100)
    assert t.phases == {"A": 7, "B": 5}


def test_one_shared_frame_time_is_synchronous():
    T = sp.Symbol("T", positive=True)
    t = timing(("FCC", "DT", T, "0.05"), ("SIM", "DT", T, "0.05"))
    assert t.synchronous and t.frame_time is T and t.frame_value == sp.Rational(1, 20)
    assert t.period == sp.Rational(1, 20) and t.phases == {"FCC": 1, "SIM": 1}


def test_commensurate_irrational_frame_times_have_a_period():
    t = timing(("A", "DA", T1, sp.sqrt(2) / 10), ("B", "DB", T2, sp.sqrt(2) / 15))
    assert sp.simplify(t.period - sp.sqrt(2) / 5) == 0 and t.phases == {"A": 2, "B": 3}


def test_incommensurate_frame_times_have_no_period():
    t = timing(("A", "DA", T1, sp.Rational(1, 10)), ("B", "DB", T2, sp.sqrt(2) / 10))
    assert t.period is None and t.phases is None and not t.synchronous


def test_two_parameters_of_equal_value_are_not_one_rate():
    # the translator needs one symbol T in z = e^{sT}: equal values under two names are refused
    t = timing(("A", "DA", T1, "0.05"), ("B", "DB", T2, "0.05"))
    assert not t.synchronous and t.phases == {"A": 1, "B": 1}
    with pytest.raises(ValueError, match="frame times DA, DB differ"):
        t.frame_time
