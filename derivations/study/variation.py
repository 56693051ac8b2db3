"""Variants of a configuration: its program text or its timing rewritten mechanically (Sec. IV.B).

The seed's problem correction compares "competing implementations: algorithms, timing, fast
and slow loops" (Sec. IV.B).  A :class:`Variant` is a configuration's TOML tree and the text of
its program files, with the :class:`Rewrite` s made to them; :meth:`Variant.configuration`
reads it exactly as a file would be read (:func:`~derivations.program.config.configuration_from_data`),
so every variant is validated and translated like any configuration, and its derivation is a
ledger.  The rewrites:

:func:`integrate`
    one integration statement ``Y = Y + DT*(...)`` replaced by Table 1's member for an advance
    ratio Δ, ``Y = Y + DT*(Δ*X + (1 - Δ)*XPAST)`` (Eq. 10), adding ``XPAST = X`` after it when
    the program keeps no past value; :meth:`Variant.ledger` verifies the new statement's
    z-transform against G(z, Δ) of Eq. 9.
:func:`frame_time`
    a computer's frame time (all computers', or one computer's alone: then it gets a parameter
    of its own, which its programs read for ``DT`` through ``bind``, Case 4's convention).
:func:`frame`
    a read taken from the writer's previous frame or from its same frame (Sec. II.D).
:func:`calls`
    which computer runs which subroutine, in what order; reads and writes follow.

Variants are plain data (picklable): a sweep sends them to worker processes or a Dask cluster.
"""
from __future__ import annotations

import copy
import re
from dataclasses import dataclass, field, replace
from fractions import Fraction
from pathlib import Path

import sympy as sp

from ..core.errors import InputError
from ..core.files import read_toml
from ..core.ledger import Ledger
from ..core.symbols import T as _T, z as _z
from ..program.config import Configuration, configuration_from_data
from ..program.fortran import FREE_FORM_SUFFIXES, FortranName, parse_program
from ..responses.integration import DELTA_EQ13, Recursion, fortran_statement, integration_recursion, integrator_z

__all__ = ["Rewrite", "Variant", "load_variant", "integrate", "frame_time", "frame", "calls",
           "ALGORITHMS", "advance_ratio", "algorithm_label", "spaced"]

#: Table 1's family by name (and Eq. 13's fifth value); any number is an advance ratio too.
ALGORITHMS = {"euler": sp.Integer(0), "trapezoidal": sp.Rational(1, 2), "rectangular": sp.Integer(1),
              "adams": sp.Rational(3, 2), "eq13": DELTA_EQ13}
#: How tables name them (Table 1's common names; Eq. 13's ratio by its equation).
_LABELS = {sp.Integer(0): "Euler", sp.Rational(1, 2): "trapezoidal", sp.Integer(1): "rectangular",
           sp.Rational(3, 2): "Adams", DELTA_EQ13: "Eq. 13"}
# Eq. 13's ratio is irrational: the statement carries it to the seed's six decimals (0.818310)
_DIGITS = 6


@dataclass(frozen=True)
class Rewrite:
    """One mechanical change: which axis, where (``file:line`` or a configuration key), the text
    before and after, and for an integration the advance ratio and the names it integrates."""

    axis: str
    where: str
    before: str
    after: str
    delta: sp.Expr | None = None    # the advance ratio the new text states (exact)
    names: tuple[str, ...] = ()     # (Y, X, XPAST, frame time) of an integration
    intended: sp.Expr | None = None  # the advance ratio asked for (Eq. 13's is irrational)
    transfer: sp.Expr | None = None  # Y/X of the parsed new statement, in z
    equation: sp.Basic | None = None  # the change as the program or configuration now states it


