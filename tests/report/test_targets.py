"""Check rows linked to where their values were computed (derivations/report/targets.py) and the
seed's places that are not ledger steps (derivations/seed/check_places.py)."""
import pytest

from derivations.core.ledger import Ledger
from derivations.core.symbols import z
from derivations.report.render import Section, ledgers_anchor, step_anchor
from derivations.report.targets import check_rows, link_checks, place, targets
from derivations.seed.check_places import PLACES


def _ledger(*marks):
    ledger = Ledger("demo", "Eq. 1")
    premise = ledger.given("premise", "Eq. 1", (z - 1) * (z + 1))
    ledger.step("expand", "algebra", z**2 - 1, premise)
    ledger.mark(*marks)
    return ledger.to_data()


def _row(id):
    return {"id": id, "status": "agrees", "published": "1", "computed": "1"}


def _sections():
    return [Section("errata", "Errata", "", {"rows": [_row("c.x.1")]}),
            Section("c", "Case C: demo", "", {"checks": [_row("c.x.1"), _row("c.x.k.2"), _row("t.1")],
                                               "nested": {"more": [_row("c.x")]}},
                    ledgers=[_ledger("unused"), _ledger("c.x"), _ledger("c.x.k")]),
            Section("t", "Tables", "", {})]


def test_a_marked_step_is_the_target_in_html_and_full_pdf_and_the_ledger_account_in_the_summary():
    found = targets(_sections())
    assert found["c.x"]["anchor"] == step_anchor("c", 2, 2) == "ledger-c-2-2"
    assert found["c.x"]["summary_anchor"] == ledgers_anchor("c")
    assert found["c.x"]["label"] == "Sec. 2 step 2.2"          # the section's number is its place
    assert "Case C: ledger 2 (demo), step 2: expand" == found["c.x"]["about"]


def test_the_longest_prefix_decides_and_places_say_what_they_are():
    sections = _sections()
    link_checks(sections, {"t": place("t", "table-t", "Table T", "a scan, not a ledger step")})
    rows = {(s.key, r["id"]): r["target"] for s in sections for r in check_rows(s.data)}
    assert rows["c", "c.x.1"]["anchor"] == "ledger-c-2-2"
    assert rows["c", "c.x.k.2"]["anchor"] == "ledger-c-3-2"        # c.x.k before c.x
    assert rows["c", "c.x"]["anchor"] == "ledger-c-2-2"            # rows nested anywhere in the data
    assert rows["errata", "c.x.1"] == rows["c", "c.x.1"]
    assert rows["c", "t.1"] == {"kind": "place", "anchor": "table-t", "summary_anchor": "table-t",
                                "label": "Sec. 3, Table T", "about": "a scan, not a ledger step"}


def test_a_row_without_a_target_is_refused_by_name():
    with pytest.raises(ValueError, match=r"check t\.1: no ledger step or place produces its value"):
        link_checks(_sections())


def test_a_value_has_one_origin():
    sections = _sections()
    sections[2].ledgers = [_ledger("c.x")]
    with pytest.raises(ValueError, match=r"'c\.x' is marked by two ledger steps"):
        targets(sections)
    with pytest.raises(ValueError, match=r"'c\.x' is both a ledger step and a place"):
        targets(_sections(), {"c.x": place("t", "a", "b", "c")})


def test_a_place_of_a_section_not_built_is_left_out():
    assert "t.1" not in targets(_sections()[:2], {"t.1": place("t", "a", "b", "c")})


def test_every_seed_place_is_named_as_not_a_ledger_step():
    # a numeric computation, a scan, a stated value: the link's title says which
    assert PLACES and all("not" in p["about"] and p["anchor"] for p in PLACES.values())
