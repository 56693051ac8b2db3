"""The mixed-domain response of a multirate loop lifted to its common period (Sec. III, Case 4).

A loop of computers at T/n_c inside a common period T is, per period, a linear map between
lifted vectors of frame values (vector switch decomposition,
:mod:`derivations.transforms.vector_switch`).  With the outside input d_c sampled by a
computer at T/n_in and the output d written by a computer at T/n_out and held,

    A^T(p) D = B^T(p) D_c,   D_c = W_{n_in*} d_c,   d = (M_{n_out} W_{n_out} / T) D      (Case 4)

so for d_c = e^{jbt} the steady state is the lifted vector v = [A^T]^{-1} B^T W_{n_in*}(jb)
at p = e^{jbT} (entry i: the value held on [mT + iT/n_out, mT + (i+1)T/n_out), times
e^{jbmT}), and d(t) = sum_i (A_i + jB_i) e^{j omega_i t}, omega_i = b + 2 pi i/T, with

    A_i + jB_i = (1/T) M_{n_out}(j omega_i) W_{n_out}(j omega_i) v,

M_n(s) = (1 - e^{-sT/n})/s the computer's hold and W_n(s) = [1, e^{-sT/n}, ...] its phases:
the seed's d/d_c = (M_2 W_2/T) [A^T]^{-1} B^T W_{3*} for Case 4.  For a real input sin(bt)
the steady state d_ss = sum_i (x_i sin omega_i t + y_i cos omega_i t), x_i + j y_i = A_i + jB_i.

:class:`LiftedModel` answers like :class:`derivations.responses.hybrid.HybridModel` (``T``,
``stable``, ``poles``, ``response``), so the fidelity metrics and the figures take either.
Its symbolic-to-numeric step is :func:`derivations.core.numeric.compiled`, once per entry.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy as sp

from ..core.numeric import compiled
from .hybrid import HybridResponse, UnstableLoopError, hold_response

__all__ = ["LiftedModel", "lifted_model"]


@dataclass(frozen=True)
class LiftedModel:
    """A lifted loop's response d/d_c, compiled: A^T(p), B^T(p) entry by entry and the poles in p."""

    T: float                                   # the common period, s
    A: list[list[Callable]]                    # n_out x n_out entries of A^T(p)
    B: list[list[Callable]]                    # n_out x n_in entries of B^T(p)
    poles: np.ndarray                          # closed-loop poles in p = e^{sT}
    output: str
    input: str
    where: str
    hold: str = "zoh"

    @property
    def n_out(self) -> int:
        return len(self.A)

    @property
    def n_in(self) -> int:
        return len(self.B[0])

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.poles) < 1.0))

    def _require_stable(self):
        if not self.stable:
            raise UnstableLoopError(self.where, self.poles)

    def lifted(self, omega) -> np.ndarray:
        """v = [A^T]^{-1} B^T W_{n_in*}(jb) at p = e^{jbT}, shape (F, n_out): the held values of one
        period of the steady state for d_c = e^{jbt} (module docstring)."""
        self._require_stable()
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        p = np.exp(1j * omega * self.T)
        A = np.stack([np.stack([f(p) for f in row], axis=-1) for row in self.A], axis=-2)
        B = np.stack([np.stack([f(p) for f in row], axis=-1) for row in self.B], axis=-2)
        sampled = np.exp(1j * omega[:, None] * self.T * np.arange(self.n_in)[None, :] / self.n_in)
        rhs = np.einsum("fik,fk->fi", B, sampled)
        return np.linalg.solve(A, rhs[..., None])[..., 0]

    def response(self, omega, aliases: int = 0) -> HybridResponse:
        """A_i + jB_i for i = -N..N at the test frequencies ``omega`` (rad/s).

        Raises
        ------
        UnstableLoopError
            a closed-loop pole with |p| >= 1.
        """
        if aliases < 0:
            raise ValueError(f"aliases must be >= 0, got {aliases}")
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        v = self.lifted(omega)
        idx = np.arange(-aliases, aliases + 1)
        wi = omega[:, None] + 2 * np.pi * idx[None, :] / self.T
        h = self.T / self.n_out
        # (1/T) M_{n_out}(j w_i) sum_k v_k e^{-j w_i k h}: the held phases' Fourier coefficients
        phases = np.exp(-1j * wi[..., None] * h * np.arange(self.n_out))
        coefficients = hold_response(wi, h) / self.T * np.einsum("fik,fk->fi", phases, v)
        return HybridResponse(omega, idx, coefficients, self.T, self.output, self.input, self.hold)

    def sinusoid(self, omega: float, t) -> np.ndarray:
        """The steady state d(t) for d_c = sin(bt), exact: Im(v_i e^{jbmT}) on each held interval."""
        t = np.asarray(t, dtype=float)
        v = self.lifted([omega])[0]
        h = self.T / self.n_out
        # the interval a sample time falls in, rounded so that t = k h lands on its own phase
        k = np.floor(np.round(t / h, 9)).astype(int)
        m, i = np.divmod(k, self.n_out)
        return np.imag(v[i] * np.exp(1j * omega * m * self.T))


def lifted_model(AT: sp.Matrix, BT: sp.Matrix, p: sp.Symbol, T: float, poles, *, values: dict | None = None,
                 output: str = "D", input: str = "DC", where: str = "lifted loop") -> LiftedModel:
    """Compile A^T(p), B^T(p) (numeric after ``values``) into a :class:`LiftedModel`."""
    if AT.rows != AT.cols or BT.rows != AT.rows:
        raise ValueError(f"A^T must be square and B^T have its rows: got {AT.shape} and {BT.shape}")
    entries = lambda M: [[compiled(M[i, k], p, values=values) for k in range(M.cols)] for i in range(M.rows)]
    return LiftedModel(float(T), entries(AT), entries(BT), np.asarray(poles, dtype=complex), output, input, where)
