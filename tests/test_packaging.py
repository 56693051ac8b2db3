"""Packaging: a wheel built from the repository, installed in a fresh virtual environment,
builds the example configuration's report from outside the repository (issue 7, item 7).

The wheel is built without build isolation (nothing is downloaded) from a copy of the
tracked files, so the test neither litters the tree nor depends on untracked files; the
virtual environment sees the machine's packages (``--system-site-packages``) and gets the
wheel with ``--no-deps``.
"""
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "pi_euler"

pytestmark = pytest.mark.slow

# Runs inside the venv, from a directory outside the repository.
_BUILD = """
import sys
from pathlib import Path
import derivations
from derivations.report.render import TEMPLATES, build_report
from derivations.report.user import user_sections
assert Path(sys.prefix) in Path(derivations.__file__).parents, derivations.__file__
assert Path(sys.prefix) in TEMPLATES.parents, TEMPLATES
sections, extra, meta = user_sections(Path(sys.argv[1]), lambda m: None)
print(sorted(build_report(sections, meta, Path(sys.argv[2]), extra)))
"""


def _run(args, **kw):
    done = subprocess.run(args, capture_output=True, text=True, **kw)
    assert done.returncode == 0, f"{args}: {done.stdout}\n{done.stderr}"
    return done.stdout


def _tracked_copy(dest: Path) -> Path:
    names = _run(["git", "ls-files", "-z"], cwd=ROOT).split("\0")
    for name in filter(None, names):
        if (ROOT / name).is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, dest / name)
    return dest


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs the git checkout (the wheel is built from the tracked files)")
    import importlib.metadata
    import importlib.util

    setuptools = tuple(int(x) for x in importlib.metadata.version("setuptools").split(".")[:2])
    if setuptools < (70, 1) and importlib.util.find_spec("wheel") is None:
        pytest.fail("building a wheel without isolation needs setuptools >= 70.1 or the 'wheel' package "
                    "(pip install wheel; listed in the 'test' extra)")
    src = _tracked_copy(tmp_path_factory.mktemp("src"))
    out = tmp_path_factory.mktemp("dist")
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(src)])
    (found,) = out.glob("*.whl")
    return found


def test_the_wheel_holds_every_package_data_file(wheel):
    import zipfile

    names = set(zipfile.ZipFile(wheel).namelist())
    # every tracked file of the package that is not Python is package data (seed programs,
    # configurations, the registry; any data a new module adds)
    data = {name for name in _run(["git", "ls-files", "derivations"], cwd=ROOT).split()
            if not name.endswith(".py")}
    templates = {"derivations/templates/" + str(q.relative_to(ROOT / "templates")) for q in (ROOT / "templates").rglob("*.j2")}
    assert data and templates and (data | templates) <= names
    packages = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    modules = {str(q.relative_to(ROOT)) for q in (ROOT / "derivations").rglob("*.py")}
    assert modules <= names and all(p.replace(".", "/") + "/" in "".join(sorted(names)) for p in packages)


def test_an_installed_wheel_builds_the_example(wheel, tmp_path):
    venv = tmp_path / "venv"
    _run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)])
    python = venv / "bin" / "python"
    _run([str(python), "-m", "pip", "install", "--no-deps", "--no-index", "-q", str(wheel)])
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    shutil.copytree(EXAMPLE, outside / "pi_euler")
    report = tmp_path / "report"
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    written = _run([str(python), "-c", _BUILD, str(outside / "pi_euler" / "system.toml"), str(report)],
                   cwd=outside, env=env)
    assert "report.html" in written
    html = (report / "report.html").read_text()
    title = tomllib.loads((EXAMPLE / "system.toml").read_text())["title"]
    assert "<math" in html and title in html
    if shutil.which("latexmk"):
        assert (report / "report.pdf").read_bytes().startswith(b"%PDF")
