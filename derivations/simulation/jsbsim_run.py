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

**The closed loop with the airframe** (``airframe=True``): the operating point is reached as the
front end's is (the airframe frozen for ``frozen`` frames after the properties are set,
:mod:`derivations.program.jsbsim.operating`), then FGPropagate runs again and the sine starts.
Such a loop settles slowly (an altitude hold without an autothrottle keeps a speed mode of
a hundred seconds), so the fit also takes the loop's slowest modes as regressors,
Re and Im of p^k for each pole p given in ``modes``: the transient is a sum of the loop's
modes, and those left after ``settle`` frames are the slow ones.  A wrong pole leaves its
transient in the residual, which the fit reports (:attr:`Measurement.residual`).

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

__all__ = ["SineTest", "Measurement", "measure", "airframe_step"]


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
    residual: float = 0.0      # the fit's largest residual over the fundamental's amplitude


def _phases(test: SineTest, frames: np.ndarray) -> np.ndarray:
    return 2 * np.pi * ((test.cycles * frames) % test.period) / test.period


def _fundamental(test: SineTest, frames: np.ndarray, values: np.ndarray, modes=()) -> tuple[complex, float]:
    """(Y, the largest residual over |Y|) of values_k = a + b s + c s^2 + Re(Y e^{j theta k}) +
    sum over ``modes`` p of Re(c_p p^(k - k0)), by least squares (module docstring)."""
    phase = _phases(test, frames)
    scaled = (frames - frames.mean()) / max(1.0, (frames.max() - frames.min()) / 2)
    columns = [np.ones(len(frames)), scaled, scaled**2, np.cos(phase), np.sin(phase)]
    for p in modes:
        decay = np.asarray(p, dtype=complex) ** (frames - frames[0])
        columns += [decay.real] + ([decay.imag] if abs(complex(p).imag) > 0 else [])
    design = np.column_stack(columns)
    beta = np.linalg.lstsq(design, values, rcond=None)[0]
    Y = complex(beta[3], -beta[4])
    return Y, float(np.max(np.abs(values - design @ beta)) / abs(Y)) if Y else float("inf")


def measure(source: AircraftSource, dt: Fraction, input: str, output: str, tests, *, amplitude: float,
            settle: int, periods: int = 2, modulus: int = 1, residue: int = 0,
            initial: dict[str, float] | None = None, trim: int | None = None,
            properties: dict[str, float] | None = None, airframe: bool = False, frozen: int = 0,
            modes=()) -> list[Measurement]:
    """Run JSBSim once per test and measure each fundamental (module docstring).

    ``settle`` frames are run before the window; the window is ``periods`` times the least
    common multiple of the sine's period and ``modulus`` frames.  ``trim`` and
    ``properties`` set the operating point as the front end's does; ``airframe`` runs the
    airframe (after ``frozen`` frames with it frozen), ``modes`` are the poles (per frame,
    of the loop's slowest modes) fitted with the fundamental.
    """
    import time

    out = []
    for test in tests:
        if modulus > 1 and (2 * test.cycles * modulus) % test.period == 0:
            raise ValueError(f"theta L = {2 * test.cycles * modulus}pi/{test.period}: a multiple of pi, "
                             "the residue's sinusoid cannot be resolved")
        start = time.perf_counter()
        if airframe:
            fdm = _operating(source, dt, initial, trim, properties, frozen)
            fdm[FREEZE_AIRFRAME] = 1
        else:
            fdm = _started(source, dt, initial, trim, properties)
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
        Y, residual = _fundamental(test, picked, y[picked] - np.mean(y[picked]), modes)
        ratio = Y / _fundamental(test, picked, us)[0]
        out.append(Measurement(test, ratio, frames, window, time.perf_counter() - start, residual))
    return out


def _started(source: AircraftSource, dt: Fraction, initial, trim, properties):
    """JSBSim loaded at ``initial``, trimmed (``trim``: do_simple_trim's mode), ``properties`` set,
    the airframe running."""
    fdm = open_fdm(source, dt, initial)
    if trim is not None:
        fdm["simulation/do_simple_trim"] = trim
    for name, value in (properties or {}).items():
        fdm[name] = value
    fdm[FREEZE_AIRFRAME] = 0
    return fdm


def _operating(source: AircraftSource, dt: Fraction, initial, trim, properties, frozen: int):
    """JSBSim at the operating point as the front end reaches it: the airframe frozen for
    ``frozen`` frames after the properties are set."""
    fdm = _started(source, dt, initial, trim, properties)
    for _ in range(max(1, frozen)):
        fdm.run()
    return fdm


def airframe_step(source: AircraftSource, dt: Fraction, surface: str, outputs: list[str], step: float, frames: int,
                  *, initial=None, trim=None, properties=None, frozen: int = 0) -> np.ndarray:
    """JSBSim's airframe alone answering a step of ``surface``: (the ``outputs`` after each of
    ``frames`` frames with the surface moved by ``step`` from the operating point, less the same
    run without it) / ``step``, one row per frame.

    The flight control system is off (``simulation/models/FGFCS/enabled = 0``, so that nothing
    writes the surface) and the fuel frozen; the airframe runs from the operating point.
    """
    runs = []
    for amount in (0.0, step):
        fdm = _operating(source, dt, initial, trim, properties, frozen)
        fdm["simulation/models/FGFCS/enabled"] = 0
        fdm["propulsion/fuel_freeze"] = 1
        fdm[FREEZE_AIRFRAME] = 1
        start = float(fdm[surface])
        rows = []
        for _ in range(frames):
            fdm[surface] = start + amount
            fdm.run()
            rows.append([float(fdm[q]) for q in outputs])
        runs.append(np.array(rows))
    return (runs[1] - runs[0]) / step
