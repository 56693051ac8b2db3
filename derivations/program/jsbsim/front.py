"""A JSBSim flight control system as the toolkit's program: channels -> subroutines -> computers.

The configuration model (:mod:`derivations.program.model`) is built directly:

* **Which components.**  Those on a signal path from the driven ``input`` property to the
  measured ``output`` property (a component reads a property another writes; FGFCS's
  surface positions in rad and deg are one value, ``FGFCS::SetDePos`` and the like,
  src/models/FGFCS.cpp).  Every other property a path component reads is held at its
  operating-point value: its deviation is 0.
* **One channel, one subroutine**, its components' statements
  (:mod:`derivations.program.jsbsim.components`) in file order.
* **Computers.**  Channels run in JSBSim's order (:mod:`derivations.program.jsbsim.aircraft`);
  consecutive channels of one ``execrate`` N form one computer with frame time N dt.  Within a
  computer, rules (a)-(c) of Sec. II.D read a property as JSBSim does, as it stands when
  read: this frame's value if an earlier statement assigned it, else the previous frame's.
* **Reads between computers.**  A property an earlier computer writes is read this frame
  (``frame = "same"``): the value it holds after the writer's latest run, at any rate.  One a
  later computer writes is its value from before this frame: the configuration's default
  read, the writer's value at its latest frame start, which is JSBSim's only when the writer
  starts whenever the reader does (its execrate divides the reader's); otherwise refused.
* **Timing.**  JSBSim runs a channel of execrate N in frames k = N - 1, 2N - 1, ... counted
  from 0 after ``run_ic`` (``FGFCSChannel::Execute``: the counter starts at N, is reset to 0
  when it reaches N, then incremented, and the channel runs when it is N again); every
  computer here starts at t = 0, so JSBSim's frame k is the toolkit's frame starting at
  (k + 1) dt, for every rate at once.
* **The airframe** (``airframe``, :mod:`derivations.program.jsbsim.airframe`): absent, every
  airframe property is held (JSBSim's airframe frozen).  Given, it is one more part of the
  signal graph, reading the surfaces it depends on and writing the airframe properties the
  channels read, and its two subroutines ``DERIVS`` and ``PROPAGATE`` run first on the
  computer of the frame time dt, before the channels, as JSBSim's frame does (shifted to start
  at its later models).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from fractions import Fraction

import sympy as sp

from ...core.errors import InputError
from ...core.symbols import T
from ..fortran import Assignment, FortranName, ProgramFile, Subroutine
from ..model import Computer, Configuration, Parameter, Read, Wanted
from ..timing import Schedule, Timing
from .aircraft import Aircraft, Channel
from .airframe import Airframe, airframe_statements
from .components import Context, Linearized, Statement, component_property, references, translate_component
from .session import AircraftSource
from .values import Environment, split_sign

__all__ = ["FrontEnd", "JSBSimConfiguration", "build_configuration", "aliases", "airframe_listing", "RADTODEG", "AIRFRAME_FILE"]

#: FGJSBBase::radtodeg = 180/M_PI, in doubles (src/FGJSBBase.h).
RADTODEG = 180.0 / math.pi
_SURFACES = ("left-aileron", "right-aileron", "elevator", "rudder", "flap", "speedbrake", "spoiler")


def aliases(prop: str) -> list[tuple[str, sp.Rational]]:
    """The FGFCS properties that change with ``prop`` when it is written: (property, factor)."""
    for surface in _SURFACES:
        rad, deg = f"fcs/{surface}-pos-rad", f"fcs/{surface}-pos-deg"
        if prop == rad:
            return [(deg, sp.Rational(repr(RADTODEG)))]
        if prop == deg:
            return [(rad, sp.Rational(repr(1 / RADTODEG)))]
    return []


@dataclass(frozen=True)
class FrontEnd:
    """What the JSBSim front end found: for the report, the proof and the checks.

    ``variables`` maps each program name to the property (or ``property#memory``) it stands
    for; ``held`` lists the properties the path reads that carry no signal; ``channels``
    the channels on the path, ``(name, section, execrate)``, in JSBSim's order.
    """

    aircraft: str
    source: AircraftSource
    dt: Fraction
    input: str
    output: str
    variables: dict[str, str]
    linearized: tuple[Linearized, ...]
    held: tuple[str, ...]
    operating_point: dict[str, float]
    channels: tuple[tuple[str, str, int], ...]
    initial: dict[str, float] = field(default_factory=dict)
    trim: int | None = None
    properties: dict[str, float] = field(default_factory=dict)
    airframe: Airframe | None = None
    settle: int = 0
    analog: dict[str, sp.Expr] = field(default_factory=dict)
    analog_notes: tuple[str, ...] = ()
    #: what the report's proofs are asked: ``amplitudes``, ``transcription`` ({file, output}), and
    #: the configuration's ``data``, ``name`` and ``base`` (for a sub-path's configuration)
    proof: dict = field(default_factory=dict, compare=False)

    @property
    def input_name(self) -> str:
        return self._name(self.input)

    @property
    def output_name(self) -> str:
        return self._name(self.output)

    def _name(self, prop: str) -> str:
        return next(k for k, v in self.variables.items() if v == prop)

    def to_data(self) -> dict:
        """Plain data for the report and ``results.json``: the path's channels, every
        linearization with where it holds, the held properties and their operating values."""
        return {"aircraft": self.aircraft, "dt": str(self.dt), "input": self.input, "output": self.output,
                "channels": [{"name": n, "section": s, "execrate": r} for n, s, r in self.channels],
                "linearized": [q.to_json() for q in self.linearized],
                "held": {p: self.operating_point.get(p) for p in self.held},
                "variables": dict(sorted(self.variables.items())),
                "airframe": None if self.airframe is None else {"inputs": list(self.airframe.inputs),
                                                                 "outputs": list(self.airframe.outputs)}}


@dataclass
class JSBSimConfiguration(Configuration):
    """A :class:`~derivations.program.model.Configuration` made from a JSBSim aircraft, with
    what its front end found (``jsbsim``)."""

    jsbsim: FrontEnd | None = None


class _Names:
    """Program names for properties and internal variables: upper case, unique, stable."""

    def __init__(self):
        self.names: dict[str, str] = {}
        self.taken: set[str] = set()

    def __call__(self, key: str) -> str:
        if key not in self.names:
            prop, _, what = key.partition("#")
            base = re.sub(r"[^A-Za-z0-9]+", "_", prop).strip("_").upper() or "P"
            if what:
                base += "__" + re.sub(r"[^A-Za-z0-9]+", "_", what).upper()
            if base[0].isdigit():
                base = "P_" + base
            name, k = base, 2
            while name in self.taken:
                name, k = f"{base}_{k}", k + 1
            self.names[key] = name
            self.taken.add(name)
        return self.names[key]


@dataclass
class _Part:
    channel: int           # the channel's index among those running; AIRFRAME for the airframe
    node: object           # the component's XML node (None for the airframe)
    reads: set
    writes: list


AIRFRAME = -1
#: The airframe's place in errors and listings.
AIRFRAME_FILE = "airframe (linearized by JSBSim at the operating point)"


def _path(parts: list[_Part], input_prop: str, output_prop: str, where: str) -> list[_Part]:
    """The components on a signal path from ``input_prop`` to ``output_prop``."""
    def related(p):
        return {p} | {q for q, _ in aliases(p)}

    writers: dict[str, list[_Part]] = {}
    for part in parts:
        for w in part.writes:
            for q in related(w):
                writers.setdefault(q, []).append(part)
    forward, frontier = set(), [input_prop]
    seen_props = {input_prop}
    while frontier:
        prop = frontier.pop()
        for part in parts:
            if id(part) not in forward and prop in part.reads:
                forward.add(id(part))
                for w in part.writes:
                    for q in related(w) - seen_props:
                        seen_props.add(q)
                        frontier.append(q)
    if output_prop not in writers:
        raise InputError(where, f"no component of the selected channels writes {output_prop}")
    backward, frontier = set(), list(writers[output_prop])
    while frontier:
        part = frontier.pop()
        if id(part) in backward:
            continue
        backward.add(id(part))
        for r in part.reads:
            frontier += writers.get(r, [])
    kept = [p for p in parts if id(p) in forward and id(p) in backward]
    if not kept:
        raise InputError(where, f"{output_prop} does not depend on {input_prop}: no component path joins them")
    return kept


def build_configuration(aircraft: Aircraft, source: AircraftSource, dt: Fraction, input_prop: str,
                        output_prop: str, operating: dict[str, float], *, name: str, path, title: str,
                        description: str, cite: str, channels: list[str] | None, key: str,
                        initial=None, trim=None, properties=None, airframe: Airframe | None = None,
                        settle: int = 0, proof: dict | None = None) -> JSBSimConfiguration:
    """The configuration of ``aircraft``'s channels between ``input_prop`` and ``output_prop``.

    ``operating`` holds the operating point's property values (from JSBSim,
    :mod:`derivations.program.jsbsim.operating`); ``channels`` restricts the path to the
    named channels (the others are held at the operating point); ``key`` names the
    configuration table in errors.
    """
    where = f"{name}: {key}"
    input_prop, output_prop = split_sign(input_prop)[1], split_sign(output_prop)[1]
    chosen = list(aircraft.channels)
    if channels is not None:
        known = {c.name for c in chosen}
        for c in channels:
            if c not in known:
                raise InputError(f"{where}.channels", f"no channel {c!r} (channels: {', '.join(sorted(known))})")
        chosen = [c for c in chosen if c.name in channels]
    linearized: list[Linearized] = []
    running = []
    for c in chosen:
        if c.execute and not operating.get(split_sign(c.execute)[1], 0.0):
            linearized.append(Linearized(c.name, "channel", c.where, "execute",
                                         f"the channel does not run ({c.execute} is off at the operating point)",
                                         f"while {c.execute} stays off"))
            continue
        running.append(c)
    parts = []
    for index, c in enumerate(running):
        for node in c.components:
            reads, writes = references(node)
            parts.append(_Part(index, node, reads, writes))
    if airframe is not None:
        parts.insert(0, _Part(AIRFRAME, None, set(airframe.inputs), list(airframe.outputs)))
    for part in parts:
        if input_prop in part.writes and part.channel == AIRFRAME:
            raise InputError(f"{where}.input", f"{input_prop} is an airframe property: the driven property must be "
                                               "one no model computes")
        if input_prop in part.writes:
            raise InputError(part.node.where, f"{component_property(part.node)} writes the input {input_prop}: "
                                              "a driven property must be written by no component")
    kept = _path(parts, input_prop, output_prop, f"{where}.output")
    owner: dict[str, _Part] = {}
    for part in kept:
        for w in part.writes:
            if w in owner:
                here = AIRFRAME_FILE if part.node is None else part.node.where
                there = AIRFRAME_FILE if owner[w].node is None else owner[w].node.where
                raise InputError(here, f"{w} is written here and at {there}: a property with two writers on the "
                                       "path has no single equation")
            owner[w] = part
    signals = {input_prop} | set(owner)
    signals |= {q for w in owner for q, _ in aliases(w)}
    env = Environment(operating, signals)
    names = _Names()
    names(input_prop)
    held = sorted({r for part in kept for r in part.reads} - signals)

    def symbol(prop: str) -> sp.Expr:
        return FortranName(names(prop))

    read_anywhere = {r for part in kept for r in part.reads} | {output_prop}
    sub_names = _unique([c.name for c in running])
    bodies: dict[int, list[Assignment]] = {}
    airframe_subs: list[Subroutine] = []
    analog: dict[str, sp.Expr] = {}
    analog_notes: list[str] = []
    for part in kept:
        if part.channel == AIRFRAME:
            airframe_subs = _airframe_subroutines(airframe, sp.Rational(dt), symbol, names, sub_names)
            continue
        channel = running[part.channel]
        ctx = Context(sp.Rational(dt) * channel.execrate, float(dt) * channel.execrate, env, symbol,
                      lambda component, what: f"{component}#{what}")
        out = translate_component(part.node, ctx)
        linearized += out.linearized
        analog_notes += out.analog_notes
        for target, value in out.analog:
            analog[names(target)] = value
        for w in part.writes:
            for alias, factor in aliases(w):
                if alias in read_anywhere and alias not in owner:
                    analog[names(alias)] = factor * symbol(w)
        statements = list(out.statements)
        for w in part.writes:
            statements += [Statement(alias, factor * symbol(w), part.node) for alias, factor in aliases(w)
                           if alias in read_anywhere and alias not in owner]
        for q in statements:
            target = names(q.target)
            reads = tuple(sorted(s.name for s in q.value.free_symbols if isinstance(s, FortranName)))
            bodies.setdefault(part.channel, []).append(Assignment(
                target, q.value, q.node.file, q.node.line, q.node.line, f"{target} = {sp.sstr(q.value)}",
                sub_names[part.channel], reads))
    subroutines = {i: Subroutine(sub_names[i], running[i].node.file, running[i].node.line, tuple(body))
                   for i, body in bodies.items()}
    if airframe is not None and not airframe_subs:
        raise InputError(f"{where}.output", f"{output_prop} does not depend on the airframe: no loop closes through it")
    computers, parameters = _computers(aircraft, running, subroutines, dt, names(input_prop), names(output_prop), key,
                                       airframe_subs)
    schedules = [Schedule(c.name, c.frame_time, parameters[c.frame_time].symbol, parameters[c.frame_time].value, c.key)
                 for c in computers.values()]
    wanted = Wanted("H", f"{output_prop} / {input_prop}", "H(z)", names(output_prop), names(input_prop), None,
                    f"{key}.output")
    variables = {v: k for k, v in names.names.items()}
    front = FrontEnd(aircraft.name, source, dt, input_prop, output_prop, variables, tuple(linearized),
                     tuple(held), dict(operating),
                     tuple((running[i].name, running[i].section, running[i].execrate) for i in sorted(subroutines)),
                     dict(initial or {}), trim, dict(properties or {}), airframe, settle, analog,
                     tuple(analog_notes), dict(proof or {}))
    return JSBSimConfiguration(name=name, path=path, title=title, cite=cite, description=description, tables={},
                               parameters=parameters, names={}, computers=computers, plant=(),
                               transfer={"H": wanted}, timing=Timing.of(schedules), jsbsim=front)


def _airframe_subroutines(airframe: Airframe, dt: sp.Rational, symbol, names: "_Names",
                           taken: list[str]) -> list[Subroutine]:
    """The airframe's ``DERIVS`` and ``PROPAGATE`` (:func:`~.airframe.airframe_statements`), their
    statements numbered as the lines of :data:`AIRFRAME_FILE`'s listing."""
    derivs, propagate = airframe_statements(airframe, dt, symbol, lambda q: f"airframe#{q}")
    out, line = [], 0
    for name, statements in (("DERIVS", derivs), ("PROPAGATE", propagate)):
        if name in taken:
            raise InputError(AIRFRAME_FILE, f"a channel's subroutine is already named {name}")
        body = []
        for target, value, what in statements:
            line += 1
            program = names(target)
            reads = tuple(sorted(s.name for s in value.free_symbols if isinstance(s, FortranName)))
            body.append(Assignment(program, value, AIRFRAME_FILE, line, line, f"{program} = {sp.sstr(value)}", name,
                                   reads))
        out.append(Subroutine(name, AIRFRAME_FILE, body[0].line, tuple(body)))
    return out


