"""Hybrid responses in the report: Figs. 14-22's kinds of figure and the Sec. IV.A metrics table.

Data and plot functions in pairs (each ``*_data`` returns plain arrays, each ``*_plot``
draws them and returns a matplotlib figure):

:func:`frequency_data` / :func:`frequency_plot`
    d/d_c(jb) with its aliases, Eqs. 16-17 (the seed's Figs. 14, 17, 21): the fundamental's
    amplitude and unwrapped phase, and the amplitude of each alias i = +-1..+-N.
:func:`sinusoid_data` / :func:`sinusoid_plot`
    the steady-state d(t) for d_c = sin(bt) at the phantom-sampler instants kT/N, Eqs. 18-19
    (the seed's Figs. 15, 18, 22).
:func:`overlay_data` / :func:`overlay_plot`
    the fundamentals of several configurations on one pair of axes.

:func:`metrics_data` gathers the fidelity metrics of :mod:`derivations.responses.fidelity`
for one configuration as table rows; :func:`system_data` makes one configuration's figures
and metrics; :func:`response_section` is the section of a user's report.  An unstable loop
has no steady state: it gets its closed-loop poles outside the unit circle and no
response numbers or figures.
"""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import InputError
from ..core.printing import Prose, configured
from ..responses import fidelity as F
from ..responses.hybrid import HybridModel
from ..responses.intersample import intersample_model
from .output import Artifact, figure_with_data
from .render import Section

__all__ = ["pole_list", "ORIGIN", "pyplot", "frequency_data", "frequency_plot", "sinusoid_data", "sinusoid_plot", "sinusoid_columns",
           "overlay_data", "overlay_plot", "equivalent_delay_plot", "signal_names", "signal_latex", "mathtext",
           "figure_with_csv", "frequency_grid", "bandwidth", "metrics_data", "system_data", "response_section",
           "HOLD_NOTES", "ALIASES", "PHANTOM_N", "MISMATCH_POINTS"]

#: Aliases plotted on each side of the fundamental.
ALIASES = 2
#: Phantom samples per frame for the sinusoid figures (Eq. 18: exact at kT/N).
PHANTOM_N = 16
#: Frequencies of the mismatch band (geometric).
MISMATCH_POINTS = 200
_POINTS = 400

#: What the continuous output is, per hold (:mod:`derivations.responses.hybrid`), for the report.
HOLD_NOTES = {
    "plant": Prose("a plant output: continuous, driven through the DAC (zero-order hold) by the value its "
                   "writer computed in the previous frame (Eq. 17, $G(s) M_0(s)$)"),
    "zoh": Prose("a computer's output: the sequence the computer writes at each frame start (the value computed "
                 "in its previous frame) held by the DAC, a zero-order hold $M_0(s)$ (Eq. 17 with $G = 1$), as a "
                 "display or motion base receives it"),
    "impulse": Prose("a computer's output sequence taken impulse-sampled, not held"),
}


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _db(x) -> np.ndarray:
    with np.errstate(divide="ignore"):
        return 20 * np.log10(np.abs(x))


def signal_names(cfg=None, names: dict | None = None) -> dict:
    """FORTRAN name -> its report name in LaTeX: the configuration's ``[names]`` (or ``names``)."""
    return dict(names if names is not None else (cfg.names if cfg is not None else {}))


def signal_latex(names: dict, variable: str) -> str:
    """A variable's report name in LaTeX, ``\\mathrm{NAME}`` without a ``[names]`` entry (as the
    translator names it: :mod:`derivations.difference.signals`)."""
    return names.get(variable) or r"\mathrm{%s}" % variable.replace("_", r"\_")


def mathtext(tex: str) -> str:
    """A formula for a figure: ``$tex$`` for matplotlib's mathtext where it can set it, else the
    formula as Unicode text (:func:`~derivations.core.terminal.latex_text`): a figure never shows
    LaTeX source."""
    from matplotlib.mathtext import MathTextParser

    try:
        MathTextParser("path").parse(f"${tex}$")
    except ValueError:
        from ..core.terminal import latex_text

        return latex_text(tex)
    return f"${tex}$"


