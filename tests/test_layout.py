"""The layout: every module has its tests, declares ``__all__``, and imports down the stack.

Read from the source with :mod:`ast`, nothing is imported.  The tests mirror the package: the
tests of ``derivations/<sub>/<name>.py`` are ``tests/<sub>/test_<name>.py`` (``tests/test_<name>.py``
for a top-level module such as ``cli.py``).  A new module either gets that file (which must import
it) or an entry in :data:`COVERED_BY` naming the test files that exercise it (each must reach it
through its imports).  A test module named for a module it imports sits at that module's mirror,
and every directory of test modules mirrors a package.  A new subpackage gets a place in
:data:`LAYERS` and in pyproject's package list.
"""
import ast
import re
import tomllib
from functools import lru_cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "derivations"
TESTS = ROOT / "tests"

#: The stack, bottom first: a module imports only from its own layer or below.
#: ``cli`` is the top-level command line (derivations/cli.py), above everything; ``api`` the Python
#: interface (derivations/api.py), which the user's report and the command line call.
LAYERS = ("core", "program", "difference", "simulation", "transforms", "loops", "responses", "checks", "study", "api", "report", "seed", "cli")
#: Imports forbidden although they point down: the report renders what it is given and
#: never reaches into the 1980 report's own material.
FORBIDDEN = {("report", "seed")}

