"""Fidelity metrics of a simulated loop (Sec. IV.A), as data.

Each metric is computed from the hybrid response (:mod:`derivations.responses.hybrid`,
Eqs. 16-17) or from the translator's discrete transfer functions:

:func:`alias_attenuation`
    "graininess" (Sec. IV.A): |A_{+1}| and |A_{-1}| relative to |A_0| in dB at stated b,
    positive when the alias is below the fundamental; also the absolute levels in dB.
:func:`effective_delay`
    the effective loop delay from the initial phase roll-off up to 180 deg (Sec. IV.A).
:func:`mismatch`
    amplitude (dB) and phase (deg) of the fundamental against a reference over a band: another
    configuration (Cases 2-3 against Case 1) or a continuous transfer function num/den in s.
:func:`stability`
    the closed-loop poles (roots of the denominators of every wanted transfer function
    without a cut) and their largest magnitude.
:func:`loop_margins`
    for each declared open loop (a wanted ``output/(input - cut)`` whose cut opens the reads of
    ``output`` itself, as Case 1's G_1 (GM_0)^T), the gain and phase margins of L(e^{jwT}) and
    their crossover frequencies, on 0 < w <= pi/T.
:func:`delay_against_standards`
    an excess delay (the delay a simulator adds to the system it simulates) against the
    transport-delay limits of ``data/simulator_standards.toml`` (FAA 14 CFR Part 60, as usually
    cited); a negative excess delay is a lead, which a limit on a lag does not judge.
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import scipy.optimize
import sympy as sp

from ..core.errors import InputError
from ..core.symbols import z as _z
from ..program.config import Configuration
from ..core.numeric import factored, merged_poles
from .hybrid import HybridModel, closed_loop_wanted

__all__ = ["AliasAttenuation", "EffectiveDelay", "Mismatch", "Stability", "Margins", "StandardVerdict",
           "alias_attenuation", "effective_delay", "mismatch", "stability", "loop_margins", "margins",
           "continuous_reference", "load_standards", "delay_against_standards", "STANDARDS_FILE"]

STANDARDS_FILE = Path(__file__).with_name("data") / "simulator_standards.toml"
_GRID = 4000


def _db(x) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return 20 * np.log10(np.abs(x))


# --------------------------------------------------------------------------- aliases

@dataclass(frozen=True)
class AliasAttenuation:
    """First aliases at the test frequencies b (rad/s); dB levels of d/d_c and attenuations."""

    omega: np.ndarray
    fundamental_db: np.ndarray     # 20 log10 |A_0|
    plus_db: np.ndarray            # 20 log10 |A_{+1}|
    minus_db: np.ndarray           # 20 log10 |A_{-1}|
    plus_attenuation_db: np.ndarray   # 20 log10 |A_0|/|A_{+1}| (positive: alias below the fundamental)
    minus_attenuation_db: np.ndarray

    @property
    def attenuation_db(self) -> np.ndarray:
        """The smaller of the two attenuations: the nearer first alias."""
        return np.minimum(self.plus_attenuation_db, self.minus_attenuation_db)


def alias_attenuation(model: HybridModel, omega) -> AliasAttenuation:
    """First-alias attenuation at ``omega`` (Sec. IV.A: "the first alias was down more than 120 db")."""
    r = model.response(omega, 1)
    f, p, m = _db(r.fundamental), _db(r.alias(1)), _db(r.alias(-1))
    return AliasAttenuation(r.omega, f, p, m, f - p, f - m)


# --------------------------------------------------------------------------- phase and delay

def continuous_reference(num, den) -> Callable[[np.ndarray], np.ndarray]:
    """A continuous reference transfer function num(s)/den(s) (float coefficients, highest power
    first) as a function of omega (rad/s): the system being simulated."""
    num, den = np.asarray(num, dtype=float), np.asarray(den, dtype=float)
    if num.ndim != 1 or den.ndim != 1 or not len(den) or not np.any(den):
        raise InputError("reference", "expected numerator and denominator coefficient lists in s")
    return lambda w: np.polyval(num, 1j * np.asarray(w, dtype=float)) / np.polyval(den, 1j * np.asarray(w, dtype=float))


def _reference(reference):
    if reference is None:
        return None
    if isinstance(reference, HybridModel):
        return lambda w: reference.response(w).fundamental
    if callable(reference):
        return reference
    num, den = reference
    return continuous_reference(num, den)


def _ratio(model: HybridModel, reference, own=None):
    """omega -> the fundamental of d/d_c, over the reference's response if there is one (``own``:
    the fundamental's function, if the caller already has one)."""
    own = own or (lambda w: model.response(w).fundamental)
    ref = _reference(reference)
    if ref is None:
        return own
    return lambda w: own(w) / ref(w)


