"""The configuration's data model: computers, reads, parameters, plant paths, wanted ratios.

These are the "essential system description" of Section II.D, step 1 (Table 6), as
:mod:`derivations.program.config` reads and validates them from TOML.  Every object is
plain data: what a later stage needs (a computer's assignments in frame order, the
parameter values, who writes what) is computed once here, when the configuration is
made, so that the stages read fields and never call back into the configuration.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import sympy as sp

from .fortran import Assignment, FortranName, ProgramFile, Subroutine
from .timing import Timing

__all__ = ["Parameter", "Read", "Computer", "PlantPath", "Cut", "Wanted", "Configuration"]


@dataclass(frozen=True)
class Parameter:
    """A FORTRAN name bound to a report symbol and an exact value (``[parameters]``)."""

    name: str
    symbol: sp.Symbol
    value: sp.Expr
    key: str


@dataclass(frozen=True)
class Read:
    """A variable a computer reads at frame start, and where it comes from."""

    variable: str
    source: str          # "outside", "plant" or a computer's name
    same_frame: bool
    key: str
    skew: sp.Expr = sp.Integer(0)   # seconds after frame start (data skew, Sec. II.C): outside and plant reads


@dataclass(frozen=True)
class Computer:
    """One digital processor: its frame, its programs and its I/O (rules (a)-(d)).

    ``assignments`` are all assignments of one frame, in execution order; ``computed``
    the variables it assigns, each with its first assignment.  ``bind`` maps a name its
    programs read to the ``[parameters]`` entry it stands for on this computer (Case 4:
    both computers' programs read DT, each its own frame time); the assignments read the
    parameter's name, so that no later stage needs to know.
    """

    name: str
    title: str
    frame_time: str
    programs: tuple[ProgramFile, ...]
    calls: tuple[Subroutine, ...]
    reads: dict[str, Read]
    writes: tuple[str, ...]
    key: str
    bind: dict[str, str] = field(default_factory=dict)
    assignments: tuple[Assignment, ...] = field(init=False, compare=False, repr=False)
    computed: dict[str, Assignment] = field(init=False, compare=False, repr=False)

    def __post_init__(self):
        assignments = tuple(q for sub in self.calls for q in sub.assignments)
        if self.bind:
            rename = {FortranName(k): FortranName(v) for k, v in self.bind.items()}
            assignments = tuple(dataclasses.replace(
                q, value=q.value.xreplace(rename), names=tuple(self.bind.get(n, n) for n in q.names))
                for q in assignments)
        computed: dict[str, Assignment] = {}
        for q in assignments:
            computed.setdefault(q.target, q)
        object.__setattr__(self, "assignments", assignments)
        object.__setattr__(self, "computed", computed)


@dataclass(frozen=True)
class PlantPath:
    """A continuous path: a computer's output through a ZOH, G(s), sampled at frame start."""

    title: str
    input: str
    output: str
    G: sp.Expr
    numerator: tuple      # float coefficient arrays (highest power first), the numeric route
    denominator: tuple
    key: str


@dataclass(frozen=True)
class Cut:
    """Where a loop is opened: the reads of ``variable`` in ``reader`` (a subroutine or ``plant``)."""

    reader: str
    variable: str

    def describe(self) -> str:
        where = "the plant" if self.reader == "plant" else self.reader
        return f"{self.variable} as read by {where}"


@dataclass(frozen=True)
class Wanted:
    """A transfer function the configuration asks for (``[transfer.NAME]``)."""

    name: str
    title: str
    latex: str
    output: str
    input: str
    cut: Cut | None
    key: str


@dataclass
class Configuration:
    """A simulator set-up, validated; :mod:`derivations.program.config` describes the file layout.

    Derived once, when made: ``values`` (report symbol -> exact value), ``symbols``
    (FORTRAN parameter name -> report symbol, RK -> K), ``outside_inputs``, ``writers``
    (variable -> the computer that writes it), ``owners`` (subroutine -> the first computer
    that calls it) and ``programs`` (each file once).
    """

    name: str
    path: Path | None
    title: str
    cite: str
    description: str
    tables: dict
    parameters: dict[str, Parameter]
    names: dict[str, str]
    computers: dict[str, Computer]
    plant: tuple[PlantPath, ...]
    transfer: dict[str, Wanted]
    timing: Timing
    notes: list[dict] = field(default_factory=list)
    values: dict[sp.Symbol, sp.Expr] = field(init=False, repr=False)
    symbols: dict[FortranName, sp.Symbol] = field(init=False, repr=False)
    outside_inputs: list[str] = field(init=False, repr=False)
    writers: dict[str, str] = field(init=False, repr=False)
    owners: dict[str, str] = field(init=False, repr=False)
    programs: list[ProgramFile] = field(init=False, repr=False)

    def __post_init__(self):
        self.values = {p.symbol: p.value for p in self.parameters.values()}
        self.symbols = {FortranName(name): p.symbol for name, p in self.parameters.items()}
        self.outside_inputs = list(dict.fromkeys(r.variable for c in self.computers.values()
                                                 for r in c.reads.values() if r.source == "outside"))
        self.writers, self.owners, programs = {}, {}, {}
        for c in self.computers.values():
            for w in c.writes:
                self.writers.setdefault(w, c.name)
            for sub in c.calls:
                self.owners.setdefault(sub.name, c.name)
            for p in c.programs:
                programs.setdefault(p.name, p)
        self.programs = list(programs.values())

    def where(self, key: str) -> str:
        return f"{self.name}: {key}"

    @property
    def skewed(self) -> list[Read]:
        """The reads made after their frame start (data skew, Sec. II.C)."""
        return [rd for c in self.computers.values() for rd in c.reads.values() if rd.skew != 0]

    def writer(self, variable: str) -> Computer | None:
        """The computer that writes ``variable`` (``writes``), if any."""
        name = self.writers.get(variable)
        return None if name is None else self.computers[name]

    def subroutine_owner(self, name: str) -> Computer | None:
        """The (first) computer that calls subroutine ``name``, if any."""
        owner = self.owners.get(name)
        return None if owner is None else self.computers[owner]
