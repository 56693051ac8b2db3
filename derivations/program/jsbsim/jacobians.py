"""The airframe's small-perturbation derivatives at the operating point, computed by JSBSim itself.

JSBSim integrates the airframe in ``FGPropagate`` from derivatives its later models compute
(``FGAuxiliary``, ``FGPropulsion``, ``FGAerodynamics``, ``FGAccelerations``, in the order of
``FGFDMExec``'s eModels, src/FGFDMExec.h).  Their first-order dependence on the longitudinal
state and on the surfaces the flight control system drives is measured here by running those
models at perturbed states:

* **The state** is set through JSBSim's initial conditions (``ic/vn-fps`` ... then
  ``run_ic()``: ``FGFDMExec::RunIC`` puts the IC into ``FGPropagate`` and runs every model
  with the frame time 0, src/FGFDMExec.cpp).  The NED velocity is set first, so that the Euler
  angles set after it keep it (``FGInitialCondition::SetNEDVelFpsIC`` sets
  ``lastSpeedSet = setned``, and ``SetEulerAngleRadIC`` then leaves ``vUVW_NED`` alone,
  src/initialization/FGInitialCondition.cpp); every perturbed state is read back and must be
  the one asked for.
* **The surfaces** are written directly, with the flight control system off
  (``simulation/models/FGFCS/enabled = 0``: ``FGModel::Run`` returns at once, so nothing
  overwrites ``fcs/elevator-pos-rad``), the airframe frozen
  (``simulation/models/FGPropagate/enabled = 0``) and the fuel frozen (``propulsion/fuel_freeze``),
  so that a frame runs the later models on the same state.
* **Two values a frame carries to the next.**  ``FGAuxiliary::Run`` computes
  ``adot = (u wdot - w udot)/(u^2 + w^2)`` from the body accelerations ``FGAccelerations``
  computed in the *previous* frame (``in.vUVWdot``, src/models/FGAuxiliary.cpp), and
  ``FGAerodynamics::Run`` computes ``aero/cl-squared = (L/(S qbar))^2`` from the *previous*
  frame's lift ``vFw(eLift)`` and this frame's qbar, before its functions run
  (src/models/FGAerodynamics.cpp): aerodynamics that read ``aero/alphadot-rad_sec`` (the
  c172x's ``CLadot``, the global5000's ``Pitch_alphadot``) or ``aero/cl-squared`` (induced
  drag) see the frame before.  So every derivative d is d = F (x, u) + k_a adot + k_c clsq:
  frozen frames at a perturbed state iterate both to their fixed point (the continuous
  model's values, the Jacobian J), and (k_a, k_c), the derivatives' sensitivities to the two
  values alone, are measured at the operating point by one frame whose adot and clsq come from
  a frame kicked before it (the state and surfaces unchanged): a kick of the first surface and
  a kick of the altitude (``position/h-sl-ft`` is written directly, FGPropagate::SetAltitudeASL)
  move (adot, clsq) in two directions, solved for (k_a, k_c).  Then F = J - k_a J_adot - k_c J_clsq.
  Both formulas are checked against JSBSim's own next-frame values.

Derivatives are central differences over four points (JSBSim's own stencil,
``FGStateSpace::numericalJacobian``: (8 (f(h) - f(-h)) - (f(2h) - f(-2h)))/(12 h),
src/math/FGStateSpace.cpp) with steps small against the aerodynamic tables' segments.

The longitudinal state is (VX, VZ, Q, THETA, H): the velocity along the trimmed heading and
down (ft/s, the NED velocity of ``velocities/v-north-fps`` ... turned to the heading), the
pitch rate (rad/s), the pitch attitude (rad) and the altitude (ft).  The accelerations
measured are the local-level (AX, AZ) = Tb2l (uvwdot + pqr x uvw), the NED axes' acceleration
relative to the Earth (``FGAccelerations::CalculateUVWdot``: uvwdot, the body-axis derivative
of the Earth-relative velocity, has the Coriolis and centripetal terms in it), the inertial
pitch acceleration ``accelerations/qidot-rad_sec2`` (FGPropagate integrates vPQRi by it), and
the body accelerations UDOT, WDOT of adot.  Left out: the NED axes' own rotation over the
round Earth (the transport rate V/R, 3e-5 rad/s for 675 ft/s), and the lateral motion, whose
coupling is measured (:attr:`Derivatives.lateral`).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace

import numpy as np

from ...core.errors import InputError
from .session import FREEZE_AIRFRAME

__all__ = ["Derivatives", "measure_derivatives", "airframe_inputs", "STATES", "ACCELERATIONS", "MEMORY", "FREEZE_FCS",
           "IC_ORDER", "PROPAGATED", "LIFT", "QBAR", "ADOT", "CLSQ"]

#: The longitudinal state, in the order of the Jacobians' columns.
STATES = ("VX", "VZ", "Q", "THETA", "H")
#: The derivatives measured (rows before the outputs'): local-level accelerations, pitch, body.
ACCELERATIONS = ("AX", "AZ", "QDOT", "UDOT", "WDOT")
#: The properties of the values a frame carries to the next, and of what they are made from.
ADOT, CLSQ, LIFT, QBAR = "aero/alphadot-rad_sec", "aero/cl-squared", "forces/fwz-aero-lbs", "aero/qbar-psf"
#: Rows after the accelerations: the carried values and their sources.
MEMORY = (ADOT, CLSQ, LIFT, QBAR)
#: The property that stops FGFCS (and nothing else) from running.
FREEZE_FCS = "simulation/models/FGFCS/enabled"
#: JSBSim's state properties and the initial conditions that set them, in the order set.
IC_ORDER = (("position/lat-gc-rad", "ic/lat-gc-rad"), ("position/long-gc-rad", "ic/long-gc-rad"),
            ("position/h-sl-ft", "ic/h-sl-ft"),
            ("velocities/v-north-fps", "ic/vn-fps"), ("velocities/v-east-fps", "ic/ve-fps"),
            ("velocities/v-down-fps", "ic/vd-fps"),
            ("attitude/phi-rad", "ic/phi-rad"), ("attitude/theta-rad", "ic/theta-rad"),
            ("attitude/psi-rad", "ic/psi-true-rad"),
            ("velocities/p-rad_sec", "ic/p-rad_sec"), ("velocities/q-rad_sec", "ic/q-rad_sec"),
            ("velocities/r-rad_sec", "ic/r-rad_sec"))
#: The properties FGPropagate computes (FGPropagate::bind, src/models/FGPropagate.cpp): the flight
#: control system, which runs after FGPropagate in a frame, reads them as this frame's.  Every
#: other airframe property is computed by a model that runs after the FCS, and the FCS reads it
#: as the previous frame left it (FGFDMExec's model order, src/FGFDMExec.h, eModels).
PROPAGATED = frozenset(
    [f"velocities/{q}" for q in ("h-dot-fps", "v-north-fps", "v-east-fps", "v-down-fps", "u-fps", "v-fps", "w-fps",
                                 "p-rad_sec", "q-rad_sec", "r-rad_sec", "pi-rad_sec", "qi-rad_sec", "ri-rad_sec",
                                 "eci-x-fps", "eci-y-fps", "eci-z-fps", "ecef-x-fps", "ecef-y-fps", "ecef-z-fps",
                                 "eci-velocity-mag-fps", "ned-velocity-mag-fps")]
    + [f"position/{q}" for q in ("h-sl-ft", "h-sl-meters", "lat-gc-rad", "long-gc-rad", "lat-gc-deg", "long-gc-deg",
                                 "lat-geod-rad", "lat-geod-deg", "geod-alt-ft", "h-agl-ft", "geod-alt-km", "h-agl-km",
                                 "radius-to-vehicle-ft", "terrain-elevation-asl-ft", "eci-x-ft", "eci-y-ft",
                                 "eci-z-ft", "ecef-x-ft", "ecef-y-ft", "ecef-z-ft", "epa-rad")]
    + [f"attitude/{q}" for q in ("phi-rad", "theta-rad", "psi-rad", "phi-deg", "theta-deg", "psi-deg", "roll-rad",
                                 "pitch-rad", "heading-true-rad")])
#: Steps of the central differences: ft/s, ft/s, rad/s, rad, ft; a surface's, rad.
STEPS = (1e-3, 1e-3, 1e-6, 1e-6, 1e-2)
SURFACE_STEP = 1e-6
#: Frozen frames run at each point: alphadot's fixed-point iteration contracts by |k . g| (about 1e-6
#: on the global5000), so a few frames reach it in double precision; the last two must agree.
FROZEN_FRAMES = 4
#: What the trim may leave for the longitudinal subsystem to stand alone (rad, rad/s).
WINGS_LEVEL = 1e-6


@dataclass(frozen=True)
class Derivatives:
    """What JSBSim measured at the operating point (module docstring).

    Rows of the Jacobians (:attr:`rows`): :data:`ACCELERATIONS`, :data:`MEMORY`, then
    ``outputs`` (airframe properties the flight control system may read); columns of ``state``:
    :data:`STATES`, of ``surfaces``: ``inputs``.  ``state`` and ``surfaces`` are the fixed
    point's Jacobians J (the continuous model's); ``carried`` the rows' sensitivities
    (k_a, k_c) to adot and clsq alone (two columns); ``adot_weights`` adot's sensitivity to
    the previous frame's (UDOT, WDOT), ``lift_weight`` and ``qbar_weight`` clsq's to the
    previous frame's lift and to this frame's qbar.
    """

    outputs: tuple[str, ...]
    inputs: tuple[str, ...]
    state: np.ndarray
    surfaces: np.ndarray
    carried: np.ndarray
    adot_weights: np.ndarray
    lift_weight: float
    qbar_weight: float
    trim: dict[str, float]
    values: dict[str, float]
    residual: dict[str, float]
    integrators: dict[str, int]
    lateral: float
    frames: int
    seconds: float
    checks: tuple[tuple[str, float, float], ...] = ()

    @property
    def rows(self) -> tuple[str, ...]:
        return ACCELERATIONS + MEMORY + self.outputs

    def row(self, name: str) -> int:
        return self.rows.index(name)

    def moves(self, name: str) -> bool:
        """Whether the row ``name`` moves with the state or the surfaces: a step of
        :data:`STEPS` (or :data:`SURFACE_STEP`) changes it by more than 1e-10 of its value."""
        i, scale = self.row(name), 1e-10 * max(1.0, abs(self.values[name]))
        return bool(np.max(np.abs(self.state[i]) * np.asarray(STEPS)) > scale
                    or np.max(np.abs(self.surfaces[i]), initial=0.0) * SURFACE_STEP > scale)

    def restricted(self, outputs) -> "Derivatives":
        """The same measurement with only ``outputs`` among the outputs."""
        keep = ACCELERATIONS + MEMORY + tuple(outputs)
        rows = [self.row(q) for q in keep]
        return replace(self, outputs=tuple(outputs), state=self.state[rows], surfaces=self.surfaces[rows],
                       carried=self.carried[rows], values={q: self.values[q] for q in keep})


def _heading_axes(psi: float) -> np.ndarray:
    """NED (north, east, down) from (along the heading, down)."""
    return np.array([[math.cos(psi), 0.0], [math.sin(psi), 0.0], [0.0, 1.0]])


class _Probe:
    """JSBSim at the operating point, frozen, with a way to put it at any nearby state."""

    def __init__(self, fdm, inputs, outputs, where):
        self.fdm, self.inputs, self.outputs, self.where = fdm, inputs, outputs, where
        self.prop = fdm.get_propagate()
        self.base = [float(fdm[p]) for p, _ in IC_ORDER]
        self.psi = self.base[8]
        self.surface0 = [float(fdm[p]) for p in inputs]
        self.frames = 0
        self.longitudinal_base = self.longitudinal()

    def longitudinal(self) -> np.ndarray:
        f = self.fdm
        vn, ve, vd = (f[f"velocities/v-{q}-fps"] for q in ("north", "east", "down"))
        along = vn * math.cos(self.psi) + ve * math.sin(self.psi)
        return np.array([along, vd, f["velocities/q-rad_sec"], f["attitude/theta-rad"], f["position/h-sl-ft"]])

    def put(self, dx: np.ndarray, du: np.ndarray):
        """The state ``dx`` away from the operating point (run_ic), the surfaces ``du`` away."""
        target = list(self.base)
        ned = _heading_axes(self.psi) @ dx[:2]
        for i, k in ((3, 0), (4, 1), (5, 2)):
            target[i] += ned[k]
        target[10] += dx[2]
        target[7] += dx[3]
        target[2] += dx[4]
        f = self.fdm
        f[FREEZE_AIRFRAME] = 1
        for (_, ic), value in zip(IC_ORDER, target):
            f[ic] = value
        f.run_ic()
        f[FREEZE_AIRFRAME] = 0
        got = self.longitudinal() - self.longitudinal_base
        if np.max(np.abs(got - dx) / np.maximum(1.0, np.abs(self.longitudinal_base))) > 1e-9:
            raise InputError(self.where, f"JSBSim's initial conditions did not put the airframe at the perturbed "
                                         f"state asked (asked {dx}, got {got})")
        for name, value, d in zip(self.inputs, self.surface0, du):
            f[name] = value + d

    def observe(self) -> np.ndarray:
        f = self.fdm
        u, v, w = (f[f"velocities/{q}-fps"] for q in "uvw")
        p, q, r = (f[f"velocities/{c}-rad_sec"] for c in "pqr")
        body = np.array([f[f"accelerations/{c}dot-ft_sec2"] for c in "uvw"])
        with warnings.catch_warnings():   # the bindings return an np.matrix, which numpy deprecates
            warnings.simplefilter("ignore", PendingDeprecationWarning)
            tl2b = np.asarray(self.prop.get_Tl2b(), dtype=float)
        ned = tl2b.T @ (body + np.cross([p, q, r], [u, v, w]))
        local = _heading_axes(self.psi).T @ ned
        return np.array([local[0], local[1], f["accelerations/qidot-rad_sec2"], body[0], body[2]]
                        + [f[name] for name in MEMORY] + [f[name] for name in self.outputs]
                        + [body[1], f["accelerations/pdot-rad_sec2"], f["accelerations/rdot-rad_sec2"]])

    def settled(self) -> np.ndarray:
        """The frozen frames' fixed point at the state put."""
        last = None
        for _ in range(FROZEN_FRAMES):
            self.fdm.run()
            self.frames += 1
            now = self.observe()
            if last is not None:
                change = np.max(np.abs(now - last) / np.maximum(1.0, np.abs(now)))
            last = now
        if change > 1e-12:
            raise InputError(self.where, f"the airframe's derivatives did not settle at a frozen state (they still "
                                         f"change by {change:.1e} relative after {FROZEN_FRAMES} frames): alphadot's "
                                         "feedback does not contract, or a model has a state of its own")
        return last