@dataclass(frozen=True)
class Variant:
    """A configuration's TOML tree and program texts, and the rewrites that made them."""

    name: str                 # how errors and tables name it
    label: str                # the configuration's file name: errors read ``label: key``
    data: dict
    base: Path
    sources: dict = field(default_factory=dict)    # resolved program path -> text
    rewrites: tuple[Rewrite, ...] = ()
    allow_outside: bool = False     # program files outside the configuration's directory (the seed's)

    def configuration(self) -> Configuration:
        """The variant read and validated as a configuration (any commensurate frame times)."""
        label = self.label if not self.rewrites else f"{self.label} [{self.name}]"
        return configuration_from_data(self.data, label, self.base, self.sources, multirate=True,
                                       allow_outside=self.allow_outside)

    def ledger(self) -> Ledger:
        """Each rewrite as a step; an integration's new statement verified against Eq. 9."""
        ledger = Ledger(f"variant {self.name} of {self.label}", "Sec. IV.B; Table 1; Eqs. 9-10")
        for q in self.rewrites:
            ledger.given(f"{q.axis} at {q.where}: {spaced(q.before)} to {spaced(q.after)}", "rewrite",
                         q.equation if q.equation is not None else ())
            if q.axis == "integration":
                ledger.step(f"the new statement's $Y/X$ in $z$ (its past value $X/z$) is $G(z, \\Delta)$ "
                            f"of Table 1's family at $\\Delta = {sp.latex(q.delta)}$", "Eqs. 9-10",
                            q.transfer, integrator_z(q.delta))
                ledger.digits_check("the statement's advance ratio is the one asked for, to its printed digits",
                                    "Table 1; Eq. 13", q.delta, float(q.intended), f"{float(q.delta):.{_DIGITS}f}")
        return ledger

    def with_rewrite(self, name: str, data: dict | None = None, sources: dict | None = None,
                     rewrite: Rewrite | None = None) -> "Variant":
        data = dict(self.data if data is None else data)
        # the notes compare the configuration with the seed's printed tables: not a variant's
        data.pop("note", None)
        return replace(self, name=name, data=data,
                       sources=self.sources if sources is None else sources,
                       rewrites=self.rewrites + ((rewrite,) if rewrite else ()))


def spaced(statement: str) -> str:
    """A statement with spaces around = and the binary + and -, so that a line can break there
    (``X=X+DT*(V/2+VP/2)`` as ``X = X + DT*(V/2 + VP/2)``)."""
    return re.sub(r"\s*(=|(?<=[\w)])[+-])\s*", r" \1 ", statement)


def load_variant(path, where: str, allow_outside: bool = False) -> Variant:
    """A configuration file as the unrewritten variant (``where`` names the study's key on error)."""
    path = Path(path)
    data, _ = read_toml(path, path.name, "configuration", where)
    base = path.resolve().parent
    # the program texts travel with the variant, so that a worker on another machine needs no files
    sources = {}
    for spec in (data.get("computer") or {}).values():
        for rel in (spec.get("programs") or []) if isinstance(spec, dict) else []:
            program = (base / str(rel)).resolve()
            if program.is_file() and (allow_outside or program.is_relative_to(base)):
                sources[program] = program.read_text(encoding="utf-8", errors="replace")
    return Variant(path.stem, path.name, data, base, sources, allow_outside=allow_outside)


def advance_ratio(value, where: str) -> sp.Expr:
    """An algorithm of Table 1's family: a name of :data:`ALGORITHMS` or a number (the advance ratio)."""
    if isinstance(value, str) and value.lower() in ALGORITHMS:
        return ALGORITHMS[value.lower()]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return sp.Rational(str(Fraction(repr(value))))
    raise InputError(where, f"unknown integration algorithm {value!r}: expected one of "
                            f"{', '.join(ALGORITHMS)} or an advance ratio (a number)")


def algorithm_label(delta: sp.Expr) -> str:
    """How tables name an advance ratio: Table 1's name, or Δ = value."""
    return _LABELS.get(delta) or f"Δ={float(delta):g}"


# --------------------------------------------------------------------------- finding an integration

