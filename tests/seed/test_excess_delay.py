"""Why the excess delays are negative (derivations.seed.excess_delay, issue 21): each part predicted
from its element alone and measured by a variant rewritten mechanically, and the text from the numbers."""
import numpy as np
import pytest

from derivations.responses import fidelity as F
from derivations.seed import excess_delay as X

pytestmark = pytest.mark.slow   # the seed's translations and the variants' transition matrices


@pytest.fixture(scope="module", params=("case2", "case3", "case4"))
def case(request):
    return request.param, X.analysis(request.param)


def test_the_output_hold_is_exactly_half_a_frame(case):
    # the hold is outside the loop: held against sampled is the ZOH's phase -bT/2, to rounding where
    # one frame is the sampling period; Case 4's sampled view is taken once per 150 ms common period,
    # two of the 8400's frames, so there it is the hold's delay only nearly
    name, a = case
    assert a.predicted["hold"] == a.frame / 2
    assert a.measured["hold"] == pytest.approx(a.predicted["hold"], abs=1e-9 if name != "case4" else 1e-3 * a.frame)


def test_the_adams_lead_is_its_elements(case):
    # SMART's DDOT statement is Table 1's Adams (3/2), parsed from the program; G(z, 3/2) leads 1/s by
    # (3/2 - 1/2) T at low omega T, and rewriting it trapezoidal moves the loop's tau by about that
    name, a = case
    assert a.delta == 1.5
    frame = a.frame
    assert a.predicted["lead"] == pytest.approx(-frame, rel=0.02)
    assert abs(a.measured["lead"] - a.predicted["lead"]) < 0.1 * frame


def test_what_remains_is_the_seeds_timing(case):
    name, a = case
    if a.predicted["remainder"] is None:        # Case 4's two rates: measured, not predicted
        assert name == "case4"
        return
    assert abs(a.measured["remainder"] - a.predicted["remainder"]) < 0.1 * a.frame
    assert a.predicted["remainder"] == {"case2": -0.05, "case3": 0.0}[name]


def test_the_fit_is_the_reports_number_and_reads_the_high_band(case):
    name, a = case
    from derivations.seed import case4_response
    from derivations.seed.responses import models

    ms = models()
    model = case4_response.model() if name == "case4" else ms[name][2]
    assert a.fit == F.effective_delay(model, ms["case1"][2]).delay < 0
    assert a.above > 0.5
    # below the crossover Cases 2 and 3 show the hold alone; above it the lead
    if name != "case4":
        assert a.low["held"] == pytest.approx(a.predicted["hold"], abs=0.05 * a.frame)
    assert a.high["held"] < 0


def test_the_sentences_carry_the_computed_numbers():
    text = " ".join(p.plain for p in X.summary(("case2", "case3")))
    for name in ("case2", "case3"):
        a = X.analysis(name)
        assert f"{a.fit * 1000:+.1f}" in text and f"{a.measured['lead'] * -1000:+.1f}" in text
    assert "not a pass" in text
    four = " ".join(p.plain for p in X.summary(("case4",)))
    assert "is not its output's hold alone" in four    # Case 4's low-b delay is its own closed loop's


def test_the_equivalent_delay_of_a_pure_delay_is_that_delay():
    w = np.geomspace(0.01, 10, 50)
    tau = X.equivalent_delay(lambda q: np.exp(-0.07j * q), lambda q: np.ones_like(q, dtype=complex), w)
    assert np.allclose(tau, 0.07)
