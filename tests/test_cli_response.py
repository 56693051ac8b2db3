"""``python build.py response``: rows of Eqs. 16-17, error paths (exit 2), unstable loops (exit 3)."""
import csv
import io
import json

import numpy as np
import pytest

from derivations import cli

from tests.hybrid_cache import EXAMPLE, model, scaled_gain


def _run(capsys, *argv):
    code = cli.main(["response", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_rows_are_the_fundamental_of_d_over_dc(capsys):
    code, out, err = _run(capsys, "--case", "2", "--omega", "0.3", "1", "20")
    assert code == 0 and err == ""
    rows = json.loads(out)
    assert [sorted(r) for r in rows] == [["magnitude_db", "omega", "phase_deg"]] * 3
    f = model("case2").response([0.3, 1.0, 20.0]).fundamental
    assert np.allclose([r["magnitude_db"] for r in rows], 20 * np.log10(np.abs(f)), rtol=0, atol=1e-12)
    assert np.allclose([r["phase_deg"] for r in rows], np.angle(f, deg=True), rtol=0, atol=1e-10)
    assert all(-180 < r["phase_deg"] <= 180 for r in rows)


def test_case4_is_the_two_rate_loop_the_simulator_runs(capsys):
    # issue 11 item 6: the same contract as Cases 1-3, checked against the event-driven simulator
    from derivations.seed import case4_response as C
    from derivations.simulation.events import steady_state_gain

    b = 2 * np.pi / (40 * C.PERIOD)
    code, out, err = _run(capsys, "--case", "4", "--omega", repr(b), "--aliases", "2")
    assert code == 0 and err == ""
    rows = json.loads(out)
    assert [r["alias"] for r in rows] == [-2, -1, 0, 1, 2]
    assert np.allclose([r["omega_alias"] for r in rows], b + 2 * np.pi * np.arange(-2, 3) / C.PERIOD)
    simulated = steady_state_gain(C.simulation_configuration(), [b], "D", "DC", settle=C.SETTLE)[0]
    fundamental = rows[2]
    assert abs(fundamental["magnitude_db"] - 20 * np.log10(abs(simulated))) < 1e-8
    assert abs(fundamental["phase_deg"] - np.angle(simulated, deg=True)) < 1e-7


def test_csv_with_aliases_for_a_configuration(capsys):
    code, out, err = _run(capsys, "--config", str(EXAMPLE), "--omega", "1.5", "--aliases", "2", "--format", "csv")
    assert code == 0 and err == ""
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [int(r["alias"]) for r in rows] == [-2, -1, 0, 1, 2]
    r = model("pi_euler").response([1.5], 2)
    for row in rows:
        i = int(row["alias"])
        assert float(row["magnitude_db"]) == pytest.approx(20 * np.log10(abs(r.alias(i)[0])), abs=1e-12)
        assert float(row["omega_alias"]) == pytest.approx(1.5 + 2 * np.pi * i / r.T)


@pytest.mark.parametrize("argv,match", [
    (["--case", "1", "--omega", "0"], "--omega"),
    (["--case", "1", "--omega", "-2"], "--omega"),
    (["--case", "1", "--omega", "abc"], "--omega"),
    (["--case", "1", "--omega", "nan"], "--omega"),
    (["--case", "5", "--omega", "1"], "--case"),
    (["--case", "1", "--omega", "1", "--aliases", "-1"], "--aliases"),
    (["--omega", "1"], "--case"),
])
def test_bad_arguments_are_one_line_and_exit_2(capsys, argv, match):
    with pytest.raises(SystemExit) as exc:
        cli.main(["response", *argv])
    out, err = capsys.readouterr()
    assert exc.value.code == 2 and out == ""
    assert len(err.splitlines()) == 1 and match in err


def test_a_configuration_without_a_closed_loop_exits_2(tmp_path, capsys):
    text = EXAMPLE.read_text().split("[transfer.closed]")[0]
    path = tmp_path / "open.toml"
    path.write_text(text.replace('"pi.f"', f'"{(EXAMPLE.parent / "pi.f").as_posix()}"'))
    code, out, err = _run(capsys, "--config", str(path), "--allow-outside", "--omega", "1")
    assert code == 2 and out == ""
    assert len(err.splitlines()) == 1 and "no closed loop" in err


def test_an_unstable_loop_exits_3_listing_the_poles_outside(tmp_path, capsys):
    path = scaled_gain(tmp_path, "case3", 100)
    code, out, err = _run(capsys, "--config", str(path), "--allow-outside", "--omega", "1")
    assert code == 3 and out == ""
    (line,) = err.splitlines()
    assert "unstable" in line and "|z| = " in line
    moduli = [float(m) for m in __import__("re").findall(r"\|z\| = ([0-9.]+)", line)]
    assert moduli and all(q >= 1 for q in moduli)


def test_the_compiled_response_is_cached_as_the_build_is(capsys, tmp_path, monkeypatch):
    """Issue 22 item 2: response shares the build's cache; a second question costs the evaluation."""
    from derivations.responses import hybrid

    calls = []
    real = hybrid.hybrid_model
    monkeypatch.setattr(hybrid, "hybrid_model", lambda *a, **k: calls.append(1) or real(*a, **k))
    args = ("--case", "3", "--omega", "0.3", "2", "--aliases", "1", "--cache-dir", str(tmp_path / "cache"))
    first = _run(capsys, *args)
    again = _run(capsys, *args)
    cold = _run(capsys, *args[:-2], "--no-cache")
    assert first[0] == 0 and first == again == cold
    assert len(calls) == 2        # the first run and the --no-cache run; the second read the cache
    # beside the unit, the index of the sources' imports its key read (report/cache.py)
    assert {p.name.split("--")[0] for p in (tmp_path / "cache").glob("*.entry")} == {"response.case3", "imports"}