#: Modules whose tests are not (only) at their mirror, tests/<sub>/test_<name>.py: module -> the
#: test files that cover it, relative to tests/.  Extend it when a module is tested elsewhere (the
#: test says which entries are missing).
COVERED_BY = {
    "derivations.checks.registry": ("checks/test_checks.py",),
    "derivations.checks.routes": ("report/test_multirate.py", "seed/test_beyond.py"),
    "derivations.study.file": ("report/test_study.py",),
    "derivations.report.study": ("report/test_study.py",),
    "derivations.core.algebra": ("transforms/test_z_domain.py",),
    "derivations.core.errors": ("program/test_configuration.py", "program/test_program_text.py", "test_build.py"),
    "derivations.core.notation": ("core/test_seed_notation.py",),
    "derivations.core.printing": ("report/test_report.py",),
    "derivations.core.symbols": ("program/test_configuration.py", "seed/test_cases.py"),
    "derivations.seed.symbols": ("seed/test_cases.py", "program/test_configuration.py"),
    "derivations.difference.execution": ("difference/test_difference_equations.py",
                                          "loops/test_translator_properties.py"),
    "derivations.difference.rules": ("difference/test_difference_equations.py",),
    "derivations.difference.signals": ("difference/test_difference_equations.py",),
    "derivations.loops.algebra": ("seed/test_cases.py",),
    "derivations.loops.interconnection": ("loops/test_translator.py", "program/test_configuration.py"),
    "derivations.loops.solve": ("transforms/test_z_domain.py",),
    "derivations.loops.translate": ("loops/test_translator.py", "loops/test_translator_properties.py"),
    "derivations.program.config": ("program/test_configuration.py",),
    # program/config.py's parts, tested through it: the error corpus names each one's keys
    "derivations.program.config_reader": ("program/test_configuration.py", "test_bad_inputs.py"),
    "derivations.program.config_parameters": ("program/test_configuration.py", "test_bad_inputs.py"),
    "derivations.program.config_computers": ("program/test_configuration.py", "test_bad_inputs.py"),
    "derivations.program.config_plant": ("program/test_configuration.py", "test_bad_inputs.py"),
    "derivations.program.config_transfer": ("program/test_configuration.py", "test_bad_inputs.py"),
    "derivations.program.config_validate": ("program/test_configuration.py", "test_bad_inputs.py"),
    "derivations.program.latex_names": ("program/test_configuration.py", "program/test_config_friction.py"),
    "derivations.program.fortran": ("program/test_program_text.py",),
    "derivations.report.output": ("report/test_report.py",),
    "derivations.report.render": ("report/test_report.py",),
    "derivations.report.translation": ("report/test_translation_report.py",),
    "derivations.report.user": ("test_build.py",),
    "derivations.responses.integration": ("seed/test_algorithmic_delay.py", "transforms/test_advanced_z.py"),
    "derivations.responses.integration_response": ("seed/test_algorithmic_delay.py",),
    "derivations.seed.case1": ("seed/test_cases.py", "checks/test_checks.py"),
    "derivations.seed.case2": ("seed/test_cases.py", "checks/test_checks.py"),
    "derivations.seed.case3": ("seed/test_cases.py", "checks/test_checks.py"),
    "derivations.seed.case_result": ("seed/test_cases.py",),
    "derivations.seed.check_places": ("report/test_targets.py", "report/test_report.py"),
    "derivations.seed.contents": ("report/test_report.py",),
    "derivations.seed.digital_loop": ("seed/test_cases.py",),
    "derivations.seed.formulation": ("report/test_report.py",),
    "derivations.seed.hand_equations": ("seed/test_cases.py", "loops/test_translator.py"),
    "derivations.seed.integration_figures": ("seed/test_algorithmic_delay.py",),
    "derivations.seed.integration_ledgers": ("seed/test_algorithmic_delay.py", "transforms/test_advanced_z.py"),
    "derivations.seed.sources": ("program/test_configuration.py", "checks/test_checks.py"),
    "derivations.seed.table2": ("seed/test_algorithmic_delay.py",),
    "derivations.seed.integration_tables": ("seed/test_algorithmic_delay.py",),
    "derivations.seed.translation": ("report/test_translation_report.py",),
    "derivations.core.numeric": ("transforms/test_z_domain.py", "loops/test_translator_properties.py"),
    "derivations.program.jsbsim.xmlfile": ("program/jsbsim/test_jsbsim_xml.py",),
    "derivations.program.jsbsim.rules": ("program/jsbsim/test_jsbsim_rules.py",),
    **dict.fromkeys(("derivations.program.jsbsim.aircraft", "derivations.program.jsbsim.components",
                     "derivations.program.jsbsim.front", "derivations.program.jsbsim.operating",
                     "derivations.program.jsbsim.table", "derivations.program.jsbsim.values"),
                    ("program/jsbsim/test_jsbsim_front.py",)),
    "derivations.program.jsbsim.session": ("program/jsbsim/test_jsbsim_facts.py",),
    **dict.fromkeys(("derivations.program.jsbsim.airframe", "derivations.program.jsbsim.analog",
                     "derivations.program.jsbsim.jacobians"), ("program/jsbsim/test_jsbsim_airframe.py",)),
    "derivations.report.jsbsim": ("report/test_jsbsim_report.py",),
    "derivations.simulation.jsbsim_run": ("responses/test_jsbsim_proof.py",),
    "derivations.responses.jsbsim_proof": ("responses/test_jsbsim_proof.py",),
    "derivations.core.files": ("test_bad_inputs.py", "program/test_configuration.py"),
    "derivations.core.srepr": ("report/test_cache_entry.py",),
    "derivations.report.cache_codec": ("report/test_cache_entry.py",),
    "derivations.seed.outline": ("test_cli.py",),
    "derivations.responses.base": ("responses/test_response_interface.py",),
    "derivations.responses.route": ("responses/test_response_interface.py",),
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


def _package_of(path: Path) -> str:
    if path.name == "__init__.py":
        return _name(path.parent)
    return _name(path).rsplit(".", 1)[0] if path.is_relative_to(PACKAGE) else ""


def _resolved(package: str, module: str | None, level: int) -> str:
    if not level:
        return module
    base = package.split(".")[:len(package.split(".")) - level + 1]
    return ".".join(base + ([module] if module else []))


def _lazy_hooks(tree: ast.Module) -> list[ast.AST]:
    """A module's PEP 562 ``__getattr__``: it runs when a name is asked of the module, not on import."""
    return [node for node in tree.body if isinstance(node, ast.FunctionDef) and node.name == "__getattr__"]


def _imports(path: Path, lazy: bool | None = None) -> set[str]:
    """Every module ``path`` imports (anywhere, function bodies included), as dotted names;
    ``from package import name`` contributes both ``package`` and ``package.name``, and
    ``importlib.import_module("name")`` (or ``(".name", __name__)``) with a literal name counts.
    ``lazy``: ``None`` every import; ``False`` those outside the module's ``__getattr__``; ``True``
    only those inside it."""
    package = _package_of(path)
    tree = _tree(path)
    hooks = _lazy_hooks(tree)
    inside = {id(n) for hook in hooks for n in ast.walk(hook)}
    out = set()
    for node in ast.walk(tree):
        if lazy is not None and (id(node) in inside) != lazy:
            continue
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            module = _resolved(package, node.module, node.level)
            out.add(module)
            out |= {f"{module}.{a.name}" for a in node.names}
        elif (isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant)
              and isinstance(node.args[0].value, str) and (
                  (isinstance(node.func, ast.Attribute) and node.func.attr == "import_module")
                  or (isinstance(node.func, ast.Name) and node.func.id == "import_module"))):
            name = node.args[0].value
            level = len(name) - len(name.lstrip("."))
            # a relative name is relative to the package given (the module's own, __name__ / __package__)
            out.add(_resolved(package, name.lstrip(".") or None, level) if level else name)
    return out


