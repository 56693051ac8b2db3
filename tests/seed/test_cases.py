"""Cases 1-3: the symbolic results against independent numeric routes.

Case 1's loop is checked against scipy's ZOH of G(s); Cases 2 and 3 against executing the
seed's FORTRAN statements (typed here as Python, Table 9) frame by frame with floats.
"""
import math

import numpy as np
import pytest
import scipy.signal
import sympy as sp

from derivations.seed import case1
from derivations.seed import case2
from derivations.seed import case3
from derivations.seed.hand_equations import G_case2, G_case3
from derivations.seed.parameters import numeric, seed_parameters
from derivations.core.agreement import MARGIN
from derivations.core.numeric import coefficients
from derivations.core.errors import DerivationError
from derivations.core.symbols import T, s
from derivations.seed.symbols import K, T_L, Z_dT, Z_w, a
from tests import seed_cases

pytestmark = seed_cases.GROUP


@pytest.fixture
def results():
    return seed_cases.derived()


def _values():
    v = {k.name: float(x) for k, x in seed_parameters().items()}
    return v["K"], v["T_L"], v["T"], v["a"], v["Z_w"], v["Z_deltaT"]


def _frames(case: int, n: int) -> np.ndarray:
    """Open-loop impulse response of d/(d_c - d): the programs run frame by frame.

    d_c = 1 in frame 0 and d is held at 0 (the loop opened).  Index k of the result is
    the d available at the start of frame k (computed in frame k-1).  In Case 3 ENGINE
    reads the DELTC that the control computer wrote at the start of the frame (Table 13).
    """
    RK, TL, DT, A, ZW, ZDT = _values()
    E = EP = DELTC = DELT = DDDOT = DDOT = DDDOTP = DDOTP = D = 0.0
    out = [0.0]
    for k in range(n - 1):
        DC = 1.0 if k == 0 else 0.0
        deltc_in = DELTC  # written at frame start by the control computer (Case 3)
        E = DC - 0.0
        EDOTHT = (E - EP) / DT
        EP = E
        DELTC = RK * (TL * EDOTHT + E)
        drive = DELTC if case == 2 else deltc_in
        DELT = math.exp(-A * DT) * DELT + (1 - math.exp(-A * DT)) * drive
        DDDOT = ZW * DDOT - ZDT * DELT
        DDOT = DDOT + DT / 2 * (3 * DDDOT - DDDOTP)
        DDDOTP = DDDOT
        D = D + DT / 2 * (DDOT + DDOTP)
        DDOTP = DDOT
        out.append(D)
    return np.array(out)


@pytest.mark.parametrize("case, G", [(2, G_case2), (3, G_case3)])
def test_open_loop_matches_frame_by_frame_execution(case, G):
    num, den = coefficients(numeric(G()))
    _, (h,) = scipy.signal.dimpulse((num, den, 1.0), n=60)
    frames = _frames(case, 60)
    assert np.max(np.abs(h.ravel() - frames)) <= 1e-12 * np.max(np.abs(frames))


def test_open_loop_differs_between_cases_2_and_3():
    # the check above must be able to fail: Case 3's timing is not Case 2's
    assert np.max(np.abs(_frames(2, 30) - _frames(3, 30))) > 1e-6


def test_case1_sensitivity_against_scipy_zoh(results):
    from derivations.transforms.zoh import zoh_scipy

    RK, TL, DT, A, ZW, ZDT = _values()
    gm0 = zoh_scipy([A * -ZDT], np.polymul([1, A], [1, -ZW, 0]), DT)
    g1 = (np.array([RK * (TL / DT + 1), -RK * TL / DT]), np.array([1.0, 0, 0]))
    S = results["case1"].expressions["S"]
    Sn, Sd = coefficients(S)
    pts = np.exp(1j * np.linspace(0.1, 3.0, 9))
    loop = np.polyval(*[g1[0], pts]) / np.polyval(g1[1], pts) * np.polyval(gm0[0], pts) / np.polyval(gm0[1], pts)
    assert np.allclose(np.polyval(Sn, pts) / np.polyval(Sd, pts), 1 / (1 + loop), rtol=1e-10, atol=0)


def test_closed_loops_are_stable_and_have_unit_dc_gain(results):
    for key in ("case2", "case3"):
        CL = results[key].expressions["closed_loop"]
        num, den = coefficients(CL)
        assert np.max(np.abs(np.roots(den))) < 1
        # the integrators force unit steady-state gain: exactly, at z = 1
        assert sp.simplify(CL.subs(sp.Symbol("z"), 1)) == 1


def test_case3_has_one_more_frame_of_delay(results):
    f2, f3 = results["case2"].forms["G(z)"], results["case3"].forms["G(z)"]
    assert f3.poles_at_origin == f2.poles_at_origin + 1
    assert f3.poles == pytest.approx(f2.poles)


def test_every_ledger_records_a_verified_step(results):
    # a step's kind is set by the ledger that records it; what can fail is a ledger of premises only
    # and a numeric route that agrees without its margin
    for result in results.values():
        for ledger in result.ledgers:
            assert any(q.check != "given" for q in ledger.steps), ledger.title
            for q in ledger.steps:
                if q.check == "cross-check":
                    assert q.measured <= MARGIN * q.tolerance, (ledger.title, q.index)


_RIGHT_PLANT = case1.plant_G


def _wrong_plant():
    # G(s) with an extra lead factor: a plausible slip, not a crash
    return _RIGHT_PLANT() * (1 + s / 1000)


@pytest.mark.parametrize("kind", ["exact", "numeric", "cross-check"])
def test_a_wrong_step_in_a_real_derivation_is_refused(monkeypatch, kind):
    """Inject a wrong step into Case 1 and see each kind of verification refuse it."""
    import derivations.core.ledger as ledger_module
    from derivations.transforms import zoh

    if kind in ("exact", "numeric"):
        if kind == "numeric":  # exact simplification "out of reach": only the seeded random points decide
            monkeypatch.setattr(ledger_module, "_exactly_zero", lambda diff: False)
        monkeypatch.setattr(case1, "plant_G", _wrong_plant)
        # the ledger's title and action carry their formulas as LaTeX ($...$, shown typeset in the report)
        match = r"Engine and airframe: \$G\(s\) = d/\\delta_\{T_c\}\$: step 3 \(eliminate \$\\delta_T\$.*does not verify"
    else:
        scipy_route = zoh.zoh_scipy
        monkeypatch.setattr(zoh, "zoh_scipy", lambda *a: tuple(np.asarray(c) * (1 + 1e-6) for c in scipy_route(*a)))
        match = r"scipy.signal.cont2discrete disagrees, normwise rel. difference 1.00e-06"
    with pytest.raises(DerivationError, match=match):
        case1.derive()


def test_the_numeric_route_accepts_the_right_steps(monkeypatch):
    """The refusal above is the check's doing: with the numeric route alone the right Case 1 passes."""
    import derivations.core.ledger as ledger_module

    monkeypatch.setattr(ledger_module, "_exactly_zero", lambda diff: False)
    checks = {q.check for L in case1.derive().ledgers for q in L.steps}
    assert "numeric" in checks and "exact" not in checks