"""Shared test set-up: a headless matplotlib, figures closed after each test."""
import os
import signal

import matplotlib
import pytest

matplotlib.use("Agg")
# builds in tests are cold (a test that patches a derivation must see it run); tests of the
# cache name their own --cache-dir
os.environ["DERIVATIONS_CACHE"] = "off"
# a test run started in the background by a shell without job control (``pytest &`` in a script)
# inherits SIGINT ignored, and Python then never raises KeyboardInterrupt: the interrupt tests
# need it delivered, here and (a handled signal is reset to the default by exec) in every build
# they start
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


def pytest_collection_modifyitems(config, items):
    """Under ``pytest -n 2 --dist loadgroup`` (the README's developer command), keep the tests
    that share a module- or session-scoped fixture of this suite on one xdist worker, so that
    the fixture is set up once, not once per worker (a module's derived section, its published
    build, its Dask cluster).  Other tests are balanced one by one; serially this does nothing."""
    if not getattr(config.option, "loadgroup", False):
        return
    for item in items:
        if item.get_closest_marker("xdist_group"):
            continue
        info = getattr(item, "_fixtureinfo", None)
        shared = sorted({(d.scope, d.baseid, d.argname) for defs in (info.name2fixturedefs.values() if info else ())
                         for d in defs[-1:] if d.scope != "function" and d.baseid.startswith("tests")})
        if shared:
            # a module's fixture lives per module, wherever it is defined; a session's per worker
            scope, baseid, name = shared[0]
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0] if scope == "module"
                                                    else f"{baseid}::{name}"))
