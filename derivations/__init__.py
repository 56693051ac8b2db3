"""Regenerate NASA CR-152340, Vol. One (Heffley et al., 1980) with verified derivations.

The pipeline, in the order of the module names:

program text (``program_text``) -> difference equations -> z-domain ->
loop algebra (``loop_algebra``) -> responses -> checks (``checks``) -> report (``report``).

Every derivation is a :class:`derivations.core.ledger.Ledger` of mechanically verified steps.

The Python interface is :mod:`derivations.api` (``docs/python.md``), its names available here
without importing anything heavy until one is used:

>>> import derivations as da
>>> sorted(set(da.__all__) - {"api"})
['advanced_z', 'analyse', 'load', 'load_text', 'zoh']
"""
__all__ = ["api", "load", "load_text", "analyse", "zoh", "advanced_z"]


def __getattr__(name: str):
    # PEP 562: ``import derivations`` stays light (the build's cache keys by import closures)
    import importlib

    if name == "api":
        return importlib.import_module(".api", __name__)
    if name in __all__:
        return getattr(importlib.import_module(".api", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
