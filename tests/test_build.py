"""build.py, the command line: a user's configuration, and bad input (exit 2, nothing touched)."""
import json
from pathlib import Path

import pytest

import build

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "pi_euler" / "system.toml"


def test_user_configuration_builds_a_report(tmp_path):
    out = tmp_path / "report"
    assert build.main(["--config", str(EXAMPLE), "--out", str(out)]) == 0
    html = (out / "report.html").read_text()
    assert "<math" in html
    checks = json.loads((out / "checks.json").read_text())["verifications"]   # the verifications that ran
    assert checks and all(c["measured"] <= c["tolerance"] for c in checks)
    assert json.loads((out / "results.json").read_text())["transfer_functions"]


@pytest.mark.parametrize("text, message", [
    ('title = "x"\n[computer.A]\nframe_time = "DT"\n', r"bad\.toml: transfer: missing"),
    ('title = "x"\n[computer\n', r"bad\.toml"),
])
def test_bad_configuration_exits_2_and_leaves_report_untouched(tmp_path, capsys, text, message):
    import re

    out = tmp_path / "report"
    out.mkdir()
    (out / "report.html").write_text("old")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    assert build.main(["--config", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert re.search(message, err[-1]) and "Traceback" not in "\n".join(err)
    assert [p.name for p in out.iterdir()] == ["report.html"] and (out / "report.html").read_text() == "old"


def test_missing_configuration_file(tmp_path, capsys):
    assert build.main(["--config", str(tmp_path / "none.toml"), "--out", str(tmp_path / "r")]) == 2
    assert "none.toml" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()
