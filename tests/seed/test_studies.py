"""The seed's shipped studies (derivations.seed.studies): each runs, and each sentence of its
findings states what its numbers show."""
import pytest

from derivations.responses import integration_response as ir
from derivations.seed import studies
from derivations.study.file import load_study
from derivations.report.study import study_results

#: The frame times the seed states (Sec. II.B, Sec. III; /work/shared/reference/README.md): Cases 1-3
#: at T = 50 ms; Case 4 the simulation computer (EAI 8400) at T/2 = 75 ms, the flight control
#: computer (Sperry 1819B) at T/3 = 50 ms.
STATED_MS = {"case1.toml": {"FCC": 50}, "case2.toml": {"SIM": 50}, "case3.toml": {"FCC": 50, "SIM": 50},
             "case4.toml": {"FCC": 50, "SIM": 75}}


def _frame_ms(configuration) -> dict[str, float]:
    return {name: round(float(s.value) * 1000, 9) for name, s in configuration.timing.schedules.items()}


@pytest.mark.parametrize("name", studies.STUDIES)
def test_study_configurations_have_the_seeds_frame_times(name):
    """Every seed configuration a shipped study names runs at the seed's stated frame times, except
    where a candidate's own frame_time axis changes one, as the candidate's name says."""
    study = load_study(studies.STUDIES_DIR / f"{name}.toml", allow_outside=True)
    named = [("reference", study.reference.variant, ())] if study.reference.variant else []
    named += [(c.name, c.base, c.changes) for c in study.candidates]
    checked = 0
    for where, base, changes in named:
        expected = dict(STATED_MS.get(base.label, {}))
        for change in changes:
            if change[0] == "frame_time":
                _, _, computer, seconds = change
                expected.update({k: 1000 * seconds for k in expected if computer in (None, k)})
                assert f"{1000 * seconds:g} ms" in where
        variant = base if not changes else next(c for c in study.candidates if c.name == where).variant()
        if expected:
            assert _frame_ms(variant.configuration()) == pytest.approx(expected), (where, base.label)
            checked += 1
    assert checked or name == "double_integration"


def test_case4_rates_candidate_is_case4s_timing():
    """The study's "Case 4's rates" candidate has Case 4's frame time on each computer (issue 21: the
    two rates were swapped)."""
    study = load_study(studies.STUDIES_DIR / "case4_vs_case3.toml", allow_outside=True)
    by_name = {c.name: c.variant().configuration() for c in study.candidates}
    assert _frame_ms(by_name["Case 3, simulation computer: 75 ms"]) == STATED_MS["case4.toml"]
    assert _frame_ms(by_name["Case 4 (simulation 75 ms, flight control 50 ms)"]) == STATED_MS["case4.toml"]
    assert "simulation computer (EAI 8400) at 75 ms" in study.description


slow = pytest.mark.slow


@pytest.fixture(scope="module")
def results():
    return {name: study_results(load_study(studies.STUDIES_DIR / f"{name}.toml", allow_outside=True), workers=1)
            for name in studies.STUDIES}


@slow
def test_every_candidate_measured(results):
    for name, res in results.items():
        assert all(r["status"] == "ok" for r in res.rows), name
        assert studies.findings(name, res)


@slow
def test_double_integration_matches_table2_algebra(results):
    res = results["double_integration"]
    seed = next(r for r in res.rows if r["name"] == "DINT: rectangular+Eq. 13")
    assert seed["band_wT"] == pytest.approx(ir.band((1.0, 0.81831), True)[0], rel=1e-9)
    (fixed,) = res.corrections
    assert fixed.value * 0.05 > seed["band_wT"]          # the text's "not the optimum of its own measure"


@slow
def test_faster_simulation_computer(results):
    res = results["case3_frame_times"]
    text = studies.findings("case3_frame_times", res)
    fid = {r["name"]: r["fidelity"] for r in res.rows}
    monotone = fid["Case 3, simulation computer: 10 ms"] < fid["Case 3, simulation computer: 25 ms"] < \
        fid["Case 3, both computers: 50 ms"]
    assert ("the faster simulation computer is the more faithful" in text) == monotone


@slow
def test_case4_attribution(results):
    res = results["case4_vs_case3"]
    fid = {r["name"]: r["fidelity"] for r in res.rows}
    four, rewritten = fid["Case 4 (simulation 75 ms, flight control 50 ms)"], fid["Case 3, simulation computer: 75 ms"]
    text = studies.findings("case4_vs_case3", res)
    # Case 3 with its simulation computer at 75 ms is Case 4's loop: the two routes to it agree
    assert abs(four - rewritten) < 1e-6 * four
    assert "the rewrite is Case 4" in text
    slow = fid["Case 3, both computers: 75 ms"]
    assert (f"more faithful than Case 4 by {four - slow:.4f}" in text) == (slow < four)
