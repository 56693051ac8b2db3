"""The report's contents, in the seed's order: which module derives which section.

=====================================  ==================================================
Report part                            Derived in
=====================================  ==================================================
II.A.3 algorithmic delay, Tables 1-2   :mod:`derivations.seed.algorithmic_delay` (its own
                                       table lists the modules it draws on)
II.D formulation (Fig. 10, G_1)        :mod:`derivations.seed.formulation`
II.D mechanical translation            :mod:`derivations.seed.translation`, translated by
                                       :mod:`derivations.loops.translate`, shown by
                                       :mod:`derivations.report.translation`
Parameters, T_L inference (Fig. 6)     :mod:`derivations.seed.parameters`
Case 1 (Table 8, Eq. 15)               :mod:`derivations.seed.case1`
Case 2 (Tables 9-11)                   :mod:`derivations.seed.case2`
Case 3 (Tables 12-14)                  :mod:`derivations.seed.case3`
Pole-zero figures of the closed loops  :mod:`derivations.report.pole_zero`
Figs. 14-22, Sec. IV.A metrics         :mod:`derivations.seed.responses`
Case 4 (Table 15, the seven elements,  :mod:`derivations.seed.case4` (elements, printed
A^T, B^T, the solved response)         forms), :mod:`derivations.seed.case4_loop` (A^T,
                                       B^T, poles), :mod:`derivations.seed.case4_response`
                                       (response, simulator), shown by
                                       :mod:`derivations.seed.case4_section`
Beyond the seed: 50/70 ms, the         :mod:`derivations.seed.beyond` (on
transition matrix, frame slip          :mod:`derivations.responses.transition`),
                                       :mod:`derivations.seed.frame_slip`
Problem detection and correction       :mod:`derivations.seed.studies` (the studies in
(Sec. IV.B): the shipped studies        ``seed/studies/``), run by :mod:`derivations.study`,
                                       shown by :mod:`derivations.report.study`
Published vs regenerated, errata       :mod:`derivations.checks.registry`,
                                       :mod:`derivations.checks.status`
=====================================  ==================================================
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from .outline import SECTION_KEYS
from .sources import BUILTIN, REGISTRY_DIR, SEED_SOURCES
from ..checks.registry import CheckResult, check_all, load_registry
from ..checks.status import Status, count_statuses
from ..core.printing import Math
from ..report.cache import OFF, Cache
from ..report.output import Artifact
from ..report.render import Section

if TYPE_CHECKING:
    from .case_result import CaseResult

# The section modules (and scipy, sympy's printers, matplotlib under them) are imported inside the
# functions that derive; the modules above are the ones reading the cache and rendering import
# anyway.  A build whose contents are all in the cache (a template edited, nothing changed) reads
# them back without importing a section module (issue 22, item 2).

__all__ = ["seed_sections", "seed_checks", "META", "SECTION_KEYS", "SEED_SOURCES"]

META = {
    "title": "The Analysis of Delays in Simulator Digital Computing Systems, Volume One — regenerated",
    "subtitle": "After R. K. Heffley, W. F. Jewell, R. F. Whitbeck, T. M. Schulman, NASA CR-152340 "
                "(STI TR-1140-1-I), February 1980. Every derivation below is recomputed and every "
                "printed number checked.",
    "abstract": "This document regenerates the report's results mechanically, including Case 4's two-rate loop, "
                "which the report formulated but left unsolved: sympy derives "
                "each transfer function as a ledger of verified steps, numpy and scipy recompute each "
                "number by an independent route, and every number the report prints is compared at its "
                "printed precision. Disagreements are listed as errata, never tuned away.",
    "author": "delay-analysis, after R. K. Heffley, W. F. Jewell, R. F. Whitbeck and T. M. Schulman (1980)",
    "subject": "NASA CR-152340 regenerated: transport and algorithmic delay, aliasing and the z-domain analysis "
               "of simulator digital computing systems, every printed number checked",
    "keywords": ["simulator", "digital computing", "time delay", "z-transform", "zero-order hold",
                 "numerical integration", "NASA CR-152340", "errata"],
}


def _case_section(result: CaseResult, title: str, cite: str, checks: list[CheckResult], intro: str,
                  entries: list, cache: Cache = OFF) -> Section:
    from .display import NOTATION
    from ..report.pole_zero import pole_zero_artifacts
    from ..report.response_figures import mathtext

    rows = [c for c in checks if c.id.startswith(result.key + ".")]
    name, label = result.closed_loop  # named where the case derives it

    def shown():
        figure, artifacts = pole_zero_artifacts(
            result.forms[label], entries, f"{result.key}.{name}",
            f"{title.split(':')[0]}: poles and zeros of {label}, computed (blue) and as printed (red)",
            f"{result.key}_pole_zero", short_title=f"{title.split(':')[0]}: {mathtext(NOTATION.get(label, label))}")
        return figure, artifacts, [L.to_data() for L in result.ledgers], [
            {"label": Math(label.replace("^T", "^{T}")), "math": form.math()} for label, form in result.forms.items()]
    # the figure and the typeset ledgers are functions of the case's derivation and the
    # registry: the case's own inputs
    figure, artifacts, ledgers, forms = cache.memo(f"{result.key}.shown", shown, _sources() + _HERE,
                                                   code=(f"derivations.seed.{result.key}", "derivations.report.pole_zero"))
    return Section(result.key, title, cite, template="case", artifacts=artifacts, ledgers=ledgers, data={
        "figure": figure,
        "intro": intro,
        "forms": forms,
        "checks": [_row(c) for c in rows if not c.formulas],
        "formula_checks": [_row(c) for c in rows if c.formulas],
    })


def _parameters_section(entries: list) -> Section:
    from .parameters import infer_T_L, seed_parameters
    from .symbols import T_L as T_L_symbol

    ledger, rows = infer_T_L()  # the printed zeros, from the registry
    values = seed_parameters()
    T_L = values[T_L_symbol]
    return Section("parameters", "Parameters of the central example", "Sec. III, Case 1; Fig. 6", {
        # the shortest decimal that reads back as the same double (0.05, not 0.050000000000000003)
        "values": [{"symbol": Math.of(sym), "value": repr(float(val))} for sym, val in values.items()],
        "intervals": [{"printed": p, "low": f"{lo:.6f}", "high": f"{hi:.6f}"} for p, lo, hi in rows],
        "K_printed": next(e.printed for e in entries if e.source == "case1.K"),
        "T_L": f"{float(T_L):.1f}",
        "all_intervals": "Both intervals" if len(rows) == 2 else f"All {len(rows)} intervals",
        "T_L_bracketed": all(lo < T_L < hi for _, lo, hi in rows),
    }, ledgers=[ledger.to_data()])


def _row(check: CheckResult) -> dict:
    """A check row for the templates: formulas typeset, numbers as printed (damaged OCR cells
    as the reader should see them); :func:`seed_sections` adds its ``target``."""
    from .table2 import transcribed

    row = check.to_json()
    for key in ("published", "note"):  # damaged OCR cells as a reader should see them
        shown = transcribed(row[key])
        row[key] = shown if shown != row[key] else row[key]
    if check.formulas:
        row["published_math"], row["computed_math"] = (Math.of(f) for f in check.formulas)
    return row


def _summary(checks: list[CheckResult]) -> dict:
    counts = count_statuses(c.status for c in checks)
    return {"counts": counts, "total": len(checks)}


def _errata_counts(checks: list[CheckResult]) -> dict:
    """The abstract's sentence and the errata's lead, counted from the checks."""
    counts = count_statuses(c.status for c in checks)
    formulas = sum(1 for c in checks if c.formulas)
    off = counts["transcription"] + counts["disagrees"]
    return {"abstract": f"Of the {len(checks)} printed values and formulas checked ({len(checks) - formulas} numbers, "
                        f"{formulas} formulas), {counts['agrees']} agree, {counts['transcription']} agree only under "
                        f"a stated misreading of the transcription and {counts['disagrees']} disagree; the errata "
                        f"table that opens the report lists those {off}.",
            "lead": f"The {off} of {len(checks)} checks that do not agree as printed: "
                    f"{counts['transcription']} transcription, {counts['disagrees']} disagrees."}


def _checks(computed: dict, formula_checks: list[CheckResult], delay_checks: list[CheckResult] | None = None,
            claim_checks: list[CheckResult] | None = None, case4_checks: list[CheckResult] | None = None):
    from . import algorithmic_delay, beyond, case4, frame_slip, responses

    entries = [e for name in ("cases_1_3.toml", "table2.toml", "multirate.toml")
               for e in load_registry(REGISTRY_DIR / name)]
    computed = {**computed, **frame_slip.computed_values(), **beyond.computed_values()}
    if delay_checks is None:
        delay_checks = algorithmic_delay.extra_checks()
    if claim_checks is None:
        claim_checks = responses.claim_checks()
    if case4_checks is None:
        case4_checks = case4.checks()
    return check_all(entries, computed) + formula_checks + delay_checks + claim_checks + case4_checks, entries


def seed_checks(results: list[CaseResult]) -> list[CheckResult]:
    """Every check of ``checks.json``, from the three cases' ``results`` and Sec. II.A.3."""
    from . import algorithmic_delay

    computed = dict(algorithmic_delay.computed_values())
    for result in results:
        computed.update(result.computed)
    return _checks(computed, [c for r in results for c in r.formula_checks])[0]


