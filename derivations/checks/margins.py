"""The margin of every cross-check: measured difference, tolerance and their ratio (issue 19 item 2).

``python build.py check`` prints one line per cross-check (a route against another, and a value
against its printed digits), ordered by ratio so that the worst comes last, and refuses a route
cross-check whose ratio exceeds :data:`~derivations.core.agreement.MARGIN`: a hundredfold margin,
so that another processor, BLAS kernel or library version cannot tip it over.  A printed literal's
margin is what its digits leave and is reported, not held to the bound.
"""
from __future__ import annotations

from ..core.agreement import MARGIN

__all__ = ["margin_rows", "margin_lines", "lost_margins"]

#: The kinds with a measured difference against a tolerance.
_KINDS = ("cross-check", "printed digits")


def margin_rows(verifications: list[dict]) -> list[dict]:
    """The verification rows (``checks.json``) with a tolerance, by ratio, the largest last."""
    rows = [r for r in verifications if r["kind"] in _KINDS]
    return sorted(rows, key=lambda r: (r["ratio"], r["id"]))


def margin_lines(verifications: list[dict]) -> list[str]:
    """One line per :func:`margin_rows` row, then the worst route cross-check's ratio."""
    rows = margin_rows(verifications)
    width = max([len(r["id"]) for r in rows] + [2])
    lines = [f"{'id':<{width}}  {'measured':>9}  {'tolerance':>9}  {'ratio':>8}  kind"]
    lines += [f"{r['id']:<{width}}  {r['measured']:9.2e}  {r['tolerance']:9.1e}  {r['ratio']:8.1e}  {r['kind']}"
              for r in rows]
    routes = [r for r in rows if r["kind"] == "cross-check"]
    if routes:
        worst = max(routes, key=lambda r: r["ratio"])
        lines.append(f"worst cross-check ratio {worst['ratio']:.1e} ({worst['id']}); the bound is {MARGIN:g} "
                     f"({len(routes)} cross-checks, {len(rows) - len(routes)} against printed digits)")
    return lines


def lost_margins(verifications: list[dict]) -> list[dict]:
    """The route cross-checks whose ratio exceeds :data:`~derivations.core.agreement.MARGIN`."""
    return [r for r in margin_rows(verifications) if r["kind"] == "cross-check" and r["ratio"] > MARGIN]
