"""Ranking with ties, unstable and failed candidates (derivations.study.ranking)."""
import math

from derivations.study.ranking import rank


def _row(name, fidelity, status="ok", band=math.nan):
    return {"name": name, "status": status, "fidelity": fidelity, "band_rad_s": band}


def test_ties_share_a_rank_and_bad_rows_follow():
    rows = [_row("a", 0.3), _row("b", 0.1), _row("u", math.nan, "unstable"), _row("c", 0.1 * (1 + 1e-12)),
            _row("f", math.nan, "failed")]
    out = rank(rows, "fidelity")
    assert [(r["name"], r["rank"], r["tie"]) for r in out] == [
        ("b", 1, True), ("c", 1, True), ("a", 3, False), ("u", None, False), ("f", None, False)]


def test_band_is_larger_better():
    out = rank([_row("a", 0, band=2.0), _row("b", 0, band=3.0)], "band")
    assert [r["name"] for r in out] == ["b", "a"]
