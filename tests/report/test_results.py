"""results.json and a user's checks.json (derivations.report.results)."""
import json
import re
import textwrap

import numpy as np
import pytest
from scipy import signal

from derivations.difference.execution import execute, parameter_floats
from derivations.loops.translate import translate
from derivations.program.config import load_configuration
from derivations.core.agreement import MARGIN
from derivations.report.checks_file import checks_artifact, verification_rows
from derivations.report.results import results_artifact, transfer_results
from tests.translation_cache import translated

PROGRAM = """\
      SUBROUTINE LAW
      E=YC-Y
      Y=A*Y+G*E
      RETURN
      END
"""


def _configuration(tmp_path, a="0.5", program=PROGRAM, extra=""):
    (tmp_path / "law.f").write_text(program)
    (tmp_path / "c.toml").write_text(textwrap.dedent(f"""
        title = "a first-order lag"
        [parameters]
        A = {{ symbol = "a", value = "{a}" }}
        G = {{ symbol = "g", value = "0.25" }}
        DT = {{ symbol = "T", value = "0.1" }}
        [computer.C]
        frame_time = "DT"
        programs = ["law.f"]
        calls = ["LAW"]
        reads = {{ YC = "outside" }}
        writes = ["Y"]
        [transfer.H]
        output = "Y"
        input = "YC"
        """) + extra)
    return load_configuration(tmp_path / "c.toml")


def _impulse(num, den, frames):
    """h_0 .. h_{frames-1} of num/den (descending powers of z) by scipy's filter."""
    u = np.zeros(frames)
    u[0] = 1.0
    k = len(den) - len(num)   # num/den = z^-k (num z^... ) : pad to a common length
    return signal.lfilter(np.concatenate([np.zeros(k), num]), den, u)


@pytest.mark.parametrize("a", ["0.5", "1.5"])
def test_coefficients_reproduce_the_executed_programs(tmp_path, a):
    cfg = _configuration(tmp_path, a)
    [entry] = transfer_results(translate(cfg))
    frames = 30
    u = np.zeros(frames)
    u[0] = 1.0
    run = execute(cfg.computers, cfg.plant, parameter_floats(cfg.parameters), 0.1, frames, {"YC": u})
    rest = execute(cfg.computers, cfg.plant, parameter_floats(cfg.parameters), 0.1, frames, {"YC": np.zeros(frames)})
    executed = run[("C", "Y")] - rest[("C", "Y")]
    got = _impulse(np.array(entry["numerator"]), np.array(entry["denominator"]), frames)
    np.testing.assert_allclose(got, executed, rtol=1e-12, atol=1e-12 * np.max(np.abs(executed)))
    # the roots are the polynomials' roots, the gain the leading coefficient over a monic denominator
    assert entry["denominator"][0] == 1.0
    for side, roots in (("numerator", "zeros"), ("denominator", "poles")):
        for re_, im in entry[roots]:
            assert abs(np.polyval(entry[side], complex(re_, im))) < 1e-12
    assert entry["gain"] == entry["numerator"][0]
    largest = float(max(np.hypot(*p) for p in entry["poles"]))
    assert entry["largest_pole_magnitude"] == pytest.approx(largest)
    assert entry["stable"] is (largest < 1) and entry["stability"] == ("stable" if largest < 1 else "unstable")
    assert entry["frame_time"] == {"symbol": "T", "value": 0.1}
    assert entry["id"] == "H" and entry["title"] == "H" and "a" in entry["symbolic"]


def test_an_integrator_is_on_the_unit_circle_not_inside(tmp_path):
    # A = 1: Y = Y + G*(YC - Y) closes around a running sum; Y = Y + G*YC alone is the sum, z = 1
    closed = transfer_results(translate(_configuration(tmp_path, "1")))[0]
    assert closed["stability"] == "stable"   # z = 1 - g
    assert closed["largest_pole_magnitude"] == pytest.approx(0.75, abs=1e-12)
    (tmp_path / "sum").mkdir()
    summed = transfer_results(translate(_configuration(tmp_path / "sum", "1", PROGRAM.replace("E=YC-Y", "E=YC"))))[0]
    assert summed["stability"] == "marginal" and summed["stable"] is False
    assert abs(summed["largest_pole_magnitude"] - 1.0) < 1e-12


