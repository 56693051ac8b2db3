"""Opening JSBSim itself (the ``jsbsim`` package's Python bindings) on an aircraft, quietly.

Facts of jsbsim 1.3.3 this module honours, each read in JSBSim's source (the git mirror's
master 0b688c80; pull request 1481 for the models' ``enabled`` properties) and measured:

* ``JSBSIM_DEBUG=0`` silences the banner: ``FGFDMExec::FGFDMExec`` reads the variable into
  ``debug_lvl`` when the executive is made (src/FGFDMExec.cpp), so it is set before.
* The frame time is fixed when the model loads: every component copies
  ``fcs->GetChannelDeltaT()`` in its constructor (src/models/flight_control/FGFCSComponent.cpp)
  and the filters compute their coefficients there (FGFilter.cpp ``CalculateDynamicFilters``;
  FGActuator.cpp ``InitializeLagCoefficients``); ``set_dt`` after ``load_model`` changes
  the executive's dt but leaves the coefficients at the old one.  So ``set_dt`` comes first.
* ``simulation/models/FGPropagate/enabled = 0`` freezes the airframe: ``FGModel::Run``
  returns ``!enabled`` and ``FGPropagate::Run`` returns at once (pull request 1481,
  src/models/FGModel.cpp), while ``FGFDMExec::IncrTime`` still advances time, so dt is not 0
  and the channels' ``execrate`` counters still count (``FGFCSChannel::Execute`` counts only
  when ``fcs->GetDt() != 0``).  ``fdm.hold()`` sets ``holding``, and ``FGFCS::Run(Holding)``
  returns before any channel runs; ``suspend_integration()`` sets dt to 0, which freezes the
  airframe and stops the counters.
* An aircraft's own ``<output>`` elements (a CSV file, a socket to ``localhost``) are opened
  by every ``run_ic()``, whatever ``disable_output()`` says: ``FGFDMExec::RunIC`` calls
  ``Models[eOutput]->InitModel()``, and ``FGOutputFile::InitModel`` opens its file (named
  relative to the output path, by default JSBSim's root: the installed package's directory)
  and ``FGOutputSocket::InitModel`` connects (src/FGFDMExec.cpp, src/input_output/).  So
  JSBSim loads a copy of the aircraft file without them, in a private temporary directory
  that is also the output path, beside links to the aircraft's other files
  (:func:`without_outputs`).
"""
from __future__ import annotations

import atexit
import os
import re
import shutil
import tempfile
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from ...core.errors import InputError

__all__ = ["AircraftSource", "require_jsbsim", "open_fdm", "messages", "without_outputs", "FREEZE_AIRFRAME",
           "INSTALL_HINT"]

#: The property that stops FGPropagate (and nothing else) from running.
FREEZE_AIRFRAME = "simulation/models/FGPropagate/enabled"
INSTALL_HINT = "a [jsbsim] configuration needs the jsbsim package (1.3.3 or later): pip install .[jsbsim]"


_LOGGER = None


def require_jsbsim(where: str):
    """The ``jsbsim`` module, or :class:`InputError` at ``where`` saying what to install.

    JSBSim's messages (a trim that fails says why) go to a logger that keeps them
    (:func:`messages`) instead of the terminal: ``JSBSIM_DEBUG=0`` silences the banner and
    the loading echo, not the warnings.
    """
    global _LOGGER
    os.environ["JSBSIM_DEBUG"] = "0"
    try:
        import jsbsim
    except ImportError:
        raise InputError(where, INSTALL_HINT) from None
    if _LOGGER is None:
        class Kept(jsbsim.FGLogger):
            def __init__(self):
                super().__init__()
                self.text: list[str] = []

            def set_level(self, level):
                pass

            def file_location(self, file, line):
                pass

            def message(self, text):
                self.text.append(text)
                del self.text[:-200]

            def format(self, style):
                pass

            def flush(self):
                pass

        _LOGGER = Kept()
    jsbsim.set_logger(_LOGGER)   # thread-local: set on every use
    return jsbsim


def messages() -> str:
    """What JSBSim has said lately (its last 200 message pieces), as one line."""
    return " ".join("".join(_LOGGER.text).split()) if _LOGGER is not None else ""


@dataclass(frozen=True)
class AircraftSource:
    """Where JSBSim finds an aircraft: its model name, the directory holding the model's
    directory (``aircraft/``), and JSBSim's root (engines, systems)."""

    model: str
    aircraft_dir: Path
    root: Path

    @property
    def file(self) -> Path:
        return self.aircraft_dir / self.model / f"{self.model}.xml"

    @property
    def systems(self) -> Path:
        return self.root / "systems"


#: A top-level ``<output ...>`` element (it has attributes; a component's ``<output>`` has none).
_OUTPUT = re.compile(r"<output\b(?=[^>]*=)[^>]*?/>|<output\b(?=[^>]*=)[^>]*>.*?</output\s*>", re.S)
_COPIES: dict[AircraftSource, AircraftSource] = {}
_SCRATCH: list[Path] = []


def _scratch() -> Path:
    if not _SCRATCH:
        _SCRATCH.append(Path(tempfile.mkdtemp(prefix="delay-analysis-jsbsim-")))
        atexit.register(shutil.rmtree, _SCRATCH[0], True)
    return _SCRATCH[0]


def without_outputs(source: AircraftSource) -> AircraftSource:
    """The aircraft as JSBSim should load it for the toolkit: its file without ``<output>``
    elements, in a private temporary directory (removed when the process exits), every other
    entry of its directory a symbolic link to the original (the autopilot, systems and
    initialisation files JSBSim looks for there)."""
    if source not in _COPIES:
        text = source.file.read_text(encoding="utf-8", errors="replace")
        home = _scratch() / f"aircraft-{len(_COPIES)}"
        directory = home / source.model
        directory.mkdir(parents=True)
        for entry in sorted(source.file.parent.iterdir()):
            if entry.name != source.file.name:
                (directory / entry.name).symlink_to(entry.resolve())
        (directory / source.file.name).write_text(_OUTPUT.sub("", text), encoding="utf-8")
        _COPIES[source] = AircraftSource(source.model, home, source.root)
    return _COPIES[source]


def open_fdm(source: AircraftSource, dt: Fraction, initial: dict[str, float] | None = None):
    """A JSBSim executive with the aircraft loaded at frame time ``dt`` (set before loading),
    without its ``<output>`` elements (:func:`without_outputs`), the ``initial`` properties
    (``ic/...``) set and ``run_ic()`` done."""
    jsbsim = require_jsbsim("jsbsim")
    copy = without_outputs(source)
    fdm = jsbsim.FGFDMExec(str(source.root))
    fdm.set_output_path(str(copy.aircraft_dir))
    fdm.set_dt(float(dt))
    fdm.set_aircraft_path(str(copy.aircraft_dir))
    if not fdm.load_model(source.model):
        raise InputError(str(source.file), "JSBSim could not load this aircraft")
    fdm.disable_output()
    for name, value in (initial or {}).items():
        fdm[name] = float(value)
    fdm.run_ic()
    return fdm
