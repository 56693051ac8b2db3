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
