"""Frame slip, 40 ms against 39 ms (Sec. II.A.5): the transport delay over the slip cycle, two ways.

The writer (40 ms) stamps each frame with its start time; the reader (39 ms) reads the stamp
and computes its age: the transport delay from the instant the writer read its input to the
instant the reader reads the result (``configs/frame_slip.toml``, ``programs/slip.f``).

* The event-driven simulator (:mod:`derivations.simulation.events`) runs the two programs
  and records the reader's age at each of its frames.
* The lifted model: the common period is T = lcm(40, 39) ms = 1.56 s, in which the writer
  runs 39 frames and the reader 40 (switch dimensions 39 and 40).  The buffer register
  (W_{40*} M_39 W_39)^T from the hold-and-sample timing
  (:func:`derivations.transforms.vector_switch.hold_sample_matrix`) says, for each read
  phase i, which write phase k (j periods back) it sees: the age is
  iT/40 - (kT/39 - jT) + T_w.
* The data path z_r/x through the two computers, solved over the 1.56 s period by the
  transition matrix (:mod:`derivations.responses.transition`), against the simulator.

The printed "about every 1.56 sec" is the common period.
"""
from __future__ import annotations

import functools
from fractions import Fraction

import numpy as np
import sympy as sp

from ..core.symbols import p
from ..program.config import Configuration, load_configuration
from ..responses.transition import TransitionModel, transition_model
from ..simulation.events import simulate
from ..transforms.vector_switch import hold_sample_matrix
from .sources import CONFIGS_DIR

__all__ = ["SLIP_CONFIG", "configuration", "lifted_ages", "simulated_ages", "path_model", "computed_values"]

SLIP_CONFIG = CONFIGS_DIR / "frame_slip.toml"


def configuration() -> Configuration:
    """The writer at 40 ms and the reader at 39 ms (loaded with ``multirate=True``)."""
    return load_configuration(SLIP_CONFIG, allow_outside=True, multirate=True)


def _times(cfg: Configuration) -> tuple[Fraction, Fraction, Fraction, int, int]:
    Tw = Fraction(str(cfg.timing.schedules["W"].value))
    Tr = Fraction(str(cfg.timing.schedules["R"].value))
    period = Fraction(str(cfg.timing.period))
    return Tw, Tr, period, cfg.timing.phases["W"], cfg.timing.phases["R"]


def lifted_ages(cfg: Configuration | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(read instants iT/n_r, ages) over one period from the buffer register's entries."""
    cfg = cfg or configuration()
    Tw, Tr, period, n_w, n_r = _times(cfg)
    register = hold_sample_matrix(n_w, n_r, p)
    instants, ages = [], []
    for i in range(n_r):
        (k,) = [k for k in range(n_w) if register[i, k] != 0]
        j = sp.Poly(1 / register[i, k], p).degree()  # the entry is p^{-j}
        t_read = i * period / n_r
        t_write = k * period / n_w - j * period
        instants.append(float(t_read))
        ages.append(float(t_read - t_write + Tw))
    return np.array(instants), np.array(ages)


def simulated_ages(cfg: Configuration | None = None, periods: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """(read instants, ages) the simulator's reader computes over ``periods`` slip cycles.

    The age computed in the reader's frame at t is written at t + T_r: it is recorded there.
    """
    cfg = cfg or configuration()
    Tw, Tr, period, n_w, n_r = _times(cfg)
    reads = [k * Tr for k in range(periods * n_r)]
    record_at = np.array([float(t + Tr) for t in reads])
    run = simulate(cfg, float(record_at[-1]), record=["A"], instants=record_at)
    return np.array([float(t) for t in reads]), run.samples["A"]


@functools.lru_cache(maxsize=1)
def path_model() -> TransitionModel:
    """z_r/x through the two computers over the 1.56 s period (39 and 40 frames)."""
    return transition_model(configuration())


def computed_values() -> dict:
    """``frame_slip.period_s``: the common period, for the printed "about every 1.56 sec"."""
    return {"frame_slip.period_s": float(configuration().timing.period)}