def _central(evaluate, step: float) -> np.ndarray:
    f1, f2, fm1, fm2 = (evaluate(m * step) for m in (1, 2, -1, -2))
    return (8 * (f1 - fm1) - (f2 - fm2)) / (12 * step)


def measure_derivatives(fdm, inputs: list[str], outputs: list[str], where: str) -> Derivatives:
    """The :class:`Derivatives` of the aircraft in ``fdm`` at its present (operating) state.

    ``fdm`` is left frozen (FCS and FGPropagate off) at that state; ``inputs`` are the surface
    properties the flight control system writes, ``outputs`` the airframe properties it may read.
    """
    import time

    start = time.perf_counter()
    if not inputs:
        raise InputError(where, "the flight control system drives no property the airframe reads")
    phi, p, r = fdm["attitude/phi-rad"], fdm["velocities/p-rad_sec"], fdm["velocities/r-rad_sec"]
    beta = fdm["aero/beta-rad"]
    if max(abs(phi), abs(p), abs(r), abs(beta)) > WINGS_LEVEL:
        raise InputError(where, f"the longitudinal airframe needs a wings-level trim (phi {phi:.2e} rad, beta "
                                f"{beta:.2e} rad, p {p:.2e}, r {r:.2e} rad/s): a lateral motion couples into it")
    integrators = {key: int(fdm[f"simulation/integrator/{key}"]) for key in
                   ("rate/rotational", "rate/translational", "position/rotational", "position/translational")}
    fdm[FREEZE_FCS] = 0
    fdm["propulsion/fuel_freeze"] = 1
    probe = _Probe(fdm, inputs, outputs, where)
    zero_x, zero_u = np.zeros(len(STATES)), np.zeros(len(inputs))
    probe.put(zero_x, zero_u)
    base = probe.settled()
    values = dict(zip(ACCELERATIONS + MEMORY + tuple(outputs), base.tolist()))

    def at(dx, du):
        probe.put(dx, du)
        return probe.settled()

    # the stencil on the state JSBSim reached, not the one asked (its IC rounds the altitude)
    columns, reached = [], []
    for j in range(len(STATES)):
        def point(h, j=j):
            y = at(np.eye(len(STATES))[j] * h, zero_u)
            return np.concatenate([y, probe.longitudinal() - probe.longitudinal_base])
        both = _central(point, STEPS[j]) * STEPS[j]
        columns.append(both[:-len(STATES)])
        reached.append(both[-len(STATES):])
    state = np.column_stack(columns) @ np.linalg.inv(np.column_stack(reached))
    surfaces = np.column_stack([_central(lambda h, j=j: at(zero_x, np.eye(len(inputs))[j] * h), SURFACE_STEP)
                                for j in range(len(inputs))])
    kicked = int(np.argmax(np.abs(surfaces[(ACCELERATIONS + MEMORY).index(LIFT)])))
    carried, weights, lift_weight, qbar_weight, checks = _carried(probe, base, kicked)
    n = len(ACCELERATIONS) + len(MEMORY) + len(outputs)
    both = np.hstack([state, surfaces])
    lateral = float(np.max(np.abs(both[n:])) / np.max(np.abs(both[:3])))
    trim = dict(zip(STATES, probe.longitudinal_base.tolist()))
    trim.update(U=float(fdm["velocities/u-fps"]), W=float(fdm["velocities/w-fps"]), heading=probe.psi,
                radius=float(fdm["position/radius-to-vehicle-ft"]))
    residual = dict(zip(ACCELERATIONS, base[:len(ACCELERATIONS)].tolist()))
    probe.put(zero_x, zero_u)
    probe.settled()
    ordered = ("rate/rotational", "rate/translational", "position/rotational", "position/translational")
    return Derivatives(tuple(outputs), tuple(inputs), state[:n], surfaces[:n], carried[:n], weights, lift_weight,
                       qbar_weight, trim, values, residual, {q: integrators[q] for q in ordered}, lateral,
                       probe.frames, time.perf_counter() - start, tuple(checks))


