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

:class:`LiftedModel` answers the response interface (:mod:`derivations.responses.base`: ``T``,
``stable``, ``poles``, ``response``, ``sinusoid``), so the fidelity metrics and the figures take it
as they take :class:`derivations.responses.hybrid.HybridModel`.
Its symbolic-to-numeric step is :func:`derivations.core.numeric.compiled`, once per entry.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy as sp

from ..core.errors import InputError
from ..core.numeric import compiled, factored, merged_poles
from ..core.symbols import p as _p, z as _z
from ..loops.elements import computer_transfers
from ..transforms.vector_switch import hold_sample_matrix
from .base import HybridResponse, ResponseModel, Sinusoidal, UnstableLoopError, closed_loop_wanted
from .hybrid import hold_response

__all__ = ["LiftedModel", "lifted_model", "vector_switch_model", "characteristic_roots"]


@dataclass(frozen=True)
class LiftedModel(ResponseModel, Sinusoidal):
    """A lifted loop's response d/d_c: the solver of its held output's lifted vector, and the poles in p."""

    T: float                                   # the common period, s
    n_out: int                                 # phases of the computer that writes d
    solve: Callable[[np.ndarray], np.ndarray]  # b (F,) -> v (F, n_out) for d_c = e^{jbt}
    poles: np.ndarray                          # closed-loop poles in p = e^{sT}
    output: str
    input: str
    where: str
    hold: str = "zoh"

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.poles) < 1.0))

    def _require_stable(self):
        if not self.stable:
            raise UnstableLoopError(self.where, self.poles)

    def lifted(self, omega) -> np.ndarray:
        """The held values of one period of the steady state for d_c = e^{jbt}, shape (F, n_out):
        entry i is held on [mT + iT/n_out, mT + (i+1)T/n_out), times e^{jbmT}."""
        self._require_stable()
        return self.solve(np.atleast_1d(np.asarray(omega, dtype=float)))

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


def _sampled(omega: np.ndarray, T: float, n: int) -> np.ndarray:
    """W_{n*}(jb): e^{jbkT/n}, k = 0..n-1, the input's samples in one period (shape (F, n))."""
    return np.exp(1j * omega[:, None] * T * np.arange(n)[None, :] / n)


def lifted_model(AT: sp.Matrix, BT: sp.Matrix, p: sp.Symbol, T: float, poles, *, values: dict | None = None,
                 output: str = "D", input: str = "DC", where: str = "lifted loop") -> LiftedModel:
    """Compile A^T(p), B^T(p) (numeric after ``values``) into a :class:`LiftedModel`:
    v = [A^T]^{-1} B^T W_{n_in*}(jb) at p = e^{jbT}."""
    if AT.rows != AT.cols or BT.rows != AT.rows:
        raise ValueError(f"A^T must be square and B^T have its rows: got {AT.shape} and {BT.shape}")
    entries = lambda M: [[compiled(M[i, k], p, values=values) for k in range(M.cols)] for i in range(M.rows)]
    A, B, n_in = entries(AT), entries(BT), BT.cols

    def solve(omega):
        pp = np.exp(1j * omega * T)
        a = np.stack([np.stack([f(pp) for f in row], axis=-1) for row in A], axis=-2)
        b = np.stack([np.stack([f(pp) for f in row], axis=-1) for row in B], axis=-2)
        rhs = np.einsum("fik,fk->fi", b, _sampled(omega, T, n_in))
        return np.linalg.solve(a, rhs[..., None])[..., 0]

    return LiftedModel(float(T), AT.rows, solve, np.asarray(poles, dtype=complex), output, input, where)


def characteristic_roots(det: Callable[[np.ndarray], np.ndarray], delta: np.ndarray, radius: float = 2.0) -> np.ndarray:
    """Roots of chi(p) = det(p) Delta(p), a polynomial of Delta's degree (Delta's coefficients, highest
    first): chi sampled on |p| = ``radius`` and its coefficients taken by FFT; those above Delta's
    degree must vanish, which is checked (a det whose poles Delta does not clear is refused)."""
    order = len(delta) - 1
    points = max(32, 2 ** int(np.ceil(np.log2(order + 16))))
    circle = radius * np.exp(2j * np.pi * np.arange(points) / points)
    chi = det(circle) * np.polyval(delta, circle)
    coeffs = np.fft.fft(chi) / points / radius ** np.arange(points)   # chi(r w^k) = sum c_j r^j w^{jk}
    tail = np.max(np.abs(coeffs[order + 1:]))
    if tail > 1e-9 * np.max(np.abs(coeffs[:order + 1])):
        raise ValueError(f"det Delta(p) is not a polynomial of degree {order} (tail {tail:.1e})")
    roots = np.roots(coeffs[:order + 1][::-1])
    # the coefficients carry the rounding of the largest; Newton steps on chi itself (a finite
    # difference for chi') restore the digits of the small roots; the cluster of frame delays
    # at p ~ 0, a multiple root, is left as found
    chi_at = lambda q: det(q) * np.polyval(delta, q)
    simple = np.abs(roots) > 1e-3
    r = roots[simple]
    for _ in range(6):
        h = 1e-7 * np.maximum(1.0, np.abs(r))
        f0, f1 = chi_at(r), chi_at(r + h)
        step = np.where(f1 != f0, f0 * h / (f1 - f0), 0.0)
        r = r - step
    roots[simple] = r
    return roots


