"""The elements of a multirate loop: each computer translated alone at its own frame time (Case 4).

Vector switch decomposition (Sec. II.A; Case 4) joins computers that run at different rates
through their buffer registers; inside, each computer is a single-rate system.  So each
computer is translated alone (:func:`derivations.loops.translate.translate`), at its own
frame time, with every read from another computer made an outside input: its transfer
matrix G_c(z_c), one entry per (written variable, read variable), each entry a ledger of
the translator.  :mod:`derivations.responses.lifted` lifts and joins them.

Plants are not split here (a continuous plant between two rates needs its own lift); a
configuration with a plant path is solved by the transition matrix
(:mod:`derivations.responses.transition`).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from ..core.errors import InputError
from ..program.config import Configuration
from ..program.model import Read, Wanted
from ..program.timing import Timing
from .translate import Translation, translate

__all__ = ["ComputerTransfer", "computer_configuration", "computer_transfers"]


@dataclass(frozen=True)
class ComputerTransfer:
    """One computer of a multirate loop: its phases in the common period and its transfer matrix."""

    name: str
    phases: int
    entries: dict[tuple[str, str], sp.Expr]     # (written, read) -> G(z) at the computer's frame time
    reads: dict[str, Read]                      # as in the multirate configuration
    translation: Translation


def _entry_name(written: str, read: str) -> str:
    return f"{written}_FROM_{read}"


def computer_configuration(cfg: Configuration, name: str) -> Configuration:
    """Computer ``name`` alone: its reads from other computers made outside inputs, one wanted
    transfer function per (written variable, read variable)."""
    c = cfg.computers[name]
    if cfg.plant:
        raise InputError(cfg.where("plant"), "the vector switch route splits computers only; a configuration "
                                             "with a plant path is solved by the transition matrix")
    reads = {var: Read(var, "outside", False, rd.key, rd.skew) for var, rd in c.reads.items()}
    wanted = {_entry_name(w, r): Wanted(_entry_name(w, r), f"{w}/{r} on {name}", "", w, r, None,
                                        f"{c.key}.writes")
              for w in c.writes for r in c.reads}
    if not wanted:
        raise InputError(cfg.where(c.key), f"{name} writes nothing or reads nothing: it is not part of a loop")
    timing = Timing.of([cfg.timing.schedules[name]])
    return replace(cfg, computers={name: replace(c, reads=reads)}, plant=(), transfer=wanted, timing=timing,
                   notes=[])


def computer_transfers(cfg: Configuration) -> dict[str, ComputerTransfer]:
    """Every computer of ``cfg`` translated alone (the expensive step: the translator's exact solve)."""
    if cfg.timing.period is None:
        raise InputError(cfg.where("computer"), "frame times are not commensurate: there is no common period")
    out = {}
    for name, c in cfg.computers.items():
        tr = translate(computer_configuration(cfg, name))
        entries = {(w, r): tr.transfer_functions[_entry_name(w, r)] for w in c.writes for r in c.reads}
        out[name] = ComputerTransfer(name, cfg.timing.phases[name], entries, dict(c.reads), tr)
    return out