def _formulation_section() -> Section:
    from .formulation import control_ledger

    ledger = control_ledger()
    # the result first: the controller as the report prints it (the ledger's last step)
    return Section("formulation", "II.D Formulation of analysis cases", "Table 6; Fig. 10; rules (a)-(d)",
                   {"result": ledger.steps[-1].math()}, ledgers=[ledger.to_data()])


def _algorithmic_delay():
    from . import algorithmic_delay

    return algorithmic_delay.section(), algorithmic_delay.computed_values(), algorithmic_delay.extra_checks()


#: This module's own file: the units whose functions it defines are keyed by it too.
_HERE = [Path(__file__)]


def _sources() -> list:
    return sorted(p for d in SEED_SOURCES for p in d.iterdir() if p.is_file())


def seed_sections(progress: Callable[[str], None] = lambda m: None,
                  cache: Cache = OFF) -> tuple[list[Section], list[Artifact]]:
    """All sections of the regenerated seed report, and ``checks.json``.

    The whole contents are one cache unit, keyed by this module's import closure (every module
    that derives a section) and the seed's files, over the units each section is (a changed
    program recomputes only the units that read it).  Each unit is ``cache.memo(name, function,
    inputs, code=modules)``: a new section is cached by wrapping its function the same way, with
    the seed files it reads (beyond the code) as ``inputs`` and the modules that compute it as
    ``code`` (the unit is keyed by them and what they import).
    """
    return cache.memo("contents", lambda: _derived(progress, cache), _sources(), code=(__name__,))


