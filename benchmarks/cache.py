"""The content cache (issue 9, item 6) measured in one run, on a temporary copy of the repository.

    python benchmarks/cache.py [--profile N]

1. cold: ``build.py`` with an empty cache directory;
2. warm: the same build again, nothing changed (goal: at most 0.1 times the cold build), and
   every output byte compared with the cold build's;
3. one template changed (a comment in ``templates/sections/beyond.tex.j2``): no derivation unit is
   computed again, only the render and latexmk (goal: at most 3 times a bare latexmk);
4. one program changed: a comment added to the copy's ``derivations/seed/programs/engine.f``
   (Cases 2 and 3); the units written anew are listed (they must be the ones that read the
   seed's programs and configurations: the translation, the parameters and the cases, whose
   parameter values come from the configurations; not the algorithmic delay or the
   formulation) and the outputs compared with a cold build of the changed copy;
5. a bare ``latexmk`` of the generated report.tex and its figures (goal: cold at most 5 times it);
6. the entries themselves (issue 20): every entry of the cold build read back from its data format
   (digest, JSON tree, npy and byte parts, sympy by the restricted reader) and written again,
   against ``pickle`` of the same values (what the cache stored before), in this process.

``--profile N`` also runs the cold build under cProfile in this process and prints the N
most expensive functions (cumulative time).  Every build is a fresh process (``python
build.py ... --quiet``), so imports are timed as a user would see them.  Times are CPU seconds
of the child processes (user + system, latexmk's included), which the machine's other load
changes far less than wall time; the ratios are of CPU seconds.
"""
from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from timing import children_cpu  # noqa: E402


def _copy_repository(where: Path) -> Path:
    """The tracked files (as they are in the work tree) in ``where``."""
    names = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    for name in filter(None, names.decode().split("\0")):
        source = ROOT / name
        if source.is_file():
            (where / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, where / name)
    return where


def _build(repo: Path, out: Path, cache: Path, *extra: str) -> float:
    """CPU seconds of one build (the build process and its children, latexmk's too)."""
    start = children_cpu()
    subprocess.run([sys.executable, "build.py", "--out", str(out), "--quiet", "--cache-dir", str(cache), *extra],
                   cwd=repo, check=True)
    return children_cpu() - start


def _files(directory: Path) -> dict[str, bytes]:
    return {str(p.relative_to(directory)): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


def _entries(cache: Path) -> set[str]:
    return {p.name for p in cache.glob("*.entry")}


def _units(names) -> list[str]:
    return sorted(name.split("--")[0] for name in names)


def _same(a: Path, b: Path) -> str:
    fa, fb = _files(a), _files(b)
    if fa == fb:
        return f"identical ({len(fa)} files)"
    differ = sorted(n for n in fa.keys() | fb.keys() if fa.get(n) != fb.get(n))
    return "DIFFER: " + ", ".join(differ)


def _bare_latexmk(out: Path, where: Path) -> float:
    shutil.copy(out / "report.tex", where / "report.tex")
    shutil.copytree(out / "figures", where / "figures")
    start = children_cpu()
    subprocess.run(["latexmk", "-pdf", "-no-shell-escape", "-interaction=nonstopmode", "-halt-on-error",
                    "report.tex"], cwd=where, check=True, capture_output=True)
    return children_cpu() - start


def _entry_speed(repo: Path, cache: Path) -> str:
    """Reading and writing every entry, the data format against pickle of the same values."""
    sys.path.insert(0, str(repo))
    import pickle

    import derivations.seed.case_result  # noqa: F401 - registers the seed's classes with the codec
    from derivations.report import cache as cache_module

    read = write = pickled_read = pickled_write = 0.0
    size = pickled_size = 0
    for path in sorted(cache.glob(f"*{cache_module.SUFFIX}")):
        unit, key = path.name[:-len(cache_module.SUFFIX)].rsplit("--", 1)
        start = time.perf_counter()
        value = cache_module._load(path, unit, key)
        read += time.perf_counter() - start
        start = time.perf_counter()
        data = cache_module._dump(value, unit, key)
        write += time.perf_counter() - start
        start = time.perf_counter()
        pickled = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
        pickled_write += time.perf_counter() - start
        start = time.perf_counter()
        pickle.loads(pickled)
        pickled_read += time.perf_counter() - start
        size, pickled_size = size + len(data), pickled_size + len(pickled)
    return (f"read {read:.3f} s (pickle {pickled_read:.3f} s, ratio {read / pickled_read:.2f}), "
            f"write {write:.3f} s (pickle {pickled_write:.3f} s, ratio {write / pickled_write:.2f}), "
            f"{size / 1e6:.1f} MB (pickle {pickled_size / 1e6:.1f} MB)")


def _profile(repo: Path, out: Path, top: int) -> str:
    sys.path.insert(0, str(repo))
    from derivations import cli

    profile = cProfile.Profile()
    profile.enable()
    cli.main(["--out", str(out), "--quiet", "--no-cache"])
    profile.disable()
    text = io.StringIO()
    pstats.Stats(profile, stream=text).sort_stats("cumulative").print_stats(top)
    return text.getvalue()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", type=int, default=0, metavar="N",
                        help="also profile a cold build and print the N costliest functions")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="cache-bench-") as tmp:
        tmp = Path(tmp)
        repo = _copy_repository(tmp / "repo")
        cache = tmp / "cache"
        cold = _build(repo, tmp / "cold", cache)
        print(f"cold build (empty cache):         {cold:7.1f} s CPU  ({len(_entries(cache))} entries written)")
        warm = _build(repo, tmp / "warm", cache)
        print(f"warm build (nothing changed):     {warm:7.1f} s  ratio {warm / cold:.3f} (goal <= 0.1); "
              f"outputs against cold: {_same(tmp / 'cold', tmp / 'warm')}")

        template = repo / "templates" / "sections" / "beyond.tex.j2"
        template.write_text(template.read_text() + "% a comment added by benchmarks/cache.py\n")
        before = _entries(cache)
        edited = _build(repo, tmp / "template", cache)
        template_units = _units(_entries(cache) - before)
        (tmp / "bare").mkdir()
        bare = _bare_latexmk(tmp / "cold", tmp / "bare")

        engine = repo / "derivations" / "seed" / "programs" / "engine.f"
        engine.write_text("C     a comment added by benchmarks/cache.py\n" + engine.read_text())
        before = _entries(cache)
        changed = _build(repo, tmp / "changed", cache)
        rebuilt = _units(_entries(cache) - before)
        kept = _units(_entries(cache) & before)
        print(f"engine.f changed:                 {changed:7.1f} s  ratio {changed / cold:.3f}; rebuilt: "
              f"{', '.join(rebuilt)}; reused: {', '.join(kept)}")
        cold_changed = _build(repo, tmp / "changed-cold", cache, "--no-cache")
        print(f"engine.f changed, --no-cache:     {cold_changed:7.1f} s; outputs against the cached build: "
              f"{_same(tmp / 'changed', tmp / 'changed-cold')}")

        print(f"bare latexmk of report.tex:       {bare:7.1f} s  cold/latexmk {cold / bare:.1f} (goal <= 5); "
              f"warm/latexmk {warm / bare:.2f}")
        print(f"a template edited:                {edited:7.1f} s  template-edit/latexmk {edited / bare:.2f} "
              f"(goal <= 3); units computed again: {', '.join(template_units) or 'none'}")
        print(f"every entry, data against pickle: {_entry_speed(repo, cache)}")
        if args.profile:
            print(_profile(repo, tmp / "profiled", args.profile))


if __name__ == "__main__":
    main()
