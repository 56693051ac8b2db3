"""Tables 1 and 2 as the 1980 report prints them: Table 1's statements and names, Table 2's rows.

The toolkit regenerates the statements (:func:`derivations.responses.integration.fortran_statement`)
and the limits (:func:`derivations.responses.integration_response.case_limits`) for any Δ; what
is the seed's own is here: the printed statements and common names of Table 1, keyed by Δ, and
the rows of Table 2 with their labels.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import sympy as sp

from ..responses.integration import DELTA_EQ13, TABLE1_DELTAS, fortran_statement, integration_recursion
from ..responses.integration_response import case_limits

__all__ = ["TABLE1_PRINTED", "common_name", "table1_rows", "Case", "CASES", "table2_limits"]

#: Table 1 as the transcription prints it, keyed by Δ: (FORTRAN statement, common name).
TABLE1_PRINTED = {
    sp.Integer(0): ("Y = Y + T * XPAST", "Euler"),
    sp.Rational(1, 2): ("Y = Y + T * (X/2 + XPAST/2)", "Trapezoidal"),
    sp.Integer(1): ("Y = Y + T * X", "Rectangular"),
    sp.Rational(3, 2): ("Y = Y + T * (3*X/2 - XPAST/2)", "Second order Adams"),
}


def common_name(delta) -> str:
    """Table 1's common name for Δ (a convention, not derived); '' when Table 1 has none."""
    entry = TABLE1_PRINTED.get(sp.nsimplify(delta) if not isinstance(delta, sp.Basic) else delta)
    return entry[1] if entry else ""


def table1_rows() -> list[dict]:
    """Table 1 regenerated: Δ, the recursion, the printed statement, its name, the seed's text."""
    rows = []
    for d in TABLE1_DELTAS:
        rec = integration_recursion(d)
        printed = TABLE1_PRINTED.get(d, ("", ""))[0]
        statement = fortran_statement(rec)
        rows.append({"delta": d, "recursion": rec.equation(), "statement": statement,
                     "name": common_name(d), "printed": printed,
                     "matches": (statement == printed) if printed else None})
    return rows


@dataclass(frozen=True)
class Case:
    """A row of Table 2: one integrator (single) or two in series (double)."""

    key: str
    label: str
    deltas: tuple

    @property
    def double(self) -> bool:
        return len(self.deltas) == 2


#: Table 2's rows, in its order, with the labels the regenerated table prints.
CASES = (
    Case("euler", "Δ = 0 (Euler)", (sp.Integer(0),)),
    Case("trap", "Δ = 0.5 (trapezoidal)", (sp.Rational(1, 2),)),
    Case("eq13", "Δ = 0.5 + 1/π", (DELTA_EQ13,)),
    Case("rect", "Δ = 1 (rectangular)", (sp.Integer(1),)),
    Case("adams", "Δ = 1.5 (Adams)", (sp.Rational(3, 2),)),
    Case("adams_trap", "Δ = 1.5, 0.5 (Adams plus trapezoidal)", (sp.Rational(3, 2), sp.Rational(1, 2))),
    Case("rect_eq13", "Δ = 1, 0.5 + 1/π (rectangular plus Δ = 0.81831)", (sp.Integer(1), DELTA_EQ13)),
)


@lru_cache(maxsize=1)
def table2_limits() -> dict:
    """Every Table 2 limit: ``{(case key, column): Limit}`` at full scan resolution."""
    return {(c.key, col): lim for c in CASES for col, lim in case_limits(c.deltas).items()}
