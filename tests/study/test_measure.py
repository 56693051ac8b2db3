"""A candidate measured against the system it simulates (derivations.study.measure); each result
against an independent route."""
import math

import numpy as np
import pytest

from derivations.responses import integration_response as ir
from derivations.responses.fidelity import mismatch
from derivations.responses.hybrid import hybrid_model
from derivations.responses.transition import transition_model
from derivations.seed.sources import CONFIGS_DIR
from derivations.study.measure import Candidate, Comparison, Reference, measure
from derivations.study.variation import integrate, load_variant

from tests import hybrid_cache


def _v(name):
    return load_variant(CONFIGS_DIR / f"{name}.toml", "t", allow_outside=True)


def test_sampled_program_is_eq14():
    """DINT's program through the transition matrix, sampled, against Eq. 14's algebra."""
    import dataclasses
    for pair in (("rectangular", "eq13"), ("adams", "trapezoidal"), (0.3, 1.7)):
        v = integrate(integrate(_v("double_integration"), "DINT:V", pair[0], "a"), "DINT:X", pair[1], "b")
        model = dataclasses.replace(transition_model(v.configuration()), marginal=True)
        w = np.array([0.5, 5.0, 30.0, 60.0])
        ours = model.sampled(w) * (1j * w) ** 2
        d1, d2 = (float(q.delta) for q in v.rewrites)
        theirs = ir.double_ratio(w * 0.05, d1, d2, True)
        assert np.max(np.abs(ours - theirs)) < 1e-10


def test_table2_band_of_the_seed_pair_is_the_algebra_s():
    ref = Reference("1/s^2", None, (1.0,), (1.0, 0.0, 0.0))
    row = measure(Candidate("seed", _v("double_integration")), ref,
                  Comparison("X", "ACC", (0.2, 20.0), "band", "sampled"))
    assert row["status"] == "ok"
    assert math.isclose(row["band_wT"], ir.band((1.0, 0.81831), True)[0], rel_tol=1e-9)


def test_case3_variant_transition_against_translator():
    """A rewritten Case 3: the transition matrix against the translator's residue route (Eq. 17)."""
    v = integrate(_v("case3"), "SMART:D", "eq13", "a")
    cfg = v.configuration()
    w = [0.1, 1.0, 5.0]
    a = transition_model(cfg).response(w, 2).coefficients
    b = hybrid_model(cfg).response(w, 2).coefficients
    assert np.max(np.abs(a - b)) < 1e-9 * np.max(np.abs(b))


def test_metrics_are_the_fidelity_module_s():
    ref, comp = Reference("Case 1", _v("case1")), Comparison("D", "DC", (0.01, 3.0))
    row = measure(Candidate("Case 3", _v("case3")), ref, comp)
    m = mismatch(hybrid_cache.model("case3"), hybrid_cache.model("case1"), (0.01, 3.0))   # the residue route
    assert row["amplitude_db"] == pytest.approx(m.max_amplitude_db, rel=1e-9)
    assert row["phase_deg"] == pytest.approx(m.max_phase_deg, rel=1e-9)
    assert row["excess_delay_s"] < 0 and row["alias_db"] > 0 and row["max_pole"] < 1


def test_unstable_and_failed_rows():
    ref, comp = Reference("Case 1", _v("case1")), Comparison("D", "DC", (0.01, 3.0))
    slow = Candidate("slow", _v("case3"), (("frame_time", "k", None, 5.0),))   # |p| = 1.41
    row = measure(slow, ref, comp)
    assert row["status"] == "unstable" and row["max_pole"] > 1
    broken = Candidate("broken", _v("case3"), (("integration", "k", ("ENGINE:DELT",), ("adams",)),))
    row = measure(broken, ref, comp)
    assert row["status"] == "failed" and "not an integration" in row["error"]
    wrong = measure(Candidate("c3", _v("case3")), ref, Comparison("Q", "DC", (0.01, 3.0)))
    assert wrong["status"] == "failed" and "does not output Q" in wrong["error"]
