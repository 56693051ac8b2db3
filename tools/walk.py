"""The walk from ``build.py --config FILE`` to the report, measured (issue 23's "climbs back").

    python tools/walk.py [FILE]          (default: examples/pi_euler/system.toml)

Every call from one module of the package to another is recorded while the build runs (cold, in
this process, into a temporary directory), and each call is classed by the stack of
``tests/test_layout.py``'s ``LAYERS`` (core at the bottom, the command line at the top):

* a *step* is a distinct (calling module, called module) pair;
* a *climb back* is a step whose called module sits in a higher layer than its caller: control
  that went down the pipeline coming back up (a callback, a late import of a higher layer);
* the calls into ``loops/translate.py`` from other modules, and of them those of ``translate``
  itself (each is a translation), are counted too.

Prints the counts and each climb back with its number of calls; :func:`walk` returns them.
"""
from __future__ import annotations

import sys
import tempfile
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.test_layout import LAYERS  # noqa: E402


def _module(frame) -> str | None:
    name = frame.f_globals.get("__name__", "")
    return name if name == "derivations" or name.startswith("derivations.") else None


def _layer(module: str) -> int:
    parts = module.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 1 and parts[1] in LAYERS else len(LAYERS)


def walk(config: Path) -> dict:
    """``{"calls": Counter of (caller, callee) module pairs, "climbs": the pairs that climb back,
    "translations": calls of translate()}`` for one cold build of ``config``."""
    from derivations.cli import main as cli

    calls: Counter = Counter()
    translations = 0

    def profile(frame, event, arg):
        nonlocal translations
        if event != "call":
            return
        callee = _module(frame)
        caller = _module(frame.f_back) if frame.f_back is not None else None
        if callee is None or caller is None or callee == caller:
            return
        if callee == "derivations.loops.translate" and frame.f_code.co_name == "translate":
            translations += 1
        calls[(caller, callee)] += 1

    with tempfile.TemporaryDirectory() as scratch:
        sys.setprofile(profile)
        try:
            status = cli(["--config", str(config), "--out", str(Path(scratch) / "report"), "--no-cache", "--quiet"])
        finally:
            sys.setprofile(None)
    if status:
        raise SystemExit(f"the build failed ({status})")
    climbs = {edge: n for edge, n in calls.items() if _layer(edge[1]) > _layer(edge[0])}
    return {"calls": calls, "climbs": climbs, "translations": translations}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    config = Path(argv[0]).resolve() if argv else ROOT / "examples" / "pi_euler" / "system.toml"
    found = walk(config)
    calls, climbs = found["calls"], found["climbs"]
    files = {m for edge in calls for m in edge}
    into = sum(n for (caller, callee), n in calls.items() if callee == "derivations.loops.translate")
    print(f"{config.relative_to(ROOT) if config.is_relative_to(ROOT) else config}: {len(files)} modules, "
          f"{len(calls)} steps, {len(climbs)} climbs back ({sum(climbs.values())} calls); loops/translate.py "
          f"entered {into} times, translate() {found['translations']}")
    for (caller, callee), n in sorted(climbs.items(), key=lambda q: -q[1]):
        print(f"  {caller} -> {callee}: {n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