#: The kicks (a surface's, rad; the altitude's, ft) whose effect the next frame carries.
KICKS = (1e-4, 1.0)
#: The largest condition of the two kicks' (adot, clsq) changes accepted.
MAX_CONDITION = 1e6


def _carried(probe: _Probe, base: np.ndarray, kicked: int):
    """(k, g, c_L, c_q, checks): every row's sensitivities k = (k_a, k_c) to adot and clsq alone;
    adot's weights g = (-W, U)/(U^2 + W^2) on the previous frame's (UDOT, WDOT) (FGAuxiliary::Run,
    no wind) and clsq's c_L = 2 clsq/L on the previous frame's lift and c_q = -2 clsq/qbar on
    this frame's qbar (FGAerodynamics::Run), each checked against JSBSim's next frame.

    At the operating state: one frozen frame kicked (the surface ``kicked``, the one that moves the
    lift most, by +-:data:`KICKS` [0], or
    the altitude by +-:data:`KICKS` [1]), then one restored, whose state and surfaces are the
    operating point's and whose adot and clsq are the kicked frame's.
    """
    f = probe.fdm
    zero_x, zero_u = np.zeros(len(STATES)), np.zeros(len(probe.inputs))
    h0 = float(f["position/h-sl-ft"])

    def surface(value):
        f[probe.inputs[kicked]] = probe.surface0[kicked] + value

    def altitude(value):
        f["position/h-sl-ft"] = h0 + value

    changes = []
    for kick, amount in ((surface, KICKS[0]), (altitude, KICKS[1])):
        pair = []
        for sign in (1, -1):
            probe.put(zero_x, zero_u)
            probe.settled()
            kick(sign * amount)
            f.run()
            frame = probe.observe()
            kick(0.0)
            f.run()
            probe.frames += 2
            pair.append((frame - base, probe.observe() - base))
        (kp, np_), (km, nm) = pair
        changes.append(((kp - km) / 2, (np_ - nm) / 2))
    i = {name: len(ACCELERATIONS) + k for k, name in enumerate(MEMORY)}
    carried_values = np.array([[after[i[ADOT]], after[i[CLSQ]]] for _, after in changes])
    condition = np.linalg.cond(carried_values)
    if not condition < MAX_CONDITION:
        raise InputError(probe.where, f"the kicks of {probe.inputs[kicked]} and of the altitude move alphadot and "
                                      f"cl-squared alike (condition {condition:.1e}): their effects cannot be told apart")
    k = np.linalg.solve(carried_values, np.array([after for _, after in changes])).T
    u, w = f["velocities/u-fps"], f["velocities/w-fps"]
    g = np.array([-w, u]) / (u * u + w * w)
    lift, qbar, clsq = base[i[LIFT]], base[i[QBAR]], base[i[CLSQ]]
    c_lift, c_qbar = 2 * clsq / lift, -2 * clsq / qbar
    checks = []
    for (frame, after), name in zip(changes, ("surface", "altitude")):
        checks.append((f"alphadot after the {name} kick: FGAuxiliary's formula against JSBSim",
                       float(g @ frame[[3, 4]]), float(after[i[ADOT]])))
        checks.append((f"cl-squared after the {name} kick: FGAerodynamics' formula against JSBSim",
                       float(c_lift * frame[i[LIFT]] + c_qbar * after[i[QBAR]]), float(after[i[CLSQ]])))
    for text, predicted, observed in checks:
        if not abs(predicted - observed) <= 1e-6 * abs(observed):
            raise InputError(probe.where, f"{text}: {predicted:.6e} against {observed:.6e} (a wind, or a model "
                                          "this front end does not know, carries values between frames)")
    return k, g, c_lift, c_qbar, checks


def airframe_inputs(fdm, candidates: list[str], where: str) -> list[str]:
    """The ``candidates`` (properties the flight control system writes) the airframe reads: those
    whose change moves the accelerations in a frozen frame (FCS and FGPropagate off)."""
    fdm[FREEZE_FCS] = 0
    fdm[FREEZE_AIRFRAME] = 0
    fdm["propulsion/fuel_freeze"] = 1
    probe = _Probe(fdm, [], [], where)
    base = probe.settled()[:3]
    found = []
    for name in candidates:
        value = float(fdm[name])
        step = 1e-6 * max(1.0, abs(value))
        fdm[name] = value + step
        moved = probe.settled()[:3]
        fdm[name] = value
        probe.settled()
        if np.max(np.abs(moved - base)) / step > 1e-9:
            found.append(name)
    return found
