"""The report's section on the mechanical translation (Sec. II.D applied to program text).

:func:`translation_section` turns translations into one :class:`~derivations.report.render.Section`
(key ``translation``): for each configuration the FORTRAN beside its difference and
z-domain equations, per computer, the plant, the transfer functions, the corrections made
to the transcription's listings, the notes comparing the printed tables, the notes on how
the compiler reads the program text (integer division, the sequence field), and the ledgers.
A transfer function that is identically zero says so and names the statements that drop
the signals they read; a user's report has a pole-zero figure for every other one.
:func:`build_sections` serves a user's own configuration (``build.py --config
system.toml``); :mod:`derivations.seed.translation` uses it for the seed's Cases 1-3.
"""
from __future__ import annotations

import re

import numpy as np
import sympy as sp

from ..program.model import Configuration
from ..core.errors import UnshowableResult
from ..core.printing import Math, configured, escape_latex, to_latex
from .render import FRACTION_CHARS, Section, TeX, widest_fraction
from ..core.notation import seed_form
from ..core.numeric import fraction_at
from ..core.symbols import s, z
from ..loops.translate import Translation, translate
from ..core.algebra import canonical, presented

__all__ = ["translation_section", "build_sections", "case_data"]

def _tt(line: str) -> TeX:
    """A program line as LaTeX typewriter text: escaped, leading and repeated blanks kept."""
    text = escape_latex(line.rstrip())
    lead = len(text) - len(text.lstrip(" "))
    body = re.sub(r"  +", lambda m: "~" * len(m.group()), text.lstrip(" "))
    return TeX(r"\texttt{" + "~" * lead + body + "}") if text.strip() else TeX(r"\texttt{~}")


def _tt_statement(text: str) -> TeX:
    """A statement for a table cell: typewriter, breakable after operators."""
    out = escape_latex(text)
    out = re.sub(r"([=+\-*/,])", r"\1\\allowbreak{}", out)
    return TeX(r"\texttt{" + out + "}")


def _listing(name: str, text: str) -> dict:
    lines = text.splitlines()
    return {"name": name, "lines": [{"number": k, "text": line, "tex": _tt(line)} for k, line in enumerate(lines, 1)]}


def _source(cfg: Configuration) -> str:
    return cfg.path.read_text(encoding="utf-8") if cfg.path is not None and cfg.path.exists() else ""


def _computer_data(tr: Translation, ct) -> dict:
    cfg, c = tr.configuration, ct.computer
    reads = []
    for sig in ct.equations.inputs:
        rd = c.reads[sig.name]
        source = {"outside": "from outside", "plant": "sampled from the plant (ADC)"}.get(
            rd.source, f"from {rd.source}, " + ("this frame's value" if rd.same_frame else "written at frame start "
                                                 "(its previous frame)"))
        reads.append({"fortran": sig.name, "math": Math.of(sig.symbol), "source": source})
    writes = [{"fortran": w, "math": Math.of(tr.signals.computed(c.name, w).symbol)} for w in c.writes]
    rows = []
    for q, zq in zip(ct.equations.equations, ct.z_equations):
        a = q.assignment
        rows.append({"where": a.where, "file": a.file, "line": a.line, "subroutine": a.subroutine,
                     "fortran": " ".join(a.text.split()), "fortran_tex": _tt_statement(" ".join(a.text.split())),
                     "difference": Math.of(q.equation), "z": zq.math})
    return {"name": c.name, "title": configured(c.title) if c.title != c.name else "", "frame_time": Math.of(cfg.timing.schedules[c.name].symbol),
            "frame_time_fortran": c.frame_time, "calls": [s_.name for s_ in c.calls], "reads": reads,
            "writes": writes, "rows": rows}


def _at_values(H, cfg: Configuration):
    """H's numerator and denominator coefficients (floats, highest power first) at the parameter
    values, or ``None`` for a ratio that vanishes there: the symbolic fraction evaluated, no exact
    gcd at the values (:func:`~derivations.core.numeric.fraction_at`)."""
    num, den = fraction_at(H, cfg.values)
    if not num:
        return None
    return np.array([float(c) for c in num]), np.array([float(c) for c in den])


