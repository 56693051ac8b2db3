"""The layout: every module has its tests, declares ``__all__``, and imports down the stack.

Read from the source with :mod:`ast`, nothing is imported.  A new module either gets
``tests/test_<name>.py`` (which must import it) or an entry in :data:`COVERED_BY` naming the
test files that exercise it (each must reach it through its imports).  A new subpackage
gets a place in :data:`LAYERS` and in pyproject's package list.
"""
import ast
import tomllib
from functools import lru_cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "derivations"
TESTS = ROOT / "tests"

#: The stack, bottom first: a module imports only from its own layer or below.
#: ``cli`` is the top-level command line (derivations/cli.py), above everything.
LAYERS = ("core", "program", "difference", "simulation", "transforms", "loops", "responses", "checks", "study", "report", "seed", "cli")
#: Imports forbidden although they point down: the report renders what it is given and
#: never reaches into the 1980 report's own material.
FORBIDDEN = {("report", "seed")}

#: Modules whose tests are not (only) in tests/test_<name>.py: module -> the test files that
#: cover it.  Extend it when a module is tested elsewhere (the test says which entries are missing).
COVERED_BY = {
    "derivations.checks.registry": ("test_checks.py",),
    "derivations.checks.routes": ("test_multirate.py", "test_beyond.py"),
    "derivations.study.file": ("test_study.py",),
    "derivations.report.study": ("test_study.py",),
    "derivations.core.algebra": ("test_z_domain.py",),
    "derivations.core.errors": ("test_configuration.py", "test_program_text.py", "test_build.py"),
    "derivations.core.notation": ("test_seed_notation.py",),
    "derivations.core.printing": ("test_report.py",),
    "derivations.core.symbols": ("test_configuration.py", "test_cases.py"),
    "derivations.difference.execution": ("test_difference_equations.py", "test_translator_properties.py"),
    "derivations.difference.rules": ("test_difference_equations.py",),
    "derivations.difference.signals": ("test_difference_equations.py",),
    "derivations.loops.algebra": ("test_cases.py",),
    "derivations.loops.interconnection": ("test_translator.py", "test_configuration.py"),
    "derivations.loops.solve": ("test_z_domain.py",),
    "derivations.loops.translate": ("test_translator.py", "test_translator_properties.py"),
    "derivations.program.config": ("test_configuration.py",),
    "derivations.program.fortran": ("test_program_text.py",),
    "derivations.report.output": ("test_report.py",),
    "derivations.report.render": ("test_report.py",),
    "derivations.report.translation": ("test_translation_report.py",),
    "derivations.report.user": ("test_build.py",),
    "derivations.responses.integration": ("test_algorithmic_delay.py", "test_advanced_z.py"),
    "derivations.responses.integration_response": ("test_algorithmic_delay.py",),
    "derivations.seed.case1": ("test_cases.py", "test_checks.py"),
    "derivations.seed.case2": ("test_cases.py", "test_checks.py"),
    "derivations.seed.case3": ("test_cases.py", "test_checks.py"),
    "derivations.seed.case_result": ("test_cases.py",),
    "derivations.seed.check_places": ("test_targets.py", "test_report.py"),
    "derivations.seed.contents": ("test_report.py",),
    "derivations.seed.digital_loop": ("test_cases.py",),
    "derivations.seed.formulation": ("test_report.py",),
    "derivations.seed.hand_equations": ("test_cases.py", "test_translator.py"),
    "derivations.seed.integration_figures": ("test_algorithmic_delay.py",),
    "derivations.seed.integration_ledgers": ("test_algorithmic_delay.py", "test_advanced_z.py"),
    "derivations.seed.sources": ("test_configuration.py", "test_checks.py"),
    "derivations.seed.table2": ("test_algorithmic_delay.py",),
    "derivations.seed.translation": ("test_translation_report.py",),
    "derivations.core.numeric": ("test_z_domain.py", "test_translator_properties.py"),
    "derivations.program.jsbsim.xmlfile": ("test_jsbsim_xml.py",),
    "derivations.program.jsbsim.rules": ("test_jsbsim_rules.py",),
    **dict.fromkeys(("derivations.program.jsbsim.aircraft", "derivations.program.jsbsim.components",
                     "derivations.program.jsbsim.front", "derivations.program.jsbsim.operating",
                     "derivations.program.jsbsim.table", "derivations.program.jsbsim.values"),
                    ("test_jsbsim_front.py",)),
    "derivations.program.jsbsim.session": ("test_jsbsim_facts.py",),
    **dict.fromkeys(("derivations.program.jsbsim.airframe", "derivations.program.jsbsim.analog",
                     "derivations.program.jsbsim.jacobians"), ("test_jsbsim_airframe.py",)),
    "derivations.report.jsbsim": ("test_jsbsim_report.py",),
    "derivations.simulation.jsbsim_run": ("test_jsbsim_proof.py",),
    "derivations.responses.jsbsim_proof": ("test_jsbsim_proof.py",),
    "derivations.core.files": ("test_bad_inputs.py", "test_configuration.py"),
    "derivations.core.srepr": ("test_cache_entry.py",),
    "derivations.report.cache_codec": ("test_cache_entry.py",),
    "derivations.seed.outline": ("test_cli.py",),
}