def _unwrapped_deg(values) -> np.ndarray:
    phase = np.unwrap(np.angle(values))
    return np.degrees(phase - 2 * np.pi * np.round(phase[0] / (2 * np.pi)))


def frequency_grid(T: float, low: float = 0.01, points: int = _POINTS) -> np.ndarray:
    """b from ``low`` to the Nyquist frequency pi/T, geometric."""
    return np.geomspace(low, np.pi / T, points)


def bandwidth(model: HybridModel) -> float:
    """The lowest b where |d/d_c| falls 3 dB below its low-frequency level (pi/(10 T) if it does
    not below pi/T): the frequency at which a user's sinusoid figure is drawn."""
    grid = frequency_grid(model.T, 1e-4 * np.pi / model.T, 2000)
    level = _db(model.response(grid).fundamental)
    below = np.nonzero(level <= level[0] - 3.0)[0]
    return float(grid[below[0]]) if len(below) else float(np.pi / (10 * model.T))


# --------------------------------------------------------------------------- frequency response

def frequency_data(model: HybridModel, omega, aliases: int = ALIASES) -> dict:
    """Eqs. 16-17 at ``omega``: ``fundamental_db``, ``phase_deg`` (unwrapped, from 0 at low b) and
    ``alias_db`` {i: 20 log10 |A_i + jB_i|} for i = -N..N, i != 0."""
    r = model.response(omega, aliases)
    return {"omega": r.omega, "fundamental_db": _db(r.fundamental), "phase_deg": _unwrapped_deg(r.fundamental),
            "alias_db": {int(i): _db(r.alias(int(i))) for i in r.aliases if i != 0}}


def _bode_panels(title: str):
    """A figure with amplitude over phase on a shared b axis."""
    plt = pyplot()
    fig, (amp, ph) = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
    fig.suptitle(title, fontsize=10)
    return fig, amp, ph


def _finish_bode(fig, amp, ph, w, phase_label: str):
    """The phase panel's labels, log b axes with a grid, the b range; laid out."""
    ph.set_ylabel(phase_label)
    ph.set_xlabel("b (rad/s)")
    for ax in (amp, ph):
        ax.set_xscale("log")
        ax.grid(True, which="both", lw=0.3, color="0.85")
    ph.set_xlim(w[0], w[-1])
    fig.tight_layout()
    return fig


def frequency_plot(data: dict, title: str):
    """Two panels on a log b axis: amplitude of the fundamental (solid) and aliases (dashed), phase."""
    fig, amp, ph = _bode_panels(title)
    w = data["omega"]
    amp.plot(w, data["fundamental_db"], color="k", lw=1.3, label="fundamental i = 0")
    styles = ("--", ":", "-.")
    for n, (i, level) in enumerate(sorted(data["alias_db"].items(), key=lambda q: (abs(q[0]), q[0]))):
        amp.plot(w, level, color="C0" if i > 0 else "C3", lw=0.9, ls=styles[(abs(i) - 1) % len(styles)],
                 label=f"alias i = {i:+d}")
    amp.set_ylabel("$|A_i + jB_i|$ (dB)")
    # every finite level the CSV holds is on the axis (a zero of H on the unit circle, z = -1 for a
    # trapezoidal integrator, sends the curves to -inf at pi/T: those points only are left off)
    levels = np.concatenate([data["fundamental_db"], *data["alias_db"].values()])
    top = float(np.max(data["fundamental_db"][np.isfinite(data["fundamental_db"])]))
    finite = levels[np.isfinite(levels)]
    amp.set_ylim(float(np.min(finite)) - 10.0, top + 10.0)
    amp.legend(fontsize=7, loc="lower left", ncol=2)
    ph.plot(w, data["phase_deg"], color="k", lw=1.3)
    return _finish_bode(fig, amp, ph, w, "phase of i = 0 (deg)")


