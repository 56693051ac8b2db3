"""A [jsbsim] configuration's report (report/jsbsim.py): its section ``jsbsim``, the proofs as
checks.json verifications with ids beginning ``jsbsim``, the closed loop through the airframe
against amplitude, an amplitude study, the hysteresis finding, the FORTRAN transcription, and a
multirate JSBSim report (report/multirate.py's vector switch check skipped, saying so).

Needs the jsbsim package; skipped, saying so, without it.
"""
import json
from pathlib import Path

import numpy as np
import pytest

from derivations.core.agreement import TOLERANCES
from derivations.program.config import load_configuration
from derivations.program.jsbsim.analog import analog_loop
from derivations.report.checks_file import section_verifications
from derivations.report.jsbsim import jsbsim_sections
from derivations.responses.jsbsim_proof import prove_closed_loop

from tests.jsbsim_aircraft import CASES, configuration

pytest.importorskip("jsbsim", reason="the report's proofs run JSBSim: needs the jsbsim package (pip install .[jsbsim])")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
JSBSIM_EXAMPLES = sorted(p.parent.name for p in EXAMPLES.glob("*/system.toml") if "[jsbsim]" in p.read_text())


def _sections(cfg):
    return jsbsim_sections(cfg, lambda text: None, {})


def test_the_channels_alone_are_verifications_with_jsbsim_ids():
    sections, artifacts, _ = _sections(configuration(*CASES["lead_lag"]))
    assert [s.key for s in sections] == ["translation", "responses", "jsbsim"]
    rows = section_verifications(sections)
    mine = [r for r in rows if r["section"] == "jsbsim"]
    assert mine and all(r["id"].startswith("jsbsim.") for r in mine)
    (proof,) = [r for r in mine if r["ledger"].startswith("JSBSim's own run")]
    assert proof["kind"] == "cross-check" and proof["tolerance"] == TOLERANCES["jsbsim"].value
    assert proof["ratio"] <= 0.01
    checks = json.loads(next(a for a in artifacts if a.name == "checks.json").data)
    assert {r["id"] for r in checks["verifications"]} >= {r["id"] for r in mine}
    # the response is measured against the analog prototype: a mismatch and an excess delay
    (system,) = sections[1].data["systems"]
    assert system["metrics"]["has_reference"] and "excess_delay" in system["metrics"]["mismatch"]


def test_a_multirate_report_says_why_vector_switch_is_not_checked():
    sections, _, _ = _sections(configuration(*CASES["execrate"]))
    notes = " ".join(sections[0].data["notes"])
    assert "Not checked against vector switch decomposition" in notes and "same frame" in notes
    assert sections[-1].key == "jsbsim"


@pytest.fixture(scope="module")
def g5000():
    return load_configuration(EXAMPLES / "jsbsim_global5000_altitude_hold" / "system.toml", multirate=True)


def test_the_closed_loop_through_the_airframe_agrees_with_jsbsim(g5000):
    proof = prove_closed_loop(g5000, [30.0, 3.0])
    shrinks, last = proof.ledger.steps[-2:]
    assert last.tolerance == TOLERANCES["jsbsim closed loop"].value and last.measured < 0.1 * last.tolerance
    assert shrinks.measured < shrinks.tolerance          # the difference at 3 is below the one at 30
    ratios = proof.ratios(1)
    assert np.max(np.abs(np.abs(ratios) - 1)) < 0.01 and np.max(np.abs(np.degrees(np.angle(ratios)))) < 1.0
    omegas = [t.theta / float(g5000.jsbsim.dt) for t in (m.test for m in proof.measurements[0])]
    assert min(omegas) <= 0.11 and max(omegas) >= 9.9
    # the proof can fail: the continuous reference, not the loop JSBSim runs, is 10 degrees off at 10 rad/s
    reference = analog_loop(g5000).response(omegas)
    measured = np.array([q.ratio for q in proof.measurements[1]])
    assert np.max(np.abs(measured / reference - 1)) > 10 * last.tolerance


def test_an_amplitude_study_shrinks_in_proportion():
    # the X-15's command gain is scheduled on the elevator the loop drives: first order in a signal
    cfg = load_configuration(EXAMPLES / "jsbsim_x15_pitch_sas" / "system.toml", multirate=True)
    assert any(q.slope.startswith("first order") for q in cfg.jsbsim.linearized)
    proof = prove_closed_loop(cfg, [0.01, 0.001])
    large, small = proof.differences()
    assert 0.05 < small / large < 0.2             # a difference of the amplitude's order
    assert large > TOLERANCES["jsbsim closed loop"].value > small   # outside 1 % at 0.01, inside at 0.001


@pytest.mark.slow
@pytest.mark.parametrize("name", JSBSIM_EXAMPLES)
def test_every_jsbsim_example_builds_its_report(tmp_path, name):
    import build

    out = tmp_path / "report"
    assert build.main(["--config", str(EXAMPLES / name / "system.toml"), "--out", str(out), "--format", "html",
                       "--quiet", "--no-cache"]) == 0
    checks = json.loads((out / "checks.json").read_text())
    ids = [r["id"] for r in checks["verifications"] if r["section"] == "jsbsim"]
    assert any("closed-loop" in i or "against-amplit" in i or "own-run" in i for i in ids)


def test_the_c172x_report_has_its_hysteresis_finding_and_its_transcription():
    cfg = load_configuration(EXAMPLES / "jsbsim_c172x_altitude_hold" / "system.toml", multirate=True)
    sections, _, _ = _sections(cfg)
    data = sections[-1].data
    (finding,) = data["findings"]
    assert finding["component"] == "fcs/elevator-actuator" and finding["width"] == "0.05"
    ratios = [float(r["ratio"]) for r in finding["rows"]]
    assert ratios[0] < 1e-12 and ratios[1] < 1e-12 and ratios[-1] > 0.1   # still below the threshold, moving above
    assert 50 < float(finding["threshold"]) < 100        # about 70 ft of setpoint at a 20 s period
    assert data["transcription"]["file"] == "althold.toml"
    rows = section_verifications(sections)
    (exact,) = [r for r in rows if r["ledger"].startswith("The FORTRAN transcription")]
    assert exact["kind"] == "exact" and exact["id"].startswith("jsbsim.")
    # the strict proof is of the path up to the actuator's input
    assert data["proofs"][0]["title"].startswith("fcs/elevator-control over ap/altitude_setpoint")
