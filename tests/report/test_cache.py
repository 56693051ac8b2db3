"""The content cache (derivations/report/cache.py): keys, atomic entries, and a warm build
whose every output byte equals the cold build's."""
import shutil
from pathlib import Path

import pytest

from derivations import cli
from derivations.report import cache as cache_module
from derivations.report.cache import OFF, Cache, code_digest, module_closure
from derivations.report.render import latexmk_available

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "pi_euler"


def _counter():
    calls = []

    def compute():
        calls.append(1)
        return {"value": len(calls)}
    return compute, calls


def test_a_value_is_computed_once_and_reused(tmp_path):
    compute, calls = _counter()
    first = Cache(tmp_path / "c").memo("unit", compute)
    again = Cache(tmp_path / "c")
    assert again.memo("unit", compute) == first == {"value": 1} and len(calls) == 1
    assert again.reused == ["unit"] and again.computed == []


def test_a_value_not_kept_is_computed_again(tmp_path):
    compute, calls = _counter()
    cache = Cache(tmp_path / "c")
    assert cache.memo("unit", compute, keep=lambda v: v["value"] > 1) == {"value": 1}
    assert cache.memo("unit", compute, keep=lambda v: v["value"] > 1) == {"value": 2}   # not stored: again
    assert cache.memo("unit", compute) == {"value": 2} and len(calls) == 2             # kept: reused


def test_an_input_file_is_part_of_the_key(tmp_path):
    source = tmp_path / "engine.f"
    source.write_text("      X=Y\n")
    compute, calls = _counter()
    c = Cache(tmp_path / "c")
    c.memo("unit", compute, [source])
    c.memo("other", compute)  # another unit: its own entry
    source.write_text("C     a comment\n      X=Y\n")
    assert c.memo("unit", compute, [source]) == {"value": 3}
    # one entry per unit: the changed input replaced the old one
    assert sorted(p.name.split("--")[0] for p in (tmp_path / "c").glob("*.entry")) == ["other", "unit"]
    c.memo("other", compute)
    assert len(calls) == 3 and c.reused == ["other"]


def test_a_corrupt_entry_is_recomputed(tmp_path):
    compute, calls = _counter()
    c = Cache(tmp_path / "c")
    c.memo("unit", compute)
    (entry,) = (tmp_path / "c").glob("unit--*.entry")
    entry.write_bytes(entry.read_bytes()[:40])
    assert Cache(tmp_path / "c").memo("unit", compute) == {"value": 2}
    assert not list((tmp_path / "c").glob(".tmp-*")), "no temporary left behind"


def test_off_and_an_unwritable_cache_only_compute(tmp_path):
    compute, calls = _counter()
    assert OFF.memo("unit", compute) == {"value": 1} and OFF.memo("unit", compute) == {"value": 2}
    blocked = tmp_path / "file"
    blocked.write_text("not a directory")
    c = Cache(blocked / "c")
    assert c.memo("unit", compute) == {"value": 3} and c.memo("unit", compute) == {"value": 4}


def test_the_code_digest_covers_the_package_but_not_per_unit_inputs(tmp_path, monkeypatch):
    package = tmp_path / "derivations"
    (package / "seed" / "programs").mkdir(parents=True)
    (package / "core.py").write_text("x = 1\n")
    (package / "seed" / "data.toml").write_text("a = 1\n")
    (package / "seed" / "programs" / "engine.f").write_text("      X=Y\n")
    monkeypatch.setattr(cache_module, "PACKAGE", package)
    per_unit = [package / "seed" / "programs"]
    before = code_digest(per_unit)
    (package / "seed" / "programs" / "engine.f").write_text("C     changed\n      X=Y\n")
    assert code_digest(per_unit) == before
    (package / "seed" / "data.toml").write_text("a = 2\n")
    changed = code_digest(per_unit)
    assert changed != before
    (package / "core.py").write_text("x = 2\n")
    assert code_digest(per_unit) != changed