def _source(module: str) -> Path | None:
    path = ROOT.joinpath(*module.split("."))
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _reaches(path: Path) -> set[str]:
    """The modules of the repository (derivations, build.py, the tests' helpers, tests.*) that ``path``
    imports, directly or through others."""
    seen, todo = set(), [path]
    while todo:
        for module in _imports(todo.pop()):
            source = _source(module)
            if source is not None and module not in seen:
                seen.add(module)
                todo.append(source)
    return seen


#: The verifying routes: each must stay independent of the others, reaching none of their modules
#: by any import (in function bodies, through ``importlib``, through a package's ``__init__.py``),
#: so that their agreement is evidence.  Each owns its own plant and statement compiler on purpose
#: (issue 23); what they share is below them all: the parser and the configuration model
#: (``program/``, the timing rules in ``program/timing.py``), ``core/``.  Route -> its modules
#: (a package stands for every module in it).
INDEPENDENT_ROUTES = {
    "the event-driven simulator": ("derivations.simulation.events",),
    "the transition matrix": ("derivations.responses.transition",),
    "the translator (difference equations, z-domain, residues)": ("derivations.loops",),
    "the JSBSim run": ("derivations.simulation.jsbsim_run",),
}


def _owns(prefixes, module: str) -> bool:
    return any(module == q or module.startswith(q + ".") for q in prefixes)


def _route_reach(modules) -> set[str]:
    """The package's modules that importing ``modules`` runs: their imports, transitively, and every
    package on the way (its ``__init__.py``); a package's ``__getattr__`` (PEP 562) counts only
    where a name that is not a module is imported from it."""
    seen, todo = set(), list(modules)
    while todo:
        module = todo.pop()
        if module in seen or _source(module) is None:
            continue
        seen.add(module)
        parts = module.split(".")
        todo += [".".join(parts[:k]) for k in range(1, len(parts))]
        for imported in _imports(_source(module), lazy=False):
            if _source(imported) is not None:
                todo.append(imported)
            elif "." in imported and _source(imported.rsplit(".", 1)[0]) is not None:
                # ``from package import name``: the package's lazy hook runs for that name
                todo += sorted(_imports(_source(imported.rsplit(".", 1)[0]), lazy=True))
    return seen


def _route_modules(prefixes) -> list[str]:
    every = [_name(p) for p in PACKAGE.rglob("*.py") if p.name != "__init__.py"]
    every += [_name(p.parent) for p in PACKAGE.rglob("__init__.py")]
    return sorted(m for m in every if _owns(prefixes, m))


@pytest.mark.parametrize("route", INDEPENDENT_ROUTES)
def test_the_verifying_routes_are_independent(route):
    own = _route_modules(INDEPENDENT_ROUTES[route])
    assert own, f"{route}: no module matches {INDEPENDENT_ROUTES[route]}"
    reached = _route_reach(own)
    for other, prefixes in INDEPENDENT_ROUTES.items():
        if other == route:
            continue
        crossing = sorted(m for m in reached if _owns(prefixes, m))
        assert not crossing, f"{route} reaches {other}: {', '.join(crossing)}"


@pytest.mark.parametrize("planted, where, message", [
    ("\ndef _later():\n    import importlib\n    return importlib.import_module('derivations.responses.transition')\n",
     "simulation/events.py", "the event-driven simulator reaches the transition matrix: derivations.responses.transition"),
    ("\nfrom ..loops import translate\n", "simulation/__init__.py",
     "the event-driven simulator reaches the translator"),
    ("\nfrom .. import analyse\n", "program/timing.py", "the event-driven simulator reaches the transition matrix"),
])
def test_the_independence_check_can_fail(monkeypatch, planted, where, message):
    """An import planted in a function body (by importlib), in a package's __init__.py, or of the
    lazy package interface from a shared module, is caught."""
    fake = PACKAGE / where
    source = fake.read_text() + planted
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: source if self == fake else _read(self, *a, **k))
    _tree.cache_clear()
    try:
        with pytest.raises(AssertionError, match=message):
            test_the_verifying_routes_are_independent("the event-driven simulator")
    finally:
        _tree.cache_clear()


