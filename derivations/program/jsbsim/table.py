"""The ``[jsbsim]`` table of a configuration: which aircraft, which property is driven and
which measured, at which frame time and operating point.

::

    title = "c172x altitude hold"            # optional (default: the aircraft and the two properties)
    description = "..."                      # optional

    [jsbsim]
    aircraft = "c172x"                       # from the installed jsbsim package, or a path to NAME/NAME.xml
    input = "ap/altitude_setpoint"           # the property driven (no component may write it)
    output = "fcs/elevator-pos-rad"          # the property measured
    dt = "1/120"                             # optional: the frame time, s (JSBSim's default 1/120)
    channels = ["Pitch altitude hold", "Pitch"]   # optional: only these channels may lie on the path
    trim = { altitude_ft = 4000, speed_kts = 100, mode = "longitudinal" }   # optional
    initial = { "ic/gamma-deg" = 0 }         # optional: more initial conditions (before run_ic)
    properties = { "ap/altitude_hold" = 1 }  # optional: set after the trim (an autopilot engaged)
    settle = 1.0                             # optional: seconds run before the operating point is read
    airframe = "simulated"                   # optional: "frozen" (the default) or "simulated"
    amplitudes = [10, 1]                     # optional: the proofs' sine amplitudes, in the input's units
    transcription = { file = "althold.toml", output = "ap/elevator_cmd" }   # optional (below)

``trim``'s ``altitude_ft`` and ``speed_kts`` are the initial conditions ``ic/h-sl-ft`` and
``ic/vt-kts`` (true airspeed); ``mode`` is FGTrim's (``full``, ``longitudinal`` (the
default), ``ground``); the engines are started (``propulsion/set-running = -1``) unless
``initial`` says otherwise.  Without ``trim`` the operating point is the initial condition.
``amplitudes`` are the sine amplitudes JSBSim is driven with for the proofs (default 1 with the
airframe frozen; with it simulated, two at least, default 10 and 1).  ``transcription`` names
a FORTRAN configuration transcribing the channels from ``input`` to ``output`` by hand: the
report shows its transfer function equal, exactly, to the XML route's.

``airframe = "simulated"`` closes the loop through the airframe as JSBSim integrates it
(:mod:`derivations.program.jsbsim.airframe`), linearized by JSBSim at the operating point
(:mod:`derivations.program.jsbsim.jacobians`); ``"frozen"`` holds every airframe property at
the operating point, as JSBSim does with ``FGPropagate`` disabled.
Every error names the key: ``system.toml: jsbsim.output: no component ... writes ...``.
"""
from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

from ...core.errors import InputError
from ...core.text import check_text
from .aircraft import load_aircraft
from .components import references
from .airframe import Airframe
from .front import JSBSimConfiguration, aliases, build_configuration
from .jacobians import airframe_inputs, measure_derivatives
from .operating import TRIM_MODES, operating_fdm, read_values
from .session import AircraftSource, require_jsbsim
from .values import split_sign

__all__ = ["jsbsim_configuration", "TOP_LEVEL", "KEYS", "DEFAULT_DT", "DEFAULT_SETTLE"]

#: The top-level keys beside [jsbsim] (the rest of a configuration is made from the aircraft).
TOP_LEVEL = {"title", "description", "cite", "jsbsim"}
KEYS = {"aircraft", "input", "output", "dt", "channels", "trim", "initial", "properties", "settle", "airframe",
        "amplitudes", "transcription"}
#: ``airframe`` values: JSBSim's airframe frozen (every airframe property held), or simulated.
AIRFRAME_MODES = ("frozen", "simulated")
#: Seconds run, airframe frozen, after ``properties`` are set and before the operating point is read.
DEFAULT_SETTLE = 1.0
#: FGFDMExec's default frame time (src/FGFDMExec.cpp: dT = 1.0/120.0).
DEFAULT_DT = Fraction(1, 120)
_TRIM = {"altitude_ft": "ic/h-sl-ft", "speed_kts": "ic/vt-kts"}


def _fail(name: str, key: str, what: str):
    raise InputError(f"{name}: {key}", what)


def _string(name, table, key, required=True):
    value = table.get(key)
    if value is None and not required:
        return None
    if not isinstance(value, str) or not value.strip():
        _fail(name, f"jsbsim.{key}", "expected a non-empty string")
    return check_text(value.strip(), f"{name}: jsbsim.{key}")


