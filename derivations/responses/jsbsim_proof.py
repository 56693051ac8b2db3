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

**The closed loop with the airframe** (``airframe = "simulated"``, :func:`prove_closed_loop`): the
prediction is the transition matrix's (the loop's coefficients are JSBSim's measured
derivatives, whose exact z-domain form is a ratio of 40-digit polynomials), JSBSim runs its
airframe, and at each of :data:`CLOSED_LOOP_TESTS` (0.1 to 10 rad/s) and each amplitude JSBSim's
fundamental over the prediction is compared with 1: one cross-check per amplitude to
``TOLERANCES["jsbsim closed loop"]`` (1 % and 1 degree), then one that the difference shrinks
with the amplitude.  :func:`prove_airframe` checks the airframe program alone against JSBSim's
airframe answering a step of a surface (the flight control system off).
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..core.agreement import TOLERANCES, Tolerance
from ..core.errors import InputError
from ..core.ledger import Ledger
from ..core.numeric import evaluate
from ..core.symbols import z
from ..simulation.jsbsim_run import Measurement, SineTest, measure

__all__ = ["Prediction", "Proof", "ClosedLoopProof", "AirframeProof", "predict", "prove", "prove_closed_loop",
           "prove_airframe", "default_tests", "closed_loop_tests", "DEFAULT_TESTS", "CLOSED_LOOP_OMEGAS", "RTOL",
           "SETTLED"]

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
    if cfg.timing.synchronous and fe.airframe is None:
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


# --------------------------------------------------------------------------- the closed loop with the airframe

#: The closed-loop proof's frequencies (rad/s): issue 24's band, 0.1 to 10 rad/s.
CLOSED_LOOP_OMEGAS = (0.1, 0.3, 1.0, 3.0, 10.0)
#: Frames run before the window: the loop's modes faster than this are gone (to 1e-9); the
#: slower ones are fitted (:func:`~derivations.simulation.jsbsim_run.measure`'s ``modes``).
CLOSED_LOOP_SETTLE_S = 10.0
_GONE = 1e-9


def closed_loop_tests(dt) -> tuple[SineTest, ...]:
    """One whole period of P = round(2 pi/(omega dt)) frames near each of :data:`CLOSED_LOOP_OMEGAS`."""
    return tuple(SineTest(1, round(2 * math.pi / (w * float(dt)))) for w in CLOSED_LOOP_OMEGAS)


@dataclass(frozen=True)
class ClosedLoopProof:
    """The prediction, JSBSim's measurements at each amplitude, their ledger and a table."""

    prediction: Prediction
    amplitudes: tuple[float, ...]
    measurements: tuple[tuple[Measurement, ...], ...]
    ledger: Ledger
    modes: int

    def ratios(self, k: int) -> np.ndarray:
        """JSBSim over the prediction at amplitude ``amplitudes[k]``, per frequency."""
        return np.array([q.ratio for q in self.measurements[k]]) / self.prediction.values

    def differences(self) -> list[float]:
        """max |ratio - 1| at each amplitude."""
        return [float(np.max(np.abs(self.ratios(k) - 1))) for k in range(len(self.amplitudes))]

    @property
    def jsbsim_seconds(self) -> float:
        return sum(q.seconds for run in self.measurements for q in run)

    def rows(self, dt) -> list[dict]:
        """One row per amplitude and frequency: |prediction|, |JSBSim|, the differences."""
        out = []
        for k, amplitude in enumerate(self.amplitudes):
            for test, p, q, r in zip((m.test for m in self.measurements[k]), self.prediction.values,
                                     self.measurements[k], self.ratios(k)):
                out.append({"amplitude": amplitude, "omega": test.theta / float(dt), "predicted": abs(p),
                            "jsbsim": abs(q.ratio), "magnitude_percent": 100 * (abs(r) - 1),
                            "phase_deg": math.degrees(np.angle(r)), "residual": q.residual})
        return out