def _name(path: Path) -> str:
    return ".".join(path.relative_to(ROOT).with_suffix("").parts)


MODULES = sorted(_name(p) for p in PACKAGE.rglob("*.py") if p.name != "__init__.py")


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1]  # derivations.<layer>.<module>, or derivations.<top-level module> (cli)


@lru_cache(maxsize=None)
def _tree(path: Path) -> ast.Module:
    return ast.parse(path.read_text(), str(path))


def _imports(path: Path) -> set[str]:
    """Every module ``path`` imports (anywhere, function bodies included), as dotted names;
    ``from package import name`` contributes both ``package`` and ``package.name``."""
    package = _name(path).rsplit(".", 1)[0] if path.is_relative_to(PACKAGE) else ""
    if path.name == "__init__.py":
        package = _name(path.parent)
    out = set()
    for node in ast.walk(_tree(path)):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module
            out.add(module)
            out |= {f"{module}.{a.name}" for a in node.names}
    return out


def _source(module: str) -> Path | None:
    if (TESTS / f"{module}.py").is_file():  # a helper of the tests (translation_cache)
        return TESTS / f"{module}.py"
    path = ROOT.joinpath(*module.split("."))
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _reaches(path: Path) -> set[str]:
    """The modules of the repository (derivations, build.py, the tests' helpers) that ``path``
    imports, directly or through others."""
    seen, todo = set(), [path]
    while todo:
        for module in _imports(todo.pop()):
            source = _source(module)
            if source is not None and module not in seen:
                seen.add(module)
                todo.append(source)
    return seen


def test_the_mapping_names_real_modules():
    assert sorted(set(COVERED_BY) - set(MODULES)) == []


@pytest.mark.parametrize("module", MODULES)
def test_every_module_has_its_tests(module):
    own = TESTS / f"test_{module.rsplit('.', 1)[1]}.py"
    files = COVERED_BY.get(module, ())
    if not files:
        assert own.is_file() and module in _imports(own), (
            f"{module}: add tests/{own.name} (importing it), or name the test files that cover it in "
            f"tests/test_layout.py COVERED_BY")
    for name in files:
        assert (TESTS / name).is_file(), f"COVERED_BY[{module!r}]: no tests/{name}"
        assert module in _reaches(TESTS / name), f"COVERED_BY[{module!r}]: tests/{name} does not reach {module}"


@pytest.mark.parametrize("module", MODULES)
def test_every_module_declares_all(module):
    tree = _tree(_source(module))
    names = [t.id for node in tree.body if isinstance(node, (ast.Assign, ast.AnnAssign))
             for t in (node.targets if isinstance(node, ast.Assign) else [node.target]) if isinstance(t, ast.Name)]
    assert "__all__" in names, f"{module} declares no __all__"


@pytest.mark.parametrize("module", MODULES)
def test_imports_point_down_the_stack(module):
    own = _layer(module)
    assert own in LAYERS, f"{module}: layer {own!r} is not in LAYERS (add it where it belongs in the stack)"
    for imported in sorted(_imports(_source(module))):
        if not imported.startswith("derivations.") or _source(imported) is None:
            continue
        other = _layer(imported)
        assert LAYERS.index(other) <= LAYERS.index(own), f"{module} imports {imported}: {other} is above {own}"
        assert (own, other) not in FORBIDDEN, f"{module} imports {imported}: {own} never imports {other}"


def test_the_layer_check_can_fail(tmp_path, monkeypatch):
    """A module of core importing seed is caught (the check above is not vacuous)."""
    fake = PACKAGE / "core" / "symbols.py"
    source = fake.read_text() + "\nfrom ..seed import parameters\n"
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: source if self == fake else _read(self, *a, **k))
    _tree.cache_clear()
    try:
        with pytest.raises(AssertionError, match="core.symbols imports derivations.seed: seed is above core"):
            test_imports_point_down_the_stack("derivations.core.symbols")
    finally:
        _tree.cache_clear()


_read = Path.read_text


def test_pyproject_lists_every_package():
    packages = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    on_disk = {_name(p.parent) for p in PACKAGE.rglob("*.py")}
    assert set(packages) == on_disk | {"derivations.templates"}


def test_the_contents_table_names_real_modules():
    """derivations/seed/contents.py maps report sections to modules: every one named exists."""
    import re

    doc = ast.get_docstring(_tree(PACKAGE / "seed" / "contents.py"))
    named = re.findall(r":mod:`(derivations[.\w]*)`", doc)
    assert named and [m for m in named if _source(m) is None] == []
