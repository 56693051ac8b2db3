"""The hybrid frequency response of a sampled-data loop, with its aliases (Eqs. 16-17).

A computer samples the outside input d_c at its frame starts (d_c^T) and, through its
programs and whatever loop it closes, produces a sequence u^T that drives a continuous
output path P(s).  For d_c = e^{jbt} the steady-state continuous output is (Eq. 16)

    d(t) = sum_i (A_i + jB_i) e^{j omega_i t},   omega_i = b + 2 pi i / T,

    A_i + jB_i = [P(s)/T]_{s = j omega_i} * H(e^{jbT})                      (Eq. 17)

where H(z) = u^T/d_c^T is the discrete transfer function from the sampled input to the
driving sequence (the translator's closed loop, :func:`derivations.loops.translate.translate`)
and P(s) is the path from that sequence to the continuous d (Poisson's summation of
sum_n u_n p(t - nT), p the path's impulse response):

``"plant"``
    d is a plant output (Case 1, Eq. 17): u^T is what the plant's DAC holds, the value
    its writer computed in the previous frame, written at frame start; P = G(s) M_0(s),
    M_0(s) = (1 - e^{-sT})/s.
``"zoh"``
    d is a computer's variable (Cases 2-3): the continuous d is the output sequence d^T
    itself (the value computed in the previous frame, written at frame start) held by a
    zero-order hold -- what a display or motion base receives; P = M_0(s).
``"impulse"``
    the same sequence impulse-sampled, not held (P = 1): d^T as a train of impulses,
    for a configuration that means its output unheld.

For a real input sin(bt) the output is sum_i Im[(A_i + jB_i) e^{j omega_i t}], i.e.
A_i sin(omega_i t) + B_i cos(omega_i t) with the aliases i < 0 counted as the seed's
sum over i >= 0 folded; here i runs over -N..N and each alias is kept separately.

The symbolic-to-numeric step is :func:`derivations.core.numeric.factored`, the toolkit's
one boundary, once per rational function; the responses are then numpy arrays of shape
(frequencies, aliases).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..core.algebra import canonical
from ..core.errors import InputError
from ..core.numeric import FactoredRational, factored
from ..core.symbols import s as _s, z as _z
from ..loops.interconnection import joined
from ..program.model import Configuration, Wanted
# the shared result types live with the interface (base.py); named here too for older callers
from .base import HybridResponse, ResponseModel, UnstableLoopError, closed_loop_wanted

__all__ = ["HybridModel", "HybridResponse", "UnstableLoopError", "hybrid_model", "hybrid_response",
           "closed_loop_wanted", "driving_transfer", "hold_response", "HOLDS"]

#: How the continuous output is made from the driving sequence (module docstring).
HOLDS = ("plant", "zoh", "impulse")
#: Name of the transfer function added to a configuration for the plant's driving sequence.
_DRIVE = "_hybrid_drive"


def driving_transfer(cfg: Configuration, output: str | None = None, input: str | None = None,
                     hold: str | None = None) -> tuple[Configuration, str, str]:
    """Where the continuous output comes from: ``(configuration, transfer name, hold)``.

    The configuration returned may carry one more wanted transfer function, from the outside
    input to the variable the plant's DAC reads (Case 1: delta_Tc/d_c); ``hold`` is resolved
    (``"plant"`` for a plant output, ``"zoh"`` by default for a computer's variable).
    """
    base = closed_loop_wanted(cfg) if output is None or input is None else None
    output = (output or base.output).upper()
    input = (input or base.input).upper()
    if input not in cfg.outside_inputs:
        raise InputError(cfg.where("transfer"), f"{input} is not an outside input "
                                                f"({', '.join(cfg.outside_inputs) or 'none'})")
    path = next((p for p in cfg.plant if p.output == output), None)
    if path is not None:
        if hold not in (None, "plant"):
            raise InputError(cfg.where(path.key), f"{output} is a plant output (continuous); hold {hold!r} "
                                                  "applies to a computer's variable")
        hold, driver = "plant", path.input
    else:
        if not any(output in c.computed for c in cfg.computers.values()):
            raise InputError(cfg.where("transfer"), f"{output} is computed by no computer and no plant path")
        hold = hold or "zoh"
        if hold not in ("zoh", "impulse"):
            raise InputError(cfg.where("transfer"), f"hold {hold!r}: expected one of zoh, impulse for a "
                                                    "computer's variable")
        driver = output
    for name, w in cfg.transfer.items():
        if w.cut is None and w.output == driver and w.input == input:
            return cfg, name, hold
    extra = Wanted(_DRIVE, f"driving sequence {driver}/{input} (hybrid response)", "u", driver, input, None,
                   f"transfer.{_DRIVE}")
    return dataclasses.replace(cfg, transfer={**cfg.transfer, _DRIVE: extra}), _DRIVE, hold


def hold_response(omega, T: float) -> np.ndarray:
    """M_0(j omega) = (1 - e^{-j omega T})/(j omega) = T e^{-j omega T/2} sinc(omega T/2pi) (Eq. 17),
    written with numpy's sinc so that omega = 0 gives T."""
    omega = np.asarray(omega, dtype=float)
    return T * np.exp(-0.5j * omega * T) * np.sinc(omega * T / (2 * np.pi))


@dataclass(frozen=True)
class HybridModel(ResponseModel):
    """A configuration's hybrid response, compiled once: H(z), P(s) and the closed-loop poles."""

    T: float
    H: FactoredRational
    G: FactoredRational | None        # the plant's G(s) (hold "plant"), else None
    output: str
    input: str
    hold: str
    poles: np.ndarray
    where: str

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.poles) < 1.0))

    def path(self, omega_i) -> np.ndarray:
        """P(j omega_i) of the continuous output path (module docstring)."""
        omega_i = np.asarray(omega_i, dtype=float)
        if self.hold == "impulse":
            return np.ones_like(omega_i, dtype=complex)
        m0 = hold_response(omega_i, self.T)
        return m0 if self.G is None else self.G(1j * omega_i) * m0

    def discrete(self, omega) -> np.ndarray:
        """H(e^{jbT}): the sampled input to the driving sequence."""
        return self.H(np.exp(1j * np.asarray(omega, dtype=float) * self.T))

    def response(self, omega, aliases: int = 0) -> HybridResponse:
        """Eq. 17 at the test frequencies ``omega`` (rad/s) for aliases -N..N.

        Raises
        ------
        UnstableLoopError
            the loop has a pole with |z| >= 1 (there is no steady state to describe).
        """
        if not self.stable:
            raise UnstableLoopError(self.where, self.poles)
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        if aliases < 0:
            raise ValueError(f"aliases must be >= 0, got {aliases}")
        idx = np.arange(-aliases, aliases + 1)
        wi = omega[:, None] + 2 * np.pi * idx[None, :] / self.T
        coefficients = self.path(wi) / self.T * self.discrete(omega)[:, None]
        return HybridResponse(omega, idx, coefficients, self.T, self.output, self.input, self.hold)