def _number(name, key, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        _fail(name, key, "expected a finite number")
    return float(value)


def _values(name, table, key) -> dict[str, float]:
    spec = table.get(key, {})
    if not isinstance(spec, dict):
        _fail(name, f"jsbsim.{key}", 'expected a table of property = number, e.g. { "ap/altitude_hold" = 1 }')
    return {split_sign(k)[1]: _number(name, f"jsbsim.{key}.{k}", v) for k, v in spec.items()}


def _dt(name, value) -> Fraction:
    if value is None:
        return DEFAULT_DT
    try:
        if isinstance(value, bool):
            raise ValueError
        dt = Fraction(value) if isinstance(value, (int, str)) else Fraction(repr(value))
    except (ValueError, ZeroDivisionError, TypeError):
        _fail(name, "jsbsim.dt", f"{value!r} is not a frame time (write seconds, e.g. \"1/120\" or 0.01)")
    if dt <= 0:
        _fail(name, "jsbsim.dt", "the frame time must be positive")
    return dt


def _source(name, spec: str, base: Path, jsbsim, allow_outside: bool) -> AircraftSource:
    root = Path(jsbsim.get_default_root_dir())
    if "/" not in spec and not spec.endswith(".xml"):
        source = AircraftSource(spec, root / "aircraft", root)
        if not source.file.is_file():
            known = sorted(p.name for p in (root / "aircraft").iterdir() if (p / f"{p.name}.xml").is_file())
            _fail(name, "jsbsim.aircraft", f"no aircraft {spec!r} in the jsbsim package (it has {', '.join(known)})")
        return source
    file = (base / spec).resolve()
    if not allow_outside and not file.is_relative_to(base.resolve()):
        _fail(name, "jsbsim.aircraft", f"{spec} is outside the configuration's directory ({base.name}/); move it "
                                       "there, or pass --allow-outside")
    if not file.is_file():
        _fail(name, "jsbsim.aircraft", f"no such file: {spec}")
    if file.stem != file.parent.name:
        _fail(name, "jsbsim.aircraft", f"JSBSim loads an aircraft NAME from NAME/NAME.xml: {spec} is not so named")
    return AircraftSource(file.stem, file.parent.parent, root)


def jsbsim_configuration(data: dict, name: str, path: Path | None, base: Path,
                         allow_outside: bool = False) -> JSBSimConfiguration:
    """The configuration a ``[jsbsim]`` table describes (module docstring); errors name the key.

    An aircraft given by path must lie under the configuration's directory unless
    ``allow_outside`` (``--allow-outside``), as program files must; the files its sections
    name must lie in its own directory tree or in jsbsim's root (:func:`~.aircraft.load_aircraft`).
    """
    for k in data:
        if k not in TOP_LEVEL:
            _fail(name, k, f"not read beside [jsbsim] (allowed: {', '.join(sorted(TOP_LEVEL))}): the computers, "
                           "programs and transfer function are made from the aircraft")
    table = data["jsbsim"]
    if not isinstance(table, dict):
        _fail(name, "jsbsim", "expected a table")
    for k in table:
        if k not in KEYS:
            _fail(name, f"jsbsim.{k}", f"unknown key (allowed: {', '.join(sorted(KEYS))})")
    jsbsim = require_jsbsim(f"{name}: jsbsim")
    spec = _string(name, table, "aircraft")
    input_prop, output_prop = (split_sign(_string(name, table, k))[1] for k in ("input", "output"))
    if input_prop == output_prop:
        _fail(name, "jsbsim.output", "the output is the input")
    dt = _dt(name, table.get("dt"))
    channels = table.get("channels")
    if channels is not None and (not isinstance(channels, list) or not all(isinstance(c, str) for c in channels)):
        _fail(name, "jsbsim.channels", "expected a list of channel names")
    initial = _values(name, table, "initial")
    trim = None
    if "trim" in table:
        spec_trim = table["trim"]
        if not isinstance(spec_trim, dict):
            _fail(name, "jsbsim.trim", "expected { altitude_ft = ..., speed_kts = ..., mode = ... }")
        for k, v in spec_trim.items():
            if k == "mode":
                if v not in TRIM_MODES:
                    _fail(name, "jsbsim.trim.mode", f"expected one of {', '.join(TRIM_MODES)}")
            elif k in _TRIM:
                initial[_TRIM[k]] = _number(name, f"jsbsim.trim.{k}", v)
            else:
                _fail(name, f"jsbsim.trim.{k}", f"unknown key (allowed: {', '.join(sorted(_TRIM))}, mode)")
        trim = TRIM_MODES[spec_trim.get("mode", "longitudinal")]
        initial.setdefault("propulsion/set-running", -1.0)
    properties = _values(name, table, "properties")
    settle = _number(name, "jsbsim.settle", table.get("settle", DEFAULT_SETTLE))
    if settle < 0:
        _fail(name, "jsbsim.settle", "expected seconds, 0 or more")
    source = _source(name, spec, base, jsbsim, allow_outside)
    aircraft = load_aircraft(source.file, source.systems, source.aircraft_dir,
                             within=None if allow_outside else (source.file.parent, source.root))
    mode = table.get("airframe", "frozen")
    if mode not in AIRFRAME_MODES:
        _fail(name, "jsbsim.airframe", f"expected one of {', '.join(AIRFRAME_MODES)}")
    amplitudes = table.get("amplitudes", [10.0, 1.0] if mode == "simulated" else [1.0])
    if not isinstance(amplitudes, list) or not amplitudes:
        _fail(name, "jsbsim.amplitudes", "expected a list of positive numbers")
    amplitudes = [_number(name, f"jsbsim.amplitudes[{k}]", a) for k, a in enumerate(amplitudes)]
    if any(a <= 0 for a in amplitudes):
        _fail(name, "jsbsim.amplitudes", "the amplitudes must be positive")
    if mode == "simulated" and len(amplitudes) < 2:
        _fail(name, "jsbsim.amplitudes", "the closed loop through the airframe is proven at two amplitudes at least")
    transcription = table.get("transcription")
    if transcription is not None:
        if not isinstance(transcription, dict) or set(transcription) != {"file", "output"} or not all(
                isinstance(v, str) and v.strip() for v in transcription.values()):
            _fail(name, "jsbsim.transcription", 'expected { file = "transcription.toml", output = "property" }')
    wanted = {input_prop, output_prop}
    written, read = set(), set()
    for c in aircraft.channels:
        if c.execute:
            wanted.add(split_sign(c.execute)[1])
        for node in c.components:
            reads, writes = references(node)
            wanted |= reads | set(writes) | {q for w in writes for q, _ in aliases(w)}
            wanted |= {f"{writes[0]}/malfunction/{flag}" for flag in
                       ("fail_zero", "fail_hardover", "fail_stuck", "fail_low", "fail_high")}
            if channels is None or c.name in channels:
                written |= set(writes)
                read |= reads
    frames = round(Fraction(repr(settle)) / dt)
    fdm = operating_fdm(source, dt, initial=initial, trim=trim, properties=properties, frames=frames,
                        where=f"{name}: jsbsim")
    operating = read_values(fdm, wanted)
    if input_prop not in operating:
        _fail(name, "jsbsim.input", f"JSBSim has no property {input_prop} (declare it, e.g. <property> in a system)")
    airframe = None
    if mode == "simulated":
        airframe = _airframe(fdm, written, (read | {output_prop}) - written, operating, f"{name}: jsbsim.airframe")
    title = data.get("title") or f"JSBSim {aircraft.name}: {output_prop} driven by {input_prop}"
    if not isinstance(title, str):
        _fail(name, "title", "expected a string")
    description = data.get("description", "")
    cite = data.get("cite", "")
    for key, value in (("description", description), ("cite", cite)):
        if not isinstance(value, str):
            _fail(name, key, "expected a string")
    return build_configuration(aircraft, source, dt, input_prop, output_prop, operating, name=name, path=path,
                               title=check_text(title, f"{name}: title"),
                               description=check_text(description, f"{name}: description", lines="paragraph"),
                               cite=cite or "JSBSim (jsbsim.sourceforge.net), its flight control components",
                               channels=channels, key="jsbsim", initial=initial, trim=trim, properties=properties,
                               airframe=airframe, settle=frames,
                               proof={"amplitudes": tuple(amplitudes), "transcription": transcription, "data": data,
                                      "name": name, "base": base, "allow_outside": allow_outside})


def _airframe(fdm, written: set[str], read: set[str], operating: dict[str, float], where: str) -> Airframe:
    """The airframe linearized by JSBSim at the operating point in ``fdm``: its inputs are the
    properties the channels write that move its accelerations, its outputs the properties the
    channels read that move with its state or its inputs."""
    manager = fdm.get_property_manager()
    canonical = sorted(w for w in written if manager.hasNode(w)
                       and not any(q in written for q, _ in aliases(w) if q.endswith("-rad")))
    inputs = airframe_inputs(fdm, canonical, where)
    # a surface's other units are the channels' (FGFCS::SetDePos and the like), not the airframe's
    written = written | {q for w in written for q, _ in aliases(w)}
    candidates = sorted(q for q in read if manager.hasNode(q) and q not in written)
    d = measure_derivatives(fdm, inputs, candidates, where)
    return Airframe(d.restricted([q for q in candidates if d.moves(q)]))