def _integration(cfg: Configuration, target: str, where: str):
    """(computer, subroutine, assignment, X, XPAST or None, frame-time name) for ``SUB:Y``."""
    sub_name, _, var = target.upper().partition(":")
    if not var:
        raise InputError(where, f"expected SUBROUTINE:VARIABLE (the integrated variable), got {target!r}")
    owner = cfg.subroutine_owner(sub_name)
    if owner is None:
        raise InputError(where, f"no computer calls subroutine {sub_name}")
    sub = next(q for q in owner.calls if q.name == sub_name)
    found = [q for q in sub.assignments if q.target == var]
    if len(found) != 1:
        raise InputError(where, f"{sub_name} assigns {var} {len(found)} times: an integration is one statement")
    q = found[0]
    frame_names = {owner.frame_time} | {k for k, v in owner.bind.items() if v == owner.frame_time}
    Y = FortranName(var)
    steps = [FortranName(n) for n in frame_names if FortranName(n) in q.value.free_symbols]
    fail = lambda why: InputError(f"{q.where}", f"{q.text.strip()} is not an integration Y = Y + DT*(...) "  # noqa: E731
                                                f"of Table 1's family: {why} (study key {where})")
    if len(steps) != 1:
        raise fail(f"no factor of the frame time {owner.frame_time}")
    DT = steps[0]
    increment = sp.expand((q.value - Y) / DT)
    names = sorted(increment.free_symbols, key=str)
    if Y in names or DT in names:
        raise fail("the increment is not DT times a combination of other variables")
    if len(names) > 2:
        raise fail(f"the increment combines {len(names)} variables; Table 1's family has the integrand and its past value")
    poly = sp.Poly(increment, *names) if names else None
    if poly is None or poly.total_degree() != 1 or poly.coeff_monomial(1) != 0 or \
            any(not c.is_number for c in poly.coeffs()):
        raise fail("the increment is not linear in the integrand and its past value")
    later = sub.assignments[sub.assignments.index(q) + 1:]
    past = {p.target: p.value for p in later if isinstance(p.value, FortranName)}
    # XPAST is a name the subroutine assigns X to after the integration (Table 1's footnote)
    pairs = [(past[str(n)], n) for n in names if str(n) in past and (len(names) == 1 or past[str(n)] in names)]
    if len(names) == 2 and not pairs:
        raise fail("two variables, neither assigned the other's value after it (XPAST = X)")
    if pairs:
        X, XP = pairs[0]
    else:   # Y = Y + DT*X: a past value may still be kept after it (XPAST = X)
        X = names[0]
        XP = next((FortranName(t) for t, v in past.items() if v == X), None)
    if sum(poly.coeffs()) != 1:
        raise fail(f"the weights of the integrand sum to {sum(poly.coeffs())}, not 1")
    return owner, sub, q, X, XP, DT


def _statement_transfer(sub, rw_names: tuple[str, ...]) -> sp.Expr:
    """Y/X of a parsed integration statement, its past value X/z: T (c1 z + c0)/(z - 1)
    (Eq. 10 read back as Eq. 9), or nan if the statement is not of that form."""
    Y, X, XP, DT = (FortranName(n) if n else None for n in rw_names)
    q = next(a for a in sub.assignments if a.target == str(Y))
    rest = sp.expand(q.value.xreplace({DT: _T}) - Y)
    c1 = rest.coeff(X)
    c0 = rest.coeff(XP) if XP is not None else sp.Integer(0)
    if sp.expand(rest - c1 * X - (c0 * XP if XP is not None else 0)) != 0:
        return sp.nan
    return sp.cancel((c1 * _z + c0) / (_z - 1))


# --------------------------------------------------------------------------- rewrites

def _source_path(file_name: str, variant: Variant) -> Path:
    for c in variant.data.get("computer", {}).values():
        for rel in c.get("programs", []):
            path = (variant.base / rel).resolve()
            if path.name == file_name:
                return path
    raise InputError(variant.label, f"program file {file_name} not found")   # pragma: no cover - parsed from it


def _fresh_name(cfg: Configuration, stem: str) -> str:
    used = set(cfg.parameters) | {n for p in cfg.programs for s in p.subroutines.values()
                                  for q in s.assignments for n in (q.target, *q.names)}
    for name in (f"{stem}P", f"{stem}PAST", *(f"{stem}P{k}" for k in range(1, 100))):
        if name not in used:
            return name
    raise InputError(cfg.name, f"no free name for the past value of {stem}")  # pragma: no cover


