"""The candidates ranked by the study's criterion (Sec. IV.B: "which is best?", Sec. II.B).

Rows that measured (status ``ok``) are ranked by :func:`~derivations.study.measure.score`, best
first; equal scores (to :data:`TIE_RTOL`) share a rank and are marked as ties.  Unstable and
failed candidates follow, unranked, in the study's order.
"""
from __future__ import annotations

import math

from .measure import CRITERIA, score

__all__ = ["rank", "TIE_RTOL"]

#: Scores this close (relative) are a tie: the two implementations are the same loop.
TIE_RTOL = 1e-9


def rank(rows: list[dict], criterion: str) -> list[dict]:
    """``rows`` in ranked order, each with ``rank`` (int or None), ``tie`` (bool) and ``score``."""
    larger_better = CRITERIA[criterion][1]
    scored = [dict(row, score=score(row, criterion)) for row in rows]
    ok = [r for r in scored if r["status"] == "ok" and not math.isnan(r["score"])]
    rest = [dict(r, rank=None, tie=False) for r in scored if r not in ok]
    ok.sort(key=lambda r: -r["score"] if larger_better else r["score"])   # stable: the study's order on ties
    out, previous = [], None
    for n, r in enumerate(ok, start=1):
        tied = previous is not None and math.isclose(r["score"], previous["score"], rel_tol=TIE_RTOL, abs_tol=1e-15)
        r = dict(r, rank=previous["rank"] if tied else n, tie=tied)
        if tied:
            out[-1]["tie"] = True
        out.append(r)
        previous = r
    return out + rest
