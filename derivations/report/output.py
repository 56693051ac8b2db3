"""Build output as bytes: artifacts (figures, CSVs) with deterministic contents.

Producers return artifacts as bytes (:class:`Artifact`); nothing touches the output
directory until the whole build has succeeded, then
:func:`derivations.report.publish.publish` swaps the complete report into place in one
step.  A failed build leaves the old report untouched.
"""
from __future__ import annotations

import io
from dataclasses import dataclass

__all__ = ["Artifact", "figure_artifacts", "figure_with_data", "csv_artifact"]


@dataclass(frozen=True)
class Artifact:
    """A file of the report: a path relative to ``report/`` and its bytes."""

    name: str
    data: bytes


def figure_artifacts(fig, stem: str) -> list[Artifact]:
    """A matplotlib figure as ``figures/<stem>.pdf`` and ``.svg`` with no timestamps.

    The SVG hash salt and the absent dates make the bytes a function of the figure alone.
    """
    import matplotlib

    out = []
    with matplotlib.rc_context({"svg.hashsalt": stem, "svg.fonttype": "none", "pdf.compression": 6}):
        for fmt, metadata in (("pdf", {"CreationDate": None, "ModDate": None, "Producer": None}),
                              ("svg", {"Date": None})):
            buf = io.BytesIO()
            fig.savefig(buf, format=fmt, metadata=metadata)
            out.append(Artifact(f"figures/{stem}.{fmt}", buf.getvalue()))
    return out


def figure_with_data(fig, stem: str, header: list[str], columns: list) -> list[Artifact]:
    """``figures/<stem>.pdf``, ``.svg`` and the plotted data beside them as ``figures/<stem>.csv``;
    closes ``fig`` (every figure of the report comes with its CSV)."""
    import matplotlib.pyplot as plt

    try:
        out = figure_artifacts(fig, stem)
    finally:
        plt.close(fig)
    return out + [csv_artifact(f"figures/{stem}.csv", header, list(zip(*columns)))]


def csv_artifact(name: str, header: list[str], rows) -> Artifact:
    """A CSV of numbers with full ``repr`` precision (round-trippable)."""
    lines = [",".join(header)]
    lines += [",".join(repr(float(v)) if not isinstance(v, str) else v for v in row) for row in rows]
    return Artifact(name, ("\n".join(lines) + "\n").encode())
