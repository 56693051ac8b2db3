"""The translator against the seed's hand derivation (derivations.seed.hand_equations): exactly."""
import pytest
import sympy as sp

from derivations.seed import hand_equations as hand
from derivations.core.symbols import T, s, z
from derivations.seed.symbols import Z_dT, Z_w, a
from derivations.transforms.zoh import zoh_residues
from tests.translation_cache import translated


def identical(a_, b_):
    return sp.cancel(sp.together(a_ - b_)) == 0


def test_case2_open_loop_is_the_seeds_G():
    assert identical(translated("case2").transfer_functions["G"], hand.G_case2())


def test_case3_open_loop_is_the_seeds_G():
    tf = translated("case3").transfer_functions
    assert identical(tf["G"], hand.G_case3())
    assert identical(tf["G1"], hand.controller_G1())
    # G_2^T: ENGINE without the z of Case 2 (delta_Tc from the previous frame), AERO, SMART
    assert identical(tf["G2"], hand.engine_case3() * hand.aero() * hand.adams() * hand.trapezoidal())


def test_case2_and_case3_differ_by_one_frame():
    G2, G3 = translated("case2").transfer_functions["G"], translated("case3").transfer_functions["G"]
    assert identical(G2, z * G3) and not identical(G2, G3)


def test_case1_controller_and_loop():
    tf = translated("case1").transfer_functions
    assert identical(tf["G1"], hand.controller_G1())
    GM0 = zoh_residues(a * (-Z_dT) / ((s + a) * s * (s - Z_w)), s, z, T)   # Table 8; Eq. 15
    assert identical(tf["GM0"], GM0)
    assert identical(tf["G"], hand.controller_G1() * GM0)
    G1 = hand.controller_G1()
    assert identical(tf["S"], G1 / (1 + G1 * GM0))                  # [1 + G1 (GM0)^T]^{-1} G1
    assert identical(tf["closed"], GM0 * G1 / (1 + G1 * GM0))       # d^T/d_c^T


def test_case1_compact_form_is_eq_15():
    tr = translated("case1")
    P = next(iter(tr.plant_symbols))
    assert identical(tr.compact["S"], hand.controller_G1() / (1 + hand.controller_G1() * P))


@pytest.mark.parametrize("case", ["case2", "case3"])
def test_closed_loops_are_G_over_1_plus_G(case):
    tf = translated(case).transfer_functions
    assert identical(tf["closed"], tf["G"] / (1 + tf["G"]))


@pytest.mark.parametrize("case", ["case1", "case2", "case3"])
def test_every_step_is_verified(case):
    tr = translated(case)
    checks = [q.check for l in tr.ledgers for q in l.steps]
    assert checks.count("cross-check") >= len(tr.configuration.transfer) + len(tr.computers)
    titles = " ".join(q.action for l in tr.ledgers for q in l.steps)
    assert "substitute the solution back" in titles and "frame by frame" in " ".join(
        q.evidence for l in tr.ledgers for q in l.steps)


def test_translation_api():
    tr = translated("case3")
    assert list(tr.difference_equations) == ["FCC", "SIM"]
    assert [len(v) for v in tr.z_domain_equations.values()] == [4, 7]
    assert set(tr.sources) == {"control.f", "engine.f", "aero.f", "smart.f"}
    assert set(tr.transfer_functions) == {"G", "G1", "G2", "closed"}
    assert all(H.free_symbols <= {z, *tr.configuration.values} for H in tr.transfer_functions.values())


_FOURTH = '''title = "A PID on a fourth-order plant"
[parameters]
GP = { symbol = "K_P", value = "0.8" }
GI = { symbol = "K_I", value = "0.2" }
GD = { symbol = "K_D", value = "0.05" }
DT = { symbol = "T", value = "0.05" }
W1 = { symbol = "omega_1", value = "2", positive = true }
Z1 = { symbol = "zeta_1", value = "0.2", positive = true }
W2 = { symbol = "omega_2", value = "8", positive = true }
Z2 = { symbol = "zeta_2", value = "0.1", positive = true }
[computer.CPU]
frame_time = "DT"
programs = ["pid.f"]
calls = ["PID"]
reads = { YC = "outside", Y = "plant" }
writes = ["U"]
[[plant]]
title = "two lightly damped modes"
input = "U"
output = "Y"
numerator = ["W1*W1*W2*W2"]
denominator = [[1, "2*Z1*W1", "W1*W1"], [1, "2*Z2*W2", "W2*W2"]]
[transfer.closed]
output = "Y"
input = "YC"
'''


@pytest.mark.slow
def test_a_pid_on_two_lightly_damped_modes_is_translated_within_the_exact_bound(tmp_path):
    """Issue 22 item 0 (benchmarks/translator.py's fourth-order plant): with zeta_1, zeta_2 symbolic
    the plant's (GM_0)^T has twelve exponentials of omega sqrt(zeta - 1) sqrt(zeta + 1), its exact
    check against the partial fractions and the closed loop's exact cancel did not finish in ten
    minutes.  Both are beyond core.algebra.EXACT_LIMIT now: the first step verified numerically and
    saying so, the closed loop taken at the parameter values, checked against the executed program."""
    import shutil
    from pathlib import Path

    import numpy as np

    from derivations.core.numeric import fraction_at
    from derivations.loops.translate import translate
    from derivations.program.config import load_configuration

    shutil.copy(Path(__file__).parents[2] / "examples" / "pid_tustin" / "pid.f", tmp_path / "pid.f")
    (tmp_path / "system.toml").write_text(_FOURTH)
    cfg = load_configuration(tmp_path / "system.toml")
    tr = translate(cfg)
    steps = tr.loops[0].ledger.steps
    plant = next(q for q in steps if q.action.startswith("zero-order hold and sampler"))
    assert plant.check == "numeric" and plant.evidence.startswith("exact reduction not attempted")
    assert plant.measured <= 1e-2 * plant.tolerance
    execution = next(q for q in steps if q.action.startswith("closed: impulse response"))
    assert "written out at the parameter values" in execution.action and execution.check == "cross-check"
    assert execution.measured <= 1e-2 * execution.tolerance
    assert tr.compact["closed"].has(sp.Symbol("{(GM_0)^T}")) and tr.transfer_functions["closed"].free_symbols == {z}
    num, den = fraction_at(tr.transfer_functions["closed"], cfg.values)
    # order 7: the plant's four poles, the PID's two (z = 1, z = 0) and the frame's delay (u written at frame end)
    assert len(den) == 8 and max(abs(complex(p)) for p in np.roots([float(c) for c in den])) < 1