def _on_grids(f):
    """``f`` (a function of an omega array) remembering its values per grid: :func:`effective_delay`
    asks for the fundamental on the same dense grid twice (alone and over the reference)."""
    values: dict[bytes, np.ndarray] = {}

    def g(w):
        w = np.asarray(w, dtype=float)
        key = w.tobytes() + str(w.shape).encode()
        if key not in values:
            values[key] = f(w)
        return values[key].copy()
    return g


@dataclass(frozen=True)
class EffectiveDelay:
    """The effective loop delay (s) and how it was measured (see :func:`effective_delay`)."""

    delay: float               # tau_e, s: minus the fitted slope of the unwrapped phase
    initial: float             # -d(phase)/d(omega) at the lowest grid frequency, s
    omega_180: float | None    # first frequency where d/d_c's phase reaches -180 deg (None: not below pi/T)
    band: tuple[float, float]  # the fit's band, rad/s
    relative: bool             # phase taken relative to a reference


def _first_180(F, T: float):
    """(omega_180 or None, dense grid, unwrapped phase on it) for the function of omega F."""
    nyquist = np.pi / T
    grid = np.geomspace(1e-4 * nyquist, nyquist, _GRID)
    phase = np.unwrap(np.angle(F(grid)))
    # continue from the branch nearest 0 as omega -> 0 (a ratio to a reference may start at 2 pi k)
    phase -= 2 * np.pi * np.round(phase[0] / (2 * np.pi))
    below = np.nonzero(phase <= -np.pi)[0]
    if not len(below):
        return None, grid, phase
    k = below[0]
    if k == 0:
        return float(grid[0]), grid, phase
    lo, hi, anchor = grid[k - 1], grid[k], phase[k - 1]
    f_lo = F(np.array([lo]))[0]
    w = scipy.optimize.brentq(lambda w: anchor + np.angle(F(np.array([w]))[0] / f_lo) + np.pi, lo, hi,
                              xtol=1e-14 * hi)
    return float(w), grid, phase


def effective_delay(model: HybridModel, reference=None, *, points: int = 200) -> EffectiveDelay:
    """Effective loop delay from the initial phase slope (Sec. IV.A).

    Definition.  phi(omega) is the unwrapped phase (rad) of the fundamental A_0 + jB_0 of
    d/d_c, or with ``reference`` (a :class:`HybridModel`, a callable of omega, or (num, den)
    in s) of the fundamental divided by the reference, continued from omega -> 0 on a grid
    of 4000 points geometric from 1e-4 pi/T to pi/T.  The band is the loop's initial phase
    roll-off: 0 < omega <= omega_180, the lowest frequency where the phase of d/d_c itself
    reaches -180 deg (bracketed on the grid, refined by Brent's method), or pi/T if it does
    not; with a reference, also not beyond the first -180 deg of the ratio's phase.  tau_e
    (``delay``) is minus the slope of the least-squares straight line
    phi = phi_0 - tau_e omega through ``points`` equally spaced frequencies on that band;
    ``initial`` is the group delay -d phi/d omega at the grid's lowest frequency (central
    difference).  Without a reference tau_e includes the closed loop's own lag (its
    dynamics); against the system simulated (a reference) it is the simulator's excess delay.
    """
    own = _on_grids(lambda w: model.response(w).fundamental)
    F = _ratio(model, reference, own)
    w180, _, _ = _first_180(own, model.T)
    end = w180 if w180 is not None else np.pi / model.T
    grid, phase = None, None
    if reference is not None:
        r180, grid, phase = _first_180(F, model.T)
        end = min(end, r180) if r180 is not None else end
    else:
        _, grid, phase = _first_180(F, model.T)
    w = np.linspace(end / points, end, points)
    phi = np.unwrap(np.angle(F(w)))
    phi -= 2 * np.pi * np.round((phi[0] - np.interp(w[0], grid, phase)) / (2 * np.pi))
    slope = np.polyfit(w, phi, 1)[0]
    h = grid[0] * 1e-3
    g = np.angle(F(np.array([grid[0] + h]))[0] / F(np.array([grid[0] - h]))[0]) / (2 * h)
    return EffectiveDelay(float(-slope), float(-g), w180, (float(w[0]), float(end)), reference is not None)


