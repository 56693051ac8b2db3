"""Which route answers a configuration's response: the translator or the transition matrix.

The choice is made here once, from the configuration's timing (Sec. II.D; Sec. IV.B):

* one frame time and no data skew: the translator's z-domain transfer function with the hold,
  :func:`~derivations.responses.hybrid.hybrid_model` (Eqs. 16-17), reusing the caller's
  :class:`~derivations.loops.translate.Translation` when it has one;
* several frame times or a skewed read: the transition matrix over the common period,
  :func:`~derivations.responses.transition.transition_model` (the translator has no data skew
  and one z).

The command line (``response``, ``audit --candidate``), the user's report and a study's margins
ask :func:`uses_translator`; every response model comes from :func:`response_model`.
"""
from __future__ import annotations

from ..program.model import Configuration
from .base import ResponseModel

__all__ = ["uses_translator", "response_model"]


def uses_translator(cfg: Configuration) -> bool:
    """True when the translator applies: every computer at one frame time, no data skew (Sec. II.D)."""
    return bool(cfg.timing.synchronous and not cfg.skewed)


def response_model(cfg: Configuration, translation=None, output: str | None = None,
                   input: str | None = None) -> ResponseModel:
    """The response model of ``output``/``input`` (defaults: the closed loop,
    :func:`~derivations.responses.base.closed_loop_wanted`) by the route :func:`uses_translator` picks.

    ``translation``: the configuration's :class:`~derivations.loops.translate.Translation`, reused
    by the translator's route (``None``: translated once there); the transition matrix needs none.

    Raises
    ------
    InputError
        no closed loop to respond, or an output or input the configuration does not have.
    """
    if uses_translator(cfg):
        from .hybrid import hybrid_model

        return hybrid_model(cfg, output, input, translation=translation)
    from .transition import transition_model

    return transition_model(cfg, output, input)
