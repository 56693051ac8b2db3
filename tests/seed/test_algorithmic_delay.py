"""Section II.A.3: ledgers, Table 1, Table 2 (every status pinned), the optima, figures, the section.

The statuses in PINNED (derivations/seed/data/pinned_statuses.toml) are decisions: a change
in the derivation, the definitions or the registry that moves any of them fails here and
must be made visibly.
"""
import math

import numpy as np

from derivations.core.agreement import MARGIN
import pytest
import sympy as sp

from derivations.seed import algorithmic_delay as ad
from derivations.checks.registry import check_all, load_registry
from derivations.responses.integration import DELTA_EQ13, fortran_statement, integration_recursion, recursion
from derivations.seed.integration_figures import fig2_data, fig3_data
from derivations.seed.integration_ledgers import all_ledgers, eq12_printed, eq13_ledger
from derivations.responses.integration_response import (AMPLITUDE_DB, PHASE_DEG, THETA_MAX, band, first_limit,
                                              normalized_response, single_ratio, double_ratio)
from derivations.seed.integration_tables import CASES, TABLE1_PRINTED, common_name, table1_rows, table2_limits
from derivations.seed.table2 import (REGISTRY, computed_values, extra_checks, latex_safe, load_glyphs,
                                            load_marks, table2_checks)
from derivations.report.render import render
from derivations.core.symbols import Delta, T, omega, z
from derivations.seed.pinned import load_pinned

# the pinned statuses (their reasons are comments in the file): a status that moves fails here
PINNED = {key: status for key, status in load_pinned().items()
          if not key.startswith(("case", "responses.", "sec2a"))}  # Sec. II.A.4-5: tests/seed/test_frame_slip.py


@pytest.fixture(scope="module")
def checks():
    return table2_checks()


@pytest.fixture(scope="module")
def section():
    return ad.section()


# --------------------------------------------------------------------------- ledgers

def test_every_ledger_step_verifies():
    # A step that does not verify raises as it is recorded (core/ledger.py), so a step's kind and
    # measured <= tolerance hold by construction; what can fail is a ledger of premises only, a
    # cross-check without its margin, and a kind of verification no ledger uses.
    kinds = []
    for L in all_ledgers():
        assert any(st.check != "given" for st in L.steps), L.title
        for st in L.steps:
            kinds.append(st.check)
            if st.check == "cross-check":
                assert st.measured <= MARGIN * st.tolerance, (L.title, st.index)
    assert {"exact", "cross-check", "printed digits"} <= set(kinds)


def test_eq12_closed_form_matches_the_numeric_response():
    theta = np.linspace(0.1, 6.0, 50)
    for d in (0.0, 0.5, 0.8, 1.5):
        closed = sp.lambdify(omega, eq12_printed().subs({Delta: d, T: 1}), "numpy")(theta)
        assert np.allclose(single_ratio(theta, d) / (1j * theta), closed, rtol=1e-12)
        assert np.allclose(single_ratio(theta, d), theta / 2 / np.tan(theta / 2) + 1j * theta * (d - 0.5))
    assert T not in normalized_response().free_symbols


def test_eq13_root_and_its_normalization():
    L = eq13_ledger()
    roots = L.steps[3].result
    assert [float(r) for r in roots] == pytest.approx([0.5 - 1 / math.pi, 0.5 + 1 / math.pi])
    # at the folding frequency the amplitude equals the ideal integrator's 1/(ωT): 0 dB
    assert abs(single_ratio(np.array([math.pi]), float(DELTA_EQ13))[0]) == pytest.approx(1.0, rel=1e-12)
    assert abs(single_ratio(np.array([math.pi]), 0.5 - 1 / math.pi)[0]) == pytest.approx(1.0, rel=1e-12)
    assert abs(single_ratio(np.array([math.pi]), 0.8)[0]) != pytest.approx(1.0, rel=1e-3)


# --------------------------------------------------------------------------- Table 1

def test_table1_statements_are_printed_from_the_recursion():
    rows = {r["delta"]: r for r in table1_rows()}
    for d, (printed, name) in TABLE1_PRINTED.items():
        assert rows[d]["statement"] == printed
        assert rows[d]["name"] == name == common_name(d)
    assert rows[DELTA_EQ13]["statement"] == "Y = Y + T * (0.818310*X + 0.181690*XPAST)"
    assert rows[DELTA_EQ13]["name"] == ""
    assert fortran_statement(integration_recursion(sp.Rational(1, 4))) == "Y = Y + T * (X/4 + 3*XPAST/4)"
    assert fortran_statement(integration_recursion(2)) == "Y = Y + T * (2*X - XPAST)"
    assert fortran_statement(integration_recursion(0.6357), digits=4) == "Y = Y + T * (0.6357*X + 0.3643*XPAST)"