def test_a_unit_is_keyed_by_the_code_it_imports_not_by_the_rest(tmp_path, monkeypatch):
    package = tmp_path / "derivations"
    (package / "sub" / "data").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("")
    (package / "sub" / "a.py").write_text("def f():\n    from . import b\n    return b.x\n")  # a lazy import
    (package / "sub" / "b.py").write_text("x = 1\n")
    (package / "c.py").write_text("y = 1\n")
    (package / "sub" / "data" / "table.toml").write_text("a = 1\n")
    monkeypatch.setattr(cache_module, "PACKAGE", package)
    unit = lambda: code_digest(modules=["derivations.sub.a"])  # noqa: E731
    assert [p.name for p in module_closure(["derivations.sub.a"])] == ["__init__.py", "__init__.py", "a.py", "b.py"]
    before = unit()
    (package / "c.py").write_text("y = 2\n")              # not imported: the key stays
    assert unit() == before
    (package / "sub" / "b.py").write_text("x = 2\n")      # imported (inside a function): a new key
    after_b = unit()
    assert after_b != before
    (package / "sub" / "data" / "table.toml").write_text("a = 2\n")   # its package's data
    assert unit() != after_b
    assert code_digest(modules=()) == code_digest(modules=[]) != unit()  # only the versions


def test_the_static_closure_holds_every_module_a_unit_loads():
    """A unit keyed by its modules' import closure must not run code outside it: each unit's function
    is run in a fresh process and the package modules it loaded are compared with the closure."""
    import subprocess
    import sys

    units = {"derivations.seed.case1": "derive", "derivations.seed.case2": "derive",
             "derivations.seed.formulation": "control_ledger"}
    for module, function in units.items():
        run = subprocess.run([sys.executable, "-c", f"import sys, {module} as m; m.{function}(); "
                              "print('\\n'.join(k for k in sys.modules if k.startswith('derivations')))"],
                             cwd=ROOT, capture_output=True, text=True, check=True)
        closure = {".".join(p.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__")
                   for p in module_closure([module])}
        loaded = set(run.stdout.split())
        assert loaded and loaded <= closure, (module, sorted(loaded - closure))


def test_the_imports_index_spares_a_second_process_the_parsing(tmp_path, monkeypatch):
    """A key computed in a new process (``_IMPORTS`` emptied) reads the imports of unchanged sources from
    the cache directory's index and parses none; the key is the same; a corrupt index is parsed again."""
    import ast

    unit = ("derivations.seed.formulation",)
    monkeypatch.setattr(cache_module, "_IMPORTS", {})
    key = Cache(tmp_path / "c").key("formulation", code=unit)
    index = list((tmp_path / "c").glob(f"{cache_module._INDEX}--*{cache_module.SUFFIX}"))
    assert len(index) == 1 and len(cache_module._IMPORTS) == len(module_closure(unit))
    monkeypatch.setattr(cache_module, "_IMPORTS", {})
    real = ast.parse
    parsed = []
    monkeypatch.setattr(ast, "parse", lambda *a, **k: parsed.append(a[1]) or real(*a, **k))
    assert Cache(tmp_path / "c").key("formulation", code=unit) == key and parsed == []
    index[0].write_bytes(index[0].read_bytes()[:-9] + b"corrupted")
    monkeypatch.setattr(cache_module, "_IMPORTS", {})
    assert Cache(tmp_path / "c").key("formulation", code=unit) == key and len(parsed) == len(module_closure(unit))


def test_a_second_cache_in_the_same_process_gets_the_index(tmp_path, monkeypatch):
    """A process that parsed its sources for one cache still writes the index into a new one, so
    the next process using that one parses nothing (a test run, a library user with two caches)."""
    unit = ("derivations.seed.formulation",)
    monkeypatch.setattr(cache_module, "_IMPORTS", {})
    Cache(tmp_path / "first").key("formulation", code=unit)
    Cache(tmp_path / "second").key("formulation", code=unit)
    assert len(list((tmp_path / "second").glob(f"{cache_module._INDEX}--*{cache_module.SUFFIX}"))) == 1


def test_templates_are_in_no_units_key(monkeypatch, tmp_path):
    from derivations.report import render

    copy = tmp_path / "templates"
    shutil.copytree(render.TEMPLATES, copy)
    monkeypatch.setattr(render, "TEMPLATES", copy)
    before = [code_digest(), code_digest(modules=["derivations.report.user"])]
    (copy / "report.tex.j2").write_text((copy / "report.tex.j2").read_text() + "% edited\n")
    assert [code_digest(), code_digest(modules=["derivations.report.user"])] == before


def _files(directory: Path) -> dict:
    return {str(p.relative_to(directory)): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


def test_a_warm_build_writes_the_cold_build_bytes(tmp_path, monkeypatch):
    from derivations.report import user

    config = tmp_path / "case" / "system.toml"
    shutil.copytree(EXAMPLE, config.parent)
    formats = "all" if latexmk_available() else "html"
    common = ["--config", str(config), "--quiet", "--cache-dir", str(tmp_path / "cache")]
    assert cli.main([*common, "--format", formats, "--out", str(tmp_path / "cold"), "--no-cache"]) == 0
    assert not (tmp_path / "cache").exists(), "--no-cache stores nothing"
    assert cli.main([*common, "--format", formats, "--out", str(tmp_path / "first")]) == 0
    calls = []
    real = user.user_sections
    monkeypatch.setattr(user, "user_sections", lambda *a, **k: calls.append(1) or real(*a, **k))
    assert cli.main([*common, "--format", formats, "--out", str(tmp_path / "warm")]) == 0
    assert calls == [], "the warm build recomputed the configuration's sections"
    cold = _files(tmp_path / "cold")
    assert _files(tmp_path / "first") == cold and _files(tmp_path / "warm") == cold
    if formats == "all":
        assert "report.pdf" in cold
    # a changed program is a different key: recomputed (the sections are the same for every
    # format, so HTML alone shows it without a fourth latexmk), and the output follows it
    program = config.parent / "pi.f"
    program.write_text(program.read_text().replace("U=GP*ERR+GI*XI", "U=GI*XI+GP*ERR"))
    assert cli.main([*common, "--format", "html", "--out", str(tmp_path / "changed")]) == 0
    assert calls == [1]


@pytest.mark.slow
def test_the_seed_report_warm_equals_cold(tmp_path):
    common = ["--quiet", "--format", "html", "--cache-dir", str(tmp_path / "cache")]
    assert cli.main([*common, "--out", str(tmp_path / "cold"), "--no-cache"]) == 0
    assert cli.main([*common, "--out", str(tmp_path / "first")]) == 0
    assert cli.main([*common, "--out", str(tmp_path / "warm")]) == 0
    cold = _files(tmp_path / "cold")
    assert _files(tmp_path / "first") == cold and _files(tmp_path / "warm") == cold


_READS = r'''
import os, sys
import derivations.seed.contents as contents
from derivations.seed.sources import builtin_configuration
roots = [str(p.resolve()) + os.sep for p in contents.SEED_SOURCES]
opened = []
def hook(event, args):
    if event == "open" and isinstance(args[0], (str, bytes, os.PathLike)):
        path = os.path.abspath(os.fsdecode(args[0]))
        if any(path.startswith(r) for r in roots):
            opened.append(path)
sys.addaudithook(hook)
contents._algorithmic_delay(); contents._formulation_section()
print(len(opened))
builtin_configuration("case2")  # the control: a unit that declares the sources reads them
print(len(opened))
'''


@pytest.mark.slow
def test_only_the_units_that_declare_the_seed_sources_read_them():
    """The seed's programs and configurations are outside the code key: a unit that reads
    them must name them as inputs (seed_sections does for the translation, the parameters and
    the cases); the algorithmic delay and the formulation do not, and must not read them."""
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-c", _READS], cwd=ROOT, capture_output=True, text=True, check=True)
    undeclared, with_control = (int(n) for n in run.stdout.split())
    assert undeclared == 0, "a unit without inputs reads the seed's programs or configurations"
    assert with_control > 0, "the audit hook saw no read at all"
