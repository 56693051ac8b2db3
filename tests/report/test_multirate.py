"""A user's multirate report (derivations.report.multirate): the transition matrix, checked by the simulator."""
import json
from pathlib import Path

import numpy as np
import pytest

from derivations import cli
from derivations.core.agreement import MARGIN, TOLERANCES
from derivations.core.errors import DerivationError
from derivations.program.config import load_configuration
from derivations.report import multirate
from derivations.responses.transition import transition_model

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "case3_50_70" / "system.toml"


@pytest.fixture(scope="module")
def configuration():
    return load_configuration(EXAMPLE, multirate=True)


def test_simulator_rows_measure_the_agreement(configuration):
    ledger = multirate.simulator_checks(configuration, transition_model(configuration))
    step, = ledger.steps
    assert step.check == "cross-check" and step.action.count("rad/s") == 1 and step.action.count(",") == 1
    assert 0 <= step.measured <= MARGIN * step.tolerance and step.tolerance == TOLERANCES["simulator"].value


def test_a_disagreement_fails_the_build(configuration, monkeypatch):
    from derivations.checks import routes

    model = transition_model(configuration)
    monkeypatch.setattr(routes, "steady_state_gain", lambda cfg, omega, *a, **k: model.response(omega).fundamental * 1.001)
    with pytest.raises(DerivationError, match=r"system.toml: transition matrix against the event-driven simulator: step 1 .* disagrees, "
                       r"normwise rel. difference 9.99e-04 > 1e-06"):
        multirate.simulator_checks(configuration, model)


def test_response_command_takes_a_multirate_configuration(capsys):
    from derivations.simulation.events import steady_state_gain, test_frequency

    b = test_frequency(1, 17, 0.35)
    assert cli.main(["response", "--config", str(EXAMPLE), "--omega", repr(b)]) == 0
    row, = json.loads(capsys.readouterr().out)
    simulated = steady_state_gain(load_configuration(EXAMPLE, multirate=True), [b], "D", "DC", settle=200.0)[0]
    assert abs(10 ** (row["magnitude_db"] / 20) / abs(simulated) - 1) < 1e-9


def test_route_rows_compare_vector_switch_decomposition(configuration):
    ledger = multirate.route_checks(configuration, transition_model(configuration))
    assert [q.index for q in ledger.steps] == [1, 2]
    assert all(0 <= q.measured <= MARGIN * q.tolerance == MARGIN * TOLERANCES["routes"].value for q in ledger.steps)


@pytest.mark.slow
@pytest.mark.parametrize("fast", ["0.04", "0.039"])
def test_frame_slip_configurations_build_their_reports(tmp_path, fast):
    """Issue 19 item 3: 40/39 and 39/40 ms, whose closed loops have a complex pair the routes must
    pair by assignment (sorting gave "poles by 7.75e-01")."""
    source = EXAMPLE.parents[1] / "frame_slip_40_39"
    for f in source.iterdir():
        (tmp_path / f.name).write_bytes(f.read_bytes())
    text = (source / "system.toml").read_text()
    slow = "0.039" if fast == "0.04" else "0.04"
    text = text.replace('DT1 = { symbol = "T_1", value = "0.04" }', f'DT1 = {{ symbol = "T_1", value = "{fast}" }}')
    text = text.replace('DT2 = { symbol = "T_2", value = "0.039" }', f'DT2 = {{ symbol = "T_2", value = "{slow}" }}')
    (tmp_path / "system.toml").write_text(text)
    cfg = load_configuration(tmp_path / "system.toml", multirate=True)
    assert sorted(float(q.value) for q in cfg.timing.schedules.values()) == [0.039, 0.04]
    sections, artifacts = multirate.multirate_sections(cfg, lambda m: None)
    checks = json.loads(next(a for a in artifacts if a.name == "checks.json").data)
    rows = checks["verifications"]
    assert len(rows) == 3 and all(r["ratio"] <= MARGIN for r in rows)
    poles = json.loads(next(a for a in artifacts if a.name == "results.json").data)["multirate"]["poles"]
    assert any(abs(im) > 0.1 for _, im in poles)           # the complex pair is there


def test_results_json_of_a_multirate_configuration_gives_what_exists(configuration):
    # issue 21: results.json listed no transfer functions for a multirate configuration
    from derivations.loops.elements import computer_transfers

    model = transition_model(configuration)
    transfers = computer_transfers(configuration)
    out = json.loads(json.dumps(multirate.multirate_results(configuration, model, transfers)))
    ids = {r["id"] for r in out["transfer_functions"]}
    assert ids == {f"{name}.{w}_FROM_{r}" for name, c in configuration.computers.items()
                   for w in c.writes for r in c.reads}
    # each computer's own functions at its own frame time, whose poles are the lifted loop's elements'
    times = {r["id"].split(".")[0]: r["frame_time"]["value"] for r in out["transfer_functions"]}
    assert times == out["multirate"]["frame_times_s"] == {"FCC": 0.05, "SIM": 0.07}
    m = out["multirate"]
    assert len(m["poles"]) == len(model.poles) and m["stable"] and m["period_s"] == pytest.approx(0.35)
    # the response is the transition matrix's fundamental
    f = model.response(m["response"]["omega_rad_s"][:3]).fundamental
    assert m["response"]["magnitude_db"][:3] == pytest.approx(list(20 * np.log10(np.abs(f))))
    assert [q["what"] for q in m["not_derived"]] == ["the closed loop's transfer function in z"]
    # with a plant path there are no per-computer functions, and the file says why
    plain = multirate.multirate_results(configuration, model, None)
    assert plain["transfer_functions"] == [] and len(plain["multirate"]["not_derived"]) == 2