# --------------------------------------------------------------------------- sinusoids

def sinusoid_data(cfg, model: HybridModel, b, periods: float = 2.0, N: int = PHANTOM_N) -> dict:
    """Eq. 18: the steady-state d(kT/N) for d_c = sin(bt), each b of ``b`` (one or several), on one
    time grid from t = 0 over ``periods`` periods of the lowest b.

    ``cfg`` None: ``model`` is a lifted loop (:class:`~derivations.responses.lifted.LiftedModel`),
    whose held steady state is exact at any t (T its common period)."""
    bs = tuple(float(q) for q in np.atleast_1d(b))
    count = int(np.ceil(periods * 2 * np.pi / min(bs) / (model.T / N))) + 1
    t = np.arange(count) * model.T / N
    inter = None if cfg is None else intersample_model(cfg, N, hybrid=model)
    outputs = [model.sinusoid(q, t) if inter is None else inter.sinusoid(q, t) for q in bs]
    return {"t": t, "b": bs, "inputs": [np.sin(q * t) for q in bs], "outputs": outputs, "N": int(N),
            "names": (model.input, model.output)}


def sinusoid_plot(data: dict, title: str, names: tuple[str, str] = ("d_c", "d")):
    """For each b a column of two panels against t: the command sin(bt) over the continuous output at
    the phantom instants (each column over as many periods as fit the lowest b's two).  ``names``:
    (input, output) in LaTeX."""
    plt = pyplot()
    columns = len(data["b"])
    fig, axes = plt.subplots(2, columns, figsize=(6.4 if columns == 1 else 7.6, 4.6), sharex="col", squeeze=False)
    fig.suptitle(title, fontsize=10)
    for k, (b, u, y) in enumerate(zip(data["b"], data["inputs"], data["outputs"])):
        top, bottom = axes[0][k], axes[1][k]
        # the higher b: four of its periods, so that its steps can be seen
        end = data["t"][-1] if k == 0 else min(data["t"][-1], 4 * 2 * np.pi / b)
        shown = data["t"] <= end
        top.plot(data["t"][shown], u[shown], color="0.4", lw=1.0)
        top.set_title(f"$b$ = {b:.4g} rad/s", fontsize=9)
        bottom.plot(data["t"][shown], y[shown], color="k", lw=1.0, drawstyle="default")
        bottom.set_xlabel("$t$ (s)")
        for ax in (top, bottom):
            ax.grid(True, lw=0.3, color="0.85")
        bottom.set_xlim(data["t"][0], end)
    axes[0][0].set_ylabel(mathtext(f"{names[0]} = \\sin(bt)"))
    axes[1][0].set_ylabel(f"{mathtext(names[1])} (steady state)")
    fig.tight_layout()
    return fig


def sinusoid_columns(data: dict) -> tuple[list[str], list]:
    """CSV header and columns of :func:`sinusoid_data`: t, then input and output per b."""
    header, columns = ["t_s"], [data["t"]]
    for b, u, y in zip(data["b"], data["inputs"], data["outputs"]):
        header += [f"input_b{b:g}", f"output_b{b:g}"]
        columns += [u, y]
    return header, columns


# --------------------------------------------------------------------------- equivalent delay