def _statement(Y: str, X: str, XP: str, DT: str, delta: sp.Expr) -> str:
    """Table 1's statement (:func:`~derivations.responses.integration.fortran_statement`) in the
    program's names, its frame time named as the program names it."""
    # Table 1 writes its ratios as small fractions (3*X/2); others print as decimals (0.818310*X)
    small = delta.is_Rational and delta.q <= 12
    rec = integration_recursion(delta if small else sp.Float(sp.N(delta, 20), 20))
    step = sp.Symbol(DT)
    rec = Recursion(rec.a, tuple(c.subs(_T, step) for c in rec.b))
    return fortran_statement(rec, names=(Y, X, XP), digits=_DIGITS, step=step).replace(" ", "")


def integrate(variant: Variant, target: str, algorithm, where: str) -> Variant:
    """``target`` (``SUBROUTINE:Y``) integrated by Table 1's member ``algorithm`` (Eq. 10)."""
    delta = advance_ratio(algorithm, where)
    cfg = variant.configuration()
    owner, sub, q, X, XP, DT = _integration(cfg, target, where)
    path = _source_path(q.file, variant)
    text = variant.sources[path]
    lines = text.split("\n")
    new_past = XP is None and delta != 1
    XP = str(XP) if XP is not None else (_fresh_name(cfg, str(X)) if new_past else "")
    statement = _statement(q.target, str(X), XP, str(DT), delta)
    indent = "  " if Path(q.file).suffix.lower() in FREE_FORM_SUFFIXES else "      "
    replacement = [f"{indent}{statement}"] + ([f"{indent}{XP}={X}"] if new_past else [])
    lines[q.line - 1:q.last_line] = replacement
    new = "\n".join(lines)
    parsed = parse_program(new, q.file)   # fail here, at the rewritten file, not later
    names = (q.target, str(X), XP if XP else "", str(DT))
    new_sub = parsed.subroutines[sub.name]
    rw = Rewrite("integration", q.where, q.text.strip(), statement + (f"; {XP}={X}" if new_past else ""),
                 _parsed_delta(new_sub, q.target, str(X), str(DT)), names, delta,
                 _statement_transfer(new_sub, names),
                 next(a.equation() for a in new_sub.assignments if a.target == q.target))
    return variant.with_rewrite(variant.name, sources={**variant.sources, path: new}, rewrite=rw)


def _parsed_delta(sub, Y: str, X: str, DT: str) -> sp.Expr:
    """Δ as the rewritten text states it: the weight of the present integrand X."""
    q = next(a for a in sub.assignments if a.target == Y)
    return sp.expand((q.value - FortranName(Y)) / FortranName(DT)).coeff(FortranName(X))


def _number(seconds, where: str) -> str:
    """A frame time as the configuration's decimal text (a real literal: exact, never an integer division)."""
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)) or not seconds > 0:
        raise InputError(where, f"expected a frame time in seconds > 0, got {seconds!r}")
    return repr(float(seconds))


