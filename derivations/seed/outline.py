"""The seed report's outline: its sections' keys, in the report's order (``build.py --only KEY``).

Apart from :mod:`derivations.seed.contents`, which derives them, so that the command line
can name them in ``--help`` and check ``--only`` without importing the derivations.
"""
__all__ = ["SECTION_KEYS"]

#: The sections' keys, in the report's order: the errata lead.
SECTION_KEYS = ("errata", "algorithmic_delay", "formulation", "translation", "parameters", "case1", "case2", "case3",
                "responses", "case4", "beyond", "studies", "checks")
