"""The seed's Cases 1-3 derived once per test process (not a test module).

``tests/seed/test_cases.py`` and ``tests/checks/test_checks.py`` both read the three results;
each used to derive them in its own set-up.  Their modules carry :data:`GROUP`, so that under
``pytest -n 2 --dist loadgroup`` one worker runs both and derives the cases once.
"""
import functools

import pytest

from derivations.seed import case1, case2, case3

#: The xdist group of the modules that read :func:`derived`.
GROUP = pytest.mark.xdist_group("seed_cases")


@functools.lru_cache(maxsize=None)
def derived() -> dict:
    """``{"case1": Result, "case2": ..., "case3": ...}``, each ``derive()`` run once, cold.

    Read only: a test that patches a derivation calls ``derive()`` itself.
    """
    return {m.__name__.split(".")[-1]: m.derive() for m in (case1, case2, case3)}
