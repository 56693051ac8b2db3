"""Translations of the built-in configurations, computed once per test session.

(Imported by the translator's test modules; not a test module itself.)
"""
import functools

from derivations.configuration import builtin_configuration
from derivations.translator import translate


@functools.lru_cache(maxsize=None)
def translated(name: str):
    """The :class:`~derivations.translator.Translation` of built-in ``name`` (case1..case3)."""
    return translate(builtin_configuration(name))
