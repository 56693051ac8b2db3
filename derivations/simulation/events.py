"""An event-driven simulator of a configuration: programs at their real frame times, plants exact.

The independent route to the hybrid responses (Eqs. 16-19): it shares the FORTRAN parser
and the configuration model (:mod:`derivations.program`) and nothing of the
transfer-function side -- no difference equations, residues, z-domain or interconnection.

Timing (the seed's idealized timing, Sec. II.D, Fig. 11; the same rules as the translator,
:mod:`derivations.program.config`; the frame times, the order of computers starting together and
the naming of a recorded variable are :mod:`derivations.program.timing`'s, which the transition
matrix it checks follows too):

* Each computer has its own frame clock: an event queue holds every computer's next frame
  start k T_c (exact rationals when T_c is rational, so that frames of different computers
  that coincide do coincide).  Nothing in the loop assumes one rate.
* At a frame start a computer first *writes*: its output registers (``writes``) and the
  values held for display take the values computed in its previous frame.  All computers
  whose frames start at that instant write before any of them reads.
* It then *reads*: an outside input is the given function of time at that instant; a plant
  output is sampled (ADC); a variable from another computer is that computer's register
  (its latest write), or, for ``frame = "same"``, the value the writer computes in its frame
  at this instant (the writer runs first).
* A read with a skew (``{ from = "plant", skew = 0.000224 }``, data skew, Sec. II.C) is made
  that many seconds after the frame start: the outside input at t + skew, the plant's
  output propagated over the skew with its DAC input as it is at the frame start.
* It then executes its subroutines statement by statement (instantaneously; all variables
  start at 0.0).  Its results are seen by others only at its next frame start.
* A plant path G(s) is a state-space realization (:func:`scipy.signal.tf2ss`) propagated
  exactly between events, x(t + h) = e^{Ah} x + (int_0^h e^{At} dt) B u (Van Loan's block
  matrix exponential, :func:`scipy.linalg.expm`), its input u the writer's register held
  by the DAC (zero-order hold).

Outputs: a plant output is the continuous C x(t); a computer's variable is the value its
computer last wrote (held: piecewise constant, right-continuous, so at a frame start it is
the new value).  Values can be recorded at given instants, and exact integrals
int d(t) e^{-jbt} dt over windows accumulated for projections: a held value piece by
piece in closed form, a plant output by the block exponential of Van Loan's kind
[[A - jbI, B, 0], [0, -jb, 0], [C, 0, 0]].

:func:`steady_state_gain` drives the outside input with cos(bt), b = 2 pi p/(q T), lets the
transient decay, and projects the output onto e^{jbt} over whole multiples of q T, where
the aliases b + 2 pi i/T and the image -b are orthogonal to e^{jbt}: the fundamental
A_0 + jB_0 of Eq. 16 is twice the mean of d(t) e^{-jbt} over the window.
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Callable, Sequence

import numpy as np
import scipy.linalg
import scipy.signal
import sympy as sp

from ..core.errors import InputError
from ..program.config import Computer, Configuration
from ..program.fortran import FortranName
# the timing rules shared with the transition matrix, which is checked against this simulator
from ..program.timing import frame_order, frame_times, resolve_variable

__all__ = ["Projection", "SimulationResult", "NotSteadyError", "simulate", "steady_state_gain",
           "commensurate", "test_frequency", "frame_times", "frame_order", "resolve_variable"]


class NotSteadyError(RuntimeError):
    """Successive projection windows disagree: the run has not reached a steady state
    (the loop may be unstable, or the settling time too short)."""


@dataclass(frozen=True)
class Projection:
    """int_{start}^{stop} variable(t) e^{-j omega t} dt, accumulated exactly during a run."""

    variable: str
    omega: float
    start: float
    stop: float


@dataclass
class SimulationResult:
    """What :func:`simulate` recorded."""

    instants: np.ndarray
    samples: dict[str, np.ndarray]        # variable -> values at ``instants``
    integrals: list[complex]              # one per Projection, in order
    frames: dict[str, int]                # computer -> frames executed


def _floats(cfg: Configuration) -> dict[str, float]:
    return {name: float(sp.N(p.value, 30)) for name, p in cfg.parameters.items()}


class _Computer:
    """One processor: memory, compiled statements, registers written at frame start."""

    def __init__(self, computer: Computer, floats: dict[str, float]):
        self.spec = computer
        self.memory = {name: 0.0 for name in computer.computed}
        self.held = dict(self.memory)      # values written at the latest frame start
        self.statements = []
        for asg in computer.assignments:
            reads = [q for q in asg.reads if q not in floats]
            expr = asg.value.xreplace({FortranName(k): sp.Float(v, 30) for k, v in floats.items()})
            func = sp.lambdify([FortranName(q) for q in reads], expr, modules="math", dummify=True)
            self.statements.append((asg.target, tuple(reads), func))

    def write(self):
        self.held = dict(self.memory)

    def execute(self, latched: dict[str, float]):
        memory = self.memory
        for target, reads, func in self.statements:
            memory[target] = float(func(*[latched[q] if q in latched else memory[q] for q in reads]))


class _Plant:
    """A continuous path G(s): state-space, propagated exactly with its input held."""

    def __init__(self, path):
        self.path = path
        A, B, C, D = scipy.signal.tf2ss(path.numerator, path.denominator)
        self.A, self.B, self.C = A, B[:, 0], C[0]
        self.m = A.shape[0]
        self.x = np.zeros(self.m)
        self._steps: dict = {}
        self._integrals: dict = {}

    def output(self, after: float = 0.0, u: float = 0.0) -> float:
        """C x now, or ``after`` seconds later with the input held at ``u`` (a skewed read)."""
        if after == 0:
            return float(self.C @ self.x)
        Ad, Bd = self._step(after)
        return float(self.C @ (Ad @ self.x + Bd * u))

    def _step(self, h: float):
        # frame starts are exact rationals rounded to floats: their differences agree to an ulp
        key = h = round(h, 13)
        if key not in self._steps:
            m = self.m
            block = np.zeros((m + 1, m + 1))
            block[:m, :m], block[:m, m] = self.A, self.B
            E = scipy.linalg.expm(block * h)
            self._steps[key] = (E[:m, :m], E[:m, m])
        return self._steps[key]

    def integral(self, h: float, omega: float, u: float, t0: float) -> complex:
        """int_0^h C x(t0 + tau) e^{-j omega (t0 + tau)} d tau from the present state."""
        key = (round(h, 13), omega)
        h = key[0]
        if key not in self._integrals:
            m = self.m
            M = np.zeros((m + 2, m + 2), dtype=complex)
            M[:m, :m] = self.A - 1j * omega * np.eye(m)
            M[:m, m] = self.B
            M[m, m] = -1j * omega
            M[m + 1, :m] = self.C
            self._integrals[key] = scipy.linalg.expm(M * h)[m + 1, :m + 1]
        row = self._integrals[key]
        return complex(np.exp(-1j * omega * t0) * (row[:self.m] @ self.x + row[self.m] * u))

    def advance(self, h: float, u: float):
        Ad, Bd = self._step(h)
        self.x = Ad @ self.x + Bd * u


def simulate(cfg: Configuration, until: float, inputs: dict[str, Callable[[float], float]] | None = None, *,
             record: Sequence[str] = (), instants=(), projections: Sequence[Projection] = ()) -> SimulationResult:
    """Run ``cfg`` from rest for 0 <= t <= ``until`` seconds.

    Parameters
    ----------
    inputs : outside input name -> function of time (s), sampled at the reader's frame starts;
        missing inputs are 0.
    record, instants : variables (plant outputs, computers' variables; ``COMPUTER.NAME`` when
        several compute it) recorded at the given instants (after the frame starts there).
    projections : exact integrals int variable(t) e^{-j omega t} dt over [start, stop].
    """
    inputs = {k.upper(): v for k, v in (inputs or {}).items()}
    unknown = set(inputs) - set(cfg.outside_inputs)
    if unknown:
        raise InputError(cfg.where("computer"), f"{', '.join(sorted(unknown))}: not an outside input "
                                                f"({', '.join(cfg.outside_inputs) or 'none'})")
    floats = _floats(cfg)
    machines = {name: _Computer(c, floats) for name, c in cfg.computers.items()}
    plants = {p.output: _Plant(p) for p in cfg.plant}
    drivers = {y: cfg.writer(p.path.input).name for y, p in plants.items()}
    periods = frame_times(cfg)
    # data skew (Sec. II.C): a read made after its frame start; the frame's computation follows
    # its reads, its results are written at the next frame start as without skew
    skews = {rd.key: float(rd.skew) for c in cfg.computers.values() for rd in c.reads.values()}
    queue = [(Fraction(0) if isinstance(T, Fraction) else 0.0, 0, name) for name, T in periods.items()]
    heapq.heapify(queue)
    counts = {name: 0 for name in machines}
    where = {v: resolve_variable(cfg, v) for v in list(record) + [p.variable for p in projections]}
    instants = np.sort(np.asarray(instants, dtype=float))
    samples = {v: np.zeros(len(instants)) for v in record}
    integrals = [0j] * len(projections)
    breaks = sorted({float(q) for p in projections for q in (p.start, p.stop)} | {float(until)})
    bi = ri = 0
    now = 0.0

    def dac(y):
        return machines[drivers[y]].held[plants[y].path.input]

    def value(v):
        owner, name = where[v]
        return plants[name].output() if owner == "plant" else machines[owner].held[name]

    def advance(target: float):
        nonlocal now
        h = target - now
        if h <= 0:
            return
        for j, p in enumerate(projections):
            lo, hi = max(now, p.start), min(target, p.stop)
            if hi <= lo:
                continue
            owner, name = where[p.variable]
            if owner == "plant":
                # breakpoints include the window's ends, so the piece is [now, target]
                integrals[j] += plants[name].integral(h, p.omega, dac(name), now)
            else:
                c = machines[owner].held[name]
                integrals[j] += c * (h if p.omega == 0 else
                                     (np.exp(-1j * p.omega * lo) - np.exp(-1j * p.omega * hi)) / (1j * p.omega))
        for y, plant in plants.items():
            plant.advance(h, dac(y))
        now = target

    while True:
        t_frame = float(queue[0][0])
        while bi < len(breaks) and breaks[bi] <= now:
            bi += 1
        t_next = min(t_frame, breaks[bi] if bi < len(breaks) else math.inf,
                     instants[ri] if ri < len(instants) else math.inf, float(until))
        advance(t_next)
        if t_frame == now and now <= until:
            start = queue[0][0]
            starting = []
            while queue and queue[0][0] == start:
                _, k, name = heapq.heappop(queue)
                starting.append(name)
                heapq.heappush(queue, (start + periods[name], k + 1, name))
            for name in starting:              # writes first: last frame's values
                machines[name].write()
            for name in frame_order(cfg, starting):
                latched = {}
                for var, rd in cfg.computers[name].reads.items():
                    if rd.source == "outside":
                        f = inputs.get(var)
                        latched[var] = float(f(now + skews[rd.key])) if f is not None else 0.0
                    elif rd.source == "plant":
                        latched[var] = plants[var].output(skews[rd.key], dac(var))
                    elif rd.same_frame:
                        latched[var] = machines[rd.source].memory[var]
                    else:
                        latched[var] = machines[rd.source].held[var]
                machines[name].execute(latched)
                counts[name] += 1
        while ri < len(instants) and instants[ri] <= now:
            for v in record:
                samples[v][ri] = value(v)
            ri += 1
        if now >= until:
            break
    return SimulationResult(instants, samples, integrals, counts)


def commensurate(omega: float, T: float, max_q: int = 10000) -> tuple[int, int]:
    """(p, q) with omega = 2 pi p/(q T) (to 1e-12 relative), q <= max_q, and -omega not an
    alias of omega (2p/q not an integer); otherwise ValueError."""
    r = Fraction(omega * T / (2 * math.pi)).limit_denominator(max_q)
    if r <= 0 or abs(float(r) - omega * T / (2 * math.pi)) > 1e-12 * omega * T:
        raise ValueError(f"omega = {omega} rad/s is not 2 pi p/(q T) with q <= {max_q}: use test_frequency(p, q, T)")
    if (2 * r).denominator == 1:
        raise ValueError(f"omega = {omega} rad/s is a multiple of pi/T: -omega is one of its aliases")
    return r.numerator, r.denominator


def test_frequency(p: int, q: int, T: float) -> float:
    """b = 2 pi p/(q T), a frequency whose aliases are orthogonal over q T."""
    return 2 * math.pi * p / (q * T)


test_frequency.__test__ = False  # not a pytest test


def steady_state_gain(cfg: Configuration, omega, output: str, input: str, *, settle: float,
                      periods: int = 1, rtol: float = 1e-9, atol: float = 1e-13) -> np.ndarray:
    """The fundamental A_0 + jB_0 of ``output``'s response to ``input`` = cos(bt) at each b.

    The run lasts ``settle`` seconds plus two windows of ``periods`` x q T each; the
    projection (2/W) int d(t) e^{-jbt} dt is taken over both, and if they differ by more
    than ``rtol`` relative plus ``atol`` (the input's amplitude is 1: far below the loop's gain, the
    rounding of the plant's state, not the transient, sets the floor) the run has not settled
    (:class:`NotSteadyError`).
    """
    Ts = sorted(set(frame_times(cfg).values()))
    out = []
    for b in np.atleast_1d(np.asarray(omega, dtype=float)):
        # the window: whole periods of every computer's frame and of e^{jbt} (exact where rational)
        W = periods * max(commensurate(b, float(Tc))[1] * Tc for Tc in Ts)
        t0 = math.ceil(settle / float(Ts[0])) * Ts[0]
        projs = [Projection(output, b, float(t0), float(t0 + W)),
                 Projection(output, b, float(t0 + W), float(t0 + 2 * W))]
        W = float(W)
        res = simulate(cfg, projs[-1].stop, {input: lambda t, b=b: math.cos(b * t)}, projections=projs)
        first, second = (2 * q / W for q in res.integrals)
        if abs(second - first) > rtol * abs(second) + atol:
            raise NotSteadyError(f"{cfg.name}: the response at {b} rad/s changed by "
                                 f"{abs(second - first) / abs(second):.3g} relative between two windows of "
                                 f"{W:.6g} s after {float(t0):.6g} s: not a steady state")
        # the second window: a later start only lets the transient decay further
        out.append(second)
    return np.array(out)
