"""The index-to-power-of-z mapping (Tables 11, 14), the linear solve and the z^{-1} expansion."""
import numpy as np
import pytest
import sympy as sp

from derivations.core.errors import NoUniqueSolution
from derivations.core.ledger import Ledger
from derivations.difference.signals import n
from derivations.core.symbols import T, z
from derivations.seed.symbols import K, T_L, Z_dT, Z_w, a
from derivations.core.algebra import presented
from derivations.loops.solve import solve_linear
from derivations.core.numeric import impulse_coefficients
from derivations.transforms.z_domain import to_z
from tests.translation_cache import translated


def _symbols(tr, computer, names):
    out = {}
    for name in names:
        try:
            out[name] = tr.signals.computed(computer, name).symbol
        except KeyError:
            out[name] = tr.signals.read(computer, name).symbol
    return out


def _same(got, want):
    assert len(got) == len(want)
    for g, w in zip(got, want):
        assert sp.expand(g.lhs - w.lhs) == 0 and sp.expand(g.rhs - w.rhs) == 0, (g, w)


def _table(v, engine_z):
    """Tables 11 and 14 as they should read (program order), typed from the seed."""
    E = sp.exp(-a * T)
    return [
        sp.Eq(z * v["E"], v["DC"] - v["D"]),
        sp.Eq(z * v["EDOTHT"], (z * v["E"] - v["EP"]) / T),
        sp.Eq(z * v["EP"], z * v["E"]),
        sp.Eq(z * v["DELTC"], K * (T_L * z * v["EDOTHT"] + z * v["E"])),
        sp.Eq(z * v["DELT"], E * v["DELT"] + (1 - E) * engine_z * v["DELTC"]),
        sp.Eq(z * v["DDDOT"], Z_w * v["DDOT"] - Z_dT * z * v["DELT"]),
        sp.Eq(z * v["TIME"], v["TIME"] + T),
        sp.Eq(z * v["DDOT"], v["DDOT"] + T / 2 * (3 * z * v["DDDOT"] - v["DDDOTP"])),
        sp.Eq(z * v["DDDOTP"], z * v["DDDOT"]),
        sp.Eq(z * v["D"], v["D"] + T / 2 * (z * v["DDOT"] + v["DDOTP"])),
        sp.Eq(z * v["DDOTP"], z * v["DDOT"]),
    ]


NAMES = ["E", "DC", "D", "EDOTHT", "EP", "DELTC", "DELT", "DDDOT", "DDOT", "TIME", "DDDOTP", "DDOTP"]


def test_table_11_case_2():
    tr = translated("case2")
    _same(tr.z_domain_equations["SIM"], _table(_symbols(tr, "SIM", NAMES), z))


def test_table_14_case_3():
    tr = translated("case3")
    v = {**_symbols(tr, "FCC", NAMES[:6]), **_symbols(tr, "SIM", NAMES[5:])}
    want = _table(v, 1)   # delta_Tc from the previous frame: no z on it
    _same(tr.z_domain_equations["FCC"] + tr.z_domain_equations["SIM"], want)


def test_display_puts_z_first_as_the_seed_prints():
    tr = translated("case2")
    tex = tr.computers[0].z_equations[0].math.tex
    assert tex.startswith("z {e}{}") and "= " in tex


def test_index_mapping():
    x = sp.IndexedBase(sp.Symbol("x"))
    assert to_z(x[n + 1] - 2 * x[n] + x[n - 1]) == z * sp.Symbol("x") - 2 * sp.Symbol("x") + sp.Symbol("x") / z


def test_solve_is_recorded_and_verified():
    x, y, u = sp.symbols("x y u")
    ledger = Ledger("t")
    sol = solve_linear(ledger, [sp.Eq(z * x, u - y), sp.Eq(z * y, x * sp.exp(-a * T))], [x, y], [y], "solve", "c")
    assert sp.cancel(sol[y] - sp.exp(-a * T) * u / (z**2 + sp.exp(-a * T))) == 0
    assert [q.check for q in ledger.steps] == ["exact", "exact"]


def test_singular_equations_are_refused():
    x, y = sp.symbols("x y")
    with pytest.raises(NoUniqueSolution, match="no unique solution"):
        solve_linear(Ledger("t"), [sp.Eq(x + y, 1), sp.Eq(2 * x + 2 * y, 3)], [x, y], [x], "solve", "c")


def test_impulse_coefficients():
    h = impulse_coefficients(z / (z - sp.Rational(1, 2)), 6)
    assert np.allclose(h, [1, 0.5, 0.25, 0.125, 0.0625, 0.03125], rtol=0, atol=1e-15)
    h = impulse_coefficients(sp.exp(-sp.Rational(1, 20)) / (z**2 - 1), 5)
    assert np.allclose(h, np.exp(-0.05) * np.array([0, 0, 1, 0, 1]), rtol=1e-15)
    with pytest.raises(ValueError, match="not proper"):
        impulse_coefficients(z**2 / (z - 1), 3)


def test_long_results_are_presented_as_numerator_and_denominator():
    G = sp.Symbol("G")
    assert len(presented(G, K / z)) == 1
    long = sum(sp.Symbol(f"c{k}") * z**k for k in range(40)) / (z**41 + K)
    shown = presented(G, long)
    assert [str(q.lhs) for q in shown] == ["G", "N(z)", "D(z)"]
    assert sp.cancel(shown[1].rhs / shown[2].rhs - long) == 0
