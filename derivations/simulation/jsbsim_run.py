"""JSBSim itself as the independent route: a sine driven into a property, the fundamental measured.

The proof of the JSBSim front end (issue 24, item 3): JSBSim (the ``jsbsim`` package's
bindings) runs the aircraft with its airframe frozen
(``simulation/models/FGPropagate/enabled = 0``, which keeps the channels' ``execrate``
counters counting; :mod:`derivations.program.jsbsim.session`), the ``input`` property is set
before every ``fdm.run()`` to

    u_k = u_0 + A sin(2 pi ((m k) mod P) / P),

its phase computed from integers so that no rounding of k theta accumulates, and the
``output`` property is read after every frame.  After ``settle`` frames the fundamental is
taken over a window of whole periods, on the frames k of the window with k = r (mod L):
the window's mean is removed first (an altitude of 4000 ft would otherwise leave rounding
of 1e-11 in a small response), then y_k is fitted by least squares as

    y_k = a + b s_k + c s_k^2 + Re(Y e^{j theta k}),   theta = 2 pi m / P,

s_k the frame index scaled to [-1, 1], and the input's deviation u_k - u_0 the same way,
Re(U e^{j theta k}); the ratio is R = Y / U.  The polynomial is the response to the
operating point's constants, which the toolkit's small-signal program leaves out by
superposition: a constant, and the ramp (or parabola) of an integrator (or two) integrating
a constant error of the operating point; over whole periods it does not leak into Y.  For a single-rate loop L = 1.  A loop
with channels at ``execrate`` N runs with period L = lcm of the rates; on each residue r the
steady output is a pure sinusoid at theta (all its aliases theta + 2 pi i / L coincide
there), so R is that residue's complex gain, provided theta L is not a multiple of pi.

This module shares nothing with the toolkit's translation: it reads no XML and imports no
translator, only the loader that opens JSBSim (:func:`~derivations.program.jsbsim.session.open_fdm`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from ..core.errors import InputError
from ..program.jsbsim.session import FREEZE_AIRFRAME, AircraftSource, open_fdm

__all__ = ["SineTest", "Measurement", "measure"]


@dataclass(frozen=True)
class SineTest:
    """theta = 2 pi m / P per frame: ``cycles`` m in ``period`` P frames (m/P < 1/2)."""

    cycles: int
    period: int

    def __post_init__(self):
        if not (self.period > 0 and 0 < 2 * self.cycles < self.period):
            raise ValueError(f"need 0 < 2m < P, got m = {self.cycles}, P = {self.period}")

    @property
    def theta(self) -> float:
        return 2 * math.pi * self.cycles / self.period


@dataclass(frozen=True)
class Measurement:
    """What one run measured: the complex gain on residue ``residue`` of ``modulus``."""

    test: SineTest
    ratio: complex
    frames: int
    window: int
    seconds: float


def _phases(test: SineTest, frames: np.ndarray) -> np.ndarray:
    return 2 * np.pi * ((test.cycles * frames) % test.period) / test.period


def _fundamental(test: SineTest, frames: np.ndarray, values: np.ndarray) -> complex:
    """Y of values_k = a + b s + c s^2 + Re(Y e^{j theta k}), by least squares (module docstring)."""
    phase = _phases(test, frames)
    scaled = (frames - frames.mean()) / max(1.0, (frames.max() - frames.min()) / 2)
    design = np.column_stack([np.ones(len(frames)), scaled, scaled**2, np.cos(phase), np.sin(phase)])
    beta = np.linalg.lstsq(design, values, rcond=None)[0]
    return complex(beta[3], -beta[4])


def measure(source: AircraftSource, dt: Fraction, input: str, output: str, tests, *, amplitude: float,
            settle: int, periods: int = 2, modulus: int = 1, residue: int = 0,
            initial: dict[str, float] | None = None, trim: int | None = None,
            properties: dict[str, float] | None = None) -> list[Measurement]:
    """Run JSBSim once per test and measure each fundamental (module docstring).

    ``settle`` frames are run before the window; the window is ``periods`` times the least
    common multiple of the sine's period and ``modulus`` frames.  ``trim`` and
    ``properties`` set the operating point as the front end's does.
    """
    import time

    out = []
    for test in tests:
        if modulus > 1 and (2 * test.cycles * modulus) % test.period == 0:
            raise ValueError(f"theta L = {2 * test.cycles * modulus}pi/{test.period}: a multiple of pi, "
                             "the residue's sinusoid cannot be resolved")
        start = time.perf_counter()
        fdm = open_fdm(source, dt, initial)
        if trim is not None:
            fdm["simulation/do_simple_trim"] = trim
        for name, value in (properties or {}).items():
            fdm[name] = value
        fdm[FREEZE_AIRFRAME] = 0
        manager = fdm.get_property_manager()
        for name in (input, output):
            if not manager.hasNode(name):
                raise InputError(name, f"JSBSim has no property {name}")
        u0 = float(fdm[input])
        window = periods * math.lcm(test.period, modulus)
        frames = settle + window
        k = np.arange(frames)
        drive = amplitude * np.sin(_phases(test, k))
        y = np.empty(frames)
        for j in range(frames):
            fdm[input] = u0 + drive[j]
            fdm.run()
            y[j] = fdm[output]
        w = k[settle:]
        picked = w[(w % modulus) == residue % modulus]
        us = (u0 + drive[picked]) - u0      # the input's deviation as JSBSim received it
        ratio = _fundamental(test, picked, y[picked] - np.mean(y[picked])) / _fundamental(test, picked, us)
        out.append(Measurement(test, ratio, frames, window, time.perf_counter() - start))
    return out
