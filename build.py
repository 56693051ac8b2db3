#!/usr/bin/env python3
"""Build the regenerated report: ``python build.py`` writes report/report.pdf and report.html.

Usage::

    python build.py                       # the seed report (Cases 1-3, Sec. II.A.3, II.D)
    python build.py --config system.toml  # a report for a user's own configuration
    python build.py --out DIR             # somewhere other than report/

Bad input (a program, a configuration) prints one line ``where: what`` and exits with
status 2; a failed build leaves an existing report untouched.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent


def _progress(start: float):
    def say(message: str) -> None:
        print(f"[{time.monotonic() - start:6.1f} s] {message}", file=sys.stderr, flush=True)
    return say


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, help="a simulator configuration (TOML) to report on")
    parser.add_argument("--out", type=Path, default=ROOT / "report", help="output directory (default: report/)")
    args = parser.parse_args(argv)

    from derivations.core.errors import DerivationError, InputError
    from derivations.report.render import ReportBuildError, build_report

    say = _progress(time.monotonic())
    try:
        if args.config:
            from derivations.report.user import user_sections
            sections, extra, meta = user_sections(args.config, say)
        else:
            from derivations.seed.contents import META, seed_sections
            sections, extra = seed_sections(say)
            meta = META
        written = build_report(sections, meta, args.out, extra, progress=say)
    except InputError as exc:
        print(exc, file=sys.stderr)
        return 2
    except (DerivationError, ReportBuildError) as exc:
        print(f"build failed, {args.out} left untouched: {exc}", file=sys.stderr)
        return 1
    say(f"wrote {len(written)} files to {args.out}: " + ", ".join(n for n in written if "/" not in n))
    return 0


if __name__ == "__main__":
    sys.exit(main())