def prove_closed_loop(cfg, amplitudes, tests=None, periods: int = 2) -> ClosedLoopProof:
    """The loop predicted and run in JSBSim at each amplitude (module docstring); raises
    :class:`~derivations.core.errors.DerivationError` through the ledger when JSBSim differs from
    the prediction by more than 1 % and 1 degree at an amplitude, or when the difference does not
    shrink from the largest amplitude to the smallest.

    With the airframe simulated: :func:`closed_loop_tests`, JSBSim's airframe running, the loop's
    slowest modes fitted.  With it frozen (an amplitude study of channels linearized first order
    in a signal): :func:`default_tests`, as :func:`prove` runs them."""
    fe = cfg.jsbsim
    amplitudes = tuple(sorted((float(a) for a in amplitudes), reverse=True))
    if len(amplitudes) < 2:
        raise InputError(cfg.where("jsbsim.amplitudes"), "the proof against amplitude needs two amplitudes at least")
    airframe = fe.airframe is not None
    modulus = int(sp.Rational(cfg.timing.period) / sp.Rational(fe.dt))
    tests = tuple(tests) if tests is not None else closed_loop_tests(fe.dt) if airframe else default_tests(modulus)
    prediction = predict(cfg, tests)
    modes: list = []
    settle = prediction.settle
    if airframe:
        if prediction.modulus != 1:
            raise InputError(cfg.where("jsbsim"), "the closed loop with the airframe runs every frame (execrate 1)")
        from .transition import transition_model

        poles = transition_model(cfg, fe.output_name, fe.input_name).poles
        settle = round(CLOSED_LOOP_SETTLE_S / float(fe.dt))
        modes = [p for p in poles if abs(p) ** settle > _GONE and p.imag >= 0]
    elif settle > _MAX_SETTLE:
        raise InputError(cfg.where("jsbsim"), f"the slowest pole needs {settle} frames to settle "
                                              f"(at most {_MAX_SETTLE} are run)")
    runs = tuple(tuple(measure(fe.source, fe.dt, fe.input, fe.output, tests, amplitude=a, settle=settle,
                               periods=periods, modulus=prediction.modulus, residue=prediction.residue,
                               initial=fe.initial, trim=fe.trim, properties=fe.properties,
                               airframe=airframe, frozen=fe.settle, modes=modes)) for a in amplitudes)
    what = "closed loop with its airframe" if airframe else "channels against amplitude, the airframe frozen"
    ledger = Ledger(f"JSBSim's {what}: {cfg.title}", "issue 24 item 3; JSBSim 1.3.3")
    tolerance = TOLERANCES["jsbsim closed loop"]
    band = f"{min(t.theta for t in tests) / float(fe.dt):.3g} to {max(t.theta for t in tests) / float(fe.dt):.3g} rad/s"
    proof = ClosedLoopProof(prediction, amplitudes, runs, ledger, len(modes))
    differences = proof.differences()
    route = (f"JSBSim {_version()} with its airframe {'running from the operating point' if airframe else 'frozen'}, "
             f"a sine driven into {fe.input}, the fundamental of {fe.output} over {periods} whole periods after "
             f"{settle} frames" + (f" with the loop's {len(modes)} slowest modes fitted" if modes else ""))
    for k in range(1, len(amplitudes)):
        larger = Tolerance(f"the difference at amplitude {amplitudes[k - 1]:g}", differences[k - 1],
                           f"max |JSBSim/prediction - 1| over the frequencies at amplitude {amplitudes[k - 1]:g}, "
                           f"{differences[k - 1]:.2e}")
        ledger.cross_check(f"the difference shrinks with the amplitude: max over {len(tests)} frequencies {band} of "
                           f"|JSBSim/prediction - 1| at {amplitudes[k]:g} against {amplitudes[k - 1]:g}",
                           "issue 24 item 3", prediction.result, [differences[k]], [0.0], larger,
                           f"{route}: {differences[k]:.2e} at amplitude {amplitudes[k]:g}")
    smallest = np.array([q.ratio for q in runs[-1]])
    ledger.cross_check(f"${fe.output}$ over ${fe.input}$ at the smallest amplitude, {amplitudes[-1]:g}, {len(tests)} "
                       f"frequencies {band}: JSBSim's run over the toolkit's prediction, against 1",
                       "issue 24 item 3", prediction.result, smallest / prediction.values, np.ones(len(tests)),
                       tolerance, f"{route}; predicted by {prediction.route}")
    ledger.mark("jsbsim.closed")
    return proof


