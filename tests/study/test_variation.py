"""Mechanical rewrites of a configuration (derivations.study.variation, Sec. IV.B)."""
import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.responses.integration import DELTA_EQ13, integrator_z
from derivations.responses.transition import transition_model
from derivations.seed.sources import CONFIGS_DIR
from derivations.study.variation import advance_ratio, calls, frame, frame_time, integrate, load_variant


@pytest.fixture(scope="module")
def case3():
    return load_variant(CONFIGS_DIR / "case3.toml", "test", allow_outside=True)


def test_integration_rewrite_is_table1_and_verified_by_eq9(case3):
    v = integrate(case3, "SMART:DDOT", "rectangular", "axis")
    v = integrate(v, "SMART:D", "eq13", "axis")
    after = [q.after for q in v.rewrites]
    assert after == ["DDOT=DDOT+DT*DDDOT", "D=D+DT*(0.818310*DDOT+0.181690*DDOTP)"]
    assert v.rewrites[1].delta == sp.Rational(81831, 100000)
    ledger = v.ledger()
    assert [s.check for s in ledger.steps] == ["given", "exact", "printed digits"] * 2
    # the statements are spaced where a line may break (the full PDF sets them in running text)
    assert "D = D + DT*(0.818310*DDOT + 0.181690*DDOTP)" in ledger.steps[3].action
    # the parsed text's z-transform is G(z, Δ) of Eq. 9, computed independently of the printing
    assert sp.simplify(v.rewrites[0].transfer - integrator_z(1)) == 0
    # the rewritten program is what the configuration now runs
    cfg = v.configuration()
    smart = next(s for s in cfg.computers["SIM"].calls if s.name == "SMART")
    assert "DDOT=DDOT+DT*DDDOT" in [q.text.strip() for q in smart.assignments]


def test_a_present_value_integration_gets_a_past_value(case3):
    v = integrate(case3, "SMART:DDOT", "rectangular", "a")
    v = integrate(v, "SMART:DDOT", "trapezoidal", "b")   # DDDOTP still there
    assert v.rewrites[-1].after == "DDOT=DDOT+DT*(DDDOT/2+DDDOTP/2)"


def test_not_an_integration_is_refused_at_its_line(case3):
    with pytest.raises(InputError, match=r"engine\.f:\d+: .*not an integration.*study key k"):
        integrate(case3, "ENGINE:DELT", "adams", "k")
    with pytest.raises(InputError, match="no computer calls subroutine NOPE"):
        integrate(case3, "NOPE:X", "adams", "k")


def test_unknown_algorithm():
    with pytest.raises(InputError, match="unknown integration algorithm 'simpson'"):
        advance_ratio("simpson", "k")
    assert advance_ratio("eq13", "k") == DELTA_EQ13
    assert advance_ratio(0.25, "k") == sp.Rational(1, 4)


def test_frame_time_alone_splits_the_shared_parameter(case3):
    v = frame_time(case3, "FCC", 0.075, "k")
    cfg = v.configuration()
    assert float(cfg.parameters["DT_FCC"].value) == 0.075 and float(cfg.parameters["DT_SIM"].value) == 0.05
    assert cfg.computers["FCC"].bind == {"DT": "DT_FCC"}
    assert cfg.timing.period == sp.Rational(3, 20)
    everyone = frame_time(case3, None, 0.025, "k").configuration()
    assert everyone.timing.period == sp.Rational(1, 40)


def test_same_frame_case3_is_case2(case3):
    """Case 3 with the simulation computer reading DELTC from the same frame is Case 2's loop."""
    same = frame(case3, "SIM.DELTC", "same", "k").configuration()
    case2 = load_variant(CONFIGS_DIR / "case2.toml", "t", allow_outside=True).configuration()
    a = transition_model(same).response([0.3, 1.0, 3.0]).fundamental
    b = transition_model(case2).response([0.3, 1.0, 3.0]).fundamental
    assert abs(a - b).max() < 1e-12 * abs(b).max()
    with pytest.raises(InputError, match="only a read from a computer has a frame"):
        frame(case3, "FCC.DC", "same", "k")


def test_calls_moves_a_subroutine_and_its_data(case3):
    v = calls(case3, {"FCC": ["CONTROL", "ENGINE"], "SIM": ["AERO", "SMART"]}, "k")
    cfg = v.configuration()
    assert cfg.computers["SIM"].reads["DELT"].source == "FCC"
    assert "DELT" in cfg.computers["FCC"].writes
    with pytest.raises(InputError, match="not called by any computer"):
        calls(case3, {"FCC": ["CONTROL", "WHAT"]}, "k")
    with pytest.raises(InputError, match="two computers"):
        calls(case3, {"FCC": ["CONTROL", "ENGINE"], "SIM": ["ENGINE", "AERO", "SMART"]}, "k")
