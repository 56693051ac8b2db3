"""derivations.core.ledger: steps verify when recorded, and a wrong step stops the derivation."""
import numpy as np
import pytest
import sympy as sp

from derivations.core.errors import DerivationError
from derivations.core.ledger import Ledger, identical
from derivations.core.symbols import T, z
from derivations.seed.symbols import a


def test_exact_step_verifies_and_records_kind():
    ledger = Ledger("t")
    e = ledger.given("premise", "Eq. 1", (z - 1) * (z + 1))
    ledger.step("expand", "algebra", z**2 - 1, e)
    assert [q.check for q in ledger.steps] == ["given", "exact"]


def test_wrong_step_names_the_ledger_and_step():
    ledger = Ledger("Case X")
    e = ledger.given("premise", "Eq. 1", (z - 1) * (z + 1))
    with pytest.raises(DerivationError, match=r"Case X: step 2 \(expand, algebra\) does not verify"):
        ledger.step("expand", "algebra", z**2 + 1, e)


def test_numeric_fallback_is_recorded_as_numeric(monkeypatch):
    import derivations.core.ledger as ledger_module

    monkeypatch.setattr(ledger_module, "_exactly_zero", lambda diff: False)  # exactness "out of reach"
    check, evidence = identical(sp.gamma(a + 1) / sp.gamma(a), a)
    assert check == "numeric" and "seeded random points" in evidence
    assert identical(sp.gamma(a + 2) / sp.gamma(a), a) is None


def test_numeric_check_detects_a_small_error():
    assert identical(sp.exp(T) * sp.exp(-T) + sp.Float("1e-20") * sp.sin(T), 1) is None


def test_cross_check_rejects_disagreement():
    ledger = Ledger("t")
    ledger.cross_check("ok", "x", 0, [1.0, 2.0], [1.0, 2.0 + 1e-14], "coefficients", "route")
    with pytest.raises(DerivationError, match=r"route disagrees, normwise rel. difference 9.99e-04 > 1e-06 \(simulator\)"):
        ledger.cross_check("bad", "x", 0, np.array([1.0]), np.array([1.001]), "simulator", "route")


def test_cross_check_is_normwise_and_its_tolerance_comes_from_the_one_table():
    ledger = Ledger("t")
    # a small entry formed by cancellation: its own relative difference would be 2e-10
    ledger.cross_check("cancel", "x", 0, [1.0, 2e-5], [1.0, 2e-5 + 4e-15], "coefficients", "route")
    assert ledger.steps[-1].measured == pytest.approx(4e-15, rel=1e-6)
    with pytest.raises(TypeError, match="TOLERANCES"):
        ledger.cross_check("loose", "x", 0, [1.0], [1.0], 1e-9, "route")
    with pytest.raises(KeyError):
        ledger.cross_check("unknown", "x", 0, [1.0], [1.0], "hairline", "route")


def test_digits_check_holds_a_value_to_its_printed_digits():
    ledger = Ledger("t")
    ledger.digits_check("Eq. 13", "x", 0, 0.5 + 1 / np.pi, "0.818310")
    step = ledger.steps[-1]
    assert step.check == "printed digits" and step.tolerance == pytest.approx(5e-7) and step.measured < 2e-7
    with pytest.raises(DerivationError, match="does not round to the printed 0.818311"):
        ledger.digits_check("Eq. 13", "x", 0, 0.5 + 1 / np.pi, "0.818311")


def test_equations_and_lists_compare_side_by_side():
    assert identical(sp.Eq(z, a * (T + 1)), sp.Eq(z, a * T + a))
    assert identical([z + 1, z], [1 + z, z])
    assert identical([z + 1], [z + 1, z]) is None


def test_steps_store_their_measured_difference_and_tolerance(monkeypatch):
    import derivations.core.ledger as ledger_module

    ledger = Ledger("demo")
    premise = ledger.given("premise", "Eq. 1", (z - 1) * (z + 1))
    ledger.step("expand", "algebra", z**2 - 1, premise)
    monkeypatch.setattr(ledger_module, "_exactly_zero", lambda diff: False)  # exactness "out of reach"
    ledger.step("gamma", "identity", sp.gamma(a + 1) / sp.gamma(a), a)
    ledger.cross_check("route", "Eq. 2", z, np.array([1.0, 2.0]), np.array([1.0, 2.0 + 2e-12]), "series", "numpy")
    given, exact, numeric, cross = ledger.steps
    assert (given.measured, given.tolerance) == (None, None)
    assert (exact.measured, exact.tolerance) == (0.0, 0.0)
    assert numeric.check == "numeric" and 0.0 <= numeric.measured <= numeric.tolerance == 1e-30
    assert cross.measured == pytest.approx(1e-12, rel=1e-3) and cross.tolerance == 1e-9   # normwise: 2e-12/2


def test_a_step_that_says_nothing_shows_nothing():
    P = sp.Symbol("{(GM_0)^T}")
    ledger = Ledger("demo")
    ledger.given("premise", "Eq. 1", [sp.Eq(P, P, evaluate=False), sp.Eq(P, 2 * P, evaluate=False)])
    assert [m.tex for m in ledger.steps[0].math()] == ["{(GM_0)^T} = 2 {(GM_0)^T}"]


def test_a_mark_names_the_latest_step_for_the_report_links():
    ledger = Ledger("demo", "Eq. 1")
    with pytest.raises(ValueError, match="demo: no step to mark"):
        ledger.mark("x")
    ledger.given("premise", "Eq. 1", z)
    ledger.step("square", "algebra", z**2, z * z)
    ledger.mark("case.x", "case.y")
    assert ledger.to_data()["marks"] == {"case.x": 2, "case.y": 2}


def test_a_difference_beyond_the_exact_bound_is_verified_numerically_and_says_so():
    """Issue 22 item 0: the exact reductions are not attempted beyond core.algebra.EXACT_LIMIT (a node
    count, the same for the same inputs); the step is still verified, at seeded points in 50 digits,
    and a wrong one still refused.  Here an exact check would succeed: the bound is what stops it."""
    from derivations.core.algebra import EXACT_LIMIT, tree_size

    def product(n):
        return sp.Mul(sp.Add(*[a ** k * z ** (k % 7) / (k + 1) for k in range(n)]), 1 + z)

    big = product(1500)
    assert tree_size(sp.expand(big) - big) > EXACT_LIMIT
    ledger = Ledger("t")
    ledger.step("expand", "algebra", sp.expand(big), big)
    step = ledger.steps[-1]
    assert step.check == "numeric" and step.evidence.startswith("exact reduction not attempted")
    assert f"more than {EXACT_LIMIT:,} nodes" in step.evidence and "6 seeded random points" in step.evidence
    assert step.measured <= 1e-2 * step.tolerance
    with pytest.raises(DerivationError, match="does not verify"):
        ledger.step("expand", "algebra", sp.expand(big) * (1 + sp.Rational(1, 10 ** 25)), big)
    # below the bound the same kind of step is exact
    ledger.step("expand", "algebra", sp.expand(product(50)), product(50))
    assert ledger.steps[-1].check == "exact"
