"""Beyond the seed (derivations.seed.beyond): 50/70 ms, the two routes on Case 4, frame slip."""
import pytest

from derivations.core.agreement import MARGIN, TOLERANCES
from derivations.seed import beyond

pytestmark = pytest.mark.slow  # the section draws its figures


@pytest.fixture(scope="module")
def section():
    return beyond.section()


def test_two_routes_agree_on_case4(section):
    routes = section.data["routes"]
    assert float(routes["poles"]) < 1e-11 and float(routes["response"]) < 1e-11


def test_every_comparison_is_a_ledger_cross_check_with_its_margin(section):
    steps = [q for L in section.ledgers for q in L["steps"]]
    assert len(steps) == 6 and all(q["check"] == "cross-check" for q in steps)
    assert all(q["measured"] <= MARGIN * q["tolerance"] for q in steps)


def test_fifty_seventy_is_checked_against_the_simulator(section):
    fifty = section.data["fifty"]
    assert fifty["phases"] == "FCC 7, SIM 5" and fifty["period_ms"] == "350"
    assert all(float(r["relative"]) < MARGIN * TOLERANCES["simulator"].value for r in fifty["agreement"])
    assert fifty["system"]["metrics"]["stable"]


def test_frame_slip_figure_and_numbers(section):
    slip = section.data["slip"]
    assert (slip["low"], slip["high"], slip["jump"]) == ("40", "79", "39")
    names = {a.name for a in section.artifacts}
    assert {"figures/beyond_frame_slip.csv", "figures/beyond_50_70_frequency.csv"} <= names


def test_data_skew_shrinks_the_loops_delay(section):
    rows = section.data["skew"]["rows"]
    assert [r["place"] for r in rows] == [2, 32, 64] and rows[-1]["skew"] == "14.112"
    # a later read of d: fresher data, less delay, growing with the place in the queue
    excess = [float(r["excess"]) for r in rows]
    assert excess[0] > excess[1] > excess[2] and excess[2] < 0
    assert all(float(r["relative"]) < MARGIN * TOLERANCES["simulator"].value for r in section.data["skew"]["agreement"])
