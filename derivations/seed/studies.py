"""The seed's problem detection and correction (Sec. IV.B), as shipped studies: one section each.

=================================  ===============================================================
Study (``seed/studies/*.toml``)     What it asks
=================================  ===============================================================
``double_integration``             Eq. 14 / Table 2: which advance ratios for the double integration
                                   with a one-frame delay; the correction of Δ, and Eq. 13's 0.818
``cases_integration``              Cases 2-3 with each integration algorithm of Table 1 in SMART
``case3_frame_times``              Case 3 at 25, 50, 75 ms; the simulation computer alone faster
``case4_vs_case3``                 Case 4's two rates against Case 3
=================================  ===============================================================

The studies run through the toolkit's own :mod:`derivations.study` and
:mod:`derivations.report.study`; this module only adds the seed's reading of their numbers
(``findings``), each sentence formatted from the computed values.
"""
from __future__ import annotations


from ..core.printing import Prose
from ..report.render import Section
from ..report.study import StudyResults, study_results, study_section
from ..responses.integration import DELTA_EQ13
from ..study.correction import folding_match
from ..study.file import load_study
from . import sources

__all__ = ["STUDIES_DIR", "STUDIES", "study_sections", "findings"]

STUDIES_DIR = sources.STUDIES_DIR
STUDIES = ("double_integration", "cases_integration", "case3_frame_times", "case4_vs_case3")


def _row(results: StudyResults, name: str) -> dict:
    return next(r for r in results.rows if r["name"] == name)


def _double(results: StudyResults) -> str:
    seed = _row(results, "DINT: rectangular+Eq. 13")
    fixed = results.corrections[0]
    eq13 = folding_match()
    below = next(q["value"] for q in fixed.sensitivity if q["offset"] < 0)
    above = next(q["value"] for q in fixed.sensitivity if q["offset"] > 0)
    return (f"Eq. 13's ratio is a different criterion from Table 2's: it equates the amplitude of one "
            f"integration, without delay, with 1/s at the folding frequency (Eq. 12); solved here by Brent's "
            f"method, Δ = {eq13:.6f} (0.5 + 1/π = {float(DELTA_EQ13):.6f}, difference {abs(eq13 - float(DELTA_EQ13)):.1e}). "
            f"Under Table 2's own criterion, the band of the double integration with the delay, the seed's pair "
            f"reaches ωT = {seed['band_wT']:.3f} (the seed prints 3.4), and with the first integration "
            f"rectangular the best second ratio is Δ = {fixed.deltas[0]:.6f} (ωT = {fixed.value * seed['T']:.3f}); "
            f"moved by −0.01 it gives ωT = {below * seed['T']:.3f}, by +0.01 ωT = {above * seed['T']:.3f}"
            + (" (a cliff: just below it the deviation reaches its limit at a much lower ωT)" if fixed.value - below > 5 * (fixed.value - above) else "")
            + ". "
            + ("The seed took 0.818 from the single integration and did not optimise the pair; its choice is "
               "good, not the optimum of its own table's measure." if fixed.value * seed['T'] > seed['band_wT'] + 1e-6
               else "The seed's pair is the optimum of its own table's measure."))


def _cases(results: StudyResults) -> str:
    parts = []
    for case in ("Case 2", "Case 3"):
        rows = [r for r in results.rows if r["name"].startswith(case + ":") and r["rank"] is not None]
        printed = _row(results, f"{case}: Adams+trapezoidal")
        parts.append(f"in {case} the best is {rows[0]['name'].split(': ')[1]} (fidelity {rows[0]['fidelity']:.4f}), "
                     f"the printed Adams plus trapezoidal ranks {printed['rank']} of {len(results.rows)} "
                     f"({printed['fidelity']:.4f})")
    return ("Across both cases, " + "; ".join(parts) + ". The ranking weighs an integration's own algorithmic "
            "delay together with the loop's other delays (Case 2's same-frame data, Case 3's frame of buffer "
            "delay): the criterion measures the whole loop against Case 1, so an algorithm's error can offset "
            "another part's.")


def _ms(row) -> float:
    return float(row["name"].rsplit(": ", 1)[1].split()[0])


