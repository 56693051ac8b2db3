"""Measure the walk of a user configuration through the toolkit's modules (issue 7, item 3).

    python benchmarks/walk.py [--root DIR] [--config FILE] [--edges]

Runs ``translate(load_configuration(FILE))`` (default ``examples/pi_euler/system.toml``)
with the ``derivations`` package of ``--root`` (default: this repository; give a
checkout of an older commit, e.g. ``git worktree add /tmp/walk-before 6f3019f``, to
measure the code before a change) under :func:`sys.setprofile`, and prints the
measures below.

Definitions (the same for every checkout):

* A *module* is a ``.py`` file under ``derivations/``; its *layer* is its subpackage in
  the stack order core < program < difference < transforms < loops < responses <
  checks < report < seed.
* A *cross-module call* is a Python ``call`` event whose callee code lives in a
  module M and whose nearest calling frame in a ``derivations`` module (library frames,
  such as sympy's printer calling back, are skipped) lives in a module other than M.
  Property getters are calls; dataclass-generated methods (file ``<string>``) are not
  in any module and do not count.
* *calls*: the number of distinct call edges, (caller module, caller function) ->
  (callee module, callee function), among the cross-module calls; *events*: the
  number of cross-module call events (each run of an edge).
* *files*: the number of distinct modules at either end of an edge.
* *climbs back up*: the number of edges whose callee module lies in an earlier layer
  than the caller module (a call from ``loops/`` into ``program/`` or ``difference/``).
  Because every layer uses ``core/`` (ledger, printing, algebra), the climbs are also
  given without the edges into ``core/`` ("climbs past core").
* *entries* of a module: the cross-module call events into it.

Two walks are measured:

* **the configuration's walk** ("followed as data"): only the cross-module calls that
  carry the :class:`Configuration` object itself -- one of the callee's arguments
  (``self`` included) is a ``Configuration``.  This is what "every stage receives the
  whole configuration" costs.
* **all calls**: every cross-module call made while translating.

The issue's figures (11 files, 48 calls, 23 climbs, ``z_domain.py`` entered 11 times)
were taken on the flat layout before commit 6f3019f with another counter; compare the
numbers this script prints for two checkouts, not with those.
"""
from __future__ import annotations

import argparse
import os
import sys
from collections import Counter
from pathlib import Path

LAYERS = ("core", "program", "difference", "transforms", "loops", "responses", "checks", "report", "seed")


def _layer(module: str) -> int:
    top = module.split("/")[0]
    return LAYERS.index(top) if top in LAYERS else len(LAYERS)


def trace(root: Path, config: Path) -> list[tuple[tuple[str, str, str, str], bool]]:
    """Cross-module call events of ``translate(load_configuration(config))``, in order.

    Each is ``((caller module, caller function, callee module, callee function),
    carries_configuration)``.
    """
    sys.path.insert(0, str(root))
    from derivations.loops.translate import translate
    from derivations.program.config import Configuration, load_configuration

    package = str(root / "derivations") + os.sep

    def module(frame):
        name = frame.f_code.co_filename
        return name[len(package):] if name.startswith(package) else None

    events = []

    def profile(frame, event, arg):
        if event != "call":
            return
        callee = module(frame)
        if callee is None:
            return
        caller = frame.f_back
        while caller is not None and module(caller) is None:
            caller = caller.f_back
        if caller is None or module(caller) == callee:
            return
        carries = any(isinstance(v, Configuration) for v in frame.f_locals.values())
        events.append(((module(caller), caller.f_code.co_name, callee, frame.f_code.co_name), carries))

    sys.setprofile(profile)
    try:
        translate(load_configuration(config))
    finally:
        sys.setprofile(None)
    return events


def measure(events) -> dict:
    """The measures of the module docstring for a list of call events."""
    edges = list(dict.fromkeys(e for e, _ in events))
    climbs = [e for e in edges if _layer(e[2]) < _layer(e[0])]
    return {
        "files": len({e[0] for e in edges} | {e[2] for e in edges}),
        "calls": len(edges),
        "events": len(events),
        "climbs": len(climbs),
        "climbs past core": sum(1 for e in climbs if _layer(e[2]) != 0),
        "entries": Counter(e[2] for e, _ in events),
        "edges": edges,
    }


def main(argv=None) -> int:
    here = Path(__file__).resolve().parents[1]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", type=Path, default=here, help="checkout whose derivations/ is measured")
    parser.add_argument("--config", type=Path, default=None, help="configuration (default: the PI example)")
    parser.add_argument("--edges", action="store_true", help="also list the edges of the configuration's walk")
    args = parser.parse_args(argv)
    root = args.root.resolve()
    config = (args.config or root / "examples" / "pi_euler" / "system.toml").resolve()
    events = trace(root, config)
    walks = {"configuration's walk": [q for q in events if q[1]], "all calls": events}
    print(f"{root} ({config.name})")
    for title, selected in walks.items():
        m = measure(selected)
        print(f"  {title}: {m['files']} files, {m['calls']} calls ({m['events']} events), "
              f"{m['climbs']} climbs back up ({m['climbs past core']} past core)")
        print("    entries: " + ", ".join(f"{k} {v}" for k, v in m["entries"].most_common()))
        if args.edges and title != "all calls":
            for e in m["edges"]:
                print(f"      {e[0]}:{e[1]} -> {e[2]}:{e[3]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
