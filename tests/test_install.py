"""tools/install.sh: every LaTeX package the templates load comes from a Debian package it installs.

Each ``\\usepackage``/``\\RequirePackage`` (and ``\\documentclass``, and fontenc's encodings)
in ``templates/`` is resolved with ``kpsewhich`` to a file, the file to its Debian package
with ``dpkg -S``, and that package must be one the install script names or one of their
``Depends``/``Pre-Depends`` (recursively, through ``Provides``).  A missing package fails
here on any machine that has it installed by other means, not only on a fresh one.
"""
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from derivations.report.render import TEX_PACKAGES

ROOT = Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "templates"
INSTALL = ROOT / "tools" / "install.sh"

_LOADS = re.compile(r"\\(usepackage|RequirePackage|documentclass)\s*(?:\[([^\]]*)\])?\s*\{([^}]*)\}")


def template_files() -> list[str]:
    """The TeX files the templates load: name.sty, name.cls, and <enc>enc.def for fontenc."""
    files = set()
    for template in sorted(TEMPLATES.rglob("*.tex.j2")):
        text = "\n".join(line.split("%")[0] for line in template.read_text(encoding="utf-8").splitlines())
        for command, options, names in _LOADS.findall(text):
            for name in (n.strip() for n in names.split(",") if n.strip()):
                files.add(f"{name}.cls" if command == "documentclass" else f"{name}.sty")
                if name == "fontenc" and options:
                    files |= {f"{enc.strip().lower()}enc.def" for enc in options.split(",") if enc.strip()}
    return sorted(files)


def install_packages() -> list[str]:
    """The Debian packages ``tools/install.sh`` installs, from its own dry run."""
    run = subprocess.run(["bash", str(INSTALL), "--dry-run"], capture_output=True, text=True, check=True)
    (line,) = [l for l in run.stdout.splitlines() if l.startswith("apt-get install")]
    return [word for word in line.split()[2:] if not word.startswith("-")]


def _installed_relations() -> tuple[dict, dict]:
    """Installed package -> the packages it depends on (every alternative); virtual -> providers."""
    fmt = "${Package}\\t${db:Status-Abbrev}\\t${Depends}, ${Pre-Depends}\\t${Provides}\\n"
    out = subprocess.run(["dpkg-query", "-W", "-f", fmt], capture_output=True, text=True, check=True).stdout
    depends, provides = {}, {}
    for line in out.splitlines():
        name, status, deps, prov = (line.split("\t") + ["", "", ""])[:4]
        if not status.startswith("ii"):
            continue
        depends[name] = {re.split(r"[\s(:]", alt.strip())[0] for dep in deps.split(",")
                         for alt in dep.split("|") if alt.strip()}
        for virtual in prov.split(","):
            if virtual.strip():
                provides.setdefault(re.split(r"[\s(:]", virtual.strip())[0], set()).add(name)
    return depends, provides


def closure(roots) -> set[str]:
    depends, provides = _installed_relations()
    seen, todo = set(), list(roots)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo += depends.get(name, set()) | provides.get(name, set())
    return seen


def test_the_templates_load_the_expected_packages():
    # the parser sees the preamble (a test of the parse, which must not come back empty)
    files = template_files()
    assert {"article.cls", "lmodern.sty", "hyperref.sty", "t1enc.def"} <= set(files)


def test_the_install_script_installs_lmodern_and_the_tex_hint_matches():
    packages = install_packages()
    assert "lmodern" in packages and "latexmk" in packages
    assert set(TEX_PACKAGES.split()) <= set(packages)


def test_the_install_script_installs_the_browser_the_browser_test_drives():
    # tests/test_browser.py: Debian's Chromium and the WebDriver that matches it
    assert {"chromium", "chromium-driver"} <= set(install_packages())


@pytest.mark.skipif(shutil.which("kpsewhich") is None, reason="kpsewhich not installed (no TeX here)")
@pytest.mark.skipif(shutil.which("dpkg") is None or shutil.which("dpkg-query") is None,
                    reason="not a Debian system (no dpkg)")
@pytest.mark.parametrize("roots", ["install.sh", "render.TEX_PACKAGES"])
def test_every_loaded_tex_file_comes_from_an_installed_package(roots):
    names = install_packages() if roots == "install.sh" else TEX_PACKAGES.split()
    if not set(names) & set(_installed_relations()[0]):
        pytest.skip("none of the install script's packages is installed here (run tools/install.sh)")
    reached = closure(names)
    missing = []
    for name in template_files():
        path = subprocess.run(["kpsewhich", name], capture_output=True, text=True).stdout.strip()
        if not path:
            missing.append(f"{name}: not found by kpsewhich")
            continue
        owner = subprocess.run(["dpkg", "-S", str(Path(path).resolve())], capture_output=True, text=True)
        if owner.returncode != 0:
            owner = subprocess.run(["dpkg", "-S", path], capture_output=True, text=True)
        if owner.returncode != 0:
            missing.append(f"{name}: {path} belongs to no Debian package")
            continue
        packages = {p.strip() for p in owner.stdout.split(":")[0].split(",")}
        if not packages & reached:
            missing.append(f"{name}: from {', '.join(sorted(packages))}, which {roots} does not install")
    assert not missing, "; ".join(missing)
