"""Independent routes to a multirate loop's response, compared as ledger cross-checks.

A multirate loop (computers at different frame times, data skew) is solved by the transition
matrix over the common period (:mod:`derivations.responses.transition`, Sec. IV.B).  Two routes
that share none of its code check it:

* the event-driven simulator (:mod:`derivations.simulation.events`): every computer on its own
  frame clock, the plant exact between events, the fundamental projected over whole periods of
  the steady state (:func:`simulator_ledger`);
* vector switch decomposition (:func:`derivations.responses.lifted.vector_switch_model`): each
  computer translated alone at its frame time, lifted, joined by its buffer registers
  (:func:`vector_switch_ledger`; only where no plant path or skew is involved).

Each comparison is a :meth:`~derivations.core.ledger.Ledger.cross_check` with the one metric and
a tolerance from the one table (:mod:`derivations.core.agreement`); a disagreement stops the
build with :class:`~derivations.core.errors.DerivationError`.
"""
from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from ..core.agreement import paired_poles
from ..core.errors import DerivationError
from ..core.ledger import Ledger
from ..simulation.events import steady_state_gain

__all__ = ["simulator_ledger", "vector_switch_ledger", "fundamental_rows"]


@contextmanager
def _named(cfg):
    """A disagreement names the configuration it was found in."""
    try:
        yield
    except DerivationError as exc:
        raise DerivationError(f"{cfg.name}: {exc}") from None


def fundamental_rows(omega, ours, theirs) -> list[dict]:
    """A comparison table's rows: each b, both routes' fundamentals, their relative difference."""
    return [{"omega": f"{w:.4f}", "ours": f"{x:.10g}", "theirs": f"{y:.10g}", "relative": f"{abs(x / y - 1):.1e}"}
            for w, x, y in zip(omega, ours, theirs)]


def simulator_ledger(title: str, cfg, model, omega, settle: float, cite: str = "Sec. IV.B; Eq. 16",
                     route: str = "transition matrix") -> tuple[Ledger, np.ndarray, np.ndarray]:
    """The fundamental of ``model`` (output/input) at each ``omega`` by ``model`` and by the
    event-driven simulator run on ``cfg`` (settled ``settle`` seconds): one cross-check.

    Returns the ledger, ``model``'s fundamentals and the simulator's.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    simulated = steady_state_gain(cfg, omega, model.output, model.input, settle=settle)
    ours = model.response(omega).fundamental
    ledger = Ledger(title, cite)
    with _named(cfg):
        ledger.cross_check(f"fundamental of {model.output}/{model.input} at b = "
                           + ", ".join(f"{w:.6g}" for w in omega) + " rad/s", cite, (), ours, simulated,
                           "simulator", f"{route} against the event-driven simulator")
    return ledger, ours, simulated


def vector_switch_ledger(cfg, model, omega) -> Ledger:
    """The closed-loop poles (paired by assignment) and the fundamental at ``omega`` by the transition
    matrix ``model`` and by vector switch decomposition of ``cfg``: two cross-checks."""
    from ..responses.lifted import vector_switch_model

    other = vector_switch_model(cfg)
    title = "transition matrix against vector switch decomposition"
    try:
        ours, theirs = paired_poles(model.poles, other.poles)
    except ValueError as exc:
        raise DerivationError(f"{cfg.name}: {title}", f"the closed-loop poles differ: {exc}") from None
    ledger = Ledger(title, "Sec. II.A; Sec. IV.B")
    with _named(cfg):
        ledger.cross_check(f"closed-loop poles with |p| > 1e-3 ({len(ours)}), paired by assignment",
                           "Sec. II.A; Sec. IV.B", (), ours, theirs, "routes", "vector switch decomposition")
        ledger.cross_check(f"fundamental of {model.output}/{model.input} at " + ", ".join(f"{w:.6g}" for w in omega)
                           + " rad/s", "Eq. 16; Case 4", (), model.response(omega).fundamental,
                           other.response(omega).fundamental, "routes", "vector switch decomposition")
    return ledger
