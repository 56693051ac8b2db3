"""The airframe two ways: the continuous plant, and the program JSBSim's frame runs.

From the derivatives JSBSim measured at the operating point
(:mod:`derivations.program.jsbsim.jacobians`):

**The continuous plant** (:meth:`Airframe.continuous`): x' = A x + B u, y = C x + D u, for the
longitudinal state x = (VX, VZ, Q, THETA, H), the surfaces u the flight control system
drives and the airframe properties y it reads, with alphadot and cl-squared at their
continuous (fixed-point) values: the rows of A are the accelerations (AX, AZ, QDOT), then the
kinematics THETA' = Q (wings level) and H' = -VZ (``FGPropagate::Gethdot`` is -vVel(eDown)).

**The airframe as JSBSim simulates it** (:func:`airframe_statements`): JSBSim's frame runs
``FGPropagate`` first, integrating the derivatives the later models computed in the frame
before, then the flight control system, then those later models at the new state
(FGFDMExec's eModels order, src/FGFDMExec.h).  Shifting the frame's start to just before the
later models gives a program the seed's rules (a)-(c) of Sec. II.D read as JSBSim runs it,
the airframe simulated on a digital computer as in the seed's Cases 2-3:

``DERIVS``
    the later models at the state the frame before left, with the surfaces the flight control
    system wrote in it: alphadot from the body accelerations of the frame before that
    (FGAuxiliary::Run), cl-squared from its lift and this qbar (FGAerodynamics::Run), then every
    derivative and every airframe property computed after the FCS, each first order:
    F (x, u) + k_a adot + k_c clsq.
``PROPAGATE``
    ``FGPropagate::Run``'s four integrations in its order (src/models/FGPropagate.cpp): the
    attitude by the rate before its update (``vQtrndot``, computed at the end of the frame
    before from vPQRi), the rate by QDOT, the position by the velocity before its update
    (``vInertialVelocity``), the velocity by (AX, AZ); each by the integrator
    ``simulation/integrator/...`` selects, ``FGPropagate::Integrate``'s
    y += dt sum_j w_j d_{n-j} over the derivatives pushed in the last frames (:data:`INTEGRATORS`);
    then the properties FGPropagate computes (h, hdot ...) from the new state.

The flight control system's channels then read the properties FGPropagate computed as this
frame's and every other airframe property as the frame before left it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import sympy as sp

from ...core.errors import InputError
from .jacobians import ACCELERATIONS, ADOT, CLSQ, LIFT, PROPAGATED, QBAR, STATES, Derivatives

__all__ = ["Airframe", "INTEGRATORS", "INTEGRATED", "airframe_statements", "exact_float"]

#: FGPropagate's eIntegrateType values the airframe program models: name and the weights w_j of
#: d_n, d_{n-1}, ... in FGPropagate::Integrate (src/models/FGPropagate.cpp, FGPropagate.h).
INTEGRATORS = {
    1: ("rectangular Euler", (sp.Integer(1),)),
    2: ("trapezoidal", (sp.Rational(1, 2), sp.Rational(1, 2))),
    3: ("Adams-Bashforth 2", (sp.Rational(3, 2), sp.Rational(-1, 2))),
    4: ("Adams-Bashforth 3", (sp.Rational(23, 12), sp.Rational(-16, 12), sp.Rational(5, 12))),
    5: ("Adams-Bashforth 4", (sp.Rational(55, 24), sp.Rational(-59, 24), sp.Rational(37, 24), sp.Rational(-9, 24))),
    9: ("Adams-Bashforth 5", (sp.Rational(1901, 720), sp.Rational(-1387, 360), sp.Rational(109, 30),
                              sp.Rational(-637, 360), sp.Rational(251, 720))),
}
_UNMODELLED = {0: "none (the variable is frozen)", 6: "Buss 1", 7: "Buss 2", 8: "local linearization"}
#: Which state each of FGPropagate's integrators integrates, and by which derivative, in Run's order.
INTEGRATED = (("position/rotational", "THETA", ("Q",)), ("rate/rotational", "Q", ("QDOT",)),
              ("position/translational", "H", ("-VZ",)), ("rate/translational", "VX", ("AX",)),
              ("rate/translational", "VZ", ("AZ",)))


def exact_float(value: float) -> sp.Rational:
    """A double measured by JSBSim as the exact rational it is."""
    return sp.Rational(repr(float(value)))


@dataclass(frozen=True)
class Airframe:
    """The longitudinal airframe at the operating point (module docstring)."""

    derivatives: Derivatives

    @property
    def inputs(self) -> tuple[str, ...]:
        return self.derivatives.inputs

    @property
    def outputs(self) -> tuple[str, ...]:
        return self.derivatives.outputs

    def integrator(self, key: str) -> tuple[str, tuple]:
        code = self.derivatives.integrators[key]
        if code not in INTEGRATORS:
            raise InputError(f"simulation/integrator/{key}", f"JSBSim's integrator {code} "
                             f"({_UNMODELLED.get(code, 'unknown')}) is not modelled")
        return INTEGRATORS[code]

    def explicit(self) -> tuple[np.ndarray, np.ndarray]:
        """(F_x, F_u): the rows' first-order parts with alphadot and cl-squared as they come,
        F = J - k_a J_adot - k_c J_clsq (:mod:`~derivations.program.jsbsim.jacobians`)."""
        d = self.derivatives
        a, c = d.row(ADOT), d.row(CLSQ)
        ka, kc = d.carried[:, 0], d.carried[:, 1]
        Fx = d.state - np.outer(ka, d.state[a]) - np.outer(kc, d.state[c])
        Fu = d.surfaces - np.outer(ka, d.surfaces[a]) - np.outer(kc, d.surfaces[c])
        return Fx, Fu

    def continuous(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, D) of x' = A x + B u, y = C x + D u; y the :attr:`outputs`."""
        d = self.derivatives
        n = len(STATES)
        A, B = np.zeros((n, n)), np.zeros((n, len(d.inputs)))
        for k, name in enumerate(("AX", "AZ", "QDOT")):
            A[k], B[k] = d.state[d.row(name)], d.surfaces[d.row(name)]
        A[3, STATES.index("Q")] = 1.0
        A[4, STATES.index("VZ")] = -1.0
        rows = [d.row(q) for q in d.outputs]
        return A, B, d.state[rows], d.surfaces[rows]

    def poles(self) -> np.ndarray:
        """The continuous airframe's poles (the eigenvalues of A), largest real part first."""
        p = np.linalg.eigvals(self.continuous()[0])
        return np.array(sorted(p, key=lambda q: (-q.real, q.imag)))