def test_a_lazy_interface_is_not_run_by_importing_its_package():
    """derivations/__init__.py's ``__getattr__`` reaches the whole toolkit; importing a submodule
    does not run it, so it is in no route's reach (the check above would otherwise be vacuous)."""
    assert "derivations.api" in _imports(PACKAGE / "__init__.py", lazy=True)
    assert "derivations.api" not in _route_reach(["derivations.simulation.events"])


def test_the_mapping_names_real_modules():
    assert sorted(set(COVERED_BY) - set(MODULES)) == []


def _mirror(module: str) -> Path:
    """Where the tests of ``module`` sit, relative to tests/: ``derivations.transforms.zoh`` ->
    ``transforms/test_zoh.py``, ``derivations.cli`` -> ``test_cli.py``."""
    *package, name = module.split(".")[1:]
    return Path(*package, f"test_{name}.py")


@pytest.mark.parametrize("module", MODULES)
def test_every_module_has_its_tests(module):
    own = TESTS / _mirror(module)
    files = COVERED_BY.get(module, ())
    if not files:
        assert own.is_file() and module in _imports(own), (
            f"{module}: add tests/{_mirror(module)} (importing it), or name the test files that cover it in "
            f"tests/test_layout.py COVERED_BY")
    for name in files:
        assert (TESTS / name).is_file(), f"COVERED_BY[{module!r}]: no tests/{name}"
        assert module in _reaches(TESTS / name), f"COVERED_BY[{module!r}]: tests/{name} does not reach {module}"


def _misplaced(tests: Path) -> list[str]:
    """What breaks the mirror under ``tests``: a test module in a directory that mirrors no package
    of derivations/, or named for modules it imports (``test_<name>.py`` importing a module
    ``<name>``) and at none of their mirrors.  Test modules named for no module (``test_cases.py``,
    the whole product's ``test_build.py``) sit in any mirrored directory."""
    found = []
    for path in sorted(tests.rglob("test_*.py")):
        where = path.relative_to(tests)
        if not PACKAGE.joinpath(*where.parent.parts, "__init__.py").is_file():
            found.append(f"tests/{where}: tests/{where.parent} mirrors no package of derivations/")
            continue
        name = path.stem.removeprefix("test_")
        named = [m for m in sorted(_imports(path)) if m in MODULES and m.rsplit(".", 1)[1] == name]
        if named and where not in {_mirror(m) for m in named}:
            found.append(f"tests/{where} tests {named[0]}: move it to tests/{_mirror(named[0])}")
    return found


def test_the_tests_mirror_the_package():
    assert _misplaced(TESTS) == []


def test_the_mirror_check_can_fail(tmp_path):
    """A module's test in another subpackage's directory and a directory that mirrors no package are
    caught; tests at their mirrors (a top-level module's at the top) and one named for no module are not."""
    for sub in ("program", "transforms", "maths"):
        (tmp_path / sub).mkdir()
    (tmp_path / "program" / "test_zoh.py").write_text("from derivations.transforms.zoh import zoh_scipy\n")
    (tmp_path / "transforms" / "test_residues.py").write_text("from derivations.transforms import residues\n")
    (tmp_path / "transforms" / "test_cases.py").write_text("from derivations.seed import case1\n")
    (tmp_path / "maths" / "test_anything.py").write_text("")
    (tmp_path / "test_cli.py").write_text("from derivations import cli\n")
    assert _misplaced(tmp_path) == [
        "tests/maths/test_anything.py: tests/maths mirrors no package of derivations/",
        "tests/program/test_zoh.py tests derivations.transforms.zoh: move it to tests/transforms/test_zoh.py"]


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


# --------------------------------------------------------------------------- printed values live in seed/

