#!/usr/bin/env python3
"""Build the regenerated report: ``python build.py`` writes report/report.pdf and report.html.

The command line is :mod:`derivations.cli` (``python build.py --help``)::

    python build.py                       # the seed report (Cases 1-3, Sec. II.A.3, II.D)
    python build.py --config system.toml  # a report for a user's own configuration
    python build.py audit case1           # a derivation's ledgers, step by step
    python build.py check                 # every check against the pinned statuses
"""
import sys

from derivations.cli import main

if __name__ == "__main__":
    sys.exit(main())