def test_fortran_printer_refuses_what_is_not_an_integration():
    with pytest.raises(ValueError, match="not an integration"):
        fortran_statement(recursion((z + 1) / (z**2 - z + sp.Rational(1, 4))))
    with pytest.raises(ValueError, match="not numbers"):
        fortran_statement(integration_recursion(Delta))


# --------------------------------------------------------------------------- Table 2 limits

def test_definitions_are_the_footnotes():
    assert (AMPLITUDE_DB, PHASE_DEG, THETA_MAX) == (6.0, 45.0, 10.0)


def test_limits_against_closed_forms():
    L = table2_limits()
    v = {k: lim.value for k, lim in L.items()}
    assert v[("euler", "phase_no_delay")] == pytest.approx(math.pi / 2, abs=1e-10)   # phase -ωT/2
    assert v[("euler", "phase_delay")] == pytest.approx(math.pi / 6, abs=1e-10)      # -3ωT/2
    assert v[("trap", "phase_delay")] == pytest.approx(math.pi / 4, abs=1e-10)       # -ωT
    assert v[("rect", "phase_no_delay")] == pytest.approx(math.pi / 2, abs=1e-10)    # +ωT/2
    assert v[("rect", "phase_delay")] == pytest.approx(math.pi / 2, abs=1e-10)       # G(z,1)/z = G(z,0)
    assert v[("adams", "phase_no_delay")] == pytest.approx(2 * math.atan(0.5), abs=1e-10)
    assert v[("eq13", "phase_no_delay")] == pytest.approx(2 * math.atan(math.pi / 2), abs=1e-10)
    # Euler/rectangular amplitude: ωT / (2 sin(ωT/2)) = 10^(6/20)
    th = v[("euler", "amplitude")]
    assert th / (2 * math.sin(th / 2)) == pytest.approx(10 ** 0.3, rel=1e-10)
    assert v[("rect", "amplitude")] == pytest.approx(th, abs=1e-10)
    assert L[("trap", "phase_no_delay")].kind == "jump"
    assert v[("trap", "phase_no_delay")] == pytest.approx(math.pi, abs=1e-9)
    assert math.isinf(v[("rect_eq13", "phase_delay")])
    # the trapezoid adds no phase below π: the double's phase limit is single Adams'
    assert v[("adams_trap", "phase_delay")] == pytest.approx(v[("adams", "phase_delay")], abs=1e-10)


def test_first_limit_finds_a_dip_between_scan_points():
    # a narrow bump peaking at 1.0001 at θ = 2.00025, midway between two scan points (spacing 5e-4)
    bump = lambda th: 1.0001 * np.exp(-((th - 2.00025) / 2e-3) ** 2)  # noqa: E731
    grid = np.linspace(0, THETA_MAX, 20001)[1:]
    assert np.all(bump(grid) < 1.0)                      # the scan alone never sees it
    lim = first_limit(bump, 1.0)
    assert lim.value == pytest.approx(2.00025 - 2e-3 * math.sqrt(math.log(1.0001)), abs=1e-9)
    assert math.isinf(first_limit(lambda th: 0.1 * th, 2.0).value)
    with pytest.raises(ValueError, match="already at the threshold"):
        first_limit(lambda th: 1 + 0 * th, 0.5)


def test_every_status_is_pinned(checks):
    assert {c.id: c.status for c in checks} == PINNED


def test_registry_works_with_check_all():
    entries = load_registry(REGISTRY)
    values = computed_values()
    assert {e.source for e in entries} <= set(values)
    assert {g.source for g in load_glyphs() + load_marks()} <= set(values)
    assert [c.status for c in check_all(entries, values)] == [PINNED[e.id] for e in entries]
    assert len(extra_checks()) == len(load_glyphs()) + len(load_marks())


def test_check_rows_are_latex_safe(checks):
    allowed = set("Δωπδ∞≤≥−±×√≈")
    for c in checks:
        for text in c.to_json().values():
            assert all(ord(ch) < 128 or ch in allowed for ch in str(text)), (c.id, text)
    assert latex_safe("ተ•ተ") == "[U+1270] [U+2022] [U+1270]"


# --------------------------------------------------------------------------- optima

def test_optima_beat_every_seed_choice():
    opts = ad.optima()
    L = table2_limits()
    for key, timing, double in (("single_no_delay", "phase_no_delay", False),
                                ("single_delay", "phase_delay", False), ("double_delay", "phase_delay", True)):
        for c in CASES:
            if c.double == double:
                seed = min(L[(c.key, "amplitude")].value, L[(c.key, timing)].value)
                assert opts[key].band >= seed - 1e-12, (key, c.key)
    assert opts["single_no_delay"].band > 2.5 > L[("trap", "amplitude")].value
    assert opts["single_delay"].band > min(L[("adams", "amplitude")].value, L[("adams", "phase_delay")].value)


