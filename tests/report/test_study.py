"""Study files (derivations.study.file), the compare command and the study's report section
(derivations.report.study)."""
import csv
import io
import json
import shutil
from pathlib import Path

import pytest

from derivations import cli
from derivations.core.errors import InputError
from derivations.report.study import (COLUMNS, MARGIN_COLUMNS, _fmt, study_csv, study_json, study_results,
                                      study_section)
from derivations.seed.sources import CONFIGS_DIR, PROGRAMS_DIR
from derivations.study.file import load_study

ROOT = Path(__file__).resolve().parents[2]
PI = ROOT / "examples" / "pi_euler"

GOOD = """
title = "t"
[reference]
configuration = "case1.toml"
[compare]
output = "D"
input = "DC"
band = [0.01, 3.0]
[[sweep]]
name = "C3"
configuration = "case3.toml"
[[sweep.axis]]
kind = "integration"
targets = ["SMART:D"]
algorithms = ["trapezoidal", "rectangular"]
"""


@pytest.fixture()
def folder(tmp_path):
    """A user's folder: the seed's Case 1 and Case 3 with their programs beside them."""
    for name in ("case1", "case3"):
        text = (CONFIGS_DIR / f"{name}.toml").read_text().replace("../programs/", "")
        (tmp_path / f"{name}.toml").write_text(text)
    for p in PROGRAMS_DIR.glob("*.f"):
        shutil.copy(p, tmp_path / p.name)
    return tmp_path


def _study(folder, text):
    path = folder / "study.toml"
    path.write_text(text)
    return path


def test_a_good_study(folder):
    study = load_study(_study(folder, GOOD))
    assert [c.name for c in study.candidates] == ["C3: trapezoidal", "C3: rectangular"]
    results = study_results(study, workers=1)
    rows = results.rows
    assert [r["rank"] for r in rows] == [1, 2] and all(r["status"] == "ok" for r in rows)
    assert rows[0]["score"] <= rows[1]["score"]
    doc = json.loads(study_json(results))
    assert [r["name"] for r in doc["rows"]] == [r["name"] for r in rows] and "curves" not in doc["rows"][0]
    table = list(csv.DictReader(io.StringIO(study_csv(results))))
    assert table[0]["name"] == rows[0]["name"] and "smart.f" in table[0]["rewrites"]
    section = study_section(results)
    assert section.template == "study" and section.data["conclusion"].source.startswith("Ranked by the fidelity index")
    assert {a.name for a in section.artifacts} >= {"figures/study_study.svg", "figures/study_study_table.csv"}


@pytest.mark.parametrize("change, match", [
    (lambda t: t.replace('kind = "integration"', 'kind = "speed"'), r"study\.toml: sweep\[0\]\.axis\[0\]\.kind: unknown axis 'speed'"),
    (lambda t: t.replace('"rectangular"]', '"simpson"]'), r"sweep\[0\]\.axis\[0\]\.algorithms\[1\]: unknown integration algorithm 'simpson'"),
    (lambda t: t.replace('output = "D"', 'output = "Q"'), r"study\.toml: reference: .*does not output Q.*no compared signal"),
    (lambda t: t.replace('algorithms = ["trapezoidal", "rectangular"]', 'algorithms = []'), r"empty sweep"),
    (lambda t: t.replace('[[sweep.axis]]\nkind = "integration"\ntargets = ["SMART:D"]\nalgorithms = ["trapezoidal", "rectangular"]\n', 'axis = []\n'), r"sweep\[0\]\.axis: an empty sweep"),
    (lambda t: t.replace('targets = ["SMART:D"]', 'targets = ["SMART:Q"]'), r"SMART assigns Q 0 times"),
    (lambda t: t.replace('band = [0.01, 3.0]', 'band = [3.0, 0.01]'), r"compare\.band: expected \[low, high\]"),
    (lambda t: t.replace('configuration = "case3.toml"', 'configuration = "../case3.toml"'), r"outside the study's directory"),
    (lambda t: t.split("[[sweep]]")[0], r"study\.toml: candidate: no candidates"),
])
def test_bad_studies_one_line(folder, change, match):
    path = _study(folder, change(GOOD))
    with pytest.raises(InputError, match=match):
        load_study(path)