def frame_time(variant: Variant, computer: str | None, seconds, where: str) -> Variant:
    """Every computer's frame time (``computer`` None), or one computer's alone."""
    value = _number(seconds, where)
    data = copy.deepcopy(variant.data)
    comps = data.get("computer", {})
    params = data.setdefault("parameters", {})
    if computer is None:
        used = sorted({str(c.get("frame_time", "")).upper() for c in comps.values()})
        if len(used) != 1:
            raise InputError(where, f"the computers have frame times {', '.join(used)}: name the computer")
        name = _parameter_key(params, used[0], where)
        return variant.with_rewrite(variant.name, data=data, rewrite=_set_frame_time(params, name, value))
    key = next((k for k in comps if k.upper() == computer.upper()), None)
    if key is None:
        raise InputError(where, f"unknown computer {computer!r}: expected one of {', '.join(comps)}")
    spec = comps[key]
    old = _parameter_key(params, str(spec.get("frame_time", "")).upper(), where)
    shared = [k for k, c in comps.items() if k != key and str(c.get("frame_time", "")).upper() == old.upper()]
    if not shared:
        return variant.with_rewrite(variant.name, data=data, rewrite=_set_frame_time(params, old, value))
    # Case 4's convention: the frame time is no parameter of its own; each computer has one,
    # which its programs read for the shared name (bind)
    elsewhere = _references(data, old)
    if elsewhere:
        raise InputError(where, f"the shared frame time {old} is also used by {elsewhere}: it cannot be split "
                                "into one frame time per computer")
    symbol = str(params[old].get("symbol", old)).replace("_", "")
    shared_value = params.pop(old)["value"]
    cfg = variant.configuration()
    for k in [key, *shared]:
        new = f"{old}_{k}".upper()
        params[new] = {"symbol": f"{symbol}_{k}", "value": value if k == key else shared_value}
        spec = comps[k]
        spec["frame_time"] = new
        reads = {n for sub in cfg.computers[k].calls for q in sub.assignments for n in q.reads}
        bind = {b.upper(): (new if str(v).upper() == old.upper() else str(v).upper())
                for b, v in spec.get("bind", {}).items()}
        if old.upper() in reads:
            bind[old.upper()] = new
        if bind:
            spec["bind"] = bind
    rw = Rewrite("frame time", f"computer.{key}.frame_time", f"{old} = {shared_value} s (shared)",
                 f"{old}_{key} = {value} s".upper().replace(" S", " s"),
                 equation=sp.Eq(FortranName(f"{old}_{key}".upper()), sp.Rational(value)))
    return variant.with_rewrite(variant.name, data=data, rewrite=rw)


def _references(data: dict, name: str) -> str:
    """The keys (other parameters' values, plant coefficients) whose text names ``name``."""
    word = re.compile(rf"\b{re.escape(name)}\b", re.I)
    found = [f"parameters.{k}" for k, v in data.get("parameters", {}).items()
             if k.upper() != name.upper() and word.search(str(v.get("value", "")))]
    found += [f"plant[{i}]" for i, p in enumerate(data.get("plant", []))
              if word.search(str(p.get("numerator", ""))) or word.search(str(p.get("denominator", "")))]
    return ", ".join(found)


def _set_frame_time(params: dict, name: str, value: str) -> Rewrite:
    """Parameter ``name`` set to ``value`` seconds, and the rewrite that says so."""
    before = f"{name} = {params[name]['value']}"
    params[name] = {**params[name], "value": value}
    return Rewrite("frame time", f"parameters.{name}", before, f"{name} = {value} s",
                   equation=sp.Eq(FortranName(name.upper()), sp.Rational(value)))


def _parameter_key(params: dict, name: str, where: str) -> str:
    key = next((k for k in params if k.upper() == name.upper()), None)
    if key is None:
        raise InputError(where, f"the frame time {name} is not in the configuration's [parameters]")
    return key


def frame(variant: Variant, read: str, mode: str, where: str) -> Variant:
    """``COMPUTER.VARIABLE`` read from the writer's ``previous`` frame or its ``same`` frame."""
    if mode not in ("previous", "same"):
        raise InputError(where, f'expected "previous" or "same", got {mode!r}')
    comp, _, var = read.partition(".")
    data = copy.deepcopy(variant.data)
    comps = data.get("computer", {})
    key = next((k for k in comps if k.upper() == comp.upper()), None)
    reads = comps.get(key, {}).get("reads", {}) if key else {}
    rkey = next((k for k in reads if k.upper() == var.upper()), None)
    if rkey is None:
        raise InputError(where, f"{read!r}: expected COMPUTER.VARIABLE, a read of the configuration")
    spec = reads[rkey]
    spec = dict(spec) if isinstance(spec, dict) else {"from": spec}
    if spec["from"].lower() in ("outside", "plant"):
        raise InputError(where, f"{read} is read from {spec['from']}: only a read from a computer has a frame")
    before = spec.get("frame", "previous")
    spec["frame"] = mode
    reads[rkey] = spec
    rw = Rewrite("frame", f"computer.{key}.reads.{rkey}", f"{before} frame", f"{mode} frame")
    return variant.with_rewrite(variant.name, data=data, rewrite=rw)


