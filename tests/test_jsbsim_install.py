"""jsbsim is an optional extra that the install script installs (issue 24, item 5), and the
[jsbsim] table is documented."""
import re
import subprocess
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_jsbsim_is_an_extra_and_in_the_test_extra():
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    assert extras["jsbsim"] == ["jsbsim>=1.3.3"]
    assert "jsbsim>=1.3.3" in extras["test"]


def test_the_install_script_installs_the_jsbsim_extra():
    run = subprocess.run(["bash", str(ROOT / "tools" / "install.sh"), "--dry-run"], capture_output=True, text=True,
                         cwd=ROOT, timeout=120)
    (line,) = [q for q in run.stdout.splitlines() if "pip install" in q]
    assert line.endswith("-e .[test,jsbsim]")


def test_every_jsbsim_key_is_documented():
    from derivations.program.jsbsim import table

    doc = (ROOT / "docs" / "configuration.md").read_text()
    for key in sorted(table.KEYS | set(table._TRIM) | {"mode"}):
        assert re.search(r"^\| `%s` \|" % re.escape(key), doc, re.M), key