def test_no_delay_band_is_symmetric_about_one_half():
    opt = ad.optima()["single_no_delay"]
    (mirror,), = opt.equivalent
    assert opt.deltas[0] + mirror == pytest.approx(1.0)
    assert band((mirror,), False)[0] == pytest.approx(opt.band, rel=1e-9)
    for d in (0.1, 0.3, 0.45):
        assert band((d,), False)[0] == pytest.approx(band((1 - d,), False)[0], rel=1e-9)


def test_double_optimum_is_a_sharp_edge():
    opt = ad.optima()["double_delay"]
    assert opt.band == pytest.approx(band(opt.deltas, True)[0])
    assert opt.band > math.pi and opt.nearby < opt.band
    assert band(opt.deltas[::-1], True)[0] == pytest.approx(opt.band, rel=1e-9)


# --------------------------------------------------------------------------- figures

def test_figure_data_sanity():
    d = fig2_data(0.5, {"amplitude": 2.3286, "phase_delay": math.pi / 4})
    low = d["omegaT"] < 0.1
    assert np.all(np.abs(d["amplitude_db"][low]) < 0.01)
    below_pi = d["omegaT"] < 3.1
    assert np.all(np.abs(d["phase_no_delay"][below_pi]) < 1e-9)       # trapezoid: no phase error below π
    assert np.allclose(d["phase_delay"][below_pi], -np.degrees(d["omegaT"][below_pi]))
    marks = {p: v for p, _, v in d["marks"]}
    assert abs(marks["amplitude"]) == pytest.approx(6.0, abs=1e-3) and marks["phase"] == pytest.approx(-45.0)
    d3 = fig3_data(1.0, float(DELTA_EQ13))
    assert np.all(np.abs(d3["phase_delay"]) < 15)                       # never near 45 deg
    assert np.allclose(d3["amplitude_db"], 20 * np.log10(np.abs(double_ratio(d3["omegaT"], 1.0, float(DELTA_EQ13)))))


# --------------------------------------------------------------------------- the section

def test_section_data_and_artifacts(section):
    assert (section.key, section.title, section.cite) == ("algorithmic_delay", "II.A.3 Algorithmic Delay",
                                                          "Eqs. 8–14, Tables 1–2, Figs. 2–3")
    names = {a.name for a in section.artifacts}
    for f in [*section.data["figures"]["regenerated"], *section.data["figures"]["beyond"]]:
        assert {f["pdf"], f["svg"], f["csv"]} <= names
    assert [len(g) for g in section.data["figures"].values()] == [len(ad.FIGURE_STEMS), 2] and len(section.ledgers) == 5
    assert {r["id"] for r in section.data["checks"]} == set(PINNED)
    assert len(section.data["table2"]) == sum(k.startswith("t2.") and k.split(".")[1] != "best"
                                               and not k.endswith("delta2") for k in PINNED)
    pdf = next(a for a in section.artifacts if a.name == "figures/ad-fig2a.pdf").data
    assert b"CreationDate" not in pdf


def test_section_renders_in_both_formats(section):
    tex, html = render([section], {"title": "t", "subtitle": "s", "abstract": "a"})
    body = tex[tex.index(r"\section{II.A.3 Algorithmic Delay}"):]
    assert r"\begin{longtable}" in body and "Y = Y + T * (3*X/2 - XPAST/2)" in body
    assert "<h2>II.A.3 Algorithmic Delay</h2>" in html and "<math" in html
    assert "ተ" not in tex


def test_findings_are_formatted_from_the_checks(checks):
    """A verdict in the prose follows the check's status, a number its printed cell."""
    import dataclasses

    from derivations.checks.status import Status

    euler = next(f for f in ad._findings(checks) if f.startswith("Euler with T delay"))
    assert "no single OCR confusion" in euler
    flipped = [dataclasses.replace(c, status=Status.AGREES) if c.id == "t2.euler.phT" else c for c in checks]
    euler = next(f for f in ad._findings(flipped) if f.startswith("Euler with T delay"))
    assert "no single OCR confusion" not in euler and "classify as agrees" in euler
    reprinted = [dataclasses.replace(c, published="4.1") if c.id == "t2.euler.amp" else c for c in checks]
    table = next(f for f in ad._findings(reprinted) if f.startswith("Table 2 as printed"))
    assert "printed 4.1" in table and "either way" in table and "about one printed digit" not in table


def test_digits_off_measures_in_units_of_the_last_printed_digit():
    P = {id: "1.0" for id, _ in ad._CURVE_READINGS}
    assert ad._digits_off(P, lambda *limit: 1.1) == "about one printed digit high"
    assert ad._digits_off(P, lambda *limit: 0.7) == "3.0 to 3.0 printed digits low"
