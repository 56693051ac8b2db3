"""Problem correction: the advance ratio that makes a loop most faithful (derivations.study.correction)."""
import math

import pytest

from derivations.responses import integration_response as ir
from derivations.responses.integration import DELTA_EQ13
from derivations.seed.studies import STUDIES_DIR
from derivations.study.correction import SENSITIVITY, candidate_at, correct, folding_match
from derivations.study.file import load_study


def test_eq13_is_the_folding_amplitude_match():
    """Eq. 13's 0.5 + 1/pi from its own criterion (Eq. 12 at omega T = pi), by Brent's method."""
    assert folding_match() == pytest.approx(float(DELTA_EQ13), abs=1e-9)


@pytest.fixture(scope="module")
def double():
    return load_study(STUDIES_DIR / "double_integration.toml", allow_outside=True)


@pytest.mark.slow
def test_table2_optimum_of_the_second_ratio(double):
    """With the first integration rectangular, the Δ that maximises Table 2's band (the program through
    the transition matrix) is at least as good as its neighbours and as 0.818 by Eq. 14's algebra."""
    c = double.corrections[0]
    found = correct(double, c)
    (d,) = found.deltas
    band = lambda q: ir.band((1.0, q), True)[0]  # noqa: E731 - the independent route (Eq. 14's algebra)
    assert found.value * 0.05 == pytest.approx(band(d), rel=1e-6)
    assert band(d) >= band(0.81831) and band(d) >= band(d + SENSITIVITY) and band(d) >= band(d - SENSITIVITY)
    assert found.statements == (f"X=X+DT*({d:.6f}*V+{1 - d:.6f}*VP)",)
    assert not found.at_bound and len(found.sensitivity) == 2 and all(q["worse_by"] >= 0 for q in found.sensitivity)
    # the seed's 0.818 is not this optimum: it comes from Eq. 13's criterion (test above)
    assert not math.isclose(d, 0.81831, abs_tol=0.05)


@pytest.mark.slow
def test_two_free_ratios(double):
    """Two free Δ (grid, then Nelder-Mead) by the fidelity criterion: no worse than the best grid
    point and than the seed's pair, each ±0.01 move no better."""
    import dataclasses
    study = dataclasses.replace(double, comparison=dataclasses.replace(double.comparison, criterion="fidelity"))
    c = dataclasses.replace(double.corrections[0], targets=("DINT:V", "DINT:X"), fixed=(), bounds=(0.5, 1.5))
    found = correct(study, c)
    assert len(found.deltas) == 2 and found.status == "ok"
    assert all(q["worse_by"] >= -1e-12 for q in found.sensitivity)
    from derivations.study.measure import measure, score
    seed = score(measure(candidate_at(c, (1.0, 0.81831)), study.reference, study.comparison), "fidelity")
    assert found.value <= seed
