"""A report for a user's own configuration (``python build.py --config system.toml``).

The same pipeline as the seed's report: the configuration is read and validated
(:mod:`derivations.program.config`), its programs translated (:mod:`derivations.loops.translate`,
by :func:`derivations.api.analyse`, the library's call) and the translation rendered.
Computers at different frame times are solved by the transition matrix instead
(:mod:`derivations.report.multirate`); a JSBSim aircraft's report is
:mod:`derivations.report.jsbsim`'s.  A user's configuration has no published values, so its
``checks.json`` (:mod:`derivations.report.checks_file`) lists the verifications its ledgers ran,
with their measured differences, tolerances and ratios; ``results.json`` holds its transfer functions
(:mod:`derivations.report.results`).
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

from ..core.printing import configured
from ..program.config import load_configuration
from .output import Artifact
from .render import Section

__all__ = ["user_sections"]


def user_sections(path: Path, progress: Callable[[str], None],
                  allow_outside: bool = False) -> tuple[list[Section], list[Artifact], dict]:
    """Sections, extra artifacts and title block for the configuration at ``path``.

    ``allow_outside``: the configuration may name program files outside its directory.
    """
    from ..api import analyse
    from ..responses.route import uses_translator
    from .response_figures import response_section
    from .checks_file import checks_artifact, section_verifications
    from .results import results_artifact
    from .translation import translation_section

    progress(f"reading {path}")
    configuration = load_configuration(path, allow_outside=allow_outside, multirate=True)
    meta = {"title": configured(configuration.title),
            "subtitle": f"Configuration {Path(path).name}, analysed by the procedure of NASA CR-152340, Sec. II.D",
            "abstract": configured(configuration.description or ""),
            # the PDF's metadata (hyperref) and the page's <meta>: what the document is, not who wrote the simulator
            "author": f"delay-analysis, from the configuration {Path(path).name}",
            "subject": f"{configured(configuration.title)}: transfer functions derived from the programs by the procedure "
                       "of NASA CR-152340 (Sec. II.D), verified against a frame-by-frame run, and their "
                       "hybrid frequency responses",
            "keywords": ["simulator", "time delay", "z-transform", "zero-order hold", Path(path).stem]}
    if getattr(configuration, "jsbsim", None) is not None:   # a JSBSim aircraft, proven by JSBSim (issue 24)
        from .jsbsim import jsbsim_sections

        return jsbsim_sections(configuration, progress, meta)
    if not uses_translator(configuration):  # the transition matrix (Sec. IV.B)
        from .multirate import multirate_sections

        sections, artifacts = multirate_sections(configuration, progress)
        return sections, artifacts, meta
    progress(f"translating {configuration.title}")
    analysis = analyse(configuration)   # the library's calls (derivations.api): one translation
    translation = analysis.translation
    sections = [translation_section(translation, figures=True)]
    sections.append(response_section(configuration, translation))  # Eqs. 16-19, Sec. IV.A
    return sections, [checks_artifact([], section_verifications(sections)), results_artifact(translation)], meta
