"""The one held-input plant: a continuous G(s) driven through a zero-order hold (DAC, Fig. 12).

A state-space realization x' = A x + B u, y = C x + D u of G(s) (:func:`scipy.signal.tf2ss`)
is advanced with the input held constant over an interval h by the matrix exponential of
the augmented matrix (Eqs. A-5 to A-7 of the Appendix):

    expm([[A, B], [0, 0]] h) = [[Phi(h), Gamma(h)], [0, 1]],   x(t + h) = Phi x(t) + Gamma u.

This is exact for a held input and independent of any residue or partial-fraction work,
which is why the frame-by-frame executor (:mod:`derivations.difference.execution`) and the
simulation route of the advanced z-transform (:mod:`derivations.transforms.advanced_z`)
both use it.  The interval h is arbitrary (not only one frame T): an event-driven
simulation advances the plant from event to event with the input held between them and
reads the output at any instant (:meth:`HeldPlant.output`, :meth:`HeldPlant.peek`).
The propagators (Phi, Gamma) are cached per interval, so a fixed frame costs one ``expm``.
"""
from __future__ import annotations

import copy
import math

import numpy as np
import scipy.linalg
import scipy.signal

__all__ = ["HeldPlant"]


class HeldPlant:
    """G(s) = num/den behind a hold; state at rest (x = 0) at time 0.

    Parameters
    ----------
    num, den : array_like
        Coefficients of G(s), highest power first (proper).

    Examples
    --------
    >>> plant = HeldPlant([1.0], [1.0, 0.0])      # an integrator
    >>> plant.advance(0.25, 2.0); plant.output()
    0.5
    """

    def __init__(self, num, den):
        A, B, C, D = scipy.signal.tf2ss(num, den)
        self.order = A.shape[0]
        self._augmented = np.zeros((self.order + 1, self.order + 1))
        self._augmented[:self.order, :self.order], self._augmented[:self.order, self.order:] = A, B
        self.A, self.B, self.C, self.D = A, B, C, D
        self._cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        self.x = np.zeros((self.order, 1))
        self.time = 0.0

    def propagator(self, duration: float) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, Gamma) over ``duration`` >= 0 with the input held: x <- Phi x + Gamma u."""
        duration = float(duration)
        if not (np.isfinite(duration) and duration >= 0):
            raise ValueError(f"held plant: an interval must be finite and >= 0, got {duration}")
        if duration not in self._cache:
            E = scipy.linalg.expm(self._augmented * duration)
            self._cache[duration] = E[:self.order, :self.order], E[:self.order, self.order:]
        return self._cache[duration]

    def output(self, u: float = 0.0) -> float:
        """y = C x + D u now (``u`` matters only for a direct feedthrough D)."""
        return float((self.C @ self.x)[0, 0] + self.D[0, 0] * u)

    def advance(self, duration: float, u: float) -> None:
        """Advance the state over ``duration`` with the input held at ``u``."""
        Phi, Gamma = self.propagator(duration)
        self.x = Phi @ self.x + Gamma * u
        self.time += float(duration)

    def peek(self, duration: float, u: float) -> float:
        """The output ``duration`` from now with ``u`` held, without advancing the state."""
        Phi, Gamma = self.propagator(duration)
        return float((self.C @ (Phi @ self.x + Gamma * u))[0, 0] + self.D[0, 0] * u)

    def step_samples(self, start: float, step: float, count: int) -> np.ndarray:
        """Step response f(t) at t = start + k step, k = 0..count-1 (0 for t < 0), from rest.

        The unit step is applied at t = 0; the state is advanced to the first instant
        t >= 0 and then by ``step`` per sample.  The plant's own state is not touched.
        """
        out = np.zeros(count)
        first = max(0, math.ceil(-start / step - 1e-12))
        if first >= count:
            return out
        walker = copy.copy(self)   # shares the realization and the propagator cache
        walker.x, walker.time = np.zeros((self.order, 1)), 0.0
        walker.advance(start + first * step, 1.0)
        for k in range(first, count):
            out[k] = walker.output(1.0)
            walker.advance(step, 1.0)
        return out