def equivalent_delay_plot(data: dict, title: str):
    """The phase of each curve against its reference (deg) over its equivalent delay
    tau(b) = -phase/b (ms), on a log b axis; solid lines as built, dashed their variants; each fit
    (``data["fits"]``: label -> (tau ms, band)) a horizontal segment over its band, the gain crossover
    and the probe frequencies marked.  ``data["curves"]``: label -> (tau ms, dashed)."""
    fig, top, bottom = _bode_panels(title)
    w = data["omega"]
    colours = {}
    for label, (tau, dashed) in data["curves"].items():
        base = next((k for k in data["fits"] if label.startswith(k)), label)
        colour = colours.setdefault(base, f"C{len(colours)}")
        style = dict(color=colour, lw=0.9 if dashed else 1.3, ls="--" if dashed else "-")
        top.plot(w, np.degrees(-tau / 1000 * w), label=label, **style)
        bottom.plot(w, tau, **style)
    for label, (tau, band) in data["fits"].items():
        bottom.plot(band, [tau, tau], color=colours.get(label, "k"), lw=2.2, alpha=0.45, ls=":",
                    label=f"{label}: the excess delay's fit")
    for ax in (top, bottom):
        ax.axvline(data["crossover"], color="0.3", lw=0.8, ls="-.")
        for b in data["probes"]:
            ax.axvline(b, color="0.6", lw=0.6, ls=":")
        ax.axhline(0.0, color="0.5", lw=0.5)
    top.set_ylabel("phase against the reference (deg)")
    top.legend(fontsize=7, loc="upper left")
    bottom.legend(fontsize=7, loc="lower left")
    return _finish_bode(fig, top, bottom, w, "equivalent delay (ms)")


# --------------------------------------------------------------------------- overlay

def overlay_data(models: dict, omega) -> dict:
    """The fundamental of each model (``{label: HybridModel}``) at ``omega``: dB and unwrapped phase."""
    out = {"omega": np.asarray(omega, dtype=float), "curves": {}}
    for label, m in models.items():
        f = m.response(omega).fundamental
        out["curves"][label] = (_db(f), _unwrapped_deg(f))
    return out


def overlay_plot(data: dict, title: str, ratio: str = "d/d_c"):
    """Amplitude and phase of every curve on shared axes, one colour each; ``ratio`` the response's
    name in LaTeX."""
    fig, amp, ph = _bode_panels(title)
    w = data["omega"]
    for n, (label, (level, phase)) in enumerate(data["curves"].items()):
        amp.plot(w, level, color=f"C{n}", lw=1.1, label=label)
        ph.plot(w, phase, color=f"C{n}", lw=1.1)
    amp.set_ylabel(f"{mathtext(f'|{ratio}|')} (dB)")
    amp.legend(fontsize=8, loc="lower left")
    return _finish_bode(fig, amp, ph, w, "phase (deg)")


def figure_with_csv(fig, stem: str, header: list[str], columns: list, caption: str) -> tuple[dict, list[Artifact]]:
    """``figures/<stem>.pdf``, ``.svg`` and ``.csv`` (the plotted data); closes ``fig``.

    Returns the template's figure dict and the artifacts.
    """
    out = figure_with_data(fig, stem, header, columns)
    return {"pdf": f"figures/{stem}.pdf", "svg": f"figures/{stem}.svg", "csv": f"figures/{stem}.csv",
            "caption": caption}, out


def frequency_columns(data: dict) -> tuple[list[str], list]:
    """CSV header and columns of :func:`frequency_data`."""
    order = sorted(data["alias_db"])
    return (["omega_rad_s", "fundamental_db", "phase_deg"] + [f"alias_{i:+d}_db" for i in order],
            [data["omega"], data["fundamental_db"], data["phase_deg"]] + [data["alias_db"][i] for i in order])


def overlay_columns(data: dict) -> tuple[list[str], list]:
    header, columns = ["omega_rad_s"], [data["omega"]]
    for n, (label, (level, phase)) in enumerate(data["curves"].items(), 1):
        header += [f"curve{n}_db", f"curve{n}_phase_deg"]
        columns += [level, phase]
    return header, columns


# --------------------------------------------------------------------------- metrics

def _g(value, digits: int = 4) -> str:
    if value is None:
        return "—"
    if isinstance(value, float) and math.isinf(value):
        return "∞ (no crossover)"
    return f"{value:.{digits}g}"


def _pole(p: complex, var: str = "z") -> str:
    return f"{p.real:.6f} {'+' if p.imag >= 0 else '−'} {abs(p.imag):.6f}j (|{var}| = {abs(p):.6f})"


#: Poles nearer the origin than this are counted, not listed: to six decimals they all read 0.
ORIGIN = 5e-7