def calls(variant: Variant, assignment: dict, where: str) -> Variant:
    """Which computer runs which subroutines, in order (``{ FCC = ["CONTROL", "ENGINE"], ... }``).

    Each computer's programs become every program file, its reads the variables its subroutines
    use and do not compute (from the computer that now computes them, outside or the plant as
    before), its writes what other computers or the plant read and what it wrote before.
    """
    data = copy.deepcopy(variant.data)
    comps = data.get("computer", {})
    if not isinstance(assignment, dict) or not assignment:
        raise InputError(where, "expected a table of computer = [subroutines, in order]")
    cfg = variant.configuration()
    named = {}
    for comp, subs in assignment.items():
        key = next((k for k in comps if k.upper() == str(comp).upper()), None)
        if key is None or not isinstance(subs, list) or not all(isinstance(s, str) for s in subs):
            raise InputError(f"{where}.{comp}", f"expected one of {', '.join(comps)} = [subroutine names]")
        named[key] = [s.upper() for s in subs]
    every = [s.name for c in cfg.computers.values() for s in c.calls]
    listed = [s for subs in named.values() for s in subs]
    moved = set(listed)
    for s in listed:
        if s not in every:
            raise InputError(where, f"subroutine {s} is not called by any computer of {variant.label}")
    if len(listed) != len(moved):
        raise InputError(where, "a subroutine is assigned to two computers")
    plan = {k: (named[k] if k in named else [s.name for s in cfg.computers[k].calls if s.name not in moved])
            for k in comps}
    if sorted(s for subs in plan.values() for s in subs) != sorted(every):
        raise InputError(where, "every subroutine the configuration calls must run on exactly one computer")
    subs = {s.name: s for c in cfg.computers.values() for s in c.calls}
    computes = {k: {q.target for s in plan[k] for q in subs[s].assignments} for k in plan}
    uses = {k: {n for s in plan[k] for q in subs[s].assignments for n in q.reads} - computes[k] - set(cfg.parameters)
            - {b for b in cfg.computers[k].bind} for k in plan}
    external = {rd.variable: rd for c in cfg.computers.values() for rd in c.reads.values()
                if rd.source in ("outside", "plant")}
    plant_inputs = {p.input for p in cfg.plant}
    programs = [rel for c in comps.values() for rel in c.get("programs", [])]
    programs = list(dict.fromkeys(programs))
    before = {k: [s.name for s in cfg.computers[k].calls] for k in plan}
    for k, spec in comps.items():
        reads = {}
        for v in sorted(uses[k]):
            if v in external:
                rd = external[v]
                reads[v] = rd.source if rd.skew == 0 else {"from": rd.source, "skew": float(rd.skew)}
                continue
            writers = [o for o in plan if v in computes[o]]
            if len(writers) != 1:
                raise InputError(where, f"{k} would read {v}, which {len(writers)} computers compute")
            old = cfg.computers[k].reads.get(v)
            reads[v] = {"from": writers[0], "frame": "same"} if old and old.same_frame else writers[0]
        readers = {v for o in plan if o != k for v in uses[o]} | plant_inputs
        old_writes = set(cfg.computers[k].writes)
        writes = sorted(v for v in computes[k] if v in readers or v in old_writes or
                        any(v in cfg.computers[o].writes for o in plan))
        spec["programs"], spec["calls"], spec["reads"], spec["writes"] = programs, plan[k], reads, writes
        read = {n for s in plan[k] for q in subs[s].assignments for n in q.reads}
        bind = {n: v for n, v in spec.get("bind", {}).items() if n.upper() in read}
        if bind:
            spec["bind"] = bind
        else:
            spec.pop("bind", None)
    text = lambda p: "; ".join(f"{k}: {' '.join(v)}" for k, v in p.items())  # noqa: E731
    rw = Rewrite("calls", "computer", text(before), text(plan))
    return variant.with_rewrite(variant.name, data=data, rewrite=rw)