def _transfer_function(work: Configuration, name: str, translation) -> sp.Expr:
    """The transfer function ``name`` of ``work`` in z: from ``translation`` when it holds it or
    its closed loop's solution holds the driving sequence (the variable a plant's DAC reads,
    Eq. 17's H), by the translator's own rule (d/d_c of the solved z-domain equations,
    :func:`~derivations.loops.interconnection.ratio`, with the plants' (GM_0)^T written out).

    ``work`` is translated only when there is no translation, or the variable asked for is one
    the translation eliminated (a computer's internal variable, neither written nor wanted)."""
    if translation is not None:
        if name in translation.transfer_functions:
            return translation.transfer_functions[name]
        w = work.transfer[name]
        loop = next((q for q in translation.loops if q.cut is None), None)
        out = translation.signals.output(w.output).symbol
        if loop is not None and out in loop.solution:
            H = canonical(sp.diff(loop.solution[out], translation.signals.outside(w.input).symbol))
            return joined(H, translation.plant_symbols, work.values)[0]
    from ..loops.translate import translate  # the expensive step: only when the translation lacks it

    return translate(work).transfer_functions[name]


def hybrid_model(cfg: Configuration, output: str | None = None, input: str | None = None,
                 hold: str | None = None, translation=None) -> HybridModel:
    """Compile the hybrid response of ``output`` to the outside ``input`` (defaults: the
    configuration's closed loop, :func:`closed_loop_wanted`).

    ``hold``: ``None`` (``"plant"`` for a plant output, ``"zoh"`` for a computer's
    variable) or ``"impulse"`` for an unheld computer output.  ``translation``: the
    :class:`~derivations.loops.translate.Translation` of ``cfg``, whose closed loop gives the
    driving sequence without translating again (``None``: the configuration is translated here).
    """
    work, name, hold = driving_transfer(cfg, output, input, hold)
    values = cfg.values
    w = work.transfer[name]
    H = factored(sp.sympify(_transfer_function(work, name, translation)).subs(values), _z)
    G = None
    if hold == "plant":
        path = next(p for p in cfg.plant if p.output == (output or closed_loop_wanted(cfg).output).upper())
        G = factored(path.G.subs(values), _s)
    T = float(sp.N(cfg.timing.frame_value, 30))
    target = (output or closed_loop_wanted(cfg).output).upper()
    return HybridModel(T, H, G, target, w.input, hold, H.poles,
                       cfg.where(f"transfer ({target}/{w.input})"))


def hybrid_response(cfg: Configuration, omega, aliases: int = 0, *, output: str | None = None,
                    input: str | None = None, hold: str | None = None, translation=None) -> HybridResponse:
    """Eqs. 16-17 for a configuration: :func:`hybrid_model` then :meth:`HybridModel.response`."""
    return hybrid_model(cfg, output, input, hold, translation).response(omega, aliases)
