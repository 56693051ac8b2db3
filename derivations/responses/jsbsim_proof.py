"""The JSBSim front end proven by JSBSim itself: the toolkit's sampled loop against JSBSim's run.

The toolkit predicts, from the configuration the front end made
(:mod:`derivations.program.jsbsim`), the ratio y_k/u_k of the output property after JSBSim's
frame k to the input property set before it, for u_k = e^{j theta k}:

* single-rate: the translator's transfer function (:mod:`derivations.loops.translate`),
  whose output index n + 1 is the value computed in the frame that read the input's index
  n, so y_k/u_k = z H(z) at z = e^{j theta};
* channels at ``execrate`` > 1: the transition matrix's sampled view
  (:meth:`~derivations.responses.transition.TransitionModel.sampled`) over the common period
  L dt: the held output at a period's start against the input there.  JSBSim's frame k is
  the toolkit's frame starting at (k + 1) dt (:mod:`derivations.program.jsbsim.front`) and a
  held value is the one computed in the frame before, so the sampled view is JSBSim's
  output after frames k = L - 2 (mod L), and y_k/u_k = e^{j theta} times it.

JSBSim runs the same loop (:mod:`derivations.simulation.jsbsim_run`, which imports none of
this), and the two complex response vectors are compared as one ledger cross-check, to
:data:`RTOL` relative.  The rows of ``checks.json`` (ids ``jsbsim.NAME.k``) give each
frequency's two values.
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..core.agreement import TOLERANCES
from ..core.errors import InputError
from ..core.ledger import Ledger
from ..core.numeric import evaluate
from ..core.symbols import z
from ..simulation.jsbsim_run import Measurement, SineTest, measure

__all__ = ["Prediction", "Proof", "predict", "prove", "default_tests", "DEFAULT_TESTS", "RTOL", "SETTLED"]

#: The agreement asked of a linear loop (issue 24: 1e-9 relative).
RTOL = TOLERANCES["jsbsim"].value
#: The transient left when the window starts, relative to its start (|p|^frames).
SETTLED = 1e-15
#: Six frequencies, theta/pi = 1/120 ... 10/11 of the Nyquist frequency (of the common period,
#: for channels at different rates: :func:`default_tests`).
DEFAULT_TESTS = (SineTest(1, 240), SineTest(1, 60), SineTest(1, 20), SineTest(1, 8), SineTest(1, 4), SineTest(5, 11))


def default_tests(modulus: int) -> tuple[SineTest, ...]:
    """:data:`DEFAULT_TESTS` with every period ``modulus`` times longer: up to 10/11 of the
    Nyquist frequency of a common period of ``modulus`` frames."""
    return tuple(SineTest(q.cycles, q.period * modulus) for q in DEFAULT_TESTS)
_MAX_SETTLE = 400_000


@dataclass(frozen=True)
class Prediction:
    """The toolkit's y_k/u_k at each test, and how JSBSim must be run to compare."""

    values: np.ndarray
    modulus: int           # L: JSBSim frames in the common period
    residue: int           # the frames k = residue (mod L) the values are for
    settle: int            # frames for the transient to fall to SETTLED
    route: str
    result: object         # the transfer function (single-rate) or the period map's size, for the ledger
    seconds: float


@dataclass(frozen=True)
class Proof:
    """A prediction, JSBSim's measurements, their ledger cross-check and checks rows."""

    prediction: Prediction
    measurements: tuple[Measurement, ...]
    ledger: Ledger
    rows: list[dict]

    @property
    def measured(self) -> np.ndarray:
        return np.array([q.ratio for q in self.measurements])

    @property
    def jsbsim_seconds(self) -> float:
        return sum(q.seconds for q in self.measurements)


def _settle(radius: float, frames_per_step: int) -> int:
    if radius <= 0:
        return 10 * frames_per_step
    steps = math.ceil(math.log(SETTLED) / math.log(radius))
    return max(10, steps) * frames_per_step