def pole_list(poles, var: str = "z") -> list[str]:
    """The poles as a reader reads them (Sec. IV.A's stability): a conjugate pair once, as
    a ± bj; a real pole without its zero imaginary part; those within :data:`ORIGIN` of 0 counted
    in one entry.  ``poles`` in the order to show (largest magnitude first)."""
    poles = [complex(q) for q in poles]
    near = [q for q in poles if abs(q) < ORIGIN]
    rest = [q for q in poles if abs(q) >= ORIGIN]
    out, used = [], set()
    for i, q in enumerate(rest):
        if i in used:
            continue
        used.add(i)
        if abs(q.imag) <= 1e-12 * abs(q):
            out.append(f"{q.real:.6f} (|{var}| = {abs(q):.6f})")
            continue
        mate = next((j for j, w in enumerate(rest) if j not in used and abs(w - q.conjugate()) <= 1e-9 * abs(q)), None)
        if mate is None:
            out.append(_pole(q, var))
            continue
        used.add(mate)
        out.append(f"{q.real:.6f} ± {abs(q.imag):.6f}j (|{var}| = {abs(q):.6f})")
    if near:
        out.append(f"{len(near) if len(near) > 1 else 'one'} at the origin (|{var}| < {ORIGIN:.7f})")
    return out


