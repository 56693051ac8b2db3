"""z-plane maps of each case's closed loop: computed poles and zeros beside the printed ones.

A data function and a plot function in a pair: :func:`pole_zero_data` gathers arrays,
:func:`plot_pole_zero` draws them (Cases 1-3; the report itself has no such figure, its
Figs. 14-22 are responses).
"""
from __future__ import annotations

import numpy as np

from ..checks.registry import Published, parse_printed
from .output import Artifact, figure_artifacts
from ..core.notation import SeedForm

__all__ = ["pole_zero_data", "plot_pole_zero", "pole_zero_artifacts"]


def _roots(reals, pairs):
    out = [complex(r) for r in reals]
    for a, b in pairs:  # [a; b]_z: roots b(-a ± j sqrt(1 - a^2))
        re, im = -a * b, b * np.sqrt(max(1 - a * a, 0.0))
        out += [complex(re, im), complex(re, -im)]
    return np.array(out, dtype=complex)


def pole_zero_data(form: SeedForm, printed: list[Published], source_prefix: str) -> dict:
    """Computed and printed zeros and poles of one factored result, as complex arrays."""
    def printed_roots(kind):
        reals = [float(parse_printed(e.printed, "factor")[0][0]) for e in printed
                 if e.source == f"{source_prefix}.{kind}s" and e.kind == "factor"]
        pairs = [tuple(float(v) for v, _ in parse_printed(e.printed, "pair")) for e in printed
                 if e.source == f"{source_prefix}.{kind}_pairs" and e.kind == "pair"]
        return _roots(reals, pairs)
    return {
        "zeros": np.concatenate([_roots(form.zeros, form.zero_pairs), np.zeros(form.zeros_at_origin)]),
        "poles": np.concatenate([_roots(form.poles, form.pole_pairs), np.zeros(form.poles_at_origin)]),
        "printed_zeros": printed_roots("zero"), "printed_poles": printed_roots("pole"),
    }


def plot_pole_zero(data: dict, title: str, printed: bool = True):
    """Two panels: the unit disk, and a zoom on z = 1 where the slow roots crowd.

    Without printed values (``printed=False``: a user's transfer function) one panel, the
    unit disk widened to hold every root; there is no report to compare with.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not printed:
        return _plot_computed(plt, data, title)
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.8))
    circle = np.exp(1j * np.linspace(0, 2 * np.pi, 400))
    for ax, (lo, hi) in zip(axes, ((-1.3, 1.3), (None, None))):
        ax.plot(circle.real, circle.imag, color="0.7", lw=0.8)
        ax.plot(data["zeros"].real, data["zeros"].imag, "o", mfc="none", mec="C0", ms=8, label="zeros (computed)")
        ax.plot(data["poles"].real, data["poles"].imag, "x", color="C0", ms=8, label="poles (computed)")
        ax.plot(data["printed_zeros"].real, data["printed_zeros"].imag, "o", color="C3", ms=3, label="zeros (printed)")
        ax.plot(data["printed_poles"].real, data["printed_poles"].imag, "+", color="C3", ms=10, label="poles (printed)")
        ax.set_aspect("equal")
        ax.grid(True, lw=0.3)
        ax.set_xlabel("Re z")
        if lo is not None:
            ax.set_xlim(lo, hi), ax.set_ylim(lo, hi)
        else:
            ax.set_xlim(0.94, 1.01), ax.set_ylim(-0.035, 0.035)
            ax.set_title("near z = 1", fontsize=9)
    axes[0].set_ylabel("Im z")
    axes[0].set_title(title, fontsize=9)
    axes[0].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig


def _plot_computed(plt, data: dict, title: str):
    fig, ax = plt.subplots(figsize=(4.2, 3.8))
    circle = np.exp(1j * np.linspace(0, 2 * np.pi, 400))
    ax.plot(circle.real, circle.imag, color="0.7", lw=0.8)
    ax.plot(data["zeros"].real, data["zeros"].imag, "o", mfc="none", mec="C0", ms=8, label="zeros")
    ax.plot(data["poles"].real, data["poles"].imag, "x", color="C0", ms=8, label="poles")
    roots = np.concatenate([data["zeros"], data["poles"]])
    reach = max([1.3] + [1.1 * float(np.max(np.abs(roots.real))), 1.1 * float(np.max(np.abs(roots.imag)))]
                if roots.size else [1.3])
    ax.set_xlim(-reach, reach), ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    ax.set_xlabel("Re z"), ax.set_ylabel("Im z")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return fig


def pole_zero_artifacts(form: SeedForm, printed: list[Published], source_prefix: str, title: str,
                        stem: str, short_title: str = "", compare: bool = True) -> tuple[dict, list[Artifact]]:
    """The figure's artifacts and the dict the templates render (``title`` is the caption).

    ``compare=False``: no printed values to set beside the computed roots (one panel).
    """
    import matplotlib.pyplot as plt

    fig = plot_pole_zero(pole_zero_data(form, printed, source_prefix), short_title or title, printed=compare)
    try:
        artifacts = figure_artifacts(fig, stem)
    finally:
        plt.close(fig)
    return {"pdf": f"figures/{stem}.pdf", "svg": f"figures/{stem}.svg", "caption": title}, artifacts