def _numeric(H, cfg: Configuration, where: str) -> Math:
    """H at the parameter values in the seed's factored notation (gain, roots, [a; b]_z).

    A zero ratio is shown as 0 (it has no factored form).

    Raises
    ------
    UnshowableResult
        ``config.toml: key: ...`` when H at the values is not a rational function of z.
    """
    try:
        sides = _at_values(H, cfg)
    except (TypeError, ValueError, sp.PolynomialError) as exc:
        raise UnshowableResult(cfg.where(where), f"{sp.sstr(H)[:120]} has no factored form in z "
                                                 f"at the parameter values ({exc})") from None
    return Math.of(sp.Integer(0)) if sides is None else seed_form(*sides).math()


def _note(tr: Translation, note: dict) -> dict:
    """A comparison with the printed tables; ``variable``/``form`` name the derived equation shown."""
    derived = None
    if "variable" in note:
        for ct in tr.computers:
            if note.get("computer", ct.computer.name) != ct.computer.name:
                continue
            for q, zq in zip(ct.equations.equations, ct.z_equations):
                if q.assignment.target == note["variable"]:
                    derived = zq.math if note.get("form", "z_domain") == "z_domain" else Math.of(q.equation)
    # the printed form is a formula (checked by the names' grammar when read), the text has its
    # formulas between $ signs: both typeset, never shown as LaTeX source
    printed = Math(note["printed"]) if note.get("printed") else ""
    return {"where": note["where"], "printed": printed, "text": configured(note["text"]), "derived": derived}


def _shown(label, expr) -> list:
    """``label = expr`` as :func:`~derivations.core.algebra.presented` gives it, or, where that
    is one fraction too wide for the line, as ``label = N(z)/D(z)`` with N and D written out
    (breqn breaks their sums; it cannot break a fraction)."""
    shown = presented(label, expr)
    if len(shown) == 1 and widest_fraction(to_latex(shown[0])) > FRACTION_CHARS:
        num, den = sp.fraction(canonical(expr))
        if den != 1:
            N, D = sp.Symbol("N(z)"), sp.Symbol("D(z)")
            return [sp.Eq(label, N / D, evaluate=False), sp.Eq(N, num, evaluate=False),
                    sp.Eq(D, den, evaluate=False)]
    return shown


def _partial_fractions_shown(label, terms: list) -> list:
    """``label = `` the sum of the partial fractions (GM_0)^T of Sec. II.D's plant, or, where a
    term is a fraction too wide for the line, ``label = R_1 + ... + R_k`` and each term R_i on a
    line of its own: one line holding them all was shrunk to a hairline (a fourth-order plant's
    four terms, 2,400 LaTeX characters), and a term alone is shrunk, if at all, to a readable size."""
    whole = sp.Eq(label, sp.Add(*terms, evaluate=False), evaluate=False)
    if len(terms) < 2 or widest_fraction(to_latex(whole)) <= FRACTION_CHARS:
        return [whole]
    names = [sp.Symbol(f"R_{{{k}}}") for k in range(1, len(terms) + 1)]
    return [sp.Eq(label, sp.Add(*names, evaluate=False), evaluate=False)] + [
        sp.Eq(name, term, evaluate=False) for name, term in zip(names, terms)]


#: A fraction whose side is longer (printed characters, :func:`~.render.widest_fraction`) is shrunk
#: to under half its size to fit the PDF's line: too small to read.
LEGIBLE_CHARS = 2 * FRACTION_CHARS


def _partial_fractions_data(label, terms: list) -> dict:
    """``GM0``: the partial fractions' lines (:func:`_partial_fractions_shown`); ``GM0_legible``:
    whether the PDF can print them at a readable size (the HTML scrolls a wide formula instead)."""
    lines = [Math.of(q) for q in _partial_fractions_shown(label, terms)]
    return {"GM0": lines, "GM0_legible": all(widest_fraction(q.tex) <= LEGIBLE_CHARS for q in lines)}


#: a rational with a larger denominator was written as a decimal (0.0125, 12.566370614359172):
#: it is shown as one, not as 125/10000 or a sixteen-digit fraction
_DECIMAL_DENOMINATOR = 1000


