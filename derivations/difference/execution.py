"""Frame-by-frame execution of the programs with floats: the translator's independent route.

Nothing here uses the difference equations or the z-domain.  Each computer keeps its own
memory (all variables start at 0.0) and, every frame, does what the seed's idealized
timing says (Sec. II.D, Fig. 11): at frame start it reads its inputs -- outside data,
the values other computers wrote at that frame start (computed in their previous frame),
the plant output sampled (ADC) -- then executes its subroutines statement by statement.
A read declared ``frame = "same"`` waits for the writer's computation in this frame.
The plant is a state-space realization of G(s) (scipy ``tf2ss``) advanced over each
frame with the matrix exponential, its input held (DAC, zero-order hold) at the value
the writer wrote at frame start.

The recorded sequence of a variable is its value at each frame start, x_n, the sequence
whose z-transform the translation computes.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from collections.abc import Mapping

from ..core.errors import DerivationError
from ..core.numeric import number
from ..program.model import Computer, Cut, Parameter, PlantPath
from ..program.fortran import FortranName
from .held_plant import HeldPlant

__all__ = ["execute", "execute_computer", "parameter_floats"]


def parameter_floats(parameters: Mapping[str, Parameter]) -> dict[str, float]:
    """The parameters' values (``[parameters]``) as floats, by FORTRAN name."""
    return {name: number(p.value) for name, p in parameters.items()}


class _Machine:
    """One computer: memory, compiled statements, one frame at a time."""

    def __init__(self, computer: Computer, floats: dict[str, float]):
        self.computer = computer
        self.memory = {name: 0.0 for name in computer.computed}
        self.program = []
        for asg in computer.assignments:  # in frame order, with the computer's bind applied
            reads = [q for q in asg.reads if q not in floats]
            expr = asg.value.xreplace({FortranName(k): sp.Float(v, 30) for k, v in floats.items()})
            func = sp.lambdify([FortranName(q) for q in reads], expr, modules="math", dummify=True)
            self.program.append((asg.subroutine, asg.target, reads, func))

    def frame(self, inputs: dict[str, float], cut: Cut | None = None, cut_now=0.0, cut_next=0.0):
        """Execute one frame; ``inputs`` are this frame's latched reads."""
        assigned = set()
        for sub, target, reads, func in self.program:
            args = []
            for name in reads:
                if cut is not None and sub == cut.reader and name == cut.variable:
                    args.append(cut_next if name in assigned else cut_now)
                elif name in inputs:
                    args.append(inputs[name])
                else:
                    args.append(self.memory[name])
            self.memory[target] = float(func(*args))
            assigned.add(target)


def execute_computer(computer: Computer, floats: Mapping[str, float], inputs: dict[str, np.ndarray],
                     frames: int) -> dict[str, np.ndarray]:
    """Run one computer alone, its reads driven by ``inputs`` (name -> sequence; missing: 0).

    ``floats`` are the parameter values by FORTRAN name (:func:`parameter_floats`).  A read
    declared ``frame = "same"`` takes ``inputs[name][n + 1]`` (the writer's value of this
    frame), any other read ``inputs[name][n]``.
    """
    machine = _Machine(computer, floats)
    out = {name: np.zeros(frames) for name in machine.memory}
    for k in range(frames):
        for name, value in machine.memory.items():
            out[name][k] = value
        latched = {}
        for var, rd in computer.reads.items():
            seq = inputs.get(var)
            j = k + 1 if rd.same_frame else k
            latched[var] = float(seq[j]) if seq is not None and j < len(seq) else 0.0
        machine.frame(latched)
    return out


def _order(computers: Mapping[str, Computer]) -> list[str]:
    """Computers in an order where same-frame writers run before their readers."""
    done: list[str] = []

    def visit(name, stack):
        if name in done:
            return
        if name in stack:
            # the configuration refuses such a cycle (config_validate.same_frame_loops); reaching it is a bug
            raise DerivationError(f"execution: {computers[name].key}",
                                  f"algebraic loop through {name} (same-frame reads around a cycle)")
        for rd in computers[name].reads.values():
            if rd.same_frame:
                visit(rd.source, stack + [name])
        done.append(name)

    for name in computers:
        visit(name, [])
    return done


def execute(computers: Mapping[str, Computer], plant: tuple[PlantPath, ...], floats: Mapping[str, float],
            frame_time: float, frames: int, drive: dict[str, np.ndarray] | None = None,
            cut: Cut | None = None, cut_drive: np.ndarray | None = None) -> dict[tuple[str, str], np.ndarray]:
    """Run the computers and the plant for ``frames`` frames (synchronous, one frame time).

    Parameters
    ----------
    computers, plant : the processors in frame order, and the continuous paths.
    floats : the parameter values by FORTRAN name (:func:`parameter_floats`).
    frame_time : the common frame time in seconds (the plant's hold interval).
    drive : outside input name -> sequence (missing inputs are 0).
    cut, cut_drive : optionally, the reads at ``cut`` see ``cut_drive`` instead
        (index n if read before the variable is assigned in the frame, n+1 after).

    Returns
    -------
    dict
        ``(computer, name)`` -> values at frame starts; plant outputs as ``("plant", name)``.
    """
    drive = drive or {}
    writers = {w: c.name for c in reversed(computers.values()) for w in c.writes}   # first writer wins
    machines = {name: _Machine(c, floats) for name, c in computers.items()}
    plants = {p.output: (p, HeldPlant(p.numerator, p.denominator)) for p in plant}
    cut_drive = np.zeros(frames + 1) if cut_drive is None else np.concatenate([cut_drive, np.zeros(2)])
    out = {(c, name): np.zeros(frames) for c, m in machines.items() for name in m.memory}
    out.update({("plant", y): np.zeros(frames) for y in plants})
    order = _order(computers)

    def outside(var, k):
        seq = drive.get(var)
        return float(seq[k]) if seq is not None and k < len(seq) else 0.0

    for k in range(frames):
        start = {c: dict(m.memory) for c, m in machines.items()}   # frame start: last frame's values
        samples = {y: plant.output() for y, (_, plant) in plants.items()}  # ADC at frame start
        for (c, name), seq in out.items():
            seq[k] = samples[name] if c == "plant" else start[c][name]
        for c in order:
            latched = {}
            for var, rd in computers[c].reads.items():
                if rd.source == "outside":
                    latched[var] = outside(var, k)
                elif rd.source == "plant":
                    latched[var] = samples[var]
                elif rd.same_frame:
                    latched[var] = machines[rd.source].memory[var]
                else:
                    latched[var] = start[rd.source][var]
            m = machines[c]
            m.frame(latched, cut, cut_drive[k], cut_drive[k + 1])
        for y, (path, plant) in plants.items():
            if cut is not None and cut.reader == "plant" and cut.variable == path.input:
                u = cut_drive[k]
            else:
                u = start[writers[path.input]][path.input]   # DAC: written at frame start
            plant.advance(frame_time, u)
    return out
