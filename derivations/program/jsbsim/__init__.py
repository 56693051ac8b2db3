"""The JSBSim front end: an aircraft's flight control system as the toolkit's program.

JSBSim (the ``jsbsim`` package, an optional extra: ``pip install .[jsbsim]``) describes its
flight control systems and autopilots in XML, as channels of components.  This package
reads them as JSBSim does and makes the configuration model of
:mod:`derivations.program.model` from them, so that the translator and the transition
matrix apply unchanged:

* :mod:`.xmlfile` -- the XML read safely, every element with its file and line;
* :mod:`.aircraft` -- the channels in JSBSim's order, files resolved as JSBSim resolves them;
* :mod:`.rules` -- each linear component's difference equation, from JSBSim's source, as
  verified ledgers;
* :mod:`.values`, :mod:`.components` -- each component as statements, its nonlinear parts
  linearized about the operating point;
* :mod:`.front` -- channels as subroutines, consecutive channels of one ``execrate`` as a
  computer; :mod:`.operating` -- the operating point from JSBSim; :mod:`.table` -- the
  ``[jsbsim]`` configuration table; :mod:`.session` -- opening JSBSim itself.
"""
from .table import jsbsim_configuration

__all__ = ["jsbsim_configuration"]