@dataclass(frozen=True)
class AirframeProof:
    """The airframe program against JSBSim's airframe answering a step of a surface."""

    surface: str
    step: float
    outputs: tuple[str, ...]
    predicted: np.ndarray     # frames x outputs, per unit step
    jsbsim: np.ndarray
    ledger: Ledger
    seconds: float


#: The airframe check's step (rad) and window (s).
AIRFRAME_STEP, AIRFRAME_SECONDS = 1e-4, 2.0


def prove_airframe(cfg, step: float = AIRFRAME_STEP, seconds: float = AIRFRAME_SECONDS) -> AirframeProof:
    """The airframe's two subroutines executed alone (:func:`~derivations.difference.execution.execute_computer`,
    the surfaces read from outside) against JSBSim's airframe with its flight control system off,
    both answering a step of the surface that moves the lift most; one cross-check over the
    airframe properties the channels read and the pitch rate and attitude."""
    from ..difference.execution import execute_computer, parameter_floats
    from ..program.jsbsim.front import AIRFRAME_FILE
    from ..program.model import Computer, Read
    from ..simulation.jsbsim_run import airframe_step

    fe = cfg.jsbsim
    airframe = fe.airframe
    (fcs,) = cfg.computers.values()
    calls = tuple(q for q in fcs.calls if q.file == AIRFRAME_FILE)
    names = {v: k for k, v in fe.variables.items()}
    d = airframe.derivatives
    surface = airframe.inputs[int(np.argmax(np.abs(d.surfaces[d.row("forces/fwz-aero-lbs")])))]
    computed = {a.target for q in calls for a in q.assignments}
    reads = {v: Read(v, "outside", False, "jsbsim.airframe") for q in calls for a in q.assignments
             for v in a.reads if v not in computed}
    computer = Computer("AIRFRAME", "the airframe alone", fcs.frame_time, fcs.programs, calls, reads, (), "jsbsim")
    frames = round(seconds / float(fe.dt))
    # JSBSim's frame k uses the surface set before it; the program's frame k + 1 reads it (DERIVS
    # computes the later models of JSBSim's frame k), and records its state at the frame start
    drive = np.concatenate([[0.0], np.ones(frames)])
    program = execute_computer(computer, parameter_floats(cfg.parameters), {names[surface]: drive}, frames + 1)
    outputs = [q for q in airframe.outputs if names.get(q) in program]
    states = {"velocities/q-rad_sec": "airframe#Q", "attitude/theta-rad": "airframe#THETA"}
    columns = outputs + [q for q in states if q not in outputs]
    predicted = np.column_stack([program[names[q] if q in outputs else names[states[q]]][1:frames + 1]
                                 for q in columns])
    start = time.perf_counter()
    measured = airframe_step(fe.source, fe.dt, surface, columns, step, frames, initial=fe.initial, trim=fe.trim,
                             properties=fe.properties, frozen=fe.settle)
    seconds_run = time.perf_counter() - start
    ledger = Ledger(f"The airframe program against JSBSim's airframe: {cfg.title}", "issue 24 item 2")
    scale = np.max(np.abs(measured), axis=0)
    # JSBSim's runs differ between processes in their last bits (about 1e-17 ft/s of h-dot, which the
    # quotient by the step makes 1e-13 of the response): compared at 10 decimals, so that the same
    # inputs give the same report
    ledger.cross_check(f"the airframe's {', '.join(f'${q}$' for q in columns)} answering a step of ${surface}$, over "
                       f"{seconds:g} s ({frames} frames), each relative to its largest value: the program of DERIVS and "
                       "PROPAGATE executed frame by frame against JSBSim's airframe",
                       "issue 24 item 2; FGPropagate.cpp", sp.Symbol("airframe"), np.round(predicted / scale, 10),
                       np.round(measured / scale, 10),
                       "jsbsim airframe", f"JSBSim {_version()}, the flight control system off, {surface} stepped by "
                       f"{step:g} from the operating point, less the same run without the step, per unit step")
    ledger.mark("jsbsim.airframe")
    return AirframeProof(surface, step, tuple(columns), predicted, measured, ledger, seconds_run)