def vector_switch_model(cfg, transfers=None, output: str | None = None, input: str | None = None) -> LiftedModel:
    """A multirate configuration's d/d_c by vector switch decomposition (Sec. II.A; Case 4).

    Each computer's transfer matrix G_c(z_c) from the translator alone at its own frame time
    (:func:`derivations.loops.elements.computer_transfers`), lifted to the common period T by
    the polyphase identity [W_{n*} G W_n]^T_ik(p) = (1/n) sum_m G(zeta_m) zeta_m^{i-k} over the
    n roots zeta_m of zeta^n = p; reads between computers through the buffer registers of the
    hold-and-sample timing (:func:`derivations.transforms.vector_switch.hold_sample_matrix`);
    the lifted written vectors X solved from (I - sum L B) X = L W_{n*} d_c.  Closed-loop poles:
    :func:`characteristic_roots` of det(I - sum L B) times each computer's lifted denominator
    prod (p - q^{n_c}).  Shares nothing with the transition matrix but the parser and the model.
    """
    wanted = closed_loop_wanted(cfg) if output is None or input is None else None
    output, input = (output or wanted.output).upper(), (input or wanted.input).upper()
    transfers = transfers or computer_transfers(cfg)
    T = float(sp.N(cfg.timing.period, 30))
    phases = {c: ct.phases for c, ct in transfers.items()}
    G = {(c, w, r): factored(sp.sympify(expr).subs(cfg.values), _z)
         for c, ct in transfers.items() for (w, r), expr in ct.entries.items()}
    blocks, start = [], {}
    for c in transfers:
        for w in cfg.computers[c].writes:
            start[(c, w)] = sum(phases[q] for q, _ in blocks)
            blocks.append((c, w))
    size = sum(phases[c] for c, _ in blocks)
    writer = cfg.writer(output)
    if writer is None:
        raise InputError(cfg.where("transfer"), f"{output} is not written by any computer: the lifted loop's "
                                                "output is a written (held) variable")
    registers = {}
    for c, ct in transfers.items():
        for r, rd in ct.reads.items():
            if rd.source in transfers:
                B = hold_sample_matrix(phases[rd.source], phases[c], _p)
                registers[(c, r)] = sp.lambdify(_p, B, "numpy")

    def lift(rational, n, pp):
        """[W_{n*} G W_n]^T at the points pp (shape (F,)): shape (F, n, n)."""
        zeta = pp[:, None] ** (1.0 / n) * np.exp(2j * np.pi * np.arange(n) / n)[None, :]
        values = rational(zeta)
        d = np.arange(n)[:, None] - np.arange(n)[None, :]
        return np.einsum("fm,fmik->fik", values / n, zeta[:, :, None, None] ** d[None, None])

    def system(pp, sampled):
        F = len(pp)
        A = np.tile(np.eye(size, dtype=complex), (F, 1, 1))
        b = np.zeros((F, size), dtype=complex)
        for c, w in blocks:
            n, rows = phases[c], slice(start[(c, w)], start[(c, w)] + phases[c])
            for r, rd in transfers[c].reads.items():
                L = lift(G[(c, w, r)], n, pp)
                if rd.source in transfers:
                    Bq = np.stack([np.asarray(registers[(c, r)](q), dtype=complex) for q in pp])
                    cols = slice(start[(rd.source, r)], start[(rd.source, r)] + phases[rd.source])
                    A[:, rows, cols] -= L @ Bq
                elif r == input and sampled is not None:
                    b[:, rows] += np.einsum("fik,fk->fi", L, sampled(n))
        return A, b

    out = slice(start[(writer.name, output)], start[(writer.name, output)] + phases[writer.name])

    def solve(omega):
        pp = np.exp(1j * omega * T)
        A, b = system(pp, lambda n: _sampled(omega, T, n))
        return np.linalg.solve(A, b[..., None])[..., 0][:, out]

    delta = np.array([1.0 + 0j])
    for c in transfers:
        for q in merged_poles(G[key].poles for key in G if key[0] == c):
            delta = np.convolve(delta, [1.0, -(q ** phases[c])])
    poles = characteristic_roots(lambda pp: np.linalg.det(system(pp, None)[0]), delta)
    return LiftedModel(T, phases[writer.name], solve, poles, output, input,
                       cfg.where(f"transfer ({output}/{input}), vector switch decomposition"))