def _frames(results: StudyResults) -> str:
    sim = [r for r in results.rows if r["name"].startswith("Case 3, simulation computer")]
    sim.append(_row(results, "Case 3, both computers: 50 ms"))
    sim.sort(key=_ms, reverse=True)
    better = all(a["fidelity"] > b["fidelity"] for a, b in zip(sim, sim[1:]))
    both = sorted((r for r in results.rows if r["name"].startswith("Case 3, both")), key=_ms)
    return ("With the flight control computer at its 50 ms and the simulation computer at "
            + ", ".join(f"{_ms(r):g} ms: fidelity {r['fidelity']:.4f}" for r in sim)
            + (": the faster simulation computer is the more faithful." if better else
               ": a faster simulation computer is not always the more faithful.")
            + " Changing both computers' frame time also changes the flight control law's own discretisation "
            "(its derivative (E - EP)/DT), which Case 1 runs at 50 ms; that comparison ("
            + ", ".join(f"{_ms(r):g} ms: {r['fidelity']:.4f}" for r in both)
            + ") mixes the controller's change with the simulation's.")


#: the seed's Case 4 (Sec. III): the simulation computer at T/2 = 75 ms, the flight control computer at T/3 = 50 ms
_CASE4 = "Case 4 (simulation 75 ms, flight control 50 ms)"
_CASE4_RATES = "Case 3, simulation computer: 75 ms"


def _four(results: StudyResults) -> str:
    four, three = _row(results, _CASE4), _row(results, "Case 3 (both at 50 ms)")
    rewritten, slow = _row(results, _CASE4_RATES), _row(results, "Case 3, both computers: 75 ms")
    same = abs(rewritten["fidelity"] - four["fidelity"])
    rate = four["fidelity"] - three["fidelity"]
    both = slow["fidelity"] - four["fidelity"]
    return (f"Case 4's two-rate loop mismatches Case 1 by {four['amplitude_db']:+z.2f} dB and {four['phase_deg']:+z.2f} deg "
            f"(fidelity {four['fidelity']:.4f}), against Case 3's {three['amplitude_db']:+z.2f} dB and "
            f"{three['phase_deg']:+z.2f} deg ({three['fidelity']:.4f}). Case 3 with its simulation computer alone "
            f"rewritten to 75 ms, Case 4's rates, gives {rewritten['fidelity']:.4f} "
            + (f"({'the same as Case 4' if same == 0 else f'within {same:.1e} of Case 4'}: the rewrite is Case 4, "
               "whose elements sit on the computers as Case 3's "
               f"do), so the {'loss' if rate > 0 else 'gain'} of {abs(rate):.4f} from Case 3 to Case 4 is the slower "
               "simulation frame alone. " if same < 1e-6 else
               f"({same:.4f} from Case 4: the rewrite does not reproduce Case 4's loop). ")
            + f"With both computers at 75 ms the fidelity is {slow['fidelity']:.4f} ({slow['amplitude_db']:+z.2f} dB, "
            f"{slow['phase_deg']:+z.2f} deg), {'more' if both < 0 else 'less'} faithful than Case 4 by {abs(both):.4f}: "
            + ("slowing the flight control computer too, which changes its control law's own discretisation, "
               "offsets part of the slower simulation's mismatch, so a slower synchronous loop can "
               "imitate Case 1 better than the two-rate one." if both < 0 else
               "slowing the flight control computer too adds to the slower simulation's mismatch."))


FINDINGS = {"double_integration": _double, "cases_integration": _cases, "case3_frame_times": _frames,
            "case4_vs_case3": _four}


def findings(name: str, results: StudyResults) -> str:
    return FINDINGS[name](results)


INTRO = ("The seed closes (Sec. IV.B) by asking for software for problem detection and correction: "
         "the frequency response of an implementation against the system it simulates, stability by the "
         "transition matrix, and the comparison of competing implementations (algorithms, timing, fast and slow "
         "loops). Each study below names a reference and its candidates, rewrites the programs or their timing "
         "mechanically for each variation, measures every candidate by the transition matrix with the metrics "
         "of Sec. IV.A, ranks them, and states its conclusion (python build.py compare runs any study).")


def study_sections(progress=lambda s: None, workers: int | None = 1) -> list[Section]:
    """The section of the shipped studies, one subsection each, in :data:`STUDIES` order."""
    parts = []
    for name in STUDIES:
        progress(f"study {name}: comparing its candidates (Sec. IV.B)")
        study = load_study(STUDIES_DIR / f"{name}.toml", allow_outside=True)
        results = study_results(study, workers=workers, progress=progress)
        parts.append(study_section(results, key=f"study-{name.replace('_', '-')}", stem=f"study_{name}",
                                   findings=findings(name, results)))
    ledgers = [dict(L, group=Prose(f"{Prose.quote(part.title)}: {L['group'].source}")) for part in parts for L in part.ledgers]
    return [Section("studies", "Problem detection and correction (Sec. IV.B)", "Sec. IV.B",
                    {"intro": INTRO, "studies": [part.data for part in parts]},
                    [a for part in parts for a in part.artifacts], template="studies", ledgers=ledgers)]
