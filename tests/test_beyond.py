"""Beyond the seed (derivations.seed.beyond): 50/70 ms, the two routes on Case 4, frame slip."""
import pytest

from derivations.seed import beyond

pytestmark = pytest.mark.slow  # the section draws its figures


@pytest.fixture(scope="module")
def section():
    return beyond.section()


def test_two_routes_agree_on_case4(section):
    routes = section.data["routes"]
    assert float(routes["poles"]) < 1e-9 and float(routes["response"]) < 1e-9


def test_fifty_seventy_is_checked_against_the_simulator(section):
    fifty = section.data["fifty"]
    assert fifty["phases"] == "FCC 7, SIM 5" and fifty["period_ms"] == "350"
    assert all(float(r["relative"]) < beyond.AGREEMENT_RTOL for r in fifty["agreement"])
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
    assert all(float(r["relative"]) < beyond.AGREEMENT_RTOL for r in section.data["skew"]["agreement"])
