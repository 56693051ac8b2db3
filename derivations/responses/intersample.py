"""The continuous output between samples: phantom samplers at T/N (Eqs. 18-19) and the step response.

A phantom sampler reads the continuous output d(t) at t = kT/N without touching the loop
(Ref. 1; Sec. III, Case 1).  The driving sequence u^T (see :mod:`derivations.responses.hybrid`)
enters the fast-rate sequence as u_m at k = mN and zeros between; the path to d seen at
the fast rate is

    P^{T/N}(z_N) = (1 - z_N^{-N}) Z_{T/N}{G(s)/s},   z_N = e^{sT/N}

for a plant output (the hold is still T long: (1 - z_N^{-N}) = (1 - z_N^{-1}) *
sum_{k<N} z_N^{-k}, so P^{T/N} is the residue ZOH at T/N,
:func:`derivations.transforms.zoh.zoh_residues`, times that sum), and the sum
sum_{k<N} z_N^{-k} alone for a computer's variable held by the zero-order hold.  With
u_m = H(e^{jbT}) e^{jbmT} the zero-filled sequence is (H/N) sum_{n<N} e^{j omega_n kT/N},
whence Eqs. 18-19:

    d(kT/N) = sum_{n=0}^{N-1} A_n sin(omega_n t) + B_n cos(omega_n t)   for d_c = sin(bt),
    A_n + jB_n = [(1/N) P^{T/N}]_{z_N = e^{j omega_n T/N}} H(e^{jbT}),   omega_n = b + 2 pi n/T,

exact at t = kT/N.  At a frame start a held output already has its new value (the hold's
step response is 1 at t = 0): the right-continuous d.

:meth:`IntersampleModel.step` gives d(kT/N) for a unit step d_c (d_c = 1 from t = 0), the
path a pilot sees, by the same fast-rate composition in the time domain.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

from ..core.errors import InputError
from ..core.symbols import s as _s, z as _z
from ..program.config import Configuration
from ..transforms.zoh import zoh_residues
from ..core.numeric import FactoredRational, factored
from .base import Sinusoidal, UnstableLoopError
from .hybrid import HybridModel, hybrid_model

__all__ = ["IntersampleModel", "intersample_model", "sinusoid_response", "step_response"]


def _padded(r: FactoredRational) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) for scipy.signal.lfilter: a proper H(z) written in powers of z^{-1}."""
    num, den = np.real_if_close(r.num), np.real_if_close(r.den)
    if len(num) > len(den):
        raise ValueError("not proper: the response would precede its input")
    return np.concatenate([np.zeros(len(den) - len(num)), num]), den


@dataclass(frozen=True)
class IntersampleModel(Sinusoidal):
    """A configuration's continuous output at the phantom sampling instants kT/N."""

    hybrid: HybridModel
    N: int
    fast: FactoredRational | None     # Z_{T/N} residue part of the plant path; None for a held variable

    @property
    def T(self) -> float:
        return self.hybrid.T

    def fast_path(self, zN) -> np.ndarray:
        """P^{T/N}(z_N): (1 - z_N^{-1}) Z_{T/N}{G/s} sum_{k<N} z_N^{-k}, or the sum alone."""
        zN = np.asarray(zN, dtype=complex)
        geometric = sum(zN ** (-k) for k in range(self.N))
        return geometric if self.fast is None else self.fast(zN) * geometric

    def coefficients(self, omega) -> np.ndarray:
        """A_n + jB_n of Eq. 19, shape (len(omega), N).

        Raises
        ------
        UnstableLoopError
            the closed loop is unstable: there is no steady-state sinusoid.
        """
        if not self.hybrid.stable:
            raise UnstableLoopError(self.hybrid.where, self.hybrid.poles)
        b = np.atleast_1d(np.asarray(omega, dtype=float))
        wn = b[:, None] + 2 * np.pi * np.arange(self.N)[None, :] / self.T
        return self.fast_path(np.exp(1j * wn * self.T / self.N)) / self.N * self.hybrid.discrete(b)[:, None]

    def sinusoid(self, omega: float, t) -> np.ndarray:
        """Eq. 18: the steady-state d(t) for d_c = sin(omega t), exact at t = kT/N."""
        t = np.asarray(t, dtype=float)
        c = self.coefficients([omega])[0]
        wn = omega + 2 * np.pi * np.arange(self.N) / self.T
        return np.imag(np.exp(1j * np.multiply.outer(t, wn)) @ c)

    def step(self, frames: int) -> tuple[np.ndarray, np.ndarray]:
        """d(kT/N), k = 0 .. frames*N, for a unit step d_c applied at t = 0 from rest."""
        b, a = _padded(self.hybrid.H)
        u = scipy.signal.lfilter(b, a, np.ones(frames + 1))          # the driving sequence u_m
        v = np.zeros(frames * self.N + 1)
        v[::self.N] = u
        y = scipy.signal.lfilter(np.ones(self.N), [1.0], v)            # the hold, T long
        if self.fast is not None:
            fb, fa = _padded(self.fast)
            y = scipy.signal.lfilter(fb, fa, y)
        return np.arange(len(v)) * self.T / self.N, y


def intersample_model(cfg: Configuration, N: int, output: str | None = None, input: str | None = None,
                      hold: str | None = None, translation=None, hybrid: HybridModel | None = None) -> IntersampleModel:
    """Compile the phantom-sampler response of ``output`` (defaults as
    :func:`~derivations.responses.hybrid.hybrid_model`) at N samples per frame."""
    if not isinstance(N, (int, np.integer)) or N < 1:
        raise InputError(cfg.where("N"), f"the phantom sampler needs an integer N >= 1 per frame, got {N!r}")
    hybrid = hybrid or hybrid_model(cfg, output, input, hold, translation)
    if hybrid.hold == "impulse":
        raise InputError(cfg.where("transfer"), "an impulse-sampled (unheld) output has no value between samples")
    fast = None
    if hybrid.hold == "plant":
        path = next(p for p in cfg.plant if p.output == hybrid.output)
        T_fast = cfg.timing.frame_value / N
        fast = factored(zoh_residues(path.G.subs(cfg.values), _s, _z, T_fast), _z)
    return IntersampleModel(hybrid, int(N), fast)


def sinusoid_response(cfg: Configuration, omega: float, N: int, periods: float = 1.0, **kw):
    """(t, d(t)) over ``periods`` periods of sin(omega t) at the instants kT/N (Eq. 18)."""
    m = intersample_model(cfg, N, **kw)
    count = int(np.ceil(periods * 2 * np.pi / omega / (m.T / N))) + 1
    t = np.arange(count) * m.T / N
    return t, m.sinusoid(omega, t)


def step_response(cfg: Configuration, N: int, frames: int, **kw):
    """(t, d(t)) at kT/N for a unit step d_c (:meth:`IntersampleModel.step`)."""
    return intersample_model(cfg, N, **kw).step(frames)
