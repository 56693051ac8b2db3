"""The seed's hybrid-response section and its Sec. IV.A claim (derivations.seed.responses)."""
import numpy as np
import pytest

from derivations.checks.status import Status
from derivations.responses import fidelity as F
from derivations.seed import responses as R

from tests.hybrid_cache import model


def test_claim_reading_bounds_and_ranges():
    assert R._holds("> 120", 120.5) and not R._holds("> 120", 120.0)
    assert R._holds("50 to 60", 60.5) and R._holds("50 to 60", 49.5) and not R._holds("50 to 60", 60.51)
    assert not R._holds("50 to 60", 49.49) and R._holds("5.5 to 6", 6.04) and not R._holds("5.5 to 6", 6.06)
    assert not R._holds("50 to 60", 42.0)
    with pytest.raises(ValueError, match="cannot read 'about 50'"):
        R._holds("about 50", 50.0)


def test_check_claim_statuses():
    entry = {"id": "x", "where": "w", "quantity": "q", "printed": "50 to 60", "source": "s"}
    assert R.check_claim(entry, {"s": 55.0}).status is Status.AGREES
    bad = R.check_claim(entry, {"s": 42.0})
    assert bad.status is Status.DISAGREES and "does not hold" in bad.note


def test_computed_attenuation_is_the_fidelity_metric_at_the_stated_b():
    values = R.computed_values()
    for key in ("case1", "case2", "case3"):
        expected = F.alias_attenuation(model(key), [R.ALIAS_B]).attenuation_db[0]
        assert values[f"responses.{key}.first_alias_db"] == pytest.approx(expected, rel=1e-12)


def test_claim_checks_cover_the_registry_file():
    checks = R.claim_checks()
    assert [c.id for c in checks] == [f"responses.case{k}.first_alias" for k in (1, 2, 3)]
    assert [c.published for c in checks] == ["> 120", "50 to 60", "50 to 60"]


def test_section_has_the_seed_figures_with_csvs_and_the_zoh_statement():
    sec = R.section(R.claim_checks())
    names = {a.name for a in sec.artifacts}
    for key, (f1, f2) in R.FIGURES.items():
        for stem in (f"fig{f1}_{key}_frequency", f"fig{f2}_{key}_sinusoid"):
            assert {f"figures/{stem}.{e}" for e in ("pdf", "svg", "csv")} <= names
    assert {"figures/responses_overlay.csv", "figures/responses_overlay.pdf"} <= names
    assert any("zero-order hold" in str(n) and "Cases 2 and 3" in str(n) for n in sec.data["notes"])   # Prose
    systems = sec.data["systems"]
    assert [s["hold"] for s in systems] == ["plant", "zoh", "zoh"]
    assert [s["metrics"]["has_reference"] for s in systems] == [False, True, True]
    assert len(sec.data["claims"]) == 3
    # the regenerated figures say which of the source's they regenerate (issue 21)
    captions = [f["caption"].source for q in systems for f in q["figures"]]
    assert [c.rsplit("Regenerates ", 1)[1] for c in captions] == [
        f"Fig. {n} of the source." for f in R.FIGURES.values() for n in f]
    # and the response between samples is checked against the simulator: rows of checks.json
    (ledger,) = sec.ledgers
    assert len(ledger["steps"]) == 3 * len(R.SINUSOID_B)


def test_the_response_between_samples_agrees_with_the_simulator():
    from derivations.core.agreement import MARGIN

    ledger = R.intersample_ledger(R.models())
    assert [q.check for q in ledger.steps] == ["cross-check"] * 3 * len(R.SINUSOID_B)
    assert all(q.measured / q.tolerance <= MARGIN for q in ledger.steps)
    # the comparison can fail: a model a hundredth of a frame late is refused
    import dataclasses
    from derivations.core.errors import DerivationError

    cfg, tr, m = R.models()["case1"]
    late = {"case1": (cfg, tr, dataclasses.replace(m, T=m.T * 1.01))}
    with pytest.raises(DerivationError, match="disagrees"):
        R.intersample_ledger(late)