def metrics_data(cfg, model: HybridModel, translation, alias_b, reference=None, reference_label: str = "",
                 band: tuple[float, float] | None = None, simulated: bool = True) -> dict:
    """The Sec. IV.A metrics of one configuration as table rows (strings), and the raw values.

    ``alias_b``: the test frequencies (rad/s) of the first-alias attenuation; ``reference``: a
    :class:`HybridModel` or (num, den) in s to measure the mismatch and the excess delay against
    (``reference_label`` names it), or None; ``band``: the mismatch band (default 1e-3 pi/T to the first -180 deg of the phase of d/d_c, or pi/T).
    ``cfg`` None: ``model`` is a lifted loop; its poles (in p = e^{sT}) are the closed loop's and
    no open-loop margins are computed.  ``simulated``: the reference is the system simulated (its
    excess delay is what the simulator adds, which transport-delay limits bound), not another
    implementation.
    """
    if cfg is None:
        poles = np.array(sorted(model.poles, key=lambda q: (-abs(q), q.real, q.imag)), dtype=complex)
        st, margins, var = F.Stability(poles, float(np.max(np.abs(poles)))), [], "p"
    else:
        st, margins, var = F.stability(cfg, translation), F.loop_margins(cfg, translation), "z"
    out = {"stable": st.stable, "largest": f"{st.largest:.6f}", "poles": pole_list(st.poles, var),
           "outside": pole_list(st.outside, var),
           "margins": [{"loop": q.loop, "gain_margin": _g(q.gain_margin_db), "phase_crossover": _g(q.phase_crossover),
                        "phase_margin": _g(q.phase_margin_deg), "gain_crossover": _g(q.gain_crossover)}
                       for q in margins],
           "values": {"largest_pole": st.largest,
                      "margins": {q.loop: (q.gain_margin_db, q.phase_crossover, q.phase_margin_deg, q.gain_crossover)
                                  for q in margins}},
           "reference": reference_label or "no reference given", "has_reference": reference is not None}
    if not st.stable or not model.stable:
        return out
    a = F.alias_attenuation(model, np.asarray(alias_b, dtype=float))
    out["aliases"] = [{"b": _g(float(b)), "fundamental": f"{f:.2f}", "minus": f"{m:.2f}", "plus": f"{p:.2f}",
                       "attenuation": f"{att:.2f}"}
                      for b, f, m, p, att in zip(a.omega, a.fundamental_db, a.minus_attenuation_db,
                                                 a.plus_attenuation_db, a.attenuation_db)]
    own = F.effective_delay(model)
    out["delay"] = {"delay": f"{own.delay:.4f}", "initial": f"{own.initial:.4f}", "omega_180": _g(own.omega_180),
                    "band": f"{own.band[0]:.4g} to {own.band[1]:.4g}"}
    out["values"].update(attenuation_db=dict(zip(map(float, a.omega), map(float, a.attenuation_db))),
                         delay_s=own.delay, omega_180=own.omega_180)
    source, _ = F.load_standards()
    if reference is None:
        # Part 60's transport delay is the delay the simulator adds to the system it simulates; a
        # loop's own effective delay includes the dynamics of what it simulates (issue 21)
        out["standards"] = {"source": source, "applies": False, "rows": [], "text": Prose(
            "Transport-delay limits bound the delay a simulator adds to the system it simulates. Without a "
            "reference there is no added delay to measure, so they do not apply here: the effective delay above, "
            f"{own.delay * 1000:.1f} ms, is the closed loop's own lag, the dynamics of what it simulates included.")}
        return out
    # the initial phase roll-off up to the first -180 deg (Sec. IV.A), where the loops are
    # compared; beyond it a zero of H on the unit circle (z = -1) makes the ratio meaningless
    band = band or (1e-3 * np.pi / model.T, own.omega_180 or np.pi / model.T)
    mm = F.mismatch(model, reference, band, MISMATCH_POINTS)
    rel = F.effective_delay(model, reference)
    out["mismatch"] = {"band": f"{band[0]:.4g} to {band[1]:.4g}", "amplitude": f"{mm.max_amplitude_db:.3f}",
                       "phase": f"{mm.max_phase_deg:.2f}", "excess_delay": f"{rel.delay:.4f}",
                       "excess_band": f"{rel.band[0]:.4g} to {rel.band[1]:.4g}"}
    out["values"].update(max_amplitude_db=mm.max_amplitude_db, max_phase_deg=mm.max_phase_deg,
                         excess_delay_s=rel.delay)
    if not simulated:
        out["standards"] = {"source": source, "applies": False, "rows": [], "text": Prose(Prose.quote(
            f"The reference, {reference_label}, is another implementation, not the system simulated: the excess delay "
            f"against it, {rel.delay * 1000:.1f} ms, is a difference between two simulators, so transport-delay limits, "
            "which bound the delay a simulator adds to the system it simulates, do not apply to it."))}
        return out
    verdicts = F.delay_against_standards(rel.delay)
    text = (f"The excess delay against {reference_label}, {rel.delay * 1000:.1f} ms, stands in here for the "
            "transport-delay (latency) test: it is the phase slope of the computed loop against the system it "
            "simulates. It leaves out what the loop's programs do not compute: the sampling of the cockpit controls, "
            "the visual, motion and instrument systems and their input and output, and the test's own measure, the "
            "time from an abrupt control input to the first response.")
    if rel.delay < 0:
        text += (" It is negative: over most of the band the simulated loop leads the system it simulates. A lead is "
                 "not a delay, so the limits do not judge it; the phase mismatch above measures it.")
    out["standards"] = {"source": source, "applies": True, "text": Prose(Prose.quote(text)),
                        "rows": [{"name": v.name, "limit": f"{v.limit * 1000:.0f}", "verdict": v.verdict}
                                 for v in verdicts]}
    return out


# --------------------------------------------------------------------------- one configuration