def test_an_identically_zero_transfer_function(tmp_path):
    cfg = _configuration(tmp_path, program=PROGRAM.replace("Y=A*Y+G*E", "Y=A*Y+1/2*G*E"))
    [entry] = transfer_results(translate(cfg))
    assert entry["identically_zero"] is True
    assert entry["numerator"] == [0.0] and entry["zeros"] == [] and entry["poles"] == []
    assert entry["gain"] == 0.0 and entry["largest_pole_magnitude"] is None


def test_the_bytes_are_deterministic_and_sorted(tmp_path):
    tr = translate(_configuration(tmp_path))
    first, second = results_artifact(tr), results_artifact(translate(_configuration(tmp_path)))
    assert first.name == "results.json" and first.data == second.data
    data = json.loads(first.data)
    assert list(data["transfer_functions"][0]) == sorted(data["transfer_functions"][0])
    # floats by repr: they round-trip
    for c in data["transfer_functions"][0]["denominator"]:
        assert float(repr(c)) == c


def test_seed_ids_and_poles_against_the_factored_notation():
    from derivations.core.algebra import canonical
    from derivations.core.numeric import coefficients

    tr = translated("case1")
    entries = {e["id"]: e for e in transfer_results([tr], ["case1"])}
    assert list(entries) == [f"case1.{n}" for n in tr.transfer_functions]
    closed = entries["case1.closed"]
    # an independent route: numpy's roots of notation's 30-digit coefficients
    num, den = coefficients(canonical(tr.transfer_functions["closed"].subs(tr.configuration.values)))
    poles = sorted(np.roots(den), key=lambda r: (r.real, r.imag))
    np.testing.assert_allclose([complex(*p) for p in closed["poles"]], poles, atol=1e-6)
    assert closed["stable"] and closed["largest_pole_magnitude"] == pytest.approx(max(abs(p) for p in poles), abs=1e-9)
    assert entries["case1.GM0"]["stability"] == "marginal"   # the airframe's integrator


def test_checks_list_every_verification_with_measured_and_tolerance():
    tr = translated("case1")
    rows = verification_rows(tr.ledgers)
    steps = [q for ledger in tr.ledgers for q in ledger.steps if q.check != "given"]
    assert len(rows) == len(steps) > 0 and len({r["id"] for r in rows}) == len(rows)
    kinds = {r["kind"] for r in rows}
    assert "cross-check" in kinds and "exact" in kinds
    for r in rows:
        assert r["measured"] is not None and r["tolerance"] is not None and r["status"] == "verified"
        assert r["measured"] <= r["tolerance"] or r["kind"] == "exact" and r["measured"] == 0.0
        assert r["ratio"] == (0.0 if r["tolerance"] == 0 else r["measured"] / r["tolerance"])
        if r["kind"] == "cross-check":   # the stored value is the one the evidence prints
            printed = float(re.search(r"normwise rel\. difference (\S+) \(<=", r["evidence"]).group(1))
            assert f"{r['measured']:.1e}" == f"{printed:.1e}"
            assert r["ratio"] <= MARGIN
    routes = " ".join(r["evidence"] for r in rows)
    assert "executed frame by frame" in routes and "scipy.signal.cont2discrete" in routes
    assert any("closed by hand" in r["action"] for r in rows)


def test_a_users_checks_json_is_not_empty(tmp_path):
    tr = translate(_configuration(tmp_path))
    art = checks_artifact([], verification_rows(tr.ledgers))
    document = json.loads(art.data)
    assert art.name == "checks.json" and document["schema"] == 1 and document["published"] == []
    assert {r["kind"] for r in document["verifications"]} >= {"cross-check"}