#: A decimal number as the seed prints it or code writes it: ``0.26498e-4``, ``3.6720``, ``2.4442E-04``.
_DECIMAL = re.compile(r"(?<![\w.])(\d+\.\d*|\.\d+|\d+)(?:[eE]([+-]?\d+))?(?!\w|\.\d)")
#: Fewer significant digits than this are common numbers (0.5, 1.5, 45.0, 3.7), not a fingerprint
#: of the seed's tables; 4 or more (0.26498e-4, 3.6720, 0.81831) are.
SIGNIFICANT = 4


def _fingerprints(text: str) -> set[float]:
    """The decimals (a point or an exponent) in ``text`` with >= :data:`SIGNIFICANT` significant
    digits, as floats: ``0.26498e-4`` and ``2.6498e-05`` are the same value."""
    out = set()
    for m in _DECIMAL.finditer(text):
        if ("." in m.group(1) or m.group(2)) and len(m.group(1).replace(".", "").lstrip("0")) >= SIGNIFICANT:
            out.add(float(m.group(0)))
    return out


def _printed_values(published: Path) -> dict[float, str]:
    """Every fingerprint in the ``printed`` fields of the seed's published tables -> its id."""
    out = {}
    for path in sorted(published.glob("*.toml")):
        for entry in tomllib.loads(path.read_text()).get("value", []):
            for value in sorted(_fingerprints(str(entry.get("printed", "")))):
                out.setdefault(value, entry["id"])
    return out


def _stray_printed_values(paths, printed: dict[float, str]) -> list[str]:
    """``file:line: literal (id)`` for each printed value found in ``paths``: in a Python file, a
    float literal or a string (docstrings included: an example quoting the seed's number is the
    seed's material); in any other file (a template), anywhere in its text."""
    found = []
    for path in paths:
        text = path.read_text()
        if path.suffix != ".py":
            hits = [(1 + text[:m.start()].count("\n"), m.group(0)) for m in _DECIMAL.finditer(text)
                    if _fingerprints(m.group(0))]
        else:
            hits = []
            for node in ast.walk(ast.parse(text, str(path))):
                if isinstance(node, ast.Constant) and isinstance(node.value, float):
                    hits.append((node.lineno, repr(node.value)))
                elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                    hits += [(node.lineno, m.group(0)) for m in _DECIMAL.finditer(node.value)]
        for line, literal in hits:
            for value in _fingerprints(literal):
                if value in printed:
                    found.append(f"{path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}:{line}: "
                                 f"{literal} ({printed[value]})")
    return found


def _outside_seed() -> list[Path]:
    code = [p for p in sorted(PACKAGE.rglob("*.py")) if not p.is_relative_to(PACKAGE / "seed")]
    return code + [p for p in sorted((ROOT / "templates").rglob("*")) if p.is_file()]


def test_printed_values_live_in_seed():
    """Only ``derivations/seed/`` holds the 1980 report's printed values (README, "Where things are").

    The rule: a number printed in the seed's published tables (``seed/data/published/*.toml``)
    with at least :data:`SIGNIFICANT` significant digits is the seed's fingerprint; it must not
    appear in the toolkit's code or templates (same value, in any spelling). A toolkit that needs
    such a number takes it from the seed's data, as a user's configuration would give its own.
    """
    printed = _printed_values(PACKAGE / "seed" / "data" / "published")
    assert len(printed) >= 20, f"only {len(printed)} printed values with {SIGNIFICANT}+ digits: the tables moved?"
    stray = _stray_printed_values(_outside_seed(), printed)
    assert not stray, "printed values outside seed/:\n" + "\n".join(stray)


def test_the_printed_value_scan_can_fail(tmp_path):
    """A planted float literal, a docstring's number and a template's are found; a 3-digit one is not."""
    printed = _printed_values(PACKAGE / "seed" / "data" / "published")
    module = tmp_path / "planted.py"
    module.write_text('"""The zero at -3.6720."""\nGAIN = 2.6498e-05\nCOMMON = 0.127\n')
    template = tmp_path / "planted.html"
    template.write_text("<p>K = 0.127, zero (z + 0.26363)</p>\n")
    stray = _stray_printed_values([module, template], printed)
    assert [q.split(": ", 1)[1] for q in stray] == [
        "3.6720 (case1.gm0.zero2)", "2.6498e-05 (case1.gm0.gain)", "0.26363 (case1.gm0.zero1)"], stray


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
