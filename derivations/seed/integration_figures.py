"""Figs. 2a-e and 3a-b regenerated, and two figures beyond the seed: data and plot in pairs.

Each ``*_data`` function returns plain arrays (tested directly); each ``*_plot`` draws them
and returns a matplotlib figure; :func:`artifacts` turns a figure and its data into the
PDF, SVG and CSV files of the report.
"""
from __future__ import annotations

import math

import numpy as np

from ..responses.integration_response import (AMPLITUDE_DB, PHASE_DEG, THETA_MAX, amplitude_db, double_ratio,
                                   phase_deg, single_ratio)
from ..report.output import Artifact, figure_with_data

__all__ = ["THETA_MIN", "FIGURE_POINTS", "fig2_data", "fig2_plot", "fig3_data", "fig3_plot",
           "band_single_data", "band_single_plot", "band_double_plot", "artifacts"]

#: Plotted range of ωT (log axis), to the end of the sought range.
THETA_MIN = 0.05
FIGURE_POINTS = 801


def _theta(points: int) -> np.ndarray:
    return np.logspace(math.log10(THETA_MIN), math.log10(THETA_MAX), points)


def _marks(ratio, limits: dict, columns) -> list[tuple[str, float, float]]:
    """(panel, ωT, curve value) at each finite limit: where Table 2's criterion is met."""
    out = []
    for column, delay in columns:
        value = (limits or {}).get(column)
        if value is None or not math.isfinite(value):
            continue
        r = ratio(np.array([value]), delay)
        panel = "amplitude" if column == "amplitude" else "phase"
        out.append((panel, value, float(amplitude_db(r)[0] if panel == "amplitude" else phase_deg(r)[0])))
    return out


def fig2_data(delta: float, limits: dict | None = None, points: int = FIGURE_POINTS) -> dict:
    """Fig. 2: amplitude ratio (dB) and phase (deg) of (1/T)G(e^{jωT}, Δ) relative to 1/(jωT).

    Phase without and with the one-frame delay e^{-jωT}, principal values; ``marks`` are
    the curve values at the given Table 2 limits (column -> ωT).
    """
    theta = _theta(points)
    ratio = lambda th, delay: single_ratio(th, delta, delay)  # noqa: E731
    now, late = ratio(theta, False), ratio(theta, True)
    return {"omegaT": theta, "amplitude_db": amplitude_db(now), "phase_no_delay": phase_deg(now),
            "phase_delay": phase_deg(late),
            "marks": _marks(ratio, limits, (("amplitude", False), ("phase_no_delay", False), ("phase_delay", True)))}


def fig3_data(delta1: float, delta2: float, limits: dict | None = None, points: int = FIGURE_POINTS) -> dict:
    """Fig. 3: (1/T)G1 (1/T)G2 e^{-jωT} relative to 1/(jωT)^2 (Eq. 14), with ``marks`` as in Fig. 2."""
    theta = _theta(points)
    ratio = lambda th, delay: double_ratio(th, delta1, delta2, delay)  # noqa: E731
    r = ratio(theta, True)
    return {"omegaT": theta, "amplitude_db": amplitude_db(r), "phase_delay": phase_deg(r),
            "marks": _marks(ratio, limits, (("amplitude", True), ("phase_delay", True)))}


def _broken(values: np.ndarray) -> np.ndarray:
    """A copy with NaN where the principal phase wraps, so no vertical line is drawn."""
    out = np.array(values, dtype=float)
    out[1:][np.abs(np.diff(out)) > 90] = np.nan
    return out