def test_compare_cli_bad_study_exit_2(folder, capsys):
    path = _study(folder, GOOD.replace('kind = "integration"', 'kind = "speed"'))
    assert cli.main(["compare", str(path), "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown axis 'speed'" in err[0]


def test_compare_cli_json(folder, capsys):
    path = _study(folder, GOOD)
    assert cli.main(["compare", str(path), "--workers", "1", "--format", "json", "--quiet"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["criterion"] == "fidelity" and len(doc["rows"]) == 2


def test_compare_shares_the_build_cache(folder, capsys, monkeypatch):
    """A warm ``compare`` measures nothing and prints the cold bytes; a program the study's
    configurations read is part of the key; --no-cache stores nothing."""
    from derivations.report import study as study_module

    path = _study(folder, GOOD)
    common = ["compare", str(path), "--workers", "1", "--format", "json", "--quiet"]
    cache = ["--cache-dir", str(folder / "cache")]
    assert cli.main([*common, "--no-cache"]) == 0
    cold = capsys.readouterr().out
    assert not (folder / "cache").exists()
    assert cli.main([*common, *cache]) == 0 and capsys.readouterr().out == cold
    calls = []
    real = study_module.study_results
    monkeypatch.setattr(study_module, "study_results", lambda *a, **k: calls.append(1) or real(*a, **k))
    assert cli.main([*common, *cache]) == 0 and capsys.readouterr().out == cold
    assert calls == [], "the warm compare measured the candidates again"
    engine = folder / "engine.f"
    engine.write_text("C     a comment\n" + engine.read_text())
    assert cli.main([*common, *cache]) == 0 and calls == [1]


@pytest.mark.slow
def test_users_study_and_its_report(tmp_path, capsys):
    """The shipped user's study (examples/pi_euler/study.toml): every candidate measured, the
    correction found, a standalone report written."""
    out = tmp_path / "out"
    assert cli.main(["compare", str(PI / "study.toml"), "--workers", "1", "--quiet", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "PI: Euler, 100 ms" in text and "Correction" in text
    assert (out / "report.html").is_file() and (out / "figures" / "study_study_table.csv").is_file()


def test_margins_of_the_declared_open_loop(folder):
    """``margins = true``: Case 3 as printed (SMART's D is trapezoidal already) has the margins of
    the seed's own Case 3 loop G, from its cached translation."""
    from tests import hybrid_cache
    from derivations.responses.fidelity import loop_margins

    study = load_study(_study(folder, GOOD.replace('band = [0.01, 3.0]', 'band = [0.01, 3.0]\nmargins = true')))
    results = study_results(study, workers=1)
    row = next(r for r in results.rows if r["name"] == "C3: trapezoidal")
    (m,) = loop_margins(hybrid_cache.configuration("case3"), hybrid_cache.translation("case3"))
    assert row["gain_margin_db"] == pytest.approx(m.gain_margin_db, rel=1e-9)
    assert row["phase_margin_deg"] == pytest.approx(m.phase_margin_deg, rel=1e-9)
    assert "gain margin (dB)" in study_section(results).data["columns"]


@pytest.mark.parametrize("column", COLUMNS + MARGIN_COLUMNS, ids=lambda c: c[0])
def test_a_zero_to_rounding_prints_one_way(column):
    """A value zero to rounding (rectangular + rectangular's phase mismatch, about 1e-13 deg) prints
    the same whichever side of zero a processor's last bit puts it: never "-0.00" on one machine
    and "+0.00" on another."""
    key, _, how = column
    assert _fmt(-1e-13, how) == _fmt(1e-13, how), key
    assert "-" not in _fmt(-1e-13, how), key
