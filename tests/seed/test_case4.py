"""derivations.seed.case4: the seven Case 4 elements, their ledgers, and the printed forms."""
from functools import lru_cache

import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.core.symbols import T, p, s, z
from derivations.seed.symbols import Z_dT, Z_w, a
from derivations.seed import case4
from derivations.seed.case4 import a0, a1, b1, b2, z2, z3
from derivations.seed.hand_equations import adams, controller_G1, engine_case3, trapezoidal


def _same(x, y):
    x, y = (q if isinstance(q, sp.MatrixBase) else sp.Matrix([q]) for q in (x, y))
    return x.shape == y.shape and all(sp.simplify(sp.cancel(u - v)) == 0 for u, v in zip(x, y))


@lru_cache(maxsize=None)
def _checks():
    return {r.id: r for r in case4.checks()}


@pytest.mark.parametrize("name", sorted(case4.ELEMENTS))
def test_every_element_ledger_verifies_and_lifts_exactly(name):
    e = case4.element(name)
    assert all(q.check in ("given", "exact", "numeric") for q in e.ledger.steps)
    lifts = [q for q in e.ledger.steps if "method of residues" in q.action]
    assert lifts and all(q.check == "exact" for q in lifts)


def test_translator_elements_against_the_hand_equations_of_cases_1_3():
    # the translator at T/n gives the Cases 1-3 hand forms (typed from Tables 11, 14) at T/n
    at = lambda G, n, zn: G.xreplace({T: T / n, z: zn})
    assert _same(case4.element("G1").translated, at(controller_G1(), 3, z3))
    assert _same(case4.element("G2").translated, at(engine_case3(), 2, z2))
    assert _same(case4.element("G4").translated, at(adams(), 2, z2))  # (T/4)(3 z_2 - 1)/(z_2 - 1)
    assert _same(case4.element("G5").translated, at(trapezoidal(), 2, z2))
    # AERO closed through the Adams loop, delta_T read at frame start (one z_2^-1):
    # d''_{n+1} = Z_w d'_n - Z_dT delta_T_n, d' = (T/4)(3 z_2 - 1)/(z_2 - 1) d''
    G3 = case4.element("G3").translated
    assert _same(G3 * (z2 * (z2 - 1) - Z_w * T / 4 * (3 * z2 - 1)), -Z_dT * (z2 - 1))


def test_control_lift_by_hand():
    # g_0 = a_0, g_1 = -a_1 (G_1 = a_0 - a_1 z_3^-1): entry (i, k) = g_{3m+i-k}
    hand = sp.Matrix([[a0, 0, -a1 / p], [-a1, a0, 0], [0, -a1, a0]]).subs({a0: case4.A0, a1: case4.A1})
    assert _same(case4.element("G1").lifted, hand)


def test_engine_lift_by_hand():
    c = sp.exp(-a * T / 2)
    hand = (1 - c) / (p - c**2) * sp.Matrix([[p, c], [c * p, p]])
    assert _same(case4.element("G2").lifted, hand)


def test_what_differs_in_the_printed_engine_is_the_prefactor():
    printed = (1 - sp.exp(-a * T)) / (p - sp.exp(-a * T)) * sp.Matrix(
        [[p, sp.exp(-a * T / 2)], [sp.exp(-a * T / 2) * p, p]])
    corrected = printed * (1 - sp.exp(-a * T / 2)) / (1 - sp.exp(-a * T))
    assert not _same(case4.element("G2").lifted, printed)
    assert _same(case4.element("G2").lifted, corrected)


def test_what_differs_in_the_printed_aero_is_the_prefactor():
    X = (b1**2 * (1 - b2) - b2**2 * (1 - b1)) / (b1 - b2)
    Y = (b1 * (b1 - 1) - b2 * (b2 - 1)) / (b1 - b2)
    printed_with_p = p / ((p - b1**2) * (p - b2**2)) * sp.Matrix([[p - X, Y - b1 * b2 / p], [p * Y - b1 * b2, p - X]])
    assert _same(case4.element("G3").lifted, -Z_dT * printed_with_p)


def test_G3_poles_b1_b2_are_the_roots_of_its_denominator():
    sums = case4.element("G3").extra["sums"]
    _, den = sp.fraction(sp.cancel(case4.element("G3").seed_form))
    r1, r2 = sp.solve(den, z2)
    assert sp.simplify(r1 + r2 - sums["b_1 + b_2"]) == 0 and sp.simplify(r1 * r2 - sums["b_1 b_2"]) == 0


def test_simulation_computer_chain_has_one_read_delay():
    assert case4.chain_ledger().steps[-1].check == "exact"


def test_buffer_registers_and_the_convention_the_print_implies():
    _, shifted, sampled = case4.buffer_register(3, 2)
    printed = sp.Matrix([[1, 0, 0], [0, 1, 0]])              # Case 4 (2), as printed
    assert sampled == printed
    assert case4.buffer_register(3, 2, "read-first")[2] != printed   # reads before writes would give p^-1
    assert _same(shifted[0, 1], (1 - sp.exp(-s * T / 3)) * sp.exp(-s * T / 3) / s)  # e^{-sT/3}: T/3 delay


def test_statuses_are_pinned():
    # in checks.json with the section: the seed's one pinned table holds them
    from derivations.seed.pinned import load_pinned

    pinned = {k: v for k, v in load_pinned().items() if k.startswith("case4.")}
    now = {k: str(r.status) for k, r in _checks().items()}
    assert now == pinned and len(now) == 50


def test_control_sign_is_a_transcription_and_engine_a_disagreement():
    c = _checks()
    assert str(c["case4.G1.lifted.10"].status) == "transcription" and "leading sign lost" in c["case4.G1.lifted.10"].note
    assert str(c["case4.G2.lifted.00"].status) == "disagrees" and "prefactor" in c["case4.G2.lifted.00"].note


def test_a_bad_registry_entry_names_its_key(tmp_path):
    bad = tmp_path / "case4.toml"
    bad.write_text('[[formula]]\nid = "x"\nwhere = "w"\nquantity = "q"\nprinted = "p +* 1"\nsource = "G4.seed"\n')
    with pytest.raises(InputError, match=r"case4.toml: formula\[0\].printed"):
        case4.load_printed(bad)
    bad.write_text('[[formula]]\nid = "x"\nwhere = "w"\nquantity = "q"\nprinted = "p"\nsource = "nowhere"\n')
    with pytest.raises(InputError, match="no derived quantity 'nowhere'"):
        case4.checks(bad)