def _decimals(expr):
    """``expr`` for display: rationals with a large power-of-ten-like denominator as decimals."""
    from decimal import Decimal, localcontext

    def decimal(q):
        den = int(q.q)
        while den % 2 == 0:
            den //= 2
        while den % 5 == 0:
            den //= 5
        if den != 1 or q.q <= _DECIMAL_DENOMINATOR:
            return q
        with localcontext() as ctx:
            ctx.prec = len(str(abs(q.p))) + len(str(q.q)) + 2   # a terminating fraction: exact
            text = str(Decimal(int(q.p)) / Decimal(int(q.q)))
        return sp.Float(text, max(15, len(text.replace("-", "").replace(".", "").lstrip("0"))))
    expr = sp.sympify(expr)
    return expr.xreplace({q: decimal(q) for q in expr.atoms(sp.Rational) if not q.is_Integer})


def _trivial(q) -> bool:
    """``X = X``: a label equal to what it names (``(GM_0)^T = (GM_0)^T``) says nothing."""
    return isinstance(q, sp.Equality) and to_latex(q.lhs) == to_latex(q.rhs)


def _dropped_names(a) -> list[str]:
    """Names a statement reads that its value no longer holds (``U2=1/2*U1``: 1/2 is 0)."""
    kept = {getattr(q, "name", str(q)).upper() for q in sp.sympify(a.value).free_symbols}
    return [n for n in a.names if n.upper() not in kept]


def _program_note(note: str) -> dict:
    """A :attr:`ProgramFile.notes` line ``file:line: text`` as ``where`` and ``text``."""
    where, sep, text = note.partition(": ")
    return {"where": where, "text": text} if sep else {"where": "", "text": note}


def _zero_causes(tr: Translation) -> list[dict]:
    """The statements that cut signal paths: each reads names its value drops, with the
    program's notes at that line (an integer division truncated to 0, Sec. II.D rule (a)
    applies to what the compiler computes)."""
    notes = {}
    for p in tr.configuration.programs:
        for q in map(_program_note, p.notes):
            notes.setdefault(q["where"], []).append(q["text"])
    causes = []
    for ct in tr.computers:
        for q in ct.equations.equations:
            a = q.assignment
            dropped = _dropped_names(a)
            if dropped:
                causes.append({"where": a.where, "fortran": " ".join(a.text.split()),
                               "fortran_tex": _tt_statement(" ".join(a.text.split())),
                               "dropped": ", ".join(dropped), "notes": notes.get(a.where, [])})
    return causes


def _figure(H, cfg: Configuration, name: str, label: str, stem: str):
    """A pole-zero map of H at the parameter values (as the seed's cases have), or None for 0."""
    from .pole_zero import pole_zero_artifacts

    sides = _at_values(H, cfg)
    if sides is None:
        return None, []
    form = seed_form(*sides)
    return pole_zero_artifacts(form, [], name, configured(f"{label}: poles and zeros at the parameter values"),
                               stem, short_title=label, compare=False)


