"""The seed's own inputs: its programs, its cases as configurations, its printed values.

Everything the 1980 report supplies lives under ``derivations/seed/``: the FORTRAN of
Fig. 10 and Tables 9 and 12 (``programs/``), Cases 1-3 as configurations of the toolkit
(``configs/``; Case 1 holds the parameters) and every printed number with its
reading of the OCR text (``data/published/``).
"""
from __future__ import annotations

from pathlib import Path

from ..core.errors import InputError

__all__ = ["SEED_DIR", "PROGRAMS_DIR", "CONFIGS_DIR", "REGISTRY_DIR", "STUDIES_DIR", "SEED_SOURCES", "BUILTIN",
           "builtin_configuration"]

SEED_DIR = Path(__file__).resolve().parent
#: The seed's programs (Fig. 10, Tables 9 and 12) as FORTRAN files.
PROGRAMS_DIR = SEED_DIR / "programs"
#: Cases 1-3 as configurations.
CONFIGS_DIR = SEED_DIR / "configs"
#: The printed values and their readings (the published-value registry).
REGISTRY_DIR = SEED_DIR / "data" / "published"
#: The seed's studies (Sec. IV.B), each beside the configurations it names.
STUDIES_DIR = SEED_DIR / "studies"
#: The seed's FORTRAN, configurations and studies: inputs of the units that read them (the
#: translation, the parameters and the cases, which load the configurations for their parameter
#: values), kept out of the other units' cache keys (:mod:`derivations.report.cache`).
SEED_SOURCES = (PROGRAMS_DIR, CONFIGS_DIR, STUDIES_DIR)
#: The built-in configurations: the seed's Cases 1-3.
BUILTIN = ("case1", "case2", "case3")


def builtin_configuration(name: str) -> "Configuration":  # noqa: F821 - imported when called
    """One of the seed's cases: ``"case1"``, ``"case2"`` or ``"case3"``."""
    from ..program.config import load_configuration   # here: the command line reads this module early

    if name not in BUILTIN:
        raise InputError(name, f"no built-in configuration (available: {', '.join(BUILTIN)})")
    # the seed keeps its programs beside its configurations, in seed/programs/
    return load_configuration(CONFIGS_DIR / f"{name}.toml", allow_outside=True)
