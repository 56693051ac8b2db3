"""Signals: each program variable under the report's name, one z-domain symbol apiece.

A variable computed by a computer is that computer's signal; a variable read from
another computer or from the plant is the writer's signal (synchronous frames: the
reader's index-n value is the writer's, Sec. II.D rule (d)); a variable read from
outside is an input.  Names come from the configuration's ``[names]`` (LaTeX), else
``\\mathrm{NAME}``; a name computed in more than one computer (each has its own memory)
is marked with the computer, ``e^{(FCC)}``.  The z-domain symbol's name is its LaTeX, so
sympy prints it as the report writes it; the difference equations use
``IndexedBase(symbol)[n + k]``.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from collections.abc import Iterable, Mapping

from ..program.model import Computer, Cut
from ..core.errors import InputError
from ..core.symbols import n

__all__ = ["Signal", "SignalTable", "n"]

#: The frame index of the difference equations (rules (b), (c)).


@dataclass(frozen=True)
class Signal:
    """A sequence of the simulation: ``kind`` is computed, outside, plant or cut."""

    kind: str
    owner: str
    name: str
    symbol: sp.Symbol

    @property
    def base(self) -> sp.IndexedBase:
        return sp.IndexedBase(self.symbol)

    def at(self, k: int) -> sp.Indexed:
        """The indexed value x_{n+k}."""
        return self.base[n + k]

    def describe(self) -> str:
        return {"computed": f"{self.name} of {self.owner}", "outside": f"{self.name} (outside input)",
                "plant": f"{self.name} (plant output)", "cut": f"{self.name} cut at {self.owner}"}[self.kind]


def _default_latex(name: str) -> str:
    return r"\mathrm{%s}" % name.replace("_", r"\_")


class SignalTable:
    """All signals of a configuration, by who computes or supplies them.

    Parameters
    ----------
    computers : the processors, in frame order (their ``computed``, ``reads`` and ``writes``).
    outside : the variables read from outside, in order of first appearance.
    plant_outputs : the plant paths' outputs (read through an ADC).
    names : FORTRAN variable -> its LaTeX name (``[names]``).
    source : the configuration's file name, for errors (``system.toml: names.E``).
    """

    def __init__(self, computers: Mapping[str, Computer], outside: Iterable[str], plant_outputs: Iterable[str],
                 names: Mapping[str, str], source: str):
        self.computers, self.names, self.source = computers, names, source
        self._writers: dict[str, str] = {}
        for c in computers.values():
            for w in c.writes:
                self._writers.setdefault(w, c.name)
        self._signals: dict[tuple[str, str], Signal] = {}
        self._by_symbol: dict[sp.Symbol, Signal] = {}
        owners: dict[str, list[str]] = {}
        for c in computers.values():
            for name in c.computed:
                owners.setdefault(name, []).append(c.name)
        for c in computers.values():
            for name in c.computed:
                latex = self.latex(name)
                if len(owners[name]) > 1:
                    latex = r"{%s}^{\mathrm{(%s)}}{}" % (latex, c.name.replace("_", r"\_"))
                self._add(Signal("computed", c.name, name, sp.Symbol(latex)))
        for name in outside:
            self._add(Signal("outside", "outside", name, sp.Symbol(self.latex(name))))
        for name in plant_outputs:
            self._add(Signal("plant", "plant", name, sp.Symbol(self.latex(name))))

    def where(self, key: str) -> str:
        """``file.toml: key`` for an error about the configuration these signals came from."""
        return f"{self.source}: {key}"

    def latex(self, name: str) -> str:
        """The report's LaTeX for a variable, braced so that sympy prints it verbatim.

        The trailing ``{}`` lets an index follow an accented, subscripted name: amsmath
        rejects ``{\\ddot{d}_p}_{n}`` as a double subscript, not ``{{\\ddot{d}_p}{}}_{n}``.
        """
        return "{%s}{}" % self.names.get(name, _default_latex(name))

    def _add(self, sig: Signal, key=None) -> Signal:
        if sig.symbol in self._by_symbol:
            other = self._by_symbol[sig.symbol]
            raise InputError(self.where(f"names.{sig.name}"),
                             f"{sig.symbol.name!r} names both {other.describe()} and {sig.describe()}")
        self._signals[key or (sig.owner, sig.name)] = sig
        self._by_symbol[sig.symbol] = sig
        return sig

    def computed(self, computer: str, name: str) -> Signal:
        return self._signals[(computer, name)]

    def outside(self, name: str) -> Signal:
        return self._signals[("outside", name)]

    def plant(self, name: str) -> Signal:
        return self._signals[("plant", name)]

    def read(self, computer: str, name: str) -> Signal:
        """The signal a computer's declared read of ``name`` delivers."""
        rd = self.computers[computer].reads[name]
        if rd.source == "outside":
            return self.outside(name)
        if rd.source == "plant":
            return self.plant(name)
        return self.computed(rd.source, name)

    def cut(self, cut: Cut) -> Signal:
        """The independent signal that replaces the reads at a cut."""
        key = (f"cut:{cut.reader}", cut.variable)
        if key not in self._signals:
            tag = r"\mathrm{cut}"
            if any(q.kind == "cut" and q.name == cut.variable for q in self._signals.values()):
                tag = r"\mathrm{cut}\,\mathrm{%s}" % cut.reader.replace("_", r"\_")
            sym = sp.Symbol(r"{%s}_{%s}{}" % (self.latex(cut.variable), tag))
            self._add(Signal("cut", cut.reader, cut.variable, sym), key)
        return self._signals[key]

    def output(self, name: str) -> Signal:
        """The signal a wanted transfer function's ``output`` names (writer first)."""
        writer = self._writers.get(name)
        if writer is not None:
            return self.computed(writer, name)
        if ("plant", name) in self._signals:
            return self.plant(name)
        owners = [c.name for c in self.computers.values() if name in c.computed]
        if len(owners) != 1:
            raise InputError(self.where("transfer"), f"{name} is computed by {', '.join(owners)}: "
                                                         "declare it in the writes of one of them")
        return self.computed(owners[0], name)

    def writer(self, name: str) -> str:
        """The computer that writes ``name`` at frame start (its ``writes``)."""
        return self._writers[name]

    def by_symbol(self, symbol: sp.Symbol) -> Signal:
        return self._by_symbol[symbol]

    def __iter__(self):
        return iter(self._signals.values())