def case_data(tr: Translation, key: str | None = None, figures: bool = False) -> dict:
    """One configuration's translation as template data (formulas as :class:`Math`).

    ``figures``: a pole-zero figure for each transfer function (its artifacts under ``artifacts``).
    """
    cfg = tr.configuration
    base = key or cfg.name.rsplit(".", 1)[0]
    artifacts = []
    params = [{"fortran": p.name, "math": Math.of(p.symbol), "value": Math.of(_decimals(p.value))}
              for p in cfg.parameters.values()]
    plant = []
    for k, p in enumerate(cfg.plant):
        from ..loops.interconnection import plant_symbol
        from ..transforms.zoh import zoh_partial_fractions

        P = plant_symbol(k, len(cfg.plant))
        plant.append({"title": configured(p.title), "input": p.input, "output": p.output,
                      "G": Math.of(sp.Eq(sp.Symbol("G(s)"), _decimals(sp.factor(p.G)), evaluate=False)),
                      **_partial_fractions_data(P, zoh_partial_fractions(p.G, s, z, cfg.timing.frame_time)),
                      "numeric": _numeric(tr.plant_symbols[P], cfg, p.key) if P in tr.plant_symbols else None})
    tfs = []
    causes = None
    for name, H in tr.transfer_functions.items():
        w = cfg.transfer[name]
        label = sp.Symbol("{%s}" % w.latex)
        compact = tr.compact[name]
        explicit = []
        if compact.free_symbols & set(tr.plant_symbols) and compact not in tr.plant_symbols:
            shown = presented(label, H)
            explicit = [Math.of(q) for q in shown if not _trivial(q)] if len(shown) == 1 else []   # long: compact and numeric only
        zero = canonical(H) == 0
        if zero and causes is None:
            causes = _zero_causes(tr)
        figure = None
        if figures and not zero:
            figure, arts = _figure(H, cfg, name, f"{name}" if w.title == name else f"{name}, {w.title}",
                                   f"{base}_{name}_pole_zero")
            artifacts += arts
            figure = dict(figure, width="0.5")
        tfs.append({"name": name, "title": configured(w.title) if w.title != name else "",
                    "math": [Math.of(q) for q in _shown(label, compact) if not _trivial(q)],
                    "explicit": explicit, "numeric": None if zero else _numeric(H, cfg, w.key),
                    "zero": zero, "causes": (causes or []) if zero else [], "figure": figure})
    corrections = [{"file": p.name, "text": t} for p in cfg.programs for t in p.corrections]
    return {
        "key": base, "title": configured(cfg.title), "artifacts": artifacts,
        "program_notes": [_program_note(q) for p in cfg.programs for q in p.notes], "cite": cfg.cite,
        "description": configured(" ".join(cfg.description.split())), "config_name": cfg.name,
        "config": _listing(cfg.name, _source(cfg)) if _source(cfg) else None,
        "tables": dict(cfg.tables), "parameters": params,
        "computers": [_computer_data(tr, ct) for ct in tr.computers],
        "plant": plant, "transfer": tfs,
        "listings": [_listing(p.name, p.text) for p in cfg.programs],
        "corrections": corrections, "notes": [_note(tr, q) for q in cfg.notes],
        "ledgers": [dict(l.to_data(), group=configured(cfg.title)) for l in tr.ledgers],
    }


_INTRO = [
    "Section II.D gives a mechanical routine: rules (a)-(d) turn the program instructions and the "
    "processor timing into difference equations, the index labels into powers of z, and a linear "
    "solve, processor by processor and then through the samplers and holds of Fig. 12, into the "
    "transfer functions. Here the routine is applied to the program text itself: the FORTRAN files "
    "are parsed (fparser), each assignment is labelled by the rules, mapped to the z-domain and solved "
    "by sympy, and every stage is checked against an independent frame-by-frame execution of the same "
    "statements.",
]


def translation_section(translations, keys=None, extra_ledgers=None, figures: bool = False) -> Section:
    """One section (key ``translation``) showing each translation in ``translations``.

    Parameters
    ----------
    translations : Translation or list of Translation
    keys : optional list of short keys (anchors) for the cases
    extra_ledgers : optional list (per translation) of further ledgers to show
    figures : a pole-zero figure for every transfer function (a user's report; the seed's
        cases have theirs in their own sections)
    """
    if isinstance(translations, Translation):
        translations = [translations]
    cases, artifacts = [], []
    for k, tr in enumerate(translations):
        data = case_data(tr, keys[k] if keys else None, figures)
        artifacts += data.pop("artifacts")
        if extra_ledgers and extra_ledgers[k]:
            data["ledgers"] += [dict(l.to_data(), group=configured(tr.configuration.title)) for l in extra_ledgers[k]]
        cases.append(data)
    # the ledgers follow the results (Section.ledgers), grouped by configuration
    ledgers = [l for case in cases for l in case.pop("ledgers")]
    return Section("translation", "Mechanical translation of the programs (Sec. II.D)",
                   "Sec. II.D; Tables 9-14; Fig. 12", {"intro": _INTRO, "cases": cases}, artifacts=artifacts,
                   ledgers=ledgers)


def build_sections(configuration: Configuration) -> list[Section]:
    """The report's sections for a user's own configuration: its translation, with figures."""
    return [translation_section(translate(configuration), figures=True)]
