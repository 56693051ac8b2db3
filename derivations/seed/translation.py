"""The seed's Cases 1-3 translated from their FORTRAN and timing (Tables 10, 11, 13, 14).

The translator's results are set beside the seed's hand derivations
(:mod:`derivations.seed.hand_equations`) step by step, exactly.
"""
from __future__ import annotations

import functools

import sympy as sp

from . import hand_equations as hand
from .sources import BUILTIN, builtin_configuration
from ..core.ledger import Ledger
from ..loops.translate import Translation, translate
from ..core.algebra import presented
from ..report.render import Section
from ..report.translation import translation_section

__all__ = ["SEED_COMPARISONS", "seed_comparison", "seed_translations", "seed_translation_section"]

#: The seed's hand-derived transfer functions each built-in translation must reproduce.
SEED_COMPARISONS = {
    "case1": [("G1", hand.controller_G1, "Sec. II.D; Case 1, G_1(z)")],
    "case2": [("G", hand.G_case2, "Table 11, G(z) after making substitutions")],
    "case3": [("G", hand.G_case3, "Table 14, G(z) = G_2^T M_0^T G_1^T"),
              ("G1", hand.controller_G1, "Table 14, delta_Tc/e and e/(d_c - d)"),
              ("G2", lambda: hand.engine_case3() * hand.aero() * hand.adams() * hand.trapezoidal(),
               "Table 14, after making substitutions")],
}


def seed_comparison(key: str, tr: Translation) -> Ledger:
    """The translator's results against the seed's hand derivation, step by step (exact)."""
    ledger = Ledger(f"{tr.configuration.title}: the translation against the seed's hand derivation",
                    tr.configuration.cite)
    for name, expected, cite in SEED_COMPARISONS.get(key, []):
        w = tr.configuration.transfer[name]
        ledger.step(f"{name} from the FORTRAN equals the seed's hand-derived form", cite,
                    presented(sp.Symbol("{%s}" % w.latex), expected()),
                    presented(sp.Symbol("{%s}" % w.latex), tr.transfer_functions[name]))
    return ledger


@functools.lru_cache(maxsize=1)
def seed_translations() -> tuple:
    """The built-in cases translated once per process (a build renders them more than once)."""
    return tuple(translate(builtin_configuration(key)) for key in BUILTIN)


def seed_translation_section() -> Section:
    """The seed's Cases 1-3 translated from their FORTRAN and timing (Tables 10, 11, 13, 14)."""
    translations = list(seed_translations())
    extras = [[seed_comparison(key, tr)] for key, tr in zip(BUILTIN, translations)]
    return translation_section(translations, list(BUILTIN), extras)


