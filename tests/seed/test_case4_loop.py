"""derivations.seed.case4_loop: A^T, B^T of Case 4 and the closed-loop poles by two routes."""
import numpy as np
import sympy as sp

from derivations.core.symbols import p
from derivations.seed import case4_loop


def test_shapes_and_the_poles_agree_between_the_routes():
    ledger, AT, BT, poles = case4_loop.verified_loop()
    assert AT.shape == (2, 2) and BT.shape == (2, 3)
    assert ledger.steps[-1].check == "cross-check"
    # order of the loop: G_1 at T/3 (2) + the 8400's d/delta_Tc at T/2 (4)
    assert len(poles) == case4_loop.open_loop_denominator(case4_loop.numeric_values()).degree() == 6


def test_the_lifted_loop_is_stable_at_the_seeds_values():
    *_, poles = case4_loop.verified_loop()
    assert np.max(np.abs(poles)) < 1


def test_a_high_gain_destabilizes_both_routes_alike():
    # the two routes must move together when the loop changes (K x 60)
    values = {**case4_loop.numeric_values()}
    K = next(k for k in values if str(k) == "K")
    values[K] = values[K] * 60
    a = case4_loop.closed_loop_poles(values)
    b = case4_loop.period_map_poles(values)
    assert np.max(np.abs(b)) > 1
    for r in b[np.abs(b) > 1e-3]:   # each pole of the period map is a root of det A^T Delta
        assert np.min(np.abs(a - r)) < 1e-7 * abs(r)


def test_open_loop_denominator_is_the_lifted_pole_polynomial():
    delta = case4_loop.open_loop_denominator(case4_loop.numeric_values())
    roots = np.roots([complex(c) for c in delta.all_coeffs()])
    assert np.isclose(np.max(np.abs(roots)), 1.0)            # the integrator: p = 1
    assert sum(abs(r) < 1e-12 for r in roots) == 2           # G_1's poles at z_3 = 0
