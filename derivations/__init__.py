"""Regenerate NASA CR-152340, Vol. One (Heffley et al., 1980) with verified derivations.

The pipeline, in the order of the module names:

program text (``program_text``) -> difference equations -> z-domain ->
loop algebra (``loop_algebra``) -> responses -> checks (``checks``) -> report (``report``).

Every derivation is a :class:`derivations.core.ledger.Ledger` of mechanically verified steps.
"""
__all__: list[str] = []
