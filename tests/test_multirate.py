"""A user's multirate report (derivations.report.multirate): the transition matrix, checked by the simulator."""
import json
from pathlib import Path

import pytest

from derivations import cli
from derivations.core.errors import DerivationError
from derivations.program.config import load_configuration
from derivations.report import multirate
from derivations.responses.transition import transition_model

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "case3_50_70" / "system.toml"


@pytest.fixture(scope="module")
def configuration():
    return load_configuration(EXAMPLE, multirate=True)


def test_simulator_rows_measure_the_agreement(configuration):
    rows = multirate.simulator_checks(configuration, transition_model(configuration))
    assert len(rows) == 2 and all(r["kind"] == "cross-check" for r in rows)
    assert all(0 <= r["measured"] <= r["tolerance"] == multirate.AGREEMENT_RTOL for r in rows)


def test_a_disagreement_fails_the_build(configuration, monkeypatch):
    model = transition_model(configuration)
    monkeypatch.setattr(multirate, "steady_state_gain", lambda cfg, omega, *a, **k: model.response(omega).fundamental * 1.001)
    with pytest.raises(DerivationError, match="disagree at .* rad/s"):
        multirate.simulator_checks(configuration, model)


def test_response_command_takes_a_multirate_configuration(capsys):
    from derivations.simulation.events import steady_state_gain, test_frequency

    b = test_frequency(1, 17, 0.35)
    assert cli.main(["response", "--config", str(EXAMPLE), "--omega", repr(b)]) == 0
    row, = json.loads(capsys.readouterr().out)
    simulated = steady_state_gain(load_configuration(EXAMPLE, multirate=True), [b], "D", "DC", settle=200.0)[0]
    assert abs(10 ** (row["magnitude_db"] / 20) / abs(simulated) - 1) < 1e-9


def test_route_rows_compare_vector_switch_decomposition(configuration):
    rows = multirate.route_checks(configuration, transition_model(configuration))
    assert [r["step"] for r in rows] == [1, 2] and all(0 <= r["measured"] <= multirate.ROUTES_RTOL for r in rows)
