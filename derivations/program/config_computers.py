"""A configuration's computers: their programs, calls, reads, writes, and frame timing.

Each ``[computer.NAME]`` loads its program files (kept under the configuration's directory),
calls subroutines of them each frame, reads variables at frame start (from outside, the plant
or another computer, the previous frame's value or this frame's, with a data skew) and writes
last frame's values.  The frame times make the :class:`~derivations.program.timing.Timing`
(Fig. 11).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Mapping

import sympy as sp

from .config_reader import IDENT, Reader
from .fortran import FREE_FORM_SUFFIXES, ProgramFile, load_program, parse_program
from .model import Computer, Parameter, Read
from .timing import Schedule, Timing

__all__ = ["read_computers", "frame_timing"]


def _program_path(r: Reader, key: str, rel: str, base: Path, allow_outside: bool,
                  sources: Mapping[Path, str] | None = None) -> Path:
    """A program file named relative to the configuration, kept under its directory (or its text
    given in ``sources``)."""
    path = (base / rel).resolve()
    if not allow_outside and not path.is_relative_to(base.resolve()):
        r.fail(key, f"{rel} is outside the configuration's directory ({base.name}/); move it there, "
                    "or pass --allow-outside")
    if not (sources and path in sources) and not path.is_file():
        r.fail(key, f"no such program file: {rel}")
    return path


def _source(r: Reader, rkey: str, src: str, computers) -> str:
    """A read's source, matched as FORTRAN would: ``Plant`` is ``plant``, ``fcc`` is ``FCC``."""
    if src.lower() in ("outside", "plant"):
        return src.lower()
    if src in computers:
        return src
    matches = [c for c in computers if c.lower() == src.lower()]
    if len(matches) == 1:
        return matches[0]
    r.fail(rkey, f"unknown source {src!r}: expected outside, plant or one of {', '.join(computers)}")


def read_computers(r: Reader, data: dict, base: Path, allow_outside: bool = False,
               sources: Mapping[Path, str] | None = None) -> dict[str, Computer]:
    """The ``[computer.NAME]`` tables, in frame order: programs loaded (each file once), calls, reads,
    writes and bound names."""
    table = r.table(data["computer"], "computer")
    if not table:
        r.fail("computer", "at least one [computer.NAME] is needed")
    loaded: dict[Path, ProgramFile] = {}
    out = {}
    for name, spec in table.items():
        key = f"computer.{name}"
        if not IDENT.match(name) or name.lower() in ("outside", "plant"):
            r.fail(key, "a computer's name is an identifier other than outside and plant")
        r.table(spec, key)
        r.keys(spec, key, {"title", "frame_time", "programs", "calls", "reads", "writes", "bind"},
               {"frame_time", "programs", "calls"})
        programs = []
        for j, rel in enumerate(r.strings(spec, key, "programs")):
            path = _program_path(r, f"{key}.programs[{j}]", rel, base, allow_outside, sources)
            if path not in loaded:
                loaded[path] = (parse_program(sources[path], path.name, free=path.suffix.lower() in FREE_FORM_SUFFIXES)
                                if sources and path in sources else load_program(path))
            programs.append(loaded[path])
        available = {}
        for p in programs:
            for sname, sub in p.subroutines.items():
                if sname in available:
                    r.fail(f"{key}.programs", f"subroutine {sname} is in {available[sname].file} and {p.name}")
                available[sname] = sub
        calls = []
        for j, sname in enumerate(r.strings(spec, key, "calls")):
            if sname.upper() not in available:
                r.fail(f"{key}.calls[{j}]", f"subroutine {sname.upper()} is in none of the programs "
                                            f"({', '.join(p.name for p in programs)})")
            calls.append(available[sname.upper()])
        reads = {}
        raw_reads = r.table(spec.get("reads", {}), f"{key}.reads")
        for var, src in raw_reads.items():
            rkey = f"{key}.reads.{var}"
            same, skew = False, None
            if isinstance(src, dict):
                r.keys(src, rkey, {"from", "frame", "skew"}, {"from"})
                frame = src.get("frame", "previous")
                if frame not in ("previous", "same"):
                    r.fail(f"{rkey}.frame", 'expected "previous" (the default) or "same"')
                same = frame == "same"
                skew = src.get("skew")
                src = src["from"]
            if not isinstance(src, str) or not src:
                r.fail(rkey, 'expected "outside", "plant", a computer\'s name or { from = ..., frame = ... }')
            source = _source(r, rkey, src, table)
            read = Read(var.upper(), source, same, rkey)
            if skew is not None:
                read = replace(read, skew=_skew(r, f"{rkey}.skew", skew, source))
            reads[var.upper()] = read
        writes = [w.upper() for w in r.strings(spec, key, "writes", default=[])]
        if isinstance(spec.get("frame_time"), (int, float)) and not isinstance(spec["frame_time"], bool):
            r.fail(f"{key}.frame_time", f"expected the name of a parameter, e.g. frame_time = \"DT\" with "
                                        f"DT = {{ symbol = \"T\", value = {spec['frame_time']} }} in [parameters]")
        out[name] = Computer(name, r.string(spec, key, "title", default=name), r.string(spec, key, "frame_time").upper(),
                             tuple(programs), tuple(calls), reads, tuple(writes), key, _bind(r, spec, key, calls))
    return out


