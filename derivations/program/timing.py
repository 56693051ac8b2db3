"""Frame schedules: each computer's frame time, the common period, synchronous or multirate.

Sec. II.D's idealized timing (Fig. 11) gives every computer a frame of length T_i: it
reads its inputs at frame start and writes, just after, what it computed in its
previous frame.  When all computers share one frame time the loop is synchronous and
the z-domain has one variable z = e^{sT} (Cases 1-3).  Case 4 of the seed runs two
computers at T_1 = 75 ms and T_2 = 50 ms: the pattern of frame starts repeats every
common period T = lcm(T_1, T_2) = 150 ms, in which computer i runs T/T_i frames (2 and
3), the basis of the vector switch decomposition.  :class:`Timing` holds that data once,
so the multirate work reads it from one place instead of adding special cases.

>>> import sympy as sp
>>> t = Timing.of([Schedule("A", "DT1", sp.Symbol("T_1"), sp.Rational(3, 40), "computer.A"),
...                Schedule("B", "DT2", sp.Symbol("T_2"), sp.Rational(1, 20), "computer.B")])
>>> t.period, t.phases, t.synchronous
(3/20, {'A': 2, 'B': 3}, False)
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from math import gcd
from typing import TYPE_CHECKING

import sympy as sp

from ..core.errors import InputError

if TYPE_CHECKING:   # the model imports this module: named for the annotations only
    from .model import Configuration

__all__ = ["Schedule", "Timing", "frame_times", "frame_order", "resolve_variable"]


@dataclass(frozen=True)
class Schedule:
    """One computer's frame: the frame-time parameter, its report symbol and exact value."""

    computer: str
    parameter: str       # the FORTRAN name in [parameters] (``frame_time = "DT"``)
    symbol: sp.Symbol    # the report's symbol (T)
    value: sp.Expr       # exact and positive
    key: str             # the configuration key of the computer (``computer.FCC``)


def _rational_lcm(ratios: list[sp.Rational]) -> sp.Rational:
    """Least common multiple of positive rationals: lcm of numerators over gcd of denominators."""
    num, den = 1, 0
    for q in ratios:
        p, d = int(q.p), int(q.q)
        num = num * p // gcd(num, p)
        den = gcd(den, d)
    return sp.Rational(num, den)


@dataclass(frozen=True)
class Timing:
    """The frame schedules of a configuration's computers, in frame order.

    ``period`` is the common period, the least common multiple of the frame times when
    they are commensurate (their ratios rational), else ``None``; ``phases[computer]``
    is the number of that computer's frames in one period.  ``synchronous`` means one
    frame-time parameter for every computer: one rate, one symbol, one z.
    """

    schedules: dict[str, Schedule]
    period: sp.Expr | None = field(compare=False)
    phases: dict[str, int] | None = field(compare=False)
    synchronous: bool = field(compare=False)

    @classmethod
    def of(cls, schedules) -> "Timing":
        """The timing of ``schedules`` (one per computer, each value exact and positive)."""
        schedules = {q.computer: q for q in schedules}
        if not schedules:
            raise ValueError("Timing needs at least one schedule")
        first = next(iter(schedules.values())).value
        ratios = [sp.simplify(q.value / first)
                  for q in schedules.values()]
        period = phases = None
        if all(r.is_Rational and r > 0 for r in ratios):
            period = sp.simplify(first * _rational_lcm(ratios))
            phases = {name: int(sp.simplify(period / q.value)) for name, q in schedules.items()}
        synchronous = len({q.parameter for q in schedules.values()}) == 1
        return cls(schedules, period, phases, synchronous)

    @property
    def parameters(self) -> list[str]:
        """The frame-time parameters, each once, in frame order."""
        return list(dict.fromkeys(q.parameter for q in self.schedules.values()))

    @property
    def frame_time(self) -> sp.Symbol:
        """The one frame time T of a synchronous configuration (raises if multirate)."""
        if not self.synchronous:
            raise ValueError(f"frame times {', '.join(self.parameters)} differ: no single frame time")
        return next(iter(self.schedules.values())).symbol

    @property
    def frame_value(self) -> sp.Expr:
        """The value of :attr:`frame_time` (exact)."""
        self.frame_time   # noqa: B018 - the same refusal when multirate
        return next(iter(self.schedules.values())).value


# --- the event rules of the idealized timing (Sec. II.D, Fig. 11) ------------------------------
# One statement of them for the two time-domain routes that must agree without sharing code:
# the event-driven simulator (derivations.simulation.events) and the transition matrix
# (derivations.responses.transition).

def _time(value) -> Fraction | float:
    """A frame time as an exact fraction when it is rational, else a float."""
    value = sp.nsimplify(value) if not isinstance(value, sp.Basic) else value
    if isinstance(value, sp.Rational):
        return Fraction(int(value.p), int(value.q))
    return float(sp.N(value, 30))


def frame_times(cfg: Configuration) -> dict[str, Fraction | float]:
    """Each computer's frame time (exact where rational)."""
    return {name: _time(q.value) for name, q in cfg.timing.schedules.items()}


def frame_order(cfg: Configuration, names) -> list[str]:
    """Computers starting a frame together, same-frame writers before their readers."""
    names, done = list(names), []

    def visit(name):
        if name in done:
            return
        for rd in cfg.computers[name].reads.values():
            if rd.same_frame and rd.source in names:
                visit(rd.source)
        done.append(name)

    for name in names:
        visit(name)
    return done


def resolve_variable(cfg: Configuration, variable: str) -> tuple[str, str]:
    """``("plant", NAME)`` or ``(computer, NAME)`` for a recorded variable (``COMPUTER.NAME`` allowed)."""
    if "." in variable:
        comp, name = variable.split(".", 1)
        if comp not in cfg.computers or name.upper() not in cfg.computers[comp].computed:
            raise InputError(cfg.where("computer"), f"no computer {comp} computing {name}")
        return comp, name.upper()
    name = variable.upper()
    if any(p.output == name for p in cfg.plant):
        return "plant", name
    writer = cfg.writer(name)
    if writer is not None:
        return writer.name, name
    owners = [c.name for c in cfg.computers.values() if name in c.computed]
    if len(owners) != 1:
        raise InputError(cfg.where("computer"), f"{name} is computed by {len(owners) or 'no'} computers"
                                                f"{' (' + ', '.join(owners) + '): name one as COMPUTER.' + name if owners else ''}")
    return owners[0], name
