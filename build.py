#!/usr/bin/env python3
"""Build the regenerated report: ``python build.py`` writes report/report.pdf and report.html.

The command line is :mod:`derivations.cli` (``python build.py --help``)::

    python build.py                       # the seed report (Cases 1-3, Sec. II.A.3, II.D)
    python build.py --config system.toml  # a report for a user's own configuration
    python build.py audit case1           # a derivation's ledgers, step by step
    python build.py check                 # every check against the pinned statuses
"""
import os
import sys

# BLAS on one thread, set before numpy loads (issue 22 item 1): the build's matrices are small
# (at most a few dozen states), so BLAS threads add only their spinning, about a seventh of a cold
# build's CPU on two shared cores.  The outputs are the same bytes either way.  A caller's own
# setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from derivations.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
