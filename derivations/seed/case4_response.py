"""Case 4 solved: the response the seed left to "the aid of a digital computer" (Sec. III, Case 4).

The lifted loop of :mod:`derivations.seed.case4_loop` (A^T, B^T, verified closed-loop poles)
compiled into a :class:`~derivations.responses.lifted.LiftedModel`: d/d_c(j omega_i) with its
aliases, d_ss for d_c = sin(bt), the Sec. IV.A metrics against Case 1, and the two figures
like Cases 1-3's (frequency response with aliases; sinusoid), each with its CSV.

The independent route is the event-driven simulator (:mod:`derivations.simulation.events`)
running ``configs/case4.toml`` as written -- the 1819 at 50 ms, the 8400 at 75 ms, the timing
convention of issue 11 item 3 -- which shares only the FORTRAN parser and the configuration
model with the lifted loop.  :func:`simulator_agreement` projects its steady state onto
e^{jbt} at :data:`AGREEMENT_FREQUENCIES` (b = 2 pi p/(q T), whose aliases are orthogonal over
q T); the Case 4 section holds the agreement as a ledger cross-check, to the simulator's tolerance
(:data:`derivations.core.agreement.TOLERANCES`; issue 11 item 5).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ..core.symbols import T, p
from ..program.config import Configuration, load_configuration
from ..responses.lifted import LiftedModel, lifted_model
from ..simulation.events import Projection, simulate, steady_state_gain, test_frequency
from .case4_loop import VALUES, numeric_values, verified_loop
from .sources import CONFIGS_DIR

__all__ = ["SIM_CONFIG", "PERIOD", "AGREEMENT_FREQUENCIES", "SETTLE", "ALIASES",
           "simulation_configuration", "model", "simulator_agreement", "simulator_aliases"]

#: The two-computer configuration the simulator runs (loaded with ``multirate=True``).
SIM_CONFIG = CONFIGS_DIR / "case4.toml"
#: The common period T (s).
PERIOD = float(VALUES[T])
#: (p, q) of the test frequencies b = 2 pi p/(q T): 0.105 to 14.0 rad/s (pi/T = 20.9 rad/s).
AGREEMENT_FREQUENCIES = ((1, 400), (1, 97), (1, 40), (1, 13), (1, 7), (1, 3))
#: Simulated seconds before the projection windows: the slowest closed-loop pole (|p| = 0.97175
#: per 150 ms, a time constant of 5.2 s) decays by e^{-29} in 150 s.
SETTLE = 150.0
#: Aliases shown on each side.  The 8400 holds d for T/2, so its own aliases are the even i; the
#: odd i exist only because the loop also runs at T/3, and are measured, not assumed, to be small.
ALIASES = 3


def simulation_configuration() -> Configuration:
    """``configs/case4.toml``: CONTROL on the 1819 at 50 ms, ENGINE, AERO, SMART on the 8400 at 75 ms."""
    return load_configuration(SIM_CONFIG, allow_outside=True, multirate=True)


@functools.lru_cache(maxsize=1)
def model() -> LiftedModel:
    """d/d_c of the lifted loop: (M_2 W_2/T) [A^T]^{-1} B^T W_{3*}, poles from :func:`verified_loop`."""
    _, AT, BT, poles = verified_loop()
    return lifted_model(AT, BT, p, PERIOD, poles, values=numeric_values(), output="D", input="DC",
                        where="Case 4 (lifted loop, configs/case4.toml)")


def simulator_agreement(frequencies=AGREEMENT_FREQUENCIES, settle: float = SETTLE) -> dict:
    """The fundamental A_0 + jB_0 at b = 2 pi p/(q T), by the lifted loop and by the simulator.

    Returns ``omega``, ``lifted``, ``simulated`` (complex arrays) and ``relative`` = |lifted/simulated - 1|.
    """
    omega = np.array([test_frequency(num, den, PERIOD) for num, den in frequencies])
    simulated = steady_state_gain(simulation_configuration(), omega, "D", "DC", settle=settle)
    lifted = model().response(omega).fundamental
    return {"omega": omega, "lifted": lifted, "simulated": simulated,
            "relative": np.abs(lifted / simulated - 1.0)}


def simulator_aliases(num: int, den: int, aliases: int = ALIASES, settle: float = SETTLE) -> dict:
    """A_i + jB_i for i = -N..N at b = 2 pi num/(den T), by the lifted loop and by projecting the
    simulator's d(t) (d_c = cos bt) onto e^{j omega_i t} over den T: the aliases are orthogonal there,
    and so is the image -b (den T is a whole number of periods of every omega_i -/+ b)."""
    b = test_frequency(num, den, PERIOD)
    window = den * PERIOD
    start = math.ceil(settle / PERIOD) * PERIOD
    idx = np.arange(-aliases, aliases + 1)
    projections = [Projection("D", b + 2 * math.pi * int(i) / PERIOD, start, start + window) for i in idx]
    run = simulate(simulation_configuration(), start + window, {"DC": lambda t: math.cos(b * t)},
                   projections=projections)
    return {"omega": b, "aliases": idx, "simulated": np.array([2 * q / window for q in run.integrals]),
            "lifted": model().response([b], aliases).coefficients[0]}