def _derived(progress: Callable[[str], None], cache: Cache) -> tuple[list[Section], list[Artifact]]:
    from . import beyond, case1, case2, case3, case4, case4_section, responses, studies
    from . import translation as seed_translation
    from .causes import grouped, likely_cause
    from .check_places import PLACES
    from .display import displayed
    from ..report.checks_file import checks_artifact, section_verifications
    from ..report.results import results_artifact
    from ..report.targets import link_checks

    sections: list[Section] = []
    computed: dict = {}
    extra_checks: list[CheckResult] = []
    progress("deriving Section II.A.3 (algorithmic delay)")
    delay_section, delay_values, delay_checks = cache.memo("algorithmic_delay", _algorithmic_delay, _HERE,
                                                           code=("derivations.seed.algorithmic_delay",))
    sections.append(delay_section)
    computed.update(delay_values)
    progress("deriving Section II.D (formulation)")
    sections.append(cache.memo("formulation", _formulation_section, _HERE, code=("derivations.seed.formulation",)))
    progress("translating the seed's FORTRAN (Sec. II.D, Tables 10, 11, 13, 14)")
    sections.append(cache.memo("translation", seed_translation.seed_translation_section, _sources(),
                               code=("derivations.seed.translation",)))
    entries = [e for name in ("cases_1_3.toml", "table2.toml") for e in load_registry(REGISTRY_DIR / name)]
    sections.append(cache.memo("parameters", lambda: _parameters_section(entries), _sources() + _HERE,
                               code=("derivations.seed.parameters", "derivations.checks.registry")))
    results = []
    for module, title, cite, intro in (
            (case1, "Case 1: the system to be simulated", "Table 8; Fig. 13; Eq. 15",
             "A digitally controlled continuous plant: CONTROL in the flight control computer, a DAC, and the continuous engine and airframe."),
            (case2, "Case 2: controller and plant in a single digital computer", "Tables 9-11; Fig. 16",
             "The controller and the plant simulated in one computer; ENGINE uses the DELTC computed in the same frame."),
            (case3, "Case 3: plant controlled by a second computer, common synchronous frames", "Tables 12-14; Figs. 19-20",
             "The same programs split between two computers; ENGINE receives DELTC from the control computer's previous frame.")):
        progress(f"deriving {title}")
        # the cases read their parameters from the seed's configurations (seed_parameters)
        result = cache.memo(module.__name__.rsplit(".", 1)[-1], module.derive, _sources(), code=(module.__name__,))
        results.append((result, title, cite, intro))
        computed.update(result.computed)
        extra_checks += result.formula_checks
    progress("computing the hybrid responses (Eqs. 16-19, Sec. IV.A)")
    claims = cache.memo("response_claims", responses.claim_checks, _sources(), code=(responses.__name__,))
    progress("deriving Case 4's seven elements and their printed forms (Table 15)")
    four = cache.memo("case4_checks", case4.checks, _sources(), code=(case4.__name__,))
    checks = _checks(computed, extra_checks, delay_checks, claims, four)[0]
    sections += [_case_section(r, t, c, checks, i, entries, cache) for r, t, c, i in results]
    # the sections given the checks are keyed by them too (their code does not compute them)
    shown_checks = json.dumps([c.to_json() for c in checks], sort_keys=True).encode()
    sections.append(cache.memo("responses", lambda: responses.section(checks), _sources(), shown_checks,
                               code=(responses.__name__,)))
    progress("solving Case 4: the lifted loop, its response, and the simulator at 75/50 ms")
    sections.append(cache.memo("case4", lambda: case4_section.section(checks, _row), _sources() + _HERE, shown_checks,
                               code=(case4_section.__name__,)))
    progress("beyond the seed: 50/70 ms and frame slip by the transition matrix and the simulator")
    sections.append(cache.memo("beyond", beyond.section, _sources(), code=(beyond.__name__,)))
    progress("problem detection and correction: the seed's studies (Sec. IV.B)")
    sections += cache.memo("studies", lambda: studies.study_sections(progress), _sources(), code=(studies.__name__,))
    sections.append(Section("checks", "Published values against regenerated values", "all printed numbers", {
        "summary": _summary(checks), "rows": [_row(c) for c in checks if not c.formulas],
        "formula_checks": [_row(c) for c in checks if c.formulas]}))
    # the errata lead the report (a reader's first question); the abstract states their counts
    sections.insert(0, Section("errata", "Errata: where the 1980 report and the regeneration differ", "findings", {
        # each row's cause as a short phrase (one page); the whole note is its HTML title
        "rows": [dict(_row(c), cause=likely_cause(c.note)) for c in checks
                 if c.status is not Status.AGREES and not c.formulas],
        "formula_checks": [dict(_row(c), cause=likely_cause(c.note)) for c in checks
                           if c.status is not Status.AGREES and c.formulas],
        # the PDF's one page: a matrix's entries with one finding as one row
        "formula_rows": grouped([dict(_row(c), cause=likely_cause(c.note)) for c in checks
                                 if c.status is not Status.AGREES and c.formulas]),
        **_errata_counts(checks)}))
    for section in sections:  # the seed's ASCII notation typeset wherever a reader reads it
        section.data, section.ledgers = displayed(section.data), displayed(section.ledgers)
    # every check row links to the ledger step (or the figure, table) that computed its value
    link_checks(sections, PLACES)
    results = cache.memo("results", lambda: results_artifact(seed_translation.seed_translations(), BUILTIN),
                         _sources(), code=(seed_translation.__name__, "derivations.report.results"))
    return sections, [checks_artifact([c.to_json() for c in checks], section_verifications(sections)), results]
