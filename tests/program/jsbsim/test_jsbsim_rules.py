"""derivations.program.jsbsim.rules: JSBSim's discretizations as verified ledgers."""
import pytest
import sympy as sp

from derivations.core.errors import DerivationError
from derivations.core.symbols import T, s, z
from derivations.program.jsbsim import rules


@pytest.fixture(scope="module")
def ledgers():
    return rules.rule_ledgers()


def test_every_rule_verifies(ledgers):
    titles = [q.title for q in ledgers]
    assert len(titles) == 7 and all(t.startswith("JSBSim") for t in titles)
    for ledger in ledgers:
        checks = [q.check for q in ledger.steps]
        assert checks[0] == "given" and set(checks) <= {"given", "exact", "cross-check"}, ledger.title
        assert "exact" in checks, ledger.title
        for q in ledger.steps:
            if q.check == "cross-check":
                assert q.measured / q.tolerance <= 0.01


def test_the_lag_is_the_tustin_transform_of_c1_over_s_plus_c1():
    c1 = sp.Symbol("c1", positive=True)
    assert sp.cancel(rules.filter_transfer("lag", T, (c1,)) - rules.tustin(c1 / (s + c1))) == 0
    # and not the backward difference, which a JSBSim lag is not
    assert sp.cancel(rules.filter_transfer("lag", T, (c1,)) - (c1 / (s + c1)).subs(s, (z - 1) / (T * z))) != 0


def test_a_wrong_coefficient_fails_its_ledger(monkeypatch):
    # Euler's cb = 1 - dt C1 in place of JSBSim's (2 - dt C1)/(2 + dt C1)
    monkeypatch.setattr(rules, "lag_coefficients", lambda dt, c1: (dt * c1 / (2 + dt * c1), 1 - dt * c1))
    with pytest.raises(DerivationError, match="Tustin"):
        rules._filter_ledger("lag")


def test_integrator_types_as_fgpid_reads_them():
    assert rules.integrator_type(None) == "ab2"                  # <ki> without type
    assert rules.integrator_type("simpson") == "ab2"             # a type FGPID does not know
    assert rules.integrator_type("ab3") == "ab3"
    assert rules.integrator_type(None, rules.INTEGRATOR_DEFAULT) == "trap"   # <integrator>
    assert rules._lagrange_weights(3, 0, T) == rules.INTEGRATOR_WEIGHTS["ab3"]


def test_pid_transfer_ab2_is_eq9_at_three_halves():
    ki = sp.Symbol("k_i")
    assert sp.cancel(rules.pid_transfer("ab2", 0, ki, 0) - ki * T * (sp.Rational(3, 2) * z - sp.Rational(1, 2)) / (z - 1)) == 0


def test_eq9_is_the_seeds():
    from derivations.core.symbols import Delta
    from derivations.seed.integration_ledgers import eq9_printed

    assert sp.simplify(rules.eq9(Delta) - eq9_printed(Delta)) == 0
