"""An aircraft's flight control system as JSBSim loads it: its channels, in JSBSim's order.

``FGFDMExec::LoadModel`` (src/FGFDMExec.cpp) hands the aircraft file's ``<system>``
elements to the one ``FGFCS`` model first, every one in file order, then the first
``<autopilot>``, then the first ``<flight_control>``; ``FGFCS::Load`` (src/models/FGFCS.cpp)
appends each one's channels, in file order, to one list, and ``FGFCS::Run`` executes that
list in order every frame.  So the frame runs the channels of all ``<system>`` elements,
then the autopilot's, then the flight control's, whatever their order in the file.

An element with ``file="NAME"`` is read from a file (``FGModelLoader::Open``,
src/input_output/FGModelLoader.cpp): relative to the aircraft's directory, ``.xml``
appended when missing (``CheckPathName``); a ``<system>`` is also looked for in the
aircraft's ``Systems/`` and ``systems/`` directories and then in the systems directory of
JSBSim's root (``FGFCS::FindFullPathName``).

A channel's ``execrate`` N (``FGFCS::Load``; 0 or 1, or none, is every frame) makes it run
every N-th frame (``FGFCSChannel::Execute``, src/models/FGFCSChannel.h); its ``execute``
property switches it on and off.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ...core.errors import InputError
from .xmlfile import Node, read_xml

__all__ = ["Channel", "Aircraft", "load_aircraft", "COMPONENTS", "SECTIONS"]

#: The component elements FGFCS::Load knows (anything else it skips with an error message).
COMPONENTS = ("lag_filter", "lead_lag_filter", "washout_filter", "second_order_filter", "pure_gain",
              "scheduled_gain", "aerosurface_scale", "summer", "deadband", "switch", "kinematic", "fcs_function",
              "pid", "integrator", "actuator", "sensor", "accelerometer", "magnetometer", "gyro", "waypoint_heading",
              "waypoint_distance", "angle", "distributor", "linear_actuator")
#: The sections, in the order FGFDMExec::LoadModel loads (and so FGFCS::Run runs) them.
SECTIONS = ("system", "autopilot", "flight_control")


@dataclass(frozen=True)
class Channel:
    """One ``<channel>``: where it is, its section, rate, on/off property and components."""

    name: str
    section: str           # system, autopilot or flight_control
    section_name: str      # the section element's name attribute (or its file)
    execrate: int
    execute: str | None    # the on/off property, if any
    node: Node
    components: tuple[Node, ...]

    @property
    def where(self) -> str:
        return self.node.where


@dataclass(frozen=True)
class Aircraft:
    """An aircraft's file, its directory and its channels in JSBSim's execution order."""

    name: str
    path: Path
    channels: tuple[Channel, ...]
    files: dict[str, str]              # label -> the text of each XML file read
    interface: tuple[tuple[str, str | None, Node], ...]   # <property> declarations: name, value, node


def _label(path: Path, root: Path) -> str:
    try:
        return str(path.resolve().relative_to(root.resolve()))
    except ValueError:
        return path.name


def _find(name: str, places: list[Path]) -> Path | None:
    """FGJSBBase's CheckPathName: ``place/name``, ``.xml`` appended when the name lacks it."""
    for place in places:
        candidate = place / name
        if candidate.suffix != ".xml":
            candidate = candidate.with_name(candidate.name + ".xml")
        if candidate.is_file():
            return candidate
    return None


def _execrate(node: Node) -> int:
    text = node.get("execrate")
    if text is None or not text.strip():
        return 1
    # GetAttributeValueAsNumber reads a number; FGFCSChannel takes rates below 1 as 1
    try:
        value = float(text)
    except ValueError:
        raise InputError(node.where, f"execrate {text!r} is not a number") from None
    if value != int(value):
        raise InputError(node.where, f"execrate {text} is not a whole number of frames")
    return max(1, int(value))


def load_aircraft(path: Path, systems: Path | None, root: Path, within: tuple[Path, ...] | None = None) -> Aircraft:
    """Read the aircraft file at ``path`` and every file its sections name.

    ``systems`` is JSBSim's root systems directory (the last place a ``<system file>`` is
    looked for); ``root`` makes the labels in errors short (paths relative to it); a file a
    section names must lie under one of ``within`` (``None``: anywhere), since the report
    shows the files read.
    """
    path = Path(path)
    files: dict[str, str] = {}

    def read(p: Path) -> Node:
        label = _label(p, root)
        node = read_xml(p, label)
        files[label] = p.read_text(encoding="utf-8", errors="replace")
        return node

    document = read(path)
    if document.tag != "fdm_config":
        raise InputError(document.where, f"<{document.tag}> is not a JSBSim aircraft (<fdm_config>)")
    here = path.parent
    channels: list[Channel] = []
    interface = []
    for section in SECTIONS:
        elements = document.findall(section)
        if section != "system":
            elements = elements[:1]   # FGFDMExec::LoadModel reads the first only (FindElement)
        for element in elements:
            body = element
            source = element.get("file")
            if source:
                places = [here] + ([here / "Systems", here / "systems"] + ([systems] if systems else [])
                                   if section == "system" else [])
                found = _find(source, places)
                if found is None:
                    raise InputError(element.where, f"<{section} file={source!r}>: no such file in "
                                                    f"{', '.join(str(q) for q in places)}")
                if within is not None and not any(found.resolve().is_relative_to(q.resolve()) for q in within):
                    raise InputError(element.where, f"<{section} file={source!r}>: {found} is outside the aircraft's "
                                                    "directory and jsbsim's own (pass --allow-outside)")
                body = read(found)
                if body.tag != section:
                    raise InputError(body.where, f"read <{body.tag}> while expecting <{section}>")
            label = element.get("name") or body.get("name") or source or section
            for holder in (body, element) if body is not element else (body,):
                for prop in holder.findall("property"):
                    interface.append((prop.value(), prop.get("value"), prop))
            for ch in body.findall("channel"):
                comps = tuple(c for c in ch if c.tag in COMPONENTS)
                channels.append(Channel(ch.get("name") or f"channel at {ch.where}", section, label,
                                        _execrate(ch), ch.get("execute"), ch, comps))
    return Aircraft(document.get("name") or path.stem, path, tuple(channels), files, tuple(interface))

