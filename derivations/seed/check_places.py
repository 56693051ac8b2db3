"""Where the seed's checks that no ledger step produces get their values (issue 12, item 5).

Most printed values are compared with a ledger step's result, and the ledger marks that step
(:meth:`~derivations.core.ledger.Ledger.mark`).  The rest come from numeric computations
that are not ledger steps: Table 2's scans of Eq. 12 and the advance-ratio search (Sec.
II.A.3), the stated parameter values (Sec. III, Case 1), the hybrid frequency responses
(Eqs. 16-17, Figs. 14, 17, 21) and the multirate periods (Sec. II.A.4-5).  Each is linked to
the table, figure or subsection that shows it, named as such in the link.
"""
from __future__ import annotations

from ..report.render import figure_anchor as _figure_anchor
from ..report.targets import place
from .responses import FIGURES

__all__ = ["PLACES", "TABLE2_ANCHOR", "OPTIMA_ANCHOR", "PARAMETERS_ANCHOR", "FIFTY_SEVENTY_ANCHOR", "figure_anchor"]

#: The anchors the section templates put on these places (HTML ``id``, LaTeX ``\hypertarget``).
TABLE2_ANCHOR = "table2-regenerated"
OPTIMA_ANCHOR = "table2-optima"
PARAMETERS_ANCHOR = "parameters-values"
FIFTY_SEVENTY_ANCHOR = "beyond-50-70"


def figure_anchor(stem: str) -> str:
    """The anchor the figure macros give ``figures/<stem>.svg``."""
    return _figure_anchor(f"figures/{stem}.svg")


PLACES = {
    "case1.K": place("parameters", PARAMETERS_ANCHOR, "values",
                     "the stated parameter values (Sec. III, Case 1): a value stated, not derived"),
    "t2": place("algorithmic_delay", TABLE2_ANCHOR, "Table 2",
                "Table 2 regenerated: a numeric scan of Eq. 12 over ωT, not a ledger step"),
    "t2.best": place("algorithmic_delay", OPTIMA_ANCHOR, "best ratios",
                     "the best advance ratio of each timing case: a grid search over the bands, not a ledger step"),
    **{f"responses.{key}.first_alias": place(
        "responses", figure_anchor(f"fig{freq}_{key}_frequency"), f"Fig. {freq}",
        f"the seed's Figure {freq} regenerated: the hybrid frequency response (Eqs. 16-17), "
        "a numeric computation, not a ledger step")
       for key, (freq, _) in FIGURES.items()},
    "sec2a4": place("beyond", FIFTY_SEVENTY_ANCHOR, "50/70 ms",
                    "the 50 ms / 70 ms configuration's common period: its timing, not a ledger step"),
    "sec2a5": place("beyond", figure_anchor("beyond_frame_slip"), "frame slip",
                    "the frame-slip figure: the transport delay over one slip cycle, simulated, not a ledger step"),
}
