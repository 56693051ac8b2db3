"""One candidate measured against the system it simulates (Sec. IV.B, "problem detection").

The seed lists the comparisons a simulator engineer needs: the frequency response of the
implementation against the actual system, stability by the transition matrix, and the
comparison of competing implementations.  :func:`measure` does them for one candidate, from
its programs and timing alone: the transition-matrix route
(:mod:`derivations.responses.transition`, any commensurate frame times), and the fidelity
metrics of Sec. IV.A (:mod:`derivations.responses.fidelity`):

* amplitude and phase mismatch of the fundamental against the reference over the band;
* the excess (effective) delay against the reference;
* the first-alias attenuation at a stated frequency;
* the Table 2 band: the largest omega below which the mismatch stays within 6 dB and 45 deg
  (the seed's "performance" of an integration algorithm, Table 2's footnotes);
* the closed-loop poles (largest |p|);
* with ``margins = true``, the gain and phase margins of the configuration's declared open loop
  (a single-rate candidate: by the translator, seconds each, so not the default).

``signal = "held"`` compares the continuous output (the fundamental A_0 + jB_0 of Eq. 16, the
DAC's hold included); ``"sampled"`` the output at the frame starts, as the seed compares the
integration algorithms in Eqs. 12 and 14 (no hold).

A row is plain data; a candidate that fails (an unstable loop, a rewrite that does not apply)
is a row that says so, and the sweep goes on.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import pickle
import traceback
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import DerivationError, InputError, ToolkitError
from ..responses.fidelity import alias_attenuation, continuous_reference, effective_delay, loop_margins, mismatch
from ..responses.base import HybridResponse, Responding, UnstableLoopError
from ..responses.integration_response import SCAN_POINTS, THETA_MAX, amplitude_db, first_limit, phase_deg
from ..responses.route import uses_translator
from ..responses.transition import TransitionModel, transition_model
from .axes import apply
from .variation import Variant

__all__ = ["Comparison", "Reference", "Candidate", "SampledView", "measure", "compared_model", "table2_band", "reference_function",
           "AMPLITUDE_DB", "PHASE_DEG", "CRITERIA", "score"]

#: Table 2's thresholds: "less than 6 db amplitude deviation", "less than 45 deg phase deviation".
AMPLITUDE_DB, PHASE_DEG = 6.0, 45.0
#: The ranking criteria: name -> (row field, True if larger is better, its name, what it means).
CRITERIA = {
    "fidelity": ("fidelity", False, "the fidelity index",
                 "the fidelity index, the worst over the band of |amplitude mismatch|/6 dB and |phase "
                 "mismatch|/45 deg (Table 2's thresholds as units; 1 is Table 2's limit)"),
    "amplitude": ("amplitude_db", False, "the amplitude mismatch", "the largest |amplitude mismatch| over the band (dB)"),
    "phase": ("phase_deg", False, "the phase mismatch", "the largest |phase mismatch| over the band (deg)"),
    "delay": ("excess_delay_s", False, "the excess delay", "|excess delay| against the reference (s)"),
    "band": ("band_rad_s", True, "Table 2's band", "Table 2's band, the largest omega below which the mismatch "
                                                    "stays within 6 dB and 45 deg (larger is better)"),
}


@dataclass(frozen=True)
class Comparison:
    """What every candidate is measured by (the study's ``[compare]`` table)."""

    output: str
    input: str
    band: tuple[float, float]       # rad/s
    criterion: str = "fidelity"
    signal: str = "held"            # "held" | "sampled"
    alias_frequency: float | None = None   # rad/s; default the band's geometric middle
    points: int = 200
    band_limit_wT: float | None = None     # Table 2's scan ends here (default: pi held, 10 sampled)
    margins: bool = False                  # the gain and phase margins of the declared open loop

    @property
    def scan_end_wT(self) -> float:
        """Where the Table 2 band's scan ends, in omega T: the folding frequency for the held output;
        for the sampled one the seed's own range (it evaluated Eqs. 12, 14 to omega T = 10, beyond
        folding: its "> 10" cell)."""
        if self.band_limit_wT is not None:
            return self.band_limit_wT
        return math.pi if self.signal == "held" else THETA_MAX


@dataclass(frozen=True)
class Reference:
    """The system being simulated: a configuration (a :class:`Variant`) or num/den in s."""

    name: str
    variant: Variant | None = None
    numerator: tuple = ()
    denominator: tuple = ()


@dataclass(frozen=True)
class Candidate:
    """One implementation to measure: a variant, or a base and the changes that make it
    (applied where it is measured, so that a sweep's rewriting runs in its workers)."""

    name: str
    base: Variant
    changes: tuple = ()     # (kind, args...) for derivations.study.axes.apply
    labels: tuple = ()      # (axis, value label) pairs, for tables

    def variant(self) -> Variant:
        return apply(self.base, self.changes, self.name)


class SampledView(Responding):
    """A transition model answering with its sampled response (Eqs. 12, 14), as a fidelity model."""

    def __init__(self, model: TransitionModel):
        self.model, self.T = model, model.T

    def response(self, omega, aliases: int = 0) -> HybridResponse:
        if aliases:
            raise InputError("compare.signal", "a sampled comparison has no aliases")
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        values = self.model.sampled(omega)[:, None]
        return HybridResponse(omega, np.array([0]), values, self.T, self.model.output, self.model.input, "sampled")


def compared_model(variant: Variant, comparison: Comparison, where: str, marginal: bool = False):
    """The candidate's (or the reference's) transition model of the compared signal, or its
    sampled view; a configuration without the signal is refused, naming ``where``."""
    cfg = variant.configuration()
    known = set(cfg.outside_inputs)
    if comparison.input not in known:
        raise InputError(where, f"{cfg.name} does not read {comparison.input} from outside "
                                f"(its outside inputs: {', '.join(sorted(known)) or 'none'})")
    produced = set(cfg.writers) | {p.output for p in cfg.plant}
    if comparison.output not in produced:
        raise InputError(where, f"{cfg.name} does not output {comparison.output} "
                                f"(written or plant outputs: {', '.join(sorted(produced))})")
    model = transition_model(cfg, comparison.output, comparison.input)
    model = dataclasses.replace(model, marginal=marginal)
    return model if comparison.signal == "held" else SampledView(model)


_MEMO: dict[bytes, dict] = {}


def reference_function(reference: Reference, comparison: Comparison):
    """The reference's response as a function of omega (rad/s), complex.

    Every candidate evaluates the reference on the same grids: the values are kept per process
    (keyed by the reference and comparison's pickled bytes), per grid (its bytes), each grid
    computed once, in one vectorized evaluation."""
    key = hashlib.sha256(pickle.dumps((reference, comparison))).digest()
    if key not in _MEMO:
        _MEMO.clear()   # one study at a time
        _MEMO[key] = {"f": _reference_function(reference, comparison), "values": {}}
    memo = _MEMO[key]

    def F(w):
        w = np.atleast_1d(np.asarray(w, dtype=float))
        grid = w.tobytes()
        if grid not in memo["values"]:
            memo["values"][grid] = np.asarray(memo["f"](w), dtype=complex)
        return memo["values"][grid].copy()

    return F


def _reference_function(reference: Reference, comparison: Comparison):
    if reference.variant is None:
        return continuous_reference(reference.numerator, reference.denominator)
    model = compared_model(reference.variant, comparison, "reference")
    if not (model.model if isinstance(model, SampledView) else model).stable:
        raise InputError("reference", f"the reference {reference.name} is unstable: it cannot be compared with")
    return lambda w: model.response(w).fundamental


def _marginal(denominator) -> bool:
    """The system simulated has poles on the imaginary axis (an integrator, 1/s^2): its simulation
    is compared by its transfer function on the unit circle, as the seed compares Eqs. 12 and 14."""
    roots = np.roots(np.trim_zeros(np.asarray(denominator, dtype=float), "f"))
    return bool(len(roots)) and bool(np.any(np.abs(roots.real) <= 1e-12 * max(1.0, float(np.max(np.abs(roots))))))


def table2_band(model, ref, T: float, scan_end_wT: float) -> float:
    """Table 2's band in omega T: the first omega T in (0, ``scan_end_wT``] at which the amplitude
    deviation |20 log10 |F/F_ref|| reaches 6 dB or the phase deviation |arg F/F_ref| (principal
    value) reaches 45 deg; ``scan_end_wT`` if neither does.  The same scan as the seed's Table 2
    regenerated (:func:`~derivations.responses.integration_response.first_limit`: a dense scan, a
    narrow excursion refined, Brent's method), so that the two routes differ only in F."""
    # the seed's Table 2 scan spacing (THETA_MAX / SCAN_POINTS = 5e-4 in omega T), over this range
    points = max(1000, round(scan_end_wT * SCAN_POINTS / THETA_MAX))
    grid = np.linspace(0.0, scan_end_wT, points + 1)[1:]
    on_grid = {}

    def ratio(theta):
        theta = np.atleast_1d(np.asarray(theta, dtype=float))
        if theta.shape == grid.shape and np.array_equal(theta, grid):
            if "r" not in on_grid:
                on_grid["r"] = model.response(grid / T).fundamental / ref(grid / T)
            return on_grid["r"]
        return model.response(theta / T).fundamental / ref(theta / T)

    limits = []
    for deviation, threshold in ((lambda th: np.abs(amplitude_db(ratio(th))), AMPLITUDE_DB),
                                 (lambda th: np.abs(phase_deg(ratio(th))), PHASE_DEG)):
        try:
            limits.append(first_limit(deviation, threshold, scan_end_wT, points).value)
        except ValueError:     # already beyond the threshold at the scan's first point
            limits.append(0.0)
    return float(min(min(limits), scan_end_wT))


@dataclass
class _Row:
    name: str
    labels: dict
    rewrites: list
    status: str = "ok"          # ok | unstable | failed
    error: str = ""
    T: float = math.nan
    max_pole: float = math.nan
    amplitude_db: float = math.nan
    phase_deg: float = math.nan
    fidelity: float = math.nan
    excess_delay_s: float = math.nan
    alias_db: float = math.nan
    band_rad_s: float = math.nan
    band_wT: float = math.nan
    band_capped: bool = False   # within 6 dB and 45 deg to the end of the scan
    gain_margin_db: float = math.nan
    phase_margin_deg: float = math.nan
    curves: dict = field(default_factory=dict)


def measure(candidate: Candidate, reference: Reference, comparison: Comparison, only: str | None = None) -> dict:
    """The candidate's row (see the module docstring); never raises for the candidate's own faults.
    ``only`` (a criterion) computes that metric alone (an optimizer's evaluations)."""
    row = _Row(candidate.name, dict(candidate.labels), [])
    try:
        variant = candidate.variant()
        row.rewrites = [f"{q.where}: {q.before} -> {q.after}" for q in variant.rewrites]
        marginal = reference.variant is None and _marginal(reference.denominator)
        model = compared_model(variant, comparison, f"candidate {candidate.name}", marginal)
        base = model.model if isinstance(model, SampledView) else model
        row.T = float(base.T)
        row.max_pole = float(np.max(np.abs(base.poles))) if len(base.poles) else 0.0
        if not base.stable and not (marginal and row.max_pole <= 1 + 1e-9):
            row.status = "unstable"
            return row.__dict__
        ref = reference_function(reference, comparison)
        wanted = lambda *names: only is None or only in names  # noqa: E731
        with np.errstate(all="ignore"):   # an overflow is refused below, by name, not warned about
            _metrics(row, model, base, ref, variant, comparison, wanted)
        bad = [k for k, by in _METRICS.items() if wanted(*by) and not math.isfinite(getattr(row, k))]
        if bad:
            raise DerivationError(f"candidate {candidate.name}", f"{', '.join(bad)} not finite over the band "
                                  f"[{comparison.band[0]:g}, {comparison.band[1]:g}] rad/s: double precision "
                                  "cannot represent the response there")
    except UnstableLoopError:
        row.status = "unstable"
    except ToolkitError as exc:
        row.status, row.error = "failed", str(exc).splitlines()[0]
    except Exception as exc:  # noqa: BLE001 - a sweep reports a variant's failure in its row
        row.status = "failed"
        row.error = f"{type(exc).__name__}: {exc} ({traceback.extract_tb(exc.__traceback__)[-1].name})"
    return row.__dict__


#: The metrics a row holds and the criteria (``only``) that compute them (``()``: every full measure).
_METRICS = {"amplitude_db": ("fidelity", "amplitude", "phase"), "phase_deg": ("fidelity", "amplitude", "phase"),
            "fidelity": ("fidelity", "amplitude", "phase"), "excess_delay_s": ("delay",), "band_wT": ("band",)}


def _metrics(row: _Row, model, base, ref, variant, comparison: Comparison, wanted) -> None:
    """The row's metrics (Sec. IV.A; Table 2's band) that ``wanted`` asks for."""
    if wanted("fidelity", "amplitude", "phase"):
        m = mismatch(model, ref, comparison.band, comparison.points)
        row.amplitude_db, row.phase_deg = m.max_amplitude_db, m.max_phase_deg
        row.fidelity = float(np.max(np.maximum(np.abs(m.amplitude_db) / AMPLITUDE_DB,
                                                np.abs(m.phase_deg) / PHASE_DEG)))
        row.curves = {"omega": m.omega.tolist(), "amplitude_db": m.amplitude_db.tolist(),
                      "phase_deg": m.phase_deg.tolist()}
    if wanted("delay"):
        row.excess_delay_s = effective_delay(model, ref).delay
    if wanted() and comparison.signal == "held":
        b = comparison.alias_frequency or math.sqrt(comparison.band[0] * comparison.band[1])
        row.alias_db = float(alias_attenuation(base, [b]).attenuation_db[0])
    if wanted() and comparison.margins:
        _margins(row, variant.configuration())
    if wanted("band"):
        row.band_wT = table2_band(model, ref, row.T, comparison.scan_end_wT)
        row.band_rad_s = row.band_wT / row.T
        row.band_capped = row.band_wT >= comparison.scan_end_wT * (1 - 1e-12)


def _margins(row: _Row, cfg) -> None:
    """The first declared open loop's gain and phase margins (Sec. IV.A; ``fidelity.loop_margins``,
    by the translator: a single-rate candidate without data skew only, else left as nan)."""
    if not uses_translator(cfg):
        return
    found = loop_margins(cfg)
    if found:
        row.gain_margin_db, row.phase_margin_deg = found[0].gain_margin_db, found[0].phase_margin_deg


def score(row: dict, criterion: str) -> float:
    """The row's value of ``criterion`` (:data:`CRITERIA`); nan for a row that is not ok."""
    key = CRITERIA[criterion][0]
    value = row[key]
    return abs(value) if row["status"] == "ok" and key != "band_rad_s" else value
