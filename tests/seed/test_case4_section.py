"""The Case 4 section (derivations.seed.case4_section): the seven elements, the loop, the comparison."""
import numpy as np
import pytest

from derivations.seed import case4, case4_section as S
from derivations.seed.contents import _row

pytestmark = pytest.mark.slow  # the section draws its figures (about 30 s)


@pytest.fixture(scope="module")
def section():
    return S.section(case4.checks(), _row)


def test_seven_elements_in_the_seeds_order_hold_every_printed_entry(section):
    elements = section.data["elements"]
    assert [e["title"][:3] for e in elements] == ["(1)", "(2)", "(3)", "(4)", "(5)", "(6)", "(6)"]
    ids = [c["id"] for e in elements for c in e["checks"]]
    assert sorted(ids) == sorted(c.id for c in case4.checks()) and len(ids) == len(set(ids)) == 50
    # results first: the ledgers (both conventions for each buffer register, one per element, the
    # chain, the loop and the simulator's agreement) are the section's, after its results
    assert len(section.ledgers) == 2 + 2 + 5 + 2 + 1 and all(e["steps"] > 0 for e in elements)
    simulator = section.ledgers[-1]
    assert [q["check"] for q in simulator["steps"]] == ["cross-check"] * 2
    assert all(q["measured"] <= 0.01 * q["tolerance"] for q in simulator["steps"])
    for e in elements:
        assert sum(e["counts"].values()) == len(e["checks"])


def test_loop_poles_and_agreement(section):
    assert len(section.data["poles"]) == 3 and section.data["near_zero"] >= 1
    assert float(section.data["agreement"]["worst"]) < 1e-6


def test_comparison_names_case4s_strongest_alias(section):
    rows = {r["case"]: r for r in section.data["comparison"]}
    assert set(rows) == {"Case 2", "Case 3", "Case 4"}
    # Case 4's strongest alias is the 8400's hold (i = +-2), far above its first alias i = +-1
    assert "i = +2" in rows["Case 4"]["strongest"] or "i = -2" in rows["Case 4"]["strongest"]
    assert float(rows["Case 4"]["alias"]) > float(rows["Case 4"]["strongest"].split()[0]) + 100
    for r in rows.values():
        assert np.isfinite(float(r["excess_delay"])) and np.isfinite(float(r["amplitude"]))


def test_figures_have_their_data(section):
    names = {a.name for a in section.artifacts}
    for stem in ("case4_frequency", "case4_sinusoid", "case4_overlay"):
        assert {f"figures/{stem}.csv", f"figures/{stem}.svg", f"figures/{stem}.pdf"} <= names