def _skew(r: Reader, key: str, raw, source: str) -> sp.Expr:
    """A read's data skew (Sec. II.C): seconds after frame start, exact as written (checked
    against the frame time in :func:`~derivations.program.config_validate.validate`)."""
    if source not in ("outside", "plant"):
        r.fail(key, "skew applies to reads from outside or from the plant (the input multiplexer's delay)")
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        r.fail(key, "expected a number of seconds after frame start, e.g. skew = 0.000224")
    value = sp.nsimplify(repr(raw), rational=True)
    if value < 0:
        r.fail(key, "the skew must be >= 0 (the read is made that long after the frame starts)")
    return value


def _bind(r: Reader, spec: dict, key: str, calls: list) -> dict[str, str]:
    """``bind = { DT = "DT2" }``: names the computer's programs read, each standing for a parameter
    (checked against [parameters] in :func:`~derivations.program.config_validate.validate`)."""
    table = r.table(spec.get("bind", {}), f"{key}.bind")
    read = {n for sub in calls for q in sub.assignments for n in q.reads}
    out = {}
    for name, param in table.items():
        if not isinstance(param, str) or not IDENT.match(param):
            r.fail(f"{key}.bind.{name}", "expected the name of a parameter, e.g. bind = { DT = \"DT2\" }")
        if name.upper() not in read:
            r.fail(f"{key}.bind.{name}", f"{name.upper()} is not read by the subroutines this computer calls")
        assigned = next((q for sub in calls for q in sub.assignments if q.target == name.upper()), None)
        if assigned is not None:
            r.fail(f"{key}.bind.{name}", f"{name.upper()} is assigned at {assigned.where}: only a name the "
                                         "programs never assign can stand for a parameter")
        out[name.upper()] = param.upper()
    return out


def frame_timing(r: Reader, computers: dict[str, Computer], params: dict[str, Parameter]) -> Timing:
    """Each computer's frame schedule: its frame time a known, positive parameter (Fig. 11)."""
    schedules = []
    for c in computers.values():
        if c.frame_time not in params:
            r.fail(f"{c.key}.frame_time", f"unknown parameter {c.frame_time} (not in [parameters])")
        p = params[c.frame_time]
        if not p.value > 0:
            r.fail(f"{c.key}.frame_time", "the frame time must be positive")
        schedules.append(Schedule(c.name, c.frame_time, p.symbol, p.value, c.key))
    return Timing.of(schedules)