def _affine(row_x, row_u, states, inputs) -> sp.Expr:
    terms = [exact_float(c) * v for c, v in zip(row_x, states) if c != 0]
    terms += [exact_float(c) * v for c, v in zip(row_u, inputs) if c != 0]
    return sp.Add(*terms)


def airframe_statements(airframe: Airframe, dt: sp.Rational, symbol: Callable[[str], sp.Expr],
                        state: Callable[[str], str]) -> tuple[list[tuple[str, sp.Expr, str]], list[tuple[str, sp.Expr, str]]]:
    """(DERIVS, PROPAGATE): each a list of (target, value, what) in the program's names (module
    docstring).  ``symbol(key)`` is the program variable of a property or of an airframe
    variable ``state(name)`` names; ``dt`` is JSBSim's frame time."""
    d = airframe.derivatives
    Fx, Fu = airframe.explicit()
    names = {q: state(q) for q in STATES + ACCELERATIONS}
    X = [symbol(names[q]) for q in STATES]
    U = [symbol(p) for p in d.inputs]
    derivs: list[tuple[str, sp.Expr, str]] = []
    ka, kc = d.carried[:, 0], d.carried[:, 1]
    g = d.adot_weights
    adot_x = d.state[d.row(ADOT)] - g @ d.state[[d.row("UDOT"), d.row("WDOT")]]
    adot_u = d.surfaces[d.row(ADOT)] - g @ d.surfaces[[d.row("UDOT"), d.row("WDOT")]]
    derivs.append((ADOT, _affine(adot_x, adot_u, X, U) + exact_float(g[0]) * symbol(names["UDOT"])
                   + exact_float(g[1]) * symbol(names["WDOT"]),
                   "FGAuxiliary::Run: (u wdot - w udot)/(u^2 + w^2), wdot and udot of the frame before"))
    derivs.append((QBAR, _affine(Fx[d.row(QBAR)], Fu[d.row(QBAR)], X, U), "FGAuxiliary::Run: qbar"))
    derivs.append((CLSQ, exact_float(d.qbar_weight) * symbol(QBAR) + exact_float(d.lift_weight) * symbol(LIFT),
                   "FGAerodynamics::Run: (L/(S qbar))^2, L the lift of the frame before"))
    carried = [(ADOT, ka), (CLSQ, kc)]
    computed = [(q, names[q], f"FGAccelerations: {q}") for q in ACCELERATIONS] + [(LIFT, LIFT, "FGAerodynamics: lift")]
    computed += [(q, q, f"{q}, computed after the FCS") for q in d.outputs if q not in PROPAGATED
                 and q not in (ADOT, CLSQ, QBAR, LIFT)]
    for row, target, what in computed:
        i = d.row(row)
        value = _affine(Fx[i], Fu[i], X, U)
        for prop, k in carried:
            if k[i] != 0:
                value += exact_float(k[i]) * symbol(prop)
        derivs.append((target, value, what))
    propagate: list[tuple[str, sp.Expr, str]] = []
    for key, target, (derivative,) in INTEGRATED:
        label, weights = airframe.integrator(key)
        current = -symbol(names["VZ"]) if derivative == "-VZ" else symbol(names[derivative])
        history = [symbol(state(f"{target}_D{j}")) for j in range(1, len(weights))]
        total = sum((w * q for w, q in zip(weights, [current] + history)), sp.Integer(0))
        propagate.append((names[target], symbol(names[target]) + dt * total,
                          f"FGPropagate::Integrate, {key} by {label}"))
        for j in range(len(history) - 1, 0, -1):
            propagate.append((state(f"{target}_D{j + 1}"), history[j - 1], "its derivative's history"))
        if history:
            propagate.append((state(f"{target}_D1"), current, "its derivative's history"))
    for prop in d.outputs:
        if prop not in PROPAGATED:
            continue
        i = d.row(prop)
        if np.any(d.surfaces[i] != 0) or np.any(d.carried[i] != 0):
            raise InputError(prop, "a property FGPropagate computes depends on the surfaces or on the frame before")
        propagate.append((prop, _affine(d.state[i], [], X, []), "FGPropagate: from the new state"))
    return derivs, propagate
