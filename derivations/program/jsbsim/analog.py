"""The reference loop: the flight control system's analog prototypes, closed through the continuous airframe.

The seed compares the simulated loop with the system it simulates (Case 1 is the reference
for Cases 2-3).  A JSBSim loop's reference is the aircraft with an ideal analog control
system: every component on the path replaced by its analog prototype
(:attr:`~derivations.program.jsbsim.components.Translated.analog`: a filter's continuous
transfer, a PID's Kp + Ki/s + Kd s ...; no frame delays, since an analog system reads each
signal as it is), and, with ``airframe = "simulated"``, the airframe as the continuous plant
y = (C (sI - A)^{-1} B + D) u (:meth:`~derivations.program.jsbsim.airframe.Airframe.continuous`).
With the airframe frozen it is the channels' analog prototype alone.

The loop is a set of linear equations in the signals with coefficients rational in s, solved
at each s = j omega (:meth:`AnalogLoop.response`): no polynomial in s is formed, so the
reference is as accurate as a linear solve of a dozen unknowns.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ...core.errors import InputError
from ...core.symbols import s
from ..fortran import FortranName

__all__ = ["AnalogLoop", "analog_loop"]


@dataclass(frozen=True)
class AnalogLoop:
    """The reference loop's signals, their equations' coefficients and the airframe's plant."""

    unknowns: tuple[str, ...]
    input: str
    output: str
    coefficients: tuple          # (row, column or None for the input, f(s)) for every equation's term
    plant: tuple | None          # (A, B, C, D, input columns, output rows) of the airframe
    notes: tuple[str, ...]

    def response(self, omega) -> np.ndarray:
        """output/input at s = j omega for each omega (rad/s)."""
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        n = len(self.unknowns)
        out = np.empty(len(omega), dtype=complex)
        for k, w in enumerate(omega):
            x = 1j * w
            M, b = np.eye(n, dtype=complex), np.zeros(n, dtype=complex)
            for row, column, f in self.coefficients:
                if column is None:
                    b[row] += f(x)
                else:
                    M[row, column] -= f(x)
            if self.plant is not None:
                A, B, C, D, inputs, outputs = self.plant
                G = C @ np.linalg.solve(x * np.eye(len(A)) - A, B) + D
                for i, row in enumerate(outputs):
                    for j, column in enumerate(inputs):
                        M[row, column] -= G[i, j]
            out[k] = np.linalg.solve(M, b)[self.unknowns.index(self.output)]
        return out


def analog_loop(cfg) -> AnalogLoop:
    """The reference loop of a JSBSim configuration (module docstring)."""
    fe = cfg.jsbsim
    names = {v: k for k, v in fe.variables.items()}
    equations = dict(fe.analog)
    plant_rows, plant_inputs = [], []
    if fe.airframe is not None:
        plant_rows = [names[q] for q in fe.airframe.outputs if q in names]
        plant_inputs = [names[q] for q in fe.airframe.inputs]
        for q in plant_inputs:
            if q not in equations:
                raise InputError(cfg.where("jsbsim"), f"the analog loop has no equation for the surface {fe.variables[q]}")
    unknowns = tuple(sorted(equations)) + tuple(q for q in plant_rows if q not in equations)
    index = {q: i for i, q in enumerate(unknowns)}
    if fe.output_name not in index:
        raise InputError(cfg.where("jsbsim"), f"{fe.output} has no analog equation")
    terms = []
    for target, expr in equations.items():
        expr = sp.expand(sp.sympify(expr))
        for sym in sorted(expr.free_symbols - {s}, key=lambda q: q.name):
            if not isinstance(sym, FortranName):
                raise InputError(cfg.where("jsbsim"), f"{fe.variables.get(target, target)}: {sym} in its analog prototype")
            coefficient = sp.cancel(sp.diff(expr, sym))
            f = sp.lambdify(s, coefficient, modules="numpy")
            column = None if sym.name == fe.input_name else index.get(sym.name)
            if column is None and sym.name != fe.input_name:
                raise InputError(cfg.where("jsbsim"), f"{fe.variables.get(target, target)} reads "
                                                      f"{fe.variables.get(sym.name, sym.name)}, which the analog loop lacks")
            terms.append((index[target], column, f))
    plant = None
    if fe.airframe is not None:
        A, B, C, D = fe.airframe.continuous()
        rows = [fe.airframe.outputs.index(fe.variables[q]) for q in plant_rows]
        plant = (A, B, C[rows], D[rows], tuple(index[q] for q in plant_inputs), tuple(index[q] for q in plant_rows))
    return AnalogLoop(unknowns, fe.input_name, fe.output_name, tuple(terms), plant, tuple(fe.analog_notes))