def predict(cfg, tests) -> Prediction:
    """The toolkit's y_k/u_k for each :class:`SineTest` (module docstring)."""
    start = time.perf_counter()
    fe = cfg.jsbsim
    thetas = np.array([q.theta for q in tests])
    if cfg.timing.synchronous:
        from ..loops.translate import translate

        H = translate(cfg).transfer_functions["H"].subs(cfg.values)
        points = np.exp(1j * thetas)
        values = points * evaluate(H, z, points)
        den = sp.Poly(sp.fraction(sp.cancel(sp.together(H)))[1], z)
        roots = np.roots([complex(c) for c in den.all_coeffs()]) if den.degree() > 0 else np.zeros(0)
        inside = [abs(p) for p in roots if abs(p) < 1 - 1e-9]
        if any(abs(p) > 1 + 1e-9 for p in roots):
            raise InputError(cfg.where("jsbsim"), "the loop is unstable: no steady sinusoid to compare")
        return Prediction(values, 1, 0, _settle(max(inside, default=0.0), 1),
                          "the translator's z-domain transfer function on the unit circle", H,
                          time.perf_counter() - start)
    from .transition import transition_model

    model = transition_model(cfg, fe.output_name, fe.input_name)
    modulus = round(model.T / float(fe.dt))
    radii = np.abs(model.poles)
    if np.any(radii > 1 + 1e-9):
        raise InputError(cfg.where("jsbsim"), "the loop is unstable: no steady sinusoid to compare")
    if np.any(radii >= 1 - 1e-9):
        model = dataclasses.replace(model, marginal=True)
    omegas = thetas / float(fe.dt)
    values = np.exp(1j * thetas) * model.sampled(omegas)
    inside = radii[radii < 1 - 1e-9]
    return Prediction(values, modulus, (modulus - 2) % modulus, _settle(float(inside.max(initial=0.0)), modulus),
                      f"the transition matrix's sampled view over the common period of {modulus} frames",
                      sp.Symbol(f"Phi_{{{len(model.Phi)}}}"), time.perf_counter() - start)


def prove(cfg, name: str, tests=None, amplitude: float = 1.0, periods: int = 2) -> Proof:
    """Predict, run JSBSim, and compare (raises :class:`~derivations.core.errors.DerivationError`
    through the ledger when they disagree by more than :data:`RTOL`); ``tests`` default to
    :func:`default_tests` of the common period."""
    fe = cfg.jsbsim
    tests = tuple(tests) if tests is not None else default_tests(int(sp.Rational(cfg.timing.period) / sp.Rational(fe.dt)))
    prediction = predict(cfg, tests)
    if prediction.settle > _MAX_SETTLE:
        raise InputError(cfg.where("jsbsim"), f"the slowest pole needs {prediction.settle} frames to settle "
                                              f"(at most {_MAX_SETTLE} are run)")
    measurements = tuple(measure(fe.source, fe.dt, fe.input, fe.output, tests, amplitude=amplitude,
                                 settle=prediction.settle, periods=periods, modulus=prediction.modulus,
                                 residue=prediction.residue, initial=fe.initial, trim=fe.trim,
                                 properties=fe.properties))
    measured = np.array([q.ratio for q in measurements])
    ledger = Ledger(f"JSBSim's own run: {cfg.title}", "issue 24 item 3; JSBSim 1.3.3")
    top = max(2 * q.cycles / q.period for q in tests)
    residue = "" if prediction.modulus == 1 else (f", frames k = {prediction.residue} (mod {prediction.modulus})")
    ledger.cross_check(f"${fe.output}$ over ${fe.input}$ at {len(tests)} frequencies up to {top:.3f} of the Nyquist "
                       "frequency: the toolkit's prediction of the sampled loop against JSBSim's own execution",
                       "issue 24 item 3", prediction.result, prediction.values, measured, "jsbsim",
                       f"JSBSim {_version()} run with the airframe frozen, a sine of amplitude {amplitude:g} "
                       f"driven into {fe.input}, the fundamental of {fe.output} over {periods} whole periods "
                       f"after {prediction.settle} frames{residue}; predicted by {prediction.route}")
    step = ledger.steps[-1].index
    ledger.mark(f"jsbsim.{name}")
    rows = []
    for k, (test, p, m) in enumerate(zip(tests, prediction.values, measured)):
        relative = float(abs(p - m) / abs(m)) if m != 0 else float("inf")
        rows.append({"id": f"jsbsim.{name}.{k}", "ledger": ledger.title, "step": step, "kind": "cross-check",
                     "quantity": f"{fe.output}/{fe.input} at theta = 2 pi {test.cycles}/{test.period} "
                                 f"({test.theta / float(fe.dt):.6g} rad/s)",
                     "predicted": [float(p.real), float(p.imag)], "jsbsim": [float(m.real), float(m.imag)],
                     "measured": relative, "tolerance": RTOL,
                     "status": "agrees" if relative <= RTOL else "disagrees"})
    return Proof(prediction, measurements, ledger, rows)


def _version() -> str:
    import jsbsim

    return jsbsim.__version__