@dataclass(frozen=True)
class Mismatch:
    """The fundamental against a reference over a band: 20 log10 |F/F_ref| and arg(F/F_ref)."""

    omega: np.ndarray
    amplitude_db: np.ndarray
    phase_deg: np.ndarray          # wrapped to (-180, 180]
    band: tuple[float, float]

    @property
    def max_amplitude_db(self) -> float:
        return float(self.amplitude_db[np.argmax(np.abs(self.amplitude_db))])

    @property
    def max_phase_deg(self) -> float:
        return float(self.phase_deg[np.argmax(np.abs(self.phase_deg))])


def mismatch(model: HybridModel, reference, band: tuple[float, float], points: int = 200) -> Mismatch:
    """Amplitude and phase mismatch of ``model`` against ``reference`` (a :class:`HybridModel`,
    a callable of omega, or (num, den) in s) on ``points`` frequencies geometric over ``band``."""
    lo, hi = band
    if not (0 < lo < hi):
        raise InputError("band", f"expected 0 < low < high rad/s, got {band}")
    w = np.geomspace(lo, hi, points)
    ratio = _ratio(model, reference)(w)
    phase = np.angle(ratio, deg=True)
    phase = np.where(phase <= -180.0, phase + 360.0, phase)   # (-180, 180]
    return Mismatch(w, _db(ratio), phase, (float(lo), float(hi)))


# --------------------------------------------------------------------------- stability

@dataclass(frozen=True)
class Stability:
    """Closed-loop poles (z-plane) and their largest magnitude."""

    poles: np.ndarray
    largest: float

    @property
    def stable(self) -> bool:
        return self.largest < 1.0

    @property
    def outside(self) -> np.ndarray:
        return self.poles[np.abs(self.poles) >= 1.0]


def _translate(cfg, translation):
    if translation is not None:
        return translation
    from ..loops.translate import translate

    return translate(cfg)


def stability(cfg: Configuration, translation=None) -> Stability:
    """The poles of every wanted transfer function without a cut (the closed loop), merged
    (poles within 1e-9 of one another counted once per transfer function's multiplicity)."""
    tr = _translate(cfg, translation)
    closed_loop_wanted(cfg)  # a configuration without a closed loop has no closed-loop poles: say so
    merged = merged_poles(factored(sp.sympify(tr.transfer_functions[name]).subs(cfg.values), _z).poles
                          for name, w in cfg.transfer.items() if w.cut is None)
    poles = np.array(sorted(merged, key=lambda p: (-abs(p), p.real, p.imag)), dtype=complex)
    return Stability(poles, float(np.max(np.abs(poles))) if len(poles) else 0.0)


@dataclass(frozen=True)
class Margins:
    """Gain and phase margins of an open loop L(z) on the unit circle (negative feedback)."""

    loop: str
    gain_margin_db: float          # -20 log10 |L| at the phase crossover nearest instability; inf if none
    phase_crossover: float | None  # rad/s, where arg L = -180 deg
    phase_margin_deg: float        # 180 + arg L at the gain crossover nearest instability; inf if none
    gain_crossover: float | None   # rad/s, where |L| = 1
    phase_crossovers: tuple = ()
    gain_crossovers: tuple = ()


