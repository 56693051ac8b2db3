"""Sec. IV.A fidelity metrics (derivations.responses.fidelity)."""
import tomllib

import numpy as np
import pytest

from derivations.core.errors import InputError
from derivations.program.config import load_configuration
from derivations.responses import fidelity as F

from tests.hybrid_cache import configuration, model, scaled, scaled_gain, translation

B = np.array([0.1, 0.3, 1.0, 3.0, 10.0])


def test_alias_attenuation_is_the_ratio_of_alias_to_fundamental():
    m = model("case2")
    a = F.alias_attenuation(m, B)
    r = m.response(B, 1)
    assert np.allclose(a.plus_attenuation_db, 20 * np.log10(np.abs(r.fundamental / r.alias(1))))
    assert np.allclose(a.minus_db, 20 * np.log10(np.abs(r.alias(-1))))
    assert np.all(a.attenuation_db <= a.plus_attenuation_db)


def test_effective_delay_of_a_pure_delay_ratio():
    # against a reference F(w) e^{+j w tau}, the ratio is e^{-j w tau}: the delay is tau exactly
    m = model("case3")
    tau = 0.0375
    ref = lambda w: m.response(w).fundamental * np.exp(1j * np.asarray(w) * tau)  # noqa: E731
    d = F.effective_delay(m, ref)
    assert d.relative and d.delay == pytest.approx(tau, rel=1e-9) and d.initial == pytest.approx(tau, rel=1e-6)
    assert d.band[1] == pytest.approx(d.omega_180)


def test_effective_delay_band_ends_at_the_first_180_degrees():
    m = model("case1")
    d = F.effective_delay(m)
    assert not d.relative and d.omega_180 is not None
    assert abs(np.angle(m.response([d.omega_180]).fundamental[0], deg=True)) == pytest.approx(180.0, abs=1e-7)
    assert 0 < d.delay < 10


def test_mismatch_against_itself_and_a_unit_reference():
    m = model("case2")
    same = F.mismatch(m, m, (0.1, 10.0))
    assert np.allclose(same.amplitude_db, 0, atol=1e-12) and np.allclose(same.phase_deg, 0, atol=1e-10)
    unit = F.mismatch(m, ([1.0], [1.0]), (0.1, 10.0), points=7)
    fundamental = m.response(unit.omega).fundamental
    assert np.allclose(unit.amplitude_db, 20 * np.log10(np.abs(fundamental)))
    assert np.all((unit.phase_deg > -180) & (unit.phase_deg <= 180))
    with pytest.raises(InputError, match="expected 0 < low < high"):
        F.mismatch(m, m, (1.0, 0.5))


@pytest.mark.parametrize("name", ["case1", "case2", "case3", "pi_euler"])
def test_closed_loop_poles_solve_the_open_loops_characteristic_equation(name):
    """Poles from the closed loop's denominator are roots of 1 + L(z) for the declared open loop."""
    from derivations.core.numeric import factored as _compile
    import sympy as sp
    from derivations.core.symbols import z

    cfg, tr = configuration(name), translation(name)
    st = F.stability(cfg, tr)
    assert st.stable and st.largest == pytest.approx(np.max(np.abs(st.poles)))
    loop = next(w for w in cfg.transfer.values() if w.cut is not None and w.cut.variable == w.output
                and w.input in cfg.outside_inputs)
    L = _compile(sp.sympify(tr.transfer_functions[loop.name]).subs(cfg.values), z)
    num, den = np.polyval(L.num, st.poles), np.polyval(L.den, st.poles)
    assert np.all(np.abs(den + num) < 1e-9 * (np.abs(den) + np.abs(num)))


def test_gain_margin_is_the_gain_that_reaches_the_unit_circle(tmp_path):
    mg = F.loop_margins(configuration("case3"), translation("case3"))
    assert [q.loop for q in mg] == ["G"]
    gm = mg[0].gain_margin_db
    assert 0 < gm < 60
    cfg = load_configuration(scaled_gain(tmp_path, "case3", f"{10 ** (gm / 20):.17g}"), allow_outside=True)
    st = F.stability(cfg)
    assert st.largest == pytest.approx(1.0, abs=1e-7)
    # and on that boundary the pole's angle is the phase crossover
    on = st.poles[np.argmin(np.abs(np.abs(st.poles) - 1))]
    assert abs(np.angle(on)) / 0.05 == pytest.approx(mg[0].phase_crossover, rel=1e-6)


def test_phase_margin_at_unit_gain():
    from derivations.core.numeric import factored as _compile
    import sympy as sp
    from derivations.core.symbols import z

    cfg, tr = configuration("pi_euler"), translation("pi_euler")
    (mg,) = F.loop_margins(cfg, tr)
    L = _compile(sp.sympify(tr.transfer_functions["L"]).subs(cfg.values), z)
    Lc = L(np.exp(1j * mg.gain_crossover * 0.1))
    assert abs(Lc) == pytest.approx(1.0, abs=1e-10)
    assert mg.phase_margin_deg == pytest.approx(180 + np.angle(Lc, deg=True), abs=1e-9)
    assert 0 < mg.phase_margin_deg < 90


def test_unstable_configuration_is_reported_with_its_poles():
    st = F.stability(*scaled("case3", 100))
    assert not st.stable and st.largest > 1 and len(st.outside) >= 1
    assert np.all(np.abs(st.outside) >= 1)


def test_standards_table_and_verdicts():
    data = tomllib.loads(F.STANDARDS_FILE.read_text())
    assert "14 CFR Part 60" in data["source"] and "as usually cited" in data["source"]
    limits = {q["name"]: q["limit_ms"] for q in data["standard"]}
    assert sorted(limits.values()) == [100, 300]
    verdicts = F.delay_against_standards(0.2)
    assert [(v.limit, v.within) for v in verdicts] == [(0.1, False), (0.3, True)]
    assert all(v.within for v in F.delay_against_standards(0.05))
    # issue 21: a negative excess delay is a lead, never a pass
    lead = F.delay_against_standards(-0.0743)
    assert all(v.lead and not v.within and v.verdict == "not judged: a lead, not a delay" for v in lead)


def test_bad_standards_file(tmp_path):
    bad = tmp_path / "s.toml"
    bad.write_text('source = "x"\n[[standard]]\nname = "n"\nlimit_ms = -1\n')
    with pytest.raises(InputError, match="s.toml: standard\\[0\\]: expected name and a positive limit_ms"):
        F.load_standards(bad)