def airframe_listing(cfg) -> str:
    """The airframe program's text, one statement a line (the lines :data:`AIRFRAME_FILE` cites)."""
    lines = []
    for computer in cfg.computers.values():
        for sub in computer.calls:
            if sub.file == AIRFRAME_FILE:
                lines += [a.text for a in sub.assignments]
    return "\n".join(lines) + "\n"


def _identifier(text: str) -> str:
    name = re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_").upper() or "CHANNEL"
    return "C_" + name if name[0].isdigit() else name


def _unique(texts: list[str]) -> list[str]:
    out: list[str] = []
    for text in texts:
        base = name = _identifier(text)
        k = 2
        while name in out:
            name, k = f"{base}_{k}", k + 1
        out.append(name)
    return out


def _computers(aircraft: Aircraft, running: list[Channel], subroutines: dict[int, Subroutine], dt: Fraction,
               input_name: str, output_name: str, key: str, airframe: list[Subroutine] = ()):
    """Consecutive channels of one execrate as one computer; reads between them by JSBSim's order;
    the airframe's subroutines first on the first computer, which must run every frame."""
    by_file: dict[str, dict[str, Subroutine]] = {}
    for sub in subroutines.values():
        by_file.setdefault(sub.file, {})[sub.name] = sub
    programs = {label: ProgramFile(label, aircraft.files[label], by_file[label]) for label in by_file}
    if airframe:
        subroutines = {AIRFRAME - k: sub for k, sub in enumerate(airframe[::-1])} | dict(subroutines)
        programs[AIRFRAME_FILE] = ProgramFile(AIRFRAME_FILE, "\n".join(a.text for s in airframe for a in s.assignments),
                                              {s.name: s for s in airframe})
    rate_of = lambda i: 1 if i < 0 else running[i].execrate
    groups: list[list[int]] = []
    for index in sorted(subroutines):
        if groups and rate_of(groups[-1][-1]) == rate_of(index):
            groups[-1].append(index)
        else:
            groups.append([index])
    if airframe and len(groups) > 1:
        raise InputError(f"{key}.channels", "the airframe runs every frame and the channels on the path at other "
                                            "execrates read it and drive it: the toolkit does not model JSBSim's "
                                            "reads between such rates (select channels of execrate 1)")
    parameters: dict[str, Parameter] = {}
    names = ["FCS"] if len(groups) == 1 else [f"FCS{g + 1}" for g in range(len(groups))]
    rates = {name: rate_of(group[0]) for name, group in zip(names, groups)}
    computed = {a.target: name for name, group in zip(names, groups) for i in group
                for a in subroutines[i].assignments}
    computers = {}
    for position, (name, group) in enumerate(zip(names, groups)):
        rate = rates[name]
        param = "DT" if rate == 1 else f"DT{rate}"
        if param not in parameters:
            symbol = T if rate == 1 else sp.Symbol(f"T_{rate}", positive=True)
            parameters[param] = Parameter(param, symbol, sp.Rational(dt) * rate, f"{key}.dt")
        calls = tuple(subroutines[i] for i in group)
        own = {a.target for sub in calls for a in sub.assignments}
        reads: dict[str, Read] = {}
        for a in (a for sub in calls for a in sub.assignments):
            for var in a.names:
                if var in own or var in reads:
                    continue
                if var == input_name:
                    reads[var] = Read(var, "outside", False, f"{key}.input")
                    continue
                writer = computed[var]
                earlier = names.index(writer) < position
                if not earlier and rate % rates[writer]:
                    raise InputError(a.where, f"{var} is read here before channel group {writer} (execrate "
                                              f"{rates[writer]}) computes it, and {writer} does not run every "
                                              f"time this channel does (execrate {rate}): JSBSim's value is its "
                                              "latest run's, which no frame-start read gives")
                reads[var] = Read(var, writer, earlier, f"{key}.channels")
        files = list(dict.fromkeys(sub.file for sub in calls))
        title = ", ".join("the airframe's " + subroutines[i].name if i < 0 else running[i].name for i in group)
        title += f" (execrate {rate})" if rate != 1 else ""
        computers[name] = (title, param, tuple(programs[f] for f in files), calls, reads)
    out = {}
    for name, (title, param, progs, calls, reads) in computers.items():
        readers = {v for other, spec in computers.items() if other != name for v, rd in spec[4].items()
                   if rd.source == name}
        own = {a.target for sub in calls for a in sub.assignments}
        writes = tuple(sorted(readers | ({output_name} & own)))
        out[name] = Computer(name, title, param, progs, calls, reads, writes, f"{key}.channels")
    return out, parameters
