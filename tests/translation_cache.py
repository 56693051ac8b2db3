"""Translations of the built-in configurations, computed once per test session.

(Imported by the translator's test modules; not a test module itself.)
"""
import functools

from derivations.seed.sources import builtin_configuration
from derivations.loops.translate import translate


@functools.lru_cache(maxsize=None)
def translated(name: str):
    """The :class:`~derivations.loops.translate.Translation` of built-in ``name`` (case1..case3)."""
    return translate(builtin_configuration(name))