def margins(L: Callable[[np.ndarray], np.ndarray], T: float, name: str = "L") -> Margins:
    """Margins of ``L`` (a function of z) over 0 < omega <= pi/T: every crossing is bracketed on a
    geometric grid of 4000 points and refined by :func:`scipy.optimize.brentq`; omega = pi/T, where
    L is real, counts as a phase crossover when L(-1) < 0."""
    nyquist = np.pi / T

    def at(w):
        return L(np.exp(1j * np.asarray(w, dtype=float) * T))

    grid = np.geomspace(1e-5 * nyquist, nyquist * (1 - 1e-9), _GRID)
    values = at(grid)

    def roots(f, vals):
        out = []
        for k in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]:
            out.append(float(scipy.optimize.brentq(f, grid[k], grid[k + 1], xtol=1e-13 * grid[k + 1])))
        return out

    phase_x = [w for w in roots(lambda w: at(w).imag, values.imag) if at(w).real < 0]
    if np.real(at(nyquist)) < 0:
        phase_x.append(float(nyquist))
    gain_x = roots(lambda w: abs(at(w)) - 1.0, np.abs(values) - 1.0)
    gm = [-20 * np.log10(abs(at(w))) for w in phase_x]
    pm = [float(np.angle(at(w), deg=True)) + 180.0 for w in gain_x]
    pm = [q - 360.0 if q > 180.0 else q for q in pm]
    i = int(np.argmin(np.abs(gm))) if gm else None
    j = int(np.argmin(np.abs(pm))) if pm else None
    return Margins(name, float(gm[i]) if gm else float("inf"), phase_x[i] if gm else None,
                   float(pm[j]) if pm else float("inf"), gain_x[j] if pm else None, tuple(phase_x), tuple(gain_x))


def loop_margins(cfg: Configuration, translation=None) -> list[Margins]:
    """Margins of each declared open loop: a wanted transfer function with a cut in a
    subroutine whose variable is its own output and whose input is an outside input (the
    seed's G = d/(d_c - d), so that the closed loop is L/(1 + L))."""
    tr = _translate(cfg, translation)
    T = float(sp.N(cfg.timing.frame_value, 30))
    out = []
    for name, w in cfg.transfer.items():
        if (w.cut is None or w.cut.reader == "plant" or w.cut.variable != w.output
                or w.input not in cfg.outside_inputs):
            continue
        L = factored(sp.sympify(tr.transfer_functions[name]).subs(cfg.values), _z)
        out.append(margins(L, T, name))
    return out


# --------------------------------------------------------------------------- standards

@dataclass(frozen=True)
class StandardVerdict:
    """An excess delay against one transport-delay limit."""

    name: str
    limit: float       # s
    delay: float       # s: the excess delay (negative: a lead)
    within: bool       # 0 <= delay <= limit

    @property
    def lead(self) -> bool:
        """The simulation leads the system it simulates: not a delay, so the limit does not judge it."""
        return self.delay < 0

    @property
    def verdict(self) -> str:
        if self.lead:
            return "not judged: a lead, not a delay"
        return "within" if self.within else "exceeds"


def load_standards(path: Path = STANDARDS_FILE) -> tuple[str, list[dict]]:
    """(source, standards) from the data table; each standard has ``name`` and ``limit_ms``."""
    data = tomllib.loads(Path(path).read_text())
    standards = data.get("standard", [])
    for i, q in enumerate(standards):
        if not isinstance(q.get("name"), str) or not isinstance(q.get("limit_ms"), (int, float)) or q["limit_ms"] <= 0:
            raise InputError(f"{Path(path).name}: standard[{i}]", "expected name and a positive limit_ms")
    return str(data.get("source", "")), standards


def delay_against_standards(delay: float, path: Path = STANDARDS_FILE) -> list[StandardVerdict]:
    """An excess delay (s; the simulator's against the system it simulates, never a loop's own
    effective delay: Part 60's transport delay is what the simulator adds) against each limit."""
    _, standards = load_standards(path)
    return [StandardVerdict(q["name"], q["limit_ms"] / 1000.0, float(delay),
                            bool(0 <= delay <= q["limit_ms"] / 1000.0)) for q in standards]