def system_data(cfg, model: HybridModel, translation, label: str, stem: str | tuple[str, str], *, sinusoid_b=None,
                alias_b=None, reference=None, reference_label: str = "", simulated: bool = True,
                frequency_caption=None, sinusoid_caption=None, aliases: int = ALIASES, sinusoid_n: int = PHANTOM_N,
                names: dict | None = None) -> tuple[dict, list[Artifact]]:
    """One configuration's figures (frequency response with aliases, sinusoids) and metrics.

    ``stem``: the figures' file stem (``<stem>_frequency``, ``<stem>_sinusoid``) or both stems.
    ``sinusoid_b``: the sinusoids' b (one or several, rad/s); default the loop's bandwidth and, where
    it is three times higher, a quarter of the folding frequency, pi/(4T) (eight samples a period,
    where the held output's steps show).  ``names``: FORTRAN name -> LaTeX (default the
    configuration's ``[names]``): the figures and captions name the signals as the report does.
    An unstable loop gets its metrics (poles, margins) and no figure.
    """
    stems = (f"{stem}_frequency", f"{stem}_sinusoid") if isinstance(stem, str) else tuple(stem)
    tex = signal_names(cfg, names)
    output, input_ = signal_latex(tex, model.output), signal_latex(tex, model.input)
    ratio = f"{output}/{input_}"
    # a configuration's title may carry $...$ formulas (validated when read): set as mathematics in
    # the text and by matplotlib's mathtext in the figures' titles
    source = label.source if isinstance(label, Prose) else label
    data = {"label": configured(source), "output": model.output, "input": model.input, "hold": model.hold,
            "hold_note": HOLD_NOTES[model.hold], "T": f"{model.T:g}", "figures": [],
            # a multirate loop's T is its common period, the period of its aliases
            "T_name": "frame time" if cfg is not None else "common period"}
    artifacts: list[Artifact] = []
    bs = tuple(np.atleast_1d(sinusoid_b)) if sinusoid_b is not None else ()
    if model.stable and not bs:
        bw, quarter = bandwidth(model), np.pi / (4 * model.T)
        bs = (bw, quarter) if quarter > 3 * bw else (bw,)
    alias_b = alias_b if alias_b is not None else list(bs[:1])
    data["metrics"] = metrics_data(cfg, model, translation, alias_b, reference, reference_label, simulated=simulated)
    if not model.stable or not data["metrics"]["stable"]:
        return data, artifacts
    fd = frequency_data(model, frequency_grid(model.T), aliases)
    header, columns = frequency_columns(fd)
    title = f"{source}\n{mathtext(ratio)} with aliases"
    f, arts = figure_with_csv(frequency_plot(fd, title), stems[0], header, columns,
                              frequency_caption or Prose(f"Frequency response ${ratio}$ with aliases (Eqs. 16-17): "
                                                         f"{source}"))
    data["figures"].append(f)
    artifacts += arts
    if model.hold != "impulse":
        sd = sinusoid_data(cfg, model, bs, N=sinusoid_n)
        b_text = " and ".join(f"{b:.4g}" for b in bs)
        command = mathtext(input_ + r" = \sin(bt)")
        title = f"{source}\n{mathtext(output)} for {command}, steady state"
        header, columns = sinusoid_columns(sd)
        f, arts = figure_with_csv(sinusoid_plot(sd, title, (input_, output)), stems[1], header, columns,
                                  sinusoid_caption or Prose(f"{source}: the steady-state ${output}$ for "
                                                            f"${input_} = \\sin(bt)$, $b$ = {b_text} rad/s, exact at "
                                                            f"$t = kT/{sd['N']}$ (Eqs. 18-19)"))
        data["figures"].append(f)
        artifacts += arts
    data["sinusoid_b"] = ", ".join(f"{b:.4g}" for b in bs)
    return data, artifacts


def response_section(cfg, translation) -> Section:
    """The hybrid-response section of a user's report (``build.py --config``): figures and metrics."""
    from ..responses.route import response_model

    data = {"intro": "The continuous response of the configuration's closed loop with its aliases (Eqs. 16-17), "
                     "its steady-state response to a sinusoid between samples (Eqs. 18-19) and the fidelity "
                     "metrics of Sec. IV.A.", "systems": [], "overlay": None, "claims": [], "notes": []}
    artifacts: list[Artifact] = []
    try:
        model = response_model(cfg, translation)
    except InputError as exc:  # no closed loop to respond: the rest of the report stands
        data["notes"].append(f"No hybrid response: {exc}.")
    else:
        system, artifacts = system_data(cfg, model, translation, cfg.title, "responses")
        data["systems"].append(system)
    return Section("responses", "Fidelity: hybrid frequency response, response between samples, metrics",
                   "Eqs. 16-19; Sec. IV.A", data, artifacts, template="responses")
