"""docs/python.md runs as written, and the API reference builds from the docstrings without warnings."""
import contextlib
import io
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WALKTHROUGH = ROOT / "docs" / "python.md"
#: The modules the reference documents (docs/python.md, "The API reference").
REFERENCE = ("derivations.api", "derivations.responses.base", "derivations.responses.route")


def _blocks(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def test_the_walkthrough_runs(monkeypatch):
    blocks = _blocks(WALKTHROUGH.read_text())
    assert len(blocks) >= 8
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    out = io.StringIO()
    for k, block in enumerate(blocks, 1):
        with contextlib.redirect_stdout(out):
            exec(compile(block, f"docs/python.md, block {k}", "exec"), namespace)  # noqa: S102 - our own docs
    printed = out.getvalue()
    # what the walkthrough says it shows
    assert "['C', 'P', 'L', 'closed']" in printed and "TransitionModel" in printed
    assert "True" in printed and "must be positive" in printed and "mine.toml" in printed


def test_the_readme_links_the_walkthrough():
    assert "(docs/python.md)" in (ROOT / "README.md").read_text()


def test_the_api_reference_builds_without_warnings(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    run = subprocess.run([sys.executable, "-W", "error", "-m", "pdoc", "-d", "numpy", "-o", str(tmp_path), *REFERENCE],
                         capture_output=True, text=True, env=env, cwd=tmp_path, timeout=120)
    assert run.returncode == 0 and run.stderr == "", run.stderr
    page = (tmp_path / "derivations" / "api.html").read_text()
    for name in ("analyse", "load_text", "to_control", "advanced_z", "Response"):
        assert name in page, name