def _axes(title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (amp, ph) = plt.subplots(2, 1, figsize=(6.4, 4.8), sharex=True)
    fig.suptitle(title, fontsize=10)
    for ax, limit in ((amp, AMPLITUDE_DB), (ph, PHASE_DEG)):
        ax.set_xscale("log")
        ax.axhline(limit, color="0.6", lw=0.8, ls=":")
        ax.axhline(-limit, color="0.6", lw=0.8, ls=":")
        ax.axvline(math.pi, color="0.6", lw=0.8, ls="-.")
        ax.grid(True, which="both", lw=0.3, color="0.85")
    amp.set_ylim(-30, 30)
    amp.set_ylabel("amplitude ratio (dB)")
    ph.set_ylim(-180, 180)
    ph.set_yticks(range(-180, 181, 45))
    ph.set_ylabel("phase difference (deg)")
    ph.set_xlabel("ωT (rad)")
    ph.set_xlim(THETA_MIN, THETA_MAX)
    amp.text(math.pi, 28, " ωT = π", fontsize=8, va="top", color="0.4")
    return fig, amp, ph


def _mark(amp, ph, marks):
    for panel, theta, value in marks:
        (amp if panel == "amplitude" else ph).plot([theta], [value], "o", ms=3.5, color="k")


def fig2_plot(data: dict, title: str):
    """Two panels: amplitude ratio, and phase without (solid) and with (dashed) the delay; dots at the limits."""
    fig, amp, ph = _axes(title)
    th = data["omegaT"]
    amp.plot(th, data["amplitude_db"], color="k", lw=1.2)
    ph.plot(th, _broken(data["phase_no_delay"]), color="k", lw=1.2, label="no delay")
    ph.plot(th, _broken(data["phase_delay"]), color="k", lw=1.2, ls="--", label="T delay")
    ph.legend(loc="lower left", fontsize=8)
    _mark(amp, ph, data["marks"])
    fig.tight_layout()
    return fig


def fig3_plot(data: dict, title: str):
    """Two panels: amplitude ratio and phase of Eq. 14 relative to the ideal double integrator."""
    fig, amp, ph = _axes(title)
    th = data["omegaT"]
    amp.plot(th, data["amplitude_db"], color="k", lw=1.2)
    ph.plot(th, _broken(data["phase_delay"]), color="k", lw=1.2, ls="--", label="T delay (Eq. 14)")
    ph.legend(loc="lower left", fontsize=8)
    _mark(amp, ph, data["marks"])
    fig.tight_layout()
    return fig


def band_single_data(bands) -> dict:
    """ωT band within both criteria against Δ: ``bands(delta, delay) -> float`` on a grid."""
    deltas = np.linspace(0.0, 2.0, 201)
    return {"delta": deltas, "band_no_delay": np.array([bands(d, False) for d in deltas]),
            "band_delay": np.array([bands(d, True) for d in deltas])}


def band_single_plot(data: dict, seed: dict, optima: dict):
    """Band against Δ for both timings; the seed's Δ (``{label: Δ}``) and the optima marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    ax.plot(data["delta"], data["band_no_delay"], color="k", lw=1.2, label="no delay")
    ax.plot(data["delta"], data["band_delay"], color="k", lw=1.2, ls="--", label="T delay")
    for d in seed.values():
        ax.axvline(d, color="0.75", lw=0.8, ls=":")
    for (d, b) in optima.values():
        ax.plot([d], [b], "o", ms=4, color="k")
    ax.axhline(math.pi, color="0.6", lw=0.8, ls="-.")
    ax.set_xlabel("advance ratio Δ")
    ax.set_ylabel("ωT band within 6 dB and 45 deg")
    ax.set_xlim(0, 2)
    ax.set_ylim(0, 4.5)
    ax.grid(True, lw=0.3, color="0.85")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


def band_double_plot(values: np.ndarray, B: np.ndarray, seed: dict, optimum: tuple):
    """Double-integration band (with delay) over (Δ1, Δ2); seed pairs (+) and the optimum (o)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.6, 4.6))
    mesh = ax.pcolormesh(values, values, B.T, shading="nearest", cmap="Greys", vmin=0, vmax=4.5)
    ax.contour(values, values, B.T, levels=[math.pi], colors="k", linewidths=0.8)
    fig.colorbar(mesh, ax=ax, label="ωT band within 6 dB and 45 deg")
    for d1, d2 in seed.values():
        ax.plot([d1], [d2], "+", ms=9, mew=1.5, color="tab:red")
    ax.plot([optimum[0]], [optimum[1]], "o", ms=5, mfc="none", mec="tab:red", mew=1.5)
    ax.set_xlabel("Δ1")
    ax.set_ylabel("Δ2")
    ax.set_aspect("equal")
    fig.tight_layout()
    return fig


def artifacts(fig, stem: str, header: list[str], columns: list) -> list[Artifact]:
    """``figures/<stem>.pdf``, ``.svg`` and the data beside them as ``figures/<stem>.csv``; closes ``fig``."""
    return figure_with_data(fig, stem, header, columns)
