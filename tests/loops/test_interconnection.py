"""derivations.loops.interconnection: processors and plant joined from their own inputs."""
import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.core.ledger import Ledger
from derivations.core.symbols import z
from derivations.difference.rules import difference_equations
from derivations.difference.signals import SignalTable
from derivations.loops.interconnection import connect, plant_symbol, processor_relations, ratio
from derivations.program.model import Wanted
from derivations.transforms.z_domain import z_equations
from tests.stage_parts import computer

ACC = """\
      SUBROUTINE ACC
      Y=Y+U
      RETURN
      END
"""


def test_plant_symbols():
    assert plant_symbol(0, 1).name == "{(GM_0)^T}"
    assert plant_symbol(1, 2).name == "{(G_{2}M_0)^T}"


def test_one_accumulator_gives_1_over_z_minus_1(tmp_path):
    acc = computer(tmp_path, "A", ACC, {"U": "outside"}, ["Y"])
    signals = SignalTable({"A": acc}, ["U"], [], {}, "sys.toml")
    ce = difference_equations(acc, {}, signals)
    ledger = Ledger("t")
    y, u = signals.computed("A", "Y").symbol, signals.outside("U").symbol
    rel = {"A": processor_relations(ledger, "A", z_equations(ce), [y], [u], [y], "c")}
    T = sp.Symbol("T", positive=True)
    solution, plants = connect(ledger, {"A": acc}, (), signals, rel, {"A": [y]}, None, T, {}, "c")
    assert plants == {} and sp.cancel(solution[y] - u / (z - 1)) == 0   # z y = y + u
    H = ratio(ledger, Wanted("H", "h", "H(z)", "Y", "U", None, "transfer.H"), solution, signals, "c")
    assert sp.cancel(H - 1 / (z - 1)) == 0
    with pytest.raises(InputError, match=r"^sys\.toml: transfer\.W\.output: Y is not a signal of this loop"):
        ratio(ledger, Wanted("W", "w", "W", "Y", "U", None, "transfer.W"), {}, signals, "c")


def test_a_pair_and_a_lag_at_the_values_without_an_exact_gcd():
    """Issue 22 item 0: G = a w^2/((s^2 + 2 zeta w s + w^2)(s + a)) with symbolic parameters; at the
    values (zeta < 1) the exponentials are complex and an exact cancel over them took minutes. The
    residue route's coprime N/D are evaluated instead, and still cross-checked against scipy."""
    from derivations.loops.interconnection import plant_discrete
    from derivations.program.model import PlantPath

    w, zeta, a, T = sp.symbols("omega_n zeta a_p T", positive=True)
    s = sp.Symbol("s")
    G = a * w ** 2 / ((s ** 2 + 2 * zeta * w * s + w ** 2) * (s + a))
    values = {w: 4, zeta: sp.Rational(2, 5), a: 3, T: sp.Rational(1, 20)}
    path = PlantPath("a pair and a lag", "U", "Y", G, (48.0,), (1.0, 6.2, 25.6, 48.0), "plant[0]")
    ledger = Ledger("t")
    H = plant_discrete(ledger, path, T, values, "c", sp.Symbol("P"), "sys.toml: plant[0]")
    step = ledger.steps[-1]
    assert step.check == "cross-check" and step.measured < 1e-3 * step.tolerance
    shown = step.result.rhs
    num, den = sp.fraction(shown)
    assert not shown.has(sp.I) and sp.degree(num, z) == 2 and sp.degree(den, z) == 3
    assert float(sp.Poly(den, z).all_coeffs()[0]) == 1.0 and H.has(T)


def test_a_loop_joined_beyond_the_exact_bound_is_taken_at_the_values(monkeypatch):
    """Issue 22 item 0: beyond core.algebra.EXACT_LIMIT a ratio with the plant written out is the
    compact ratio at the values with the plant's 30-digit (GM_0)^T, cancelled over the rationals;
    it is the symbolic one at the values, and says which it is."""
    import derivations.loops.interconnection as ic
    from derivations.loops.interconnection import joined
    from derivations.transforms.zoh import zoh_residues

    w, zeta, k, T = sp.symbols("omega_n zeta K T", positive=True)
    s, P = sp.Symbol("s"), sp.Symbol("P")
    H = zoh_residues(w ** 2 / (s ** 2 + 2 * zeta * w * s + w ** 2), s, z, T)
    compact = k * P / (1 + k * P)
    values = {w: 3, zeta: sp.Rational(3, 10), k: sp.Rational(3, 2), T: sp.Rational(1, 20)}
    symbolic, at_values = joined(compact, {P: H}, values)
    assert not at_values and symbolic.has(T)
    monkeypatch.setattr(ic, "EXACT_LIMIT", 10)
    numeric, at_values = joined(compact, {P: H}, values)
    assert at_values and numeric.free_symbols == {z}
    num, den = sp.fraction(numeric)
    assert sp.degree(num, z) == 1 and sp.degree(den, z) == 2 and all(c.is_Rational for c in sp.Poly(den, z).all_coeffs())
    for q in (sp.exp(sp.I * sp.Rational(7, 10)), sp.Rational(-1, 3), 2 * sp.I):
        exact = complex(sp.N(symbolic.subs(values).subs(z, q), 30))
        assert abs(complex(sp.N(numeric.subs(z, q), 30)) - exact) <= 1e-25 * abs(exact)
