"""Difference equations from program text and timing: rules (a)-(d) of Section II.D.

(a) Consider one frame of one processor, its subroutines executed in the order called.
(b) Label every input to the frame, "either data from outside sources or variables
    computed during the previous frame", index n.
(c) Label every computation of the frame index n+1.
(d) Apply the same rules to each additional processor.

Applied statement by statement: a variable read before this frame assigns it is its
previous-frame value (n); read after, it is this frame's (n+1) -- which is why Case 2's
ENGINE sees DELTC_{n+1} (computed by CONTROL earlier in the same frame) while Case 3's
ENGINE, on the other computer, reads the DELTC_n written at frame start (Table 13's
note).  Parameters become the report's symbols (RK -> K, DT -> T ...).  The results are
Tables 10 and 13.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from collections.abc import Mapping

from ..program.model import Computer, Cut
from ..core.errors import InputError
from ..program.fortran import Assignment, FortranName
from .signals import Signal, SignalTable, n

__all__ = ["DifferenceEquation", "ComputerEquations", "difference_equations", "iterate"]


@dataclass(frozen=True)
class DifferenceEquation:
    """One statement's difference equation ``x_{n+1} = ...`` and the statement it came from."""

    assignment: Assignment
    signal: Signal
    equation: sp.Eq


@dataclass(frozen=True)
class ComputerEquations:
    """A processor's difference equations for one frame, and the signals it reads."""

    computer: Computer
    equations: tuple[DifferenceEquation, ...]
    inputs: tuple[Signal, ...]     # read from outside, other computers, the plant or a cut
    cut: Cut | None
    cut_used: bool

    @property
    def unknowns(self) -> list[Signal]:
        """The computed signals, in the order of their final assignment."""
        return [q.signal for q in self.equations]


def _check_linear(rhs: sp.Expr, asg: Assignment):
    signals = sorted(rhs.atoms(sp.Indexed), key=sp.default_sort_key)
    if not signals:
        return
    try:
        poly = sp.Poly(rhs, *signals)
    except sp.PolynomialError:
        poly = None
    if poly is None or poly.total_degree() > 1:
        raise InputError(asg.where, "not linear in the signals: "
                         f"{' '.join(asg.text.split())} (a product, quotient or function of variables "
                         "has no transfer function)")


def difference_equations(computer: Computer, parameters: Mapping[FortranName, sp.Symbol], signals: SignalTable,
                         cut: Cut | None = None) -> ComputerEquations:
    """Label one processor's frame by rules (a)-(c) (Sec. II.D; Tables 10, 13).

    Parameters
    ----------
    computer : the processor (rule (d): call once per processor).
    parameters : FORTRAN parameter names -> report symbols (RK -> K, TL -> T_L, DT -> T ...).
    signals : the configuration's :class:`~derivations.difference.signals.SignalTable`.
    cut : optional; reads of ``cut.variable`` in subroutine ``cut.reader`` see the cut
        signal instead, at the index the read would have had (the loop opened there).

    Raises
    ------
    InputError
        ``file:line``: a variable read that is neither a parameter, an input of this
        computer nor computed by it; a variable assigned twice in one frame; a
        statement that is not linear in the variables.
    """
    params = parameters
    computed = computer.computed
    assigned: dict[str, Assignment] = {}
    inputs: dict[Signal, None] = {}
    equations = []
    cut_used = False
    for asg in computer.assignments:
        mapping = {}
        for name in asg.reads:
            sym = FortranName(name)
            k = 1 if name in assigned else 0
            if sym in params:
                mapping[sym] = params[sym]
            elif cut is not None and asg.subroutine == cut.reader and name == cut.variable:
                sig = signals.cut(cut)
                inputs[sig] = None
                mapping[sym] = sig.at(k)
                cut_used = True
            elif name in computer.reads:
                rd = computer.reads[name]
                sig = signals.read(computer.name, name)
                inputs[sig] = None
                # rule (b): an input at frame start is n -- unless it is read after its
                # writer's computation in this same frame (frame = "same"): then n+1
                mapping[sym] = sig.at(1 if rd.same_frame else 0)
            elif name in computed:
                # rule (b): computed in the previous frame -> n; rule (c): this frame -> n+1
                mapping[sym] = signals.computed(computer.name, name).at(k)
            else:
                raise InputError(asg.where, f"{name} is read but never assigned by {computer.name}, "
                                            f"and is neither an input of it ({signals.where(computer.key)}.reads) "
                                            "nor a parameter ([parameters])")
        if asg.target in assigned:
            raise InputError(asg.where, f"{asg.target} is assigned twice in one frame (first at "
                                        f"{assigned[asg.target].where}); rule (c) labels each "
                                        "computation n+1 once")
        rhs = asg.value.xreplace(mapping)
        _check_linear(rhs, asg)
        sig = signals.computed(computer.name, asg.target)
        equations.append(DifferenceEquation(asg, sig, sp.Eq(sig.at(1), rhs, evaluate=False)))
        assigned[asg.target] = asg
    return ComputerEquations(computer, tuple(equations), tuple(inputs), cut, cut_used)


def iterate(ce: ComputerEquations, inputs: dict, frames: int, values: dict) -> dict:
    """Iterate the difference equations numerically from zero initial values.

    ``inputs`` maps input :class:`~derivations.difference.signals.Signal` s to sequences (missing:
    0); ``values`` maps report symbols to numbers.  Returns ``{Signal: x_0 ... x_{frames-1}}``.
    """
    import numpy as np

    floats = {k: sp.Float(sp.N(v, 30), 30) for k, v in values.items()}
    state = {q.signal: np.zeros(frames + 1) for q in ce.equations}
    by_base = {q.signal.base: q.signal for q in ce.equations}
    by_base.update({sig.base: sig for sig in ce.inputs})
    compiled = []
    for q in ce.equations:
        atoms = sorted(q.equation.rhs.atoms(sp.Indexed), key=sp.default_sort_key)
        args = [(by_base[a.base], int(a.indices[0] - n)) for a in atoms]
        func = sp.lambdify(atoms, q.equation.rhs.xreplace(floats), modules="math", dummify=True)
        compiled.append((q.signal, args, func))

    def value(sig, j):
        if sig in state:
            return state[sig][j]
        seq = inputs.get(sig)
        return float(seq[j]) if seq is not None and j < len(seq) else 0.0

    for j in range(frames):
        for sig, args, func in compiled:
            state[sig][j + 1] = float(func(*[value(s, j + k) for s, k in args]))
    return {sig: seq[:frames] for sig, seq in state.items()}
