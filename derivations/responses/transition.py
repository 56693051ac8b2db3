"""The transition-matrix route (Sec. IV.B; the seed's Volume Two): a configuration's sampled
system over one common period, built from its programs and timing, and its response.

The state S is every computer's memory (the variables it computes), every computer's
registers (the values it wrote at its latest frame start) and every plant's state x.  One
common period T (the least common multiple of the frame times, :mod:`derivations.program.timing`)
is walked event by event by the timing rules the event-driven simulator it is checked against
also follows (:mod:`derivations.program.timing`, one statement of them; issue 11 item 3): at a frame start the starting
computers write (registers <- memory), then read (an outside input's sample, a plant's
C x, another computer's register, or its memory for ``frame = "same"``) and execute their
statements, each a linear map of S; between events a plant moves exactly,
x <- e^{Ah} x + (int_0^h e^{At} dt) B u, its input u a register held by the DAC.  Hence

    S_{k+1} = Phi S_k + sum_j Gamma_j d_c(kT + tau_j),

tau_j the instants in [0, T) where d_c is read.  The closed-loop poles are the eigenvalues of
Phi (in p = e^{sT}); for d_c = e^{jbt} the steady state is S_k = p^k (pI - Phi)^{-1}
sum_j Gamma_j e^{jb tau_j}, p = e^{jbT}, and walking one period from it gives the output
d(kT + tau) = p^k g(tau), whose Fourier coefficients are the A_i + jB_i of Eq. 16 at
omega_i = b + 2 pi i/T:  (1/T) int_0^T g(tau) e^{-j omega_i tau} d tau, piece by piece (a held
register: constant, in closed form; a plant output C x: Gauss-Legendre quadrature of its exact
held-input trajectory, exact to rounding).  Every test frequency is walked at once (back substitutions
on Phi's Schur form, made once per model, then one matrix product per event), so the cost is linear
in the events per period and nearly flat in the number of frequencies.

It shares nothing with the residue route (translator, z-domain, vector switch) but the
FORTRAN parser, the configuration model and the one held-input plant
(:mod:`derivations.difference.held_plant`), and works for any commensurate frame times.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import scipy.linalg
import sympy as sp

from ..core.errors import InputError
from ..difference.held_plant import HeldPlant
from ..program.config import Configuration
from ..program.fortran import FortranName
from ..program.timing import frame_order, frame_times, resolve_variable
from .base import HybridResponse, ResponseModel, Sampled, Sinusoidal, UnstableLoopError, closed_loop_wanted

__all__ = ["TransitionModel", "transition_model"]


def _index(cfg: Configuration) -> dict:
    """State component -> position: ("mem"|"held", computer, variable), ("plant", output, k)."""
    keys = []
    for name, c in cfg.computers.items():
        keys += [(kind, name, v) for kind in ("mem", "held") for v in c.computed]
    for p in cfg.plant:
        order = len(p.denominator) - 1
        keys += [("plant", p.output, k) for k in range(order)]
    return {k: i for i, k in enumerate(keys)}


def _coefficients(asg, floats: dict[str, float]) -> dict[str, float]:
    """d target / d read for a statement affine in the variables it reads (parameters as values)."""
    expr = asg.value.xreplace({FortranName(k): sp.Float(v, 30) for k, v in floats.items()})
    names = [q for q in asg.reads if q not in floats]
    syms = [FortranName(q) for q in names]
    out = {}
    for q, sym in zip(names, syms):
        d = sp.diff(expr, sym)
        if d.free_symbols:
            raise InputError(asg.where, f"{asg.target} = {asg.text.strip()} is not linear in {q}: the "
                                        "transition matrix needs linear statements")
        out[q] = float(d)
    # a constant term (SMART's clock TIME = TIME + DT) drives the loop independently of d_c:
    # by superposition it adds nothing at the frequencies of d_c's response, so it is left out
    return out


@dataclass(frozen=True)
class TransitionModel(ResponseModel, Sinusoidal, Sampled):
    """A configuration's one-period map S -> Phi S + Gamma d_c and its readout (module docstring)."""

    T: float
    Phi: np.ndarray
    Gamma: np.ndarray                  # one column per input instant tau_j
    taus: np.ndarray
    steps: tuple                       # the period's walk: ("event", M, G, instants) and ("advance", h, P)
    readout: tuple                     # ("held", index) or ("plant", x indices, u index, HeldPlant)
    poles: np.ndarray
    output: str
    input: str
    hold: str
    where: str

    #: Poles on the unit circle allowed (an open-loop integrator compared with 1/s, Eqs. 12, 14):
    #: the steady state is then the particular solution, defined for every b with e^{jbT} not a pole.
    marginal: bool = False

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.poles) < 1.0))

    def _require_steady_state(self):
        if self.stable or (self.marginal and np.all(np.abs(self.poles) <= 1.0 + 1e-9)):
            return
        raise UnstableLoopError(self.where, self.poles)

    @functools.cached_property
    def _schur(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(U, Z, Phi): Phi = Z U Z^H, U upper triangular (the complex Schur form), and Phi as
        complex, computed once per model."""
        U, Z = scipy.linalg.schur(self.Phi, output="complex")
        return U, Z, self.Phi.astype(complex)

    def _steady(self, omega: np.ndarray) -> np.ndarray:
        """S_0 for d_c = e^{jbt}, one row per b of ``omega``: (pI - Phi) S_0 = sum_j Gamma_j e^{jb tau_j}.

        Solved on Phi's Schur form: (pI - U) y = Z^H r is triangular for every p at once, so a
        test frequency costs back substitutions (n^2) rather than a factorization of its own (n^3).
        Z is unitary and one step of refinement on the residual follows, so the normwise backward
        error is the LU solve's (or smaller) on every shipped configuration.  Every product is an
        elementwise sum in a fixed order, so a frequency's value does not depend on the others
        evaluated with it: a root finder refining a grid's bracket one point at a time sees the
        grid's values (a BLAS product's rounding changes with the batch's size and threads).
        """
        p = np.exp(1j * omega * self.T)
        rhs = (np.exp(1j * np.outer(omega, self.taus)) @ self.Gamma.T).T
        S = self._triangular(p, rhs)
        residual = rhs - (p * S - _product(self._schur[2], S))
        return (S + self._triangular(p, residual)).T

    def _triangular(self, p: np.ndarray, rhs: np.ndarray) -> np.ndarray:
        """(pI - Phi)^{-1} r for each column r of ``rhs`` and its p, by the Schur form's back substitution."""
        U, Z, _ = self._schur
        y = _product(Z.conj().T, rhs)           # Z^H r, one column per p
        for j in range(len(U) - 1, -1, -1):     # by columns of U: y_j, then its share of the rows above
            y[j] /= p - U[j, j]
            y[:j] += U[:j, j, None] * y[j]
        return _product(Z, y)

    def _segments(self, omega: np.ndarray):
        """(start, h, states) for each segment of the period, for d_c = e^{jbt} at every b of ``omega``
        at once: ``states[k]`` the state just after the segment's event for the k-th b."""
        S, t = self._steady(omega), 0.0
        for step in self.steps:
            if step[0] == "event":
                _, M, G, at = step
                S = S @ M.T + np.exp(1j * np.outer(omega, at)) @ G.T
            else:
                yield t, step[1], S
                S = S @ step[2].T
                t += step[1]

    def response(self, omega, aliases: int = 0) -> HybridResponse:
        """A_i + jB_i for i = -N..N at the test frequencies ``omega`` (rad/s), all at once.

        Raises
        ------
        UnstableLoopError
            an eigenvalue of Phi with |p| >= 1 (> 1 if :attr:`marginal`).
        """
        self._require_steady_state()
        if aliases < 0:
            raise ValueError(f"aliases must be >= 0, got {aliases}")
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        idx = np.arange(-aliases, aliases + 1)
        out = np.zeros((len(omega), len(idx)), dtype=complex)
        if len(omega):
            ws = omega[:, None] + 2 * np.pi * idx[None, :] / self.T
            for start, h, S in self._segments(omega):
                out += self._integrals(start, h, S, ws)
        return HybridResponse(omega, idx, out / self.T, self.T, self.output, self.input, self.hold)

    def _integrals(self, start: float, h: float, S: np.ndarray, ws: np.ndarray) -> np.ndarray:
        """int_start^{start+h} g(tau) e^{-j w tau} d tau on one segment, for each test frequency's
        state (rows of ``S``) and each of its frequencies w (the row of ``ws``).

        A held register is constant on the segment: the integral in closed form.  A plant output
        C x(tau) is C e^{K tau} [x; u] with K = [[A, B], [0, 0]] (the held input), an entire
        function of tau: integrated by Gauss-Legendre quadrature on [0, h], its nodes' propagators
        exact (:meth:`~derivations.difference.held_plant.HeldPlant.propagator`) and as many nodes as
        make the rule exact to rounding (:func:`_quadrature`).  Van Loan's block exponential, one per
        frequency, gives the same to rounding (tests/responses/test_transition.py) at a thousand times the cost.
        """
        shift = np.exp(-1j * ws * start)
        if self.readout[0] == "held":
            v = S[:, self.readout[1]][:, None]
            with np.errstate(divide="ignore", invalid="ignore"):
                piece = np.where(ws == 0, h, (1 - np.exp(-1j * ws * h)) / (1j * np.where(ws == 0, 1, ws)))
            return v * shift * piece
        _, xs, u, plant = self.readout
        nodes, weights = _quadrature(h, float(np.max(np.abs(ws))) + _norm(plant))
        rows = np.array([plant.C[0] @ np.hstack(plant.propagator(q)) for q in nodes])   # C e^{K tau_i}, (nodes, m + 1)
        y = S[:, [*xs, u]] @ rows.T                                       # C x(tau_i) per b, (b, nodes)
        kernel = np.exp(-1j * ws[..., None] * nodes) * weights            # (b, alias, nodes)
        return shift * np.einsum("fai,fi->fa", kernel, y)

    def sampled(self, omega) -> np.ndarray:
        """d(kT)/d_c(kT) for d_c = e^{jbt}: the output just after the period's first frame start,
        the sampled response the seed compares in Eqs. 12 and 14 (no hold), at each ``omega``.

        Raises
        ------
        UnstableLoopError
            an eigenvalue of Phi with |p| >= 1 (> 1 if :attr:`marginal`).
        """
        self._require_steady_state()
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        _, _, S = next(self._segments(omega))
        if self.readout[0] == "held":
            return S[:, self.readout[1]].astype(complex)
        _, xs, _, plant = self.readout
        return (S[:, list(xs)] @ plant.C[0]).astype(complex)

    def sinusoid(self, omega: float, t) -> np.ndarray:
        """The steady state d(t) for d_c = sin(bt), exact at every t."""
        t = np.asarray(t, dtype=float)
        segments = [(start, h, S[0]) for start, h, S in self._segments(np.array([float(omega)]))]
        starts = np.array([q[0] for q in segments])
        k, tau = np.divmod(t, self.T)
        # a sample at a segment's start belongs to it (after the event), rounded so that t = kT lands there
        k = np.round(k + np.round(tau / self.T, 12) // 1).astype(int)
        tau = np.round(t - k * self.T, 12)
        which = np.searchsorted(np.round(starts, 12), tau, side="right") - 1
        out = np.empty(t.shape)
        for n, (seg, kk, s) in enumerate(zip(which, k, tau)):
            start, h, S = segments[seg]
            if self.readout[0] == "held":
                g = S[self.readout[1]]
            else:
                _, xs, u, plant = self.readout
                Phi, Gamma = plant.propagator(s - start)
                g = plant.C[0] @ (Phi @ S[list(xs)] + Gamma[:, 0] * S[u])
            out[n] = np.imag(g * np.exp(1j * omega * kk * self.T))
        return out


def _product(A: np.ndarray, X: np.ndarray) -> np.ndarray:
    """A X, column by column of A in order: each entry a sum in a fixed order, whatever the number of
    columns of X (:meth:`TransitionModel._steady`: a frequency's value independent of the batch)."""
    out = np.zeros((A.shape[0], X.shape[1]), dtype=complex)
    for j in range(A.shape[1]):
        out += A[:, j, None] * X[j]
    return out


def _norm(plant: HeldPlant) -> float:
    """||K||_1 of the held plant's K = [[A, B], [0, 0]]: with |w| it bounds how fast the integrand
    C e^{K tau} e^{-j w tau} turns."""
    return float(np.linalg.norm(plant._augmented, 1))


def _quadrature(h: float, rate: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes on [0, h] and their weights for an integrand e^{X tau} with ||X|| <= ``rate``.

    On [-1, 1] the integrand is e^{beta x}-like with beta = rate h / 2; the n-point rule's error for
    it falls as (e beta / 4n)^{2n}: n = beta + 16 puts it below 1e-30 for every beta (1e-29 at
    beta = 30, an alias beyond the fifth), far under the double-precision rounding of the nodes'
    values.
    """
    n = int(np.ceil(rate * h / 2)) + 16
    x, w = _legendre(n)
    return h * (1 + x) / 2, w * h / 2


@functools.lru_cache(maxsize=64)
def _legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(n)


def _event_map(cfg, index, starting, floats, plants, input_name):
    """(M, g): the state after the frame starts of ``starting`` is M S + g d_c (writes, reads, statements)."""
    n = len(index)
    skews = sorted({float(rd.skew) for name in starting for var, rd in cfg.computers[name].reads.items()
                    if rd.source == "outside" and var == input_name} | {0.0})
    M, g = np.eye(n), np.zeros((n, len(skews)))   # g: one column per instant d_c is read at

    def assign(target, row, coeff):
        nonlocal M, g
        new_M, new_g = M.copy(), g.copy()
        new_M[target], new_g[target] = row @ M, row @ g + coeff
        M, g = new_M, new_g

    for name in starting:                       # writes first: last frame's values
        for v in cfg.computers[name].computed:
            row = np.zeros(n)
            row[index[("mem", name, v)]] = 1.0
            assign(index[("held", name, v)], row, 0.0)
    for name in frame_order(cfg, starting):
        c = cfg.computers[name]
        latched = {}
        for var, rd in c.reads.items():
            row, coeff = np.zeros(n), np.zeros(len(skews))
            if rd.source == "outside":
                if var == input_name:
                    coeff[skews.index(float(rd.skew))] = 1.0
            elif rd.source == "plant":
                xs, u, plant = plants[var]
                # the output rd.skew after the frame start (0: at it), its DAC input as written at it
                Phi, Gamma = plant.propagator(float(rd.skew))
                row[list(xs)] = plant.C[0] @ Phi
                row[u] += plant.C[0] @ Gamma[:, 0]
            else:
                row[index[("mem" if rd.same_frame else "held", rd.source, var)]] = 1.0
            latched[var] = (row, coeff)
        for asg in c.assignments:
            row, coeff = np.zeros(n), np.zeros(len(skews))
            for q, a in _coefficients(asg, floats).items():
                if q in latched:
                    row, coeff = row + a * latched[q][0], coeff + a * latched[q][1]
                else:
                    row[index[("mem", name, q)]] += a
            assign(index[("mem", name, asg.target)], row, coeff)
    return M, g, skews


def transition_model(cfg: Configuration, output: str | None = None, input: str | None = None) -> TransitionModel:
    """The one-period map of ``cfg`` from its programs and timing, for ``output``/``input``
    (defaults: the closed loop, :func:`~derivations.responses.hybrid.closed_loop_wanted`)."""
    wanted = closed_loop_wanted(cfg) if output is None or input is None else None
    output = (output or wanted.output).upper()
    input = (input or wanted.input).upper()
    if cfg.timing.period is None:
        raise InputError(cfg.where("computer"), "frame times are not commensurate: there is no common period")
    index = _index(cfg)
    n = len(index)
    floats = {name: float(sp.N(q.value, 30)) for name, q in cfg.parameters.items()}
    plants = {}   # output -> (its state's positions, its DAC register's position, the held plant)
    for p in cfg.plant:
        plant = HeldPlant(p.numerator, p.denominator)
        xs = tuple(index[("plant", p.output, k)] for k in range(plant.order))
        plants[p.output] = (xs, index[("held", cfg.writer(p.input).name, p.input)], plant)
    periods = frame_times(cfg)
    if not all(isinstance(q, Fraction) for q in periods.values()):
        raise InputError(cfg.where("computer"), "the frame times must be rational numbers for the transition matrix")
    period = Fraction(str(cfg.timing.period))
    instants = sorted({k * Tc for Tc in periods.values() for k in range(int(period / Tc))})
    steps, taus, seen = [], [], []          # seen: the map from S_k to the state on each segment
    Phi, Gamma = np.eye(n), np.zeros((n, 0))
    for e, t0 in enumerate(instants):
        starting = [name for name, Tc in periods.items() if (t0 / Tc).denominator == 1]
        M, g, skews = _event_map(cfg, index, starting, floats, plants, input)
        at = [float(t0) + q for q in skews]
        steps.append(("event", M, g, np.array(at)))
        Phi, Gamma = M @ Phi, np.column_stack([M @ Gamma, g])
        taus += at
        seen.append(Phi)
        h = float((instants[e + 1] if e + 1 < len(instants) else period) - t0)
        P = np.eye(n)
        for xs, u, plant in plants.values():
            Phi_h, Gamma_h = plant.propagator(h)
            P[np.ix_(xs, xs)] = Phi_h
            P[list(xs), u] = Gamma_h[:, 0]
        steps.append(("advance", h, P))
        Phi, Gamma = P @ Phi, P @ Gamma
    owner, name = resolve_variable(cfg, output)
    if owner == "plant":
        xs, u, plant = plants[name]
        readout, hold, read = ("plant", xs, u, plant), "plant", [*xs, u]
    else:
        readout, hold = ("held", index[("held", owner, name)]), "zoh"
        read = [readout[1]]
    keep = _relevant(Phi, Gamma, [Q[read] for Q in seen])
    poles = np.linalg.eigvals(Phi[np.ix_(keep, keep)]) if keep else np.zeros(0, dtype=complex)
    return TransitionModel(float(period), Phi, Gamma, np.array(taus), tuple(steps), readout,
                           poles, output, input, hold, cfg.where(f"transfer ({output}/{input})"))


def _relevant(Phi: np.ndarray, Gamma: np.ndarray, readouts: list[np.ndarray]) -> list[int]:
    """The state components both driven by d_c and seen in the output, by the structure of the maps.

    Others (SMART's clock TIME, a computer's unused memory) cannot move the response to d_c;
    their eigenvalues (TIME's is 1) are not the closed loop's poles.
    """
    nz = Phi != 0
    reach = set(np.flatnonzero(np.any(Gamma != 0, axis=1)))
    frontier = list(reach)
    while frontier:
        j = frontier.pop()
        for i in np.flatnonzero(nz[:, j]):
            if i not in reach:
                reach.add(i)
                frontier.append(i)
    seen = set(np.flatnonzero(np.any(np.vstack(readouts) != 0, axis=0)))
    frontier = list(seen)
    while frontier:
        i = frontier.pop()
        for j in np.flatnonzero(nz[i]):
            if j not in seen:
                seen.add(j)
                frontier.append(j)
    return sorted(int(q) for q in reach & seen)
