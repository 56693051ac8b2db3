"""What a response model answers: the one interface of the routes to a loop's response (Eqs. 16-19).

Every route to a configuration's continuous response -- the translator's H(z) with the hold
(:class:`~derivations.responses.hybrid.HybridModel`), the lifted multirate loop
(:class:`~derivations.responses.lifted.LiftedModel`), the transition matrix over the common
period (:class:`~derivations.responses.transition.TransitionModel`), a sampled comparison
(:class:`~derivations.study.measure.SampledView`) and the phantom sampler between samples
(:class:`~derivations.responses.intersample.IntersampleModel`) -- answers some of these
questions, declared here as protocols so that the fidelity metrics, the figures and the
command line take any of them:

=============================  =========  =============  ==========  =========
class                          Responding ResponseModel  Sinusoidal  Sampled
=============================  =========  =============  ==========  =========
``HybridModel``                yes        yes            no          no
``LiftedModel``                yes        yes            yes         no
``TransitionModel``            yes        yes            yes         yes
``SampledView``                yes        no             no          no
``IntersampleModel``           no         no             yes         no
=============================  =========  =============  ==========  =========

:class:`Responding`
    ``T`` and ``response(omega, aliases)``: the A_i + jB_i of Eq. 17 (a :class:`HybridResponse`).
:class:`ResponseModel`
    also the closed-loop ``poles`` (in z = e^{sT}, or p for a common period), ``stable``, and the
    ``output``, ``input``, ``hold`` and ``where`` it answers for.
:class:`Sinusoidal`
    ``sinusoid(omega, t)``: the steady-state d(t) for d_c = sin(omega t) (Eq. 18).
:class:`Sampled`
    ``sampled(omega)``: d(kT)/d_c(kT), the response the seed compares in Eqs. 12 and 14.

>>> import numpy as np
>>> r = HybridResponse(np.array([1.0]), np.array([-1, 0, 1]), np.array([[0.1, 1.0, 0.2]]), 0.05, "D", "DC", "zoh")
>>> r.fundamental.tolist(), round(float(r.frequencies[0, 2]), 4)
([1.0], 126.6637)
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from ..core.errors import InputError, UnstableLoopError
from ..program.model import Configuration, Wanted

__all__ = ["HybridResponse", "Responding", "ResponseModel", "Sinusoidal", "Sampled", "UnstableLoopError",
           "closed_loop_wanted"]


@dataclass(frozen=True)
class HybridResponse:
    """A_i + jB_i of Eq. 17 at test frequencies b (rows) and aliases i = -N..N (columns)."""

    omega: np.ndarray          # b, rad/s, shape (F,)
    aliases: np.ndarray        # i = -N..N, shape (2N + 1,)
    coefficients: np.ndarray   # A_i + jB_i, shape (F, 2N + 1)
    T: float
    output: str
    input: str
    hold: str

    @property
    def frequencies(self) -> np.ndarray:
        """omega_i = b + 2 pi i / T, shape (F, 2N + 1)."""
        return self.omega[:, None] + 2 * np.pi * self.aliases[None, :] / self.T

    @property
    def fundamental(self) -> np.ndarray:
        """A_0 + jB_0: the continuous output's component at the input frequency b."""
        return self.alias(0)

    def alias(self, i: int) -> np.ndarray:
        """A_i + jB_i at every b."""
        n = (len(self.aliases) - 1) // 2
        if abs(i) > n:
            raise IndexError(f"alias {i} not computed (aliases -{n}..{n})")
        return self.coefficients[:, n + i]

    @property
    def total(self) -> np.ndarray:
        """Eq. 16 truncated to the aliases computed (the output's value at t = 0 for e^{jbt})."""
        return self.coefficients.sum(axis=1)


@runtime_checkable
class Responding(Protocol):
    """A model with a hybrid frequency response (Eqs. 16-17) over its period ``T`` (s)."""

    T: float

    def response(self, omega, aliases: int = 0) -> HybridResponse:
        """A_i + jB_i for i = -aliases..aliases at the test frequencies ``omega`` (rad/s).

        Raises
        ------
        UnstableLoopError
            the loop has no steady state (a pole on or outside the unit circle).
        """
        ...


@runtime_checkable
class ResponseModel(Responding, Protocol):
    """A loop's response model: its response, its closed-loop poles and what it answers for."""

    poles: np.ndarray
    output: str
    input: str
    hold: str
    where: str

    @property
    def stable(self) -> bool:
        """Every closed-loop pole strictly inside the unit circle."""
        ...


@runtime_checkable
class Sinusoidal(Protocol):
    """A model that gives the steady-state output in time for a sinusoidal input (Eq. 18)."""

    def sinusoid(self, omega: float, t) -> np.ndarray:
        """d(t) for d_c = sin(omega t), steady state, at the instants ``t`` (s)."""
        ...


@runtime_checkable
class Sampled(Protocol):
    """A model that gives the sampled response d(kT)/d_c(kT) (Eqs. 12, 14)."""

    def sampled(self, omega) -> np.ndarray:
        """d(kT)/d_c(kT) for d_c = e^{jbt} at each b of ``omega`` (rad/s), complex."""
        ...


def closed_loop_wanted(cfg: Configuration) -> Wanted:
    """The configuration's closed loop d/d_c: a ``[transfer.NAME]`` without a cut, preferably one
    whose output is fed back (a variable some other wanted transfer function cuts, as Case 1's d
    where CONTROL reads it), then one whose output is a plant output, then the first."""
    free = [w for w in cfg.transfer.values() if w.cut is None]
    if not free:
        raise InputError(cfg.where("transfer"), "no closed loop: every [transfer.NAME] has a cut, so there "
                                                "is no d/d_c to respond (add one without cut)")
    fed_back = {w.cut.variable for w in cfg.transfer.values() if w.cut is not None and w.cut.reader != "plant"}
    plant_outputs = {p.output for p in cfg.plant}
    for group in (fed_back, plant_outputs):
        for w in free:
            if w.output in group:
                return w
    return free[0]
