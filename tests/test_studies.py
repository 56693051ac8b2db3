"""The seed's shipped studies (derivations.seed.studies): each runs, and each sentence of its
findings states what its numbers show."""
import pytest

from derivations.responses import integration_response as ir
from derivations.seed import studies
from derivations.study.file import load_study
from derivations.report.study import study_results

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def results():
    return {name: study_results(load_study(studies.STUDIES_DIR / f"{name}.toml", allow_outside=True), workers=1)
            for name in studies.STUDIES}


def test_every_candidate_measured(results):
    for name, res in results.items():
        assert all(r["status"] == "ok" for r in res.rows), name
        assert studies.findings(name, res)


def test_double_integration_matches_table2_algebra(results):
    res = results["double_integration"]
    seed = next(r for r in res.rows if r["name"] == "DINT: rectangular+Eq. 13")
    assert seed["band_wT"] == pytest.approx(ir.band((1.0, 0.81831), True)[0], rel=1e-9)
    (fixed,) = res.corrections
    assert fixed.value * 0.05 > seed["band_wT"]          # the text's "not the optimum of its own measure"


def test_faster_simulation_computer(results):
    res = results["case3_frame_times"]
    text = studies.findings("case3_frame_times", res)
    fid = {r["name"]: r["fidelity"] for r in res.rows}
    monotone = fid["Case 3, simulation computer: 10 ms"] < fid["Case 3, simulation computer: 25 ms"] < \
        fid["Case 3, both computers: 50 ms"]
    assert ("the faster simulation computer is the more faithful" in text) == monotone


def test_case4_attribution(results):
    res = results["case4_vs_case3"]
    fid = {r["name"]: r["fidelity"] for r in res.rows}
    rate = fid["Case 3, flight control computer: 75 ms"] - fid["Case 3 (both at 50 ms)"]
    split = fid["Case 4 (75 and 50 ms)"] - fid["Case 3, flight control computer: 75 ms"]
    text = studies.findings("case4_vs_case3", res)
    assert ("not the slower control frame" in text) == (split > rate)
