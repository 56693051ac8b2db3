"""The operating point: JSBSim's property values where the nonlinear components are linearized.

The aircraft is loaded at the frame time (set before loading, :mod:`derivations.program.jsbsim.session`),
its initial conditions set and ``run_ic()`` run; if asked, JSBSim trims it
(``simulation/do_simple_trim``: 0 full, 1 longitudinal, 2 ground; ``FGTrim``); the
configuration's other properties are then set (an autopilot engaged, a setpoint), the
airframe frozen (``simulation/models/FGPropagate/enabled = 0``) and one frame run, so that
the channels have seen those properties.  The values read then are the operating point.
"""
from __future__ import annotations

from fractions import Fraction

from ...core.errors import InputError
from .session import FREEZE_AIRFRAME, AircraftSource, messages, open_fdm, require_jsbsim

__all__ = ["operating_point", "operating_fdm", "read_values", "TRIM_MODES"]

#: ``trim.mode`` -> FGTrim's mode number (``simulation/do_simple_trim``).
TRIM_MODES = {"full": 0, "longitudinal": 1, "ground": 2}


def operating_point(source: AircraftSource, dt: Fraction, names: set[str], *, initial: dict[str, float],
                    trim: int | None, properties: dict[str, float], frames: int, where: str) -> dict[str, float]:
    """The values of the properties ``names`` (those JSBSim has) at the operating point."""
    fdm = operating_fdm(source, dt, initial=initial, trim=trim, properties=properties, frames=frames, where=where)
    return read_values(fdm, names)


def read_values(fdm, names: set[str]) -> dict[str, float]:
    """The values of the properties ``names`` that JSBSim has."""
    manager = fdm.get_property_manager()
    return {name: float(fdm[name]) for name in sorted(names) if manager.hasNode(name)}


def operating_fdm(source: AircraftSource, dt: Fraction, *, initial: dict[str, float], trim: int | None,
                  properties: dict[str, float], frames: int, where: str):
    """JSBSim at the operating point: loaded, trimmed, ``properties`` set, the airframe frozen and
    ``frames`` frames run (module docstring)."""
    jsbsim = require_jsbsim(where)
    fdm = open_fdm(source, dt, initial)
    manager = fdm.get_property_manager()
    if trim is not None:
        try:
            fdm["simulation/do_simple_trim"] = trim
        except jsbsim.TrimFailureError as exc:
            said = messages()
            raise InputError(f"{where}.trim", f"JSBSim's trim did not converge ({exc}"
                                              f"{': ' + said[-300:] if said else ''})") from None
    for name, value in properties.items():
        if not manager.hasNode(name):
            raise InputError(f"{where}.properties.{name}", "JSBSim has no such property")
        fdm[name] = value
    fdm[FREEZE_AIRFRAME] = 0
    for _ in range(max(1, frames)):
        fdm.run()
    return fdm
