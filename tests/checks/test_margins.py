"""derivations.checks.margins: every cross-check's margin, the worst last, and the hundredfold bound."""
from derivations.checks.margins import lost_margins, margin_lines, margin_rows


def _row(id, kind, measured, tolerance):
    return {"id": id, "kind": kind, "measured": measured, "tolerance": tolerance,
            "ratio": 0.0 if tolerance == 0 else measured / tolerance}


ROWS = [_row("a.1", "cross-check", 1e-14, 1e-9), _row("b.2", "exact", 0.0, 0.0),
        _row("c.3", "printed digits", 1.1e-7, 5e-7), _row("d.4", "cross-check", 3e-12, 1e-10),
        _row("e.5", "cross-check", 5e-13, 1e-9)]


def test_rows_are_by_ratio_the_worst_last_and_exact_steps_left_out():
    assert [r["id"] for r in margin_rows(ROWS)] == ["a.1", "e.5", "d.4", "c.3"]


def test_lines_end_with_the_worst_cross_check():
    lines = margin_lines(ROWS)
    assert lines[0].split()[:4] == ["id", "measured", "tolerance", "ratio"]
    assert lines[-2].startswith("c.3") and lines[-2].endswith("printed digits")
    assert lines[-1] == ("worst cross-check ratio 3.0e-02 (d.4); the bound is 0.01 "
                         "(3 cross-checks, 1 against printed digits)")


def test_a_cross_check_within_a_hundredfold_is_lost_a_printed_literal_is_not():
    assert [r["id"] for r in lost_margins(ROWS)] == ["d.4"]
    assert lost_margins([r for r in ROWS if r["id"] != "d.4"]) == []
