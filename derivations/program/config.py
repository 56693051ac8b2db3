"""Simulator configurations: computers, timing, programs, plant and wanted transfer functions.

A configuration is the "essential system description" of Section II.D, step 1 (Table 6):
the program instructions, the digital processor timing and, where there is one, the
continuous plant.  It is a TOML file; the seed's Cases 1-3 are the built-ins
``derivations/seed/configs/case1.toml`` ... ``case3.toml``.  Every error names the file
and the key: ``case3.toml: computer.SIM.calls: subroutine ENGNE is in none of the programs``.
This module reads and validates; the objects it makes are the dataclasses of
:mod:`derivations.program.model`, and the computers' frame schedules a
:class:`~derivations.program.timing.Timing`.

Layout (every key but those marked optional is required)::

    title = "Case 3: ..."                  # the report's heading for this configuration
    cite = "Sec. III, Case 3; Table 12"    # optional: where the seed describes it
    description = "..."                    # optional: a paragraph for the report
    tables = { program = "Table 12", difference = "Table 13", z_domain = "Table 14" }  # optional

    [parameters]          # FORTRAN name = report symbol and exact value
    RK = { symbol = "K", value = "0.3**2*SQRT(2.)" }   # value: a number or a FORTRAN constant expression
    DT = { symbol = "T", value = 0.05 }

    [names]               # optional: FORTRAN variable = its name in the report (LaTeX)
    DELTC = '\\delta_{T_c}'

    [computer.FCC]        # one table per computer, in frame order
    title = "Flight control computer"      # optional
    frame_time = "DT"                      # a parameter; all computers share it (synchronous)
    programs = ["../programs/control.f"]   # relative to this file
    calls = ["CONTROL"]                    # subroutines called each frame, in order
    reads = { DC = "outside", D = "SIM" }  # read at frame start: "outside", "plant" or a computer
    writes = ["DELTC"]                     # written at frame start: last frame's values

    [[plant]]             # optional: continuous paths, DAC (zero-order hold) in, ADC out
    input = "DELTC"                        # written by a computer
    output = "D"                           # read by a computer from "plant"
    numerator = ["-A*ZDT"]                 # G(s): coefficients, highest power of s first,
    denominator = [[1, "A"], [1, 0], [1, "-ZW"]]   # or a list of such factors (multiplied)

    [transfer.G]          # the transfer functions wanted
    title = "open loop"                    # optional
    latex = 'G(z)'                         # optional
    output = "D"
    input = "DC"
    cut = { reader = "CONTROL", variable = "D" }   # optional: open the loop there

    [[note]]              # optional: a comparison with the printed tables, for the report
    where = "Table 14, row 6"
    variable = "DELTC"                     # optional: show this variable's derived equation,
    form = "z_domain"                      # "z_domain" (default) or "difference"
    printed = 'z\\delta_{T} = K(T_{L} z\\dot{e} + ze)'
    text = "subscript c lost (transcription)"

A parameter's ``symbol`` is one of the report's (K, T_L, T, a, Z_w, Z_deltaT, Delta:
:mod:`derivations.core.symbols`) or a new name (created real; ``positive = true`` makes it
positive).  Names in ``[names]`` may use letters, digits, sub- and superscripts, braces
and a short list of LaTeX commands (Greek letters, accents, ``\\mathrm`` ...), nothing
that could reach outside the formula.

The seed's idealized timing (Sec. II.D, Fig. 11) is the default: a computer reads its
inputs at frame start and writes, just after, the values computed in its previous frame,
so a value read from another computer is that computer's index-n value.  A read may
instead be ``{ from = "FCC", frame = "same" }``: the reader waits for the writer's
computation in this frame (index n+1); a cycle of such reads is an algebraic loop and is
refused.

A wanted transfer function without ``cut`` is the closed-loop ratio output/input.  With a
cut, the reads of ``variable`` in ``reader`` (a subroutine, or ``"plant"``) see an
independent signal instead; if ``input`` is that variable the ratio is output/cut signal
(e.g. Case 1's (GM_0)^T), otherwise output/(input - cut signal), the seed's open loop
G(z) = d/(d_c - d), and the translator checks that the output depends on the difference
alone.
"""
from __future__ import annotations

import copy
import re
from dataclasses import replace
from decimal import Decimal
from pathlib import Path
from typing import Mapping

import sympy as sp

from ..core.errors import InputError
from ..core.files import read_toml
from ..core.numeric import coefficients_at
from ..core.text import check_text
from .fortran import FREE_FORM_SUFFIXES, FortranName, ProgramFile, load_program, parse_expression, parse_program
from .model import Computer, Configuration, Cut, Parameter, PlantPath, Read, Wanted
from .timing import Schedule, Timing
from ..core import symbols as _symbols

# the dataclasses live in .model; they are re-exported here for the readers of a configuration
__all__ = ["Configuration", "Computer", "Read", "Parameter", "PlantPath", "Cut", "Wanted",
           "load_configuration", "configuration_from_data", "check_latex", "REPORT_SYMBOLS"]


#: Report symbols a parameter may name (derivations.core.symbols); others are created real.
REPORT_SYMBOLS = {"K": _symbols.K, "T_L": _symbols.T_L, "T": _symbols.T, "a": _symbols.a,
                  "Z_w": _symbols.Z_w, "Z_deltaT": _symbols.Z_dT, "Z_dT": _symbols.Z_dT,
                  "Delta": _symbols.Delta}
_RESERVED = {"s", "z", "n", "p"}
_SYMBOL_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9]*(_[A-Za-z0-9]+)?$")
_IDENT = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
_FORTRAN_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
# LaTeX a name may use: letters, digits, sub/superscripts, braces and these commands only,
# so that a configuration cannot break (or reach outside) the report's LaTeX.
_LATEX_COMMANDS = {
    "alpha", "beta", "gamma", "delta", "epsilon", "varepsilon", "zeta", "eta", "theta", "vartheta",
    "iota", "kappa", "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi",
    "varphi", "chi", "psi", "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma",
    "Upsilon", "Phi", "Psi", "Omega", "dot", "ddot", "dddot", "hat", "widehat", "bar", "overline",
    "tilde", "widetilde", "vec", "check", "breve", "acute", "grave", "mathrm", "mathit", "mathbf",
    "mathsf", "mathtt", "prime", "frac", "left", "right", "cdot", "ast", "star", "circ", "infty",
    # a printed formula's ([[note]] printed) marks and spacing
    "intercal", "vdots", "ldots", "cdots", "quad"}
_LATEX_TOKEN = re.compile(r"\\([A-Za-z]+)|\\(.)|([A-Za-z0-9_^{}()\[\]',+\-/.*|:;= ])|(.)", re.S)


# --------------------------------------------------------------------------- reading

class _Reader:
    """Typed access to the TOML tree that names ``file: key`` in every error."""

    def __init__(self, name: str):
        self.name = name

    def fail(self, key: str, what: str):
        raise InputError(f"{self.name}: {key}", what)

    def table(self, data, key) -> dict:
        if not isinstance(data, dict):
            self.fail(key, "expected a table")
        return data

    def keys(self, data: dict, key: str, allowed: set, required: set = frozenset()):
        for k in data:
            if k not in allowed:
                self.fail(f"{key}.{k}" if key else k, f"unknown key (allowed: {', '.join(sorted(allowed))})")
        for k in sorted(required):   # sorted: the same key named whatever the hash seed
            if k not in data:
                self.fail(f"{key}.{k}" if key else k, "missing")

    def string(self, data: dict, key: str, sub: str, default=None, lines: str = "one") -> str:
        if sub not in data:
            if default is None:
                self.fail(f"{key}.{sub}" if key else sub, "missing")
            return default
        value = data[sub]
        where = f"{key}.{sub}" if key else sub
        if not isinstance(value, str) or not value.strip():
            self.fail(where, "expected a non-empty string")
        text = check_text(value.strip(), f"{self.name}: {where}", lines=lines)
        if sub in ("title", "description", "text"):
            self.formulas(text, where)
        return text

    def formulas(self, text: str, where: str) -> None:
        """A title's or the description's ``$...$`` are set as formulas (core.printing.configured):
        paired, and each held to :func:`check_latex`."""
        spans = text.split("$")
        if len(spans) % 2 == 0:
            self.fail(where, "unpaired '$': a formula is written between two, $x_c$")
        for span in spans[1::2]:
            check_latex(span, f"{self.name}: {where}")

    def strings(self, data: dict, key: str, sub: str, default=None) -> list[str]:
        if sub not in data:
            if default is None:
                self.fail(f"{key}.{sub}", "missing")
            return list(default)
        value = data[sub]
        if not isinstance(value, list) or not all(isinstance(v, str) and v.strip() for v in value):
            self.fail(f"{key}.{sub}", "expected a list of strings")
        return [check_text(v.strip(), f"{self.name}: {key}.{sub}[{j}]") for j, v in enumerate(value)]


#: Magnitudes a parameter may have: the results are computed in double precision too,
#: and a frame time of 1e-308 s makes (GM_0)^T underflow to 0.
_SMALLEST, _LARGEST = sp.Rational(1, 10**100), sp.Integer(10)**100


def _exact(value, where: str) -> sp.Expr:
    """A TOML number or a FORTRAN constant expression as an exact sympy number."""
    if isinstance(value, bool):
        raise InputError(where, "expected a number or a FORTRAN expression, got a boolean")
    if isinstance(value, int):
        return sp.Integer(value)
    if isinstance(value, float):
        if value != value or value in (float("inf"), float("-inf")):
            raise InputError(where, "not a finite number")
        return sp.Rational(str(Decimal(repr(value))))
    if isinstance(value, str):
        return parse_expression(value, where, integer_division="refuse")
    raise InputError(where, "expected a number or a FORTRAN expression")


def _check_magnitude(value: sp.Expr, where: str):
    magnitude = abs(value)
    if magnitude > _LARGEST:
        raise InputError(where, f"{sp.N(value, 6)} is too large for the numeric routes (at most 1e100)")
    if magnitude != 0 and magnitude < _SMALLEST:
        raise InputError(where, f"{sp.N(value, 6)} is too small: the numeric results would underflow "
                                "(at least 1e-100 in magnitude, or 0)")


#: Commands that take arguments, and how many (the rest are symbols: Greek letters ...).
_LATEX_ARITY = {"frac": 2, "dot": 1, "ddot": 1, "dddot": 1, "hat": 1, "widehat": 1, "bar": 1, "overline": 1,
                "tilde": 1, "widetilde": 1, "vec": 1, "check": 1, "breve": 1, "acute": 1, "grave": 1,
                "mathrm": 1, "mathit": 1, "mathbf": 1, "mathsf": 1, "mathtt": 1}


def _argument_end(tokens, j: int) -> int | None:
    """The index after the argument starting at token ``j``: a brace group or one token."""
    while j < len(tokens) and tokens[j].group(3) == " ":
        j += 1
    if j >= len(tokens) or tokens[j].group(3) in ("}", "^", "_"):
        return None
    if tokens[j].group(3) != "{":
        return j + 1
    depth = 0
    for k in range(j, len(tokens)):
        depth += {"{": 1, "}": -1}.get(tokens[k].group(3), 0)
        if depth == 0:
            return k + 1
    return None


def check_latex(text: str, where: str) -> str:
    """Validate a report name against the allowed LaTeX grammar.

    The grammar: letters, digits, the listed commands (each followed by its arguments),
    braces that balance, ``\\left``/``\\right`` in pairs, at most one subscript and one
    superscript per base, and no ``^^`` (TeX's character escape, which could spell any
    control sequence).  Whatever passes is also converted to MathML once, so that the
    HTML cannot fail on it later.
    """
    if "^^" in text:
        raise InputError(where, "'^^' (TeX's character escape) not allowed in a name")
    if not text.strip():
        raise InputError(where, "empty name")
    tokens = list(_LATEX_TOKEN.finditer(text))
    depth, lefts, scripts = 0, [0], [set()]
    for i, m in enumerate(tokens):
        command, escaped, plain, other = m.groups()
        if command is not None and command not in _LATEX_COMMANDS:
            raise InputError(where, f"LaTeX command \\{command} not allowed in a name")
        if escaped is not None and escaped not in ",;! ":
            raise InputError(where, f"LaTeX \\{escaped} not allowed in a name")
        if other is not None:
            raise InputError(where, f"character {other!r} not allowed in a name")
        if command in _LATEX_ARITY:
            j = i + 1
            for _ in range(_LATEX_ARITY[command]):
                j = _argument_end(tokens, j)
                if j is None:
                    raise InputError(where, f"\\{command} needs {_LATEX_ARITY[command]} argument(s)")
        if command == "left":
            lefts[-1] += 1
        elif command == "right":
            lefts[-1] -= 1
            if lefts[-1] < 0:
                raise InputError(where, "\\right without \\left")
        if plain in ("_", "^"):
            if plain in scripts[-1]:
                raise InputError(where, f"double {'subscript' if plain == '_' else 'superscript'}: "
                                        "brace the first one")
            scripts[-1].add(plain)
        elif plain == "{":
            depth += 1
            lefts.append(0)
            scripts.append(set())
        elif plain == "}":
            depth -= 1
            if depth < 0:
                raise InputError(where, "unbalanced braces")
            if lefts.pop():
                raise InputError(where, "\\left without \\right")
            scripts.pop()
        elif plain not in (None, " ") or (command is not None and command not in ("left", "right")):
            # a new base: the scripts of the previous one are closed, unless this token
            # is the script's own argument
            previous = tokens[i - 1].group(3) if i else None
            if previous not in ("_", "^"):
                scripts[-1] = set()
    if depth:
        raise InputError(where, "unbalanced braces")
    if lefts[-1]:
        raise InputError(where, "\\left without \\right")
    from ..core.printing import to_mathml

    try:
        to_mathml(text)
    except Exception as exc:  # latex2mathml raises many kinds: any of them means "cannot show"
        raise InputError(where, f"the HTML's MathML converter cannot read it ({type(exc).__name__})") from None
    return text


def _resolve(r: _Reader, raw: dict[str, sp.Expr]) -> dict[str, sp.Expr]:
    """Parameter values with references to other parameters substituted (``2*PI*F``)."""
    done: dict[str, sp.Expr] = {}

    def value(name, chain):
        if name in done:
            return done[name]
        if name in chain:
            cycle = " -> ".join(chain[chain.index(name):] + [name])
            r.fail(f"parameters.{chain[-1]}.value", f"parameters defined in a circle: {cycle}")
        expr = raw[name]
        refs = {}
        for q in sorted(expr.free_symbols, key=lambda q: q.name):
            if q.name not in raw:
                r.fail(f"parameters.{name}.value", f"{q.name} is neither a number nor a parameter")
            refs[q] = value(q.name, chain + [name])
        done[name] = expr.xreplace(refs) if refs else expr
        return done[name]

    for name in raw:
        value(name, [])
    return done


def _parameters(r: _Reader, data: dict) -> dict[str, Parameter]:
    table = r.table(data.get("parameters", {}), "parameters")
    specs, raw = {}, {}
    for name, spec in table.items():
        key = f"parameters.{name}"
        if not _FORTRAN_NAME.match(name):
            r.fail(key, "not a FORTRAN name")
        upper = name.upper()
        if not isinstance(spec, dict):
            r.fail(key, 'expected { symbol = "...", value = ... }')
        r.keys(spec, key, {"symbol", "value", "positive"}, {"symbol", "value"})
        if upper in specs:
            r.fail(key, "defined twice")
        specs[upper] = (key, spec)
        raw[upper] = _exact(spec["value"], f"{r.name}: {key}.value")
    values = _resolve(r, raw)
    out, by_symbol = {}, {}
    for upper, (key, spec) in specs.items():
        sym_name = r.string(spec, key, "symbol")
        if not _SYMBOL_NAME.match(sym_name) or sym_name in _RESERVED:
            r.fail(f"{key}.symbol", "expected a symbol name like K, T_L or omega_n (not s, z, n, p)")
        value = values[upper]
        if not value.is_real:
            r.fail(f"{key}.value", "not a real number")
        _check_magnitude(value, f"{r.name}: {key}.value")
        positive = spec.get("positive")
        if positive is not None and not isinstance(positive, bool):
            r.fail(f"{key}.positive", "expected true or false")
        report = REPORT_SYMBOLS.get(sym_name)
        if report is not None and (positive is None or bool(positive) == bool(report.is_positive)) \
                and (value > 0 or not report.is_positive):
            symbol = report
        else:
            # a symbol is positive only when the configuration says so: choosing the name
            # of a positive report symbol (K) does not forbid a negative value
            symbol = sp.Symbol(sym_name, positive=True) if positive else sp.Symbol(sym_name, real=True)
        if symbol.is_positive and not value > 0:
            r.fail(f"{key}.value", f"{sym_name} is a positive symbol; {value} is not positive")
        if symbol in by_symbol:
            r.fail(f"{key}.symbol", f"{sym_name} is also the symbol of {by_symbol[symbol]}")
        by_symbol[symbol] = upper
        out[upper] = Parameter(upper, symbol, value, key)
    return out


def _coefficients(r: _Reader, spec, key: str, params: dict[str, Parameter], used: set):
    """A polynomial in s from a coefficient list or a list of factor lists."""
    s = _symbols.s
    if not isinstance(spec, list) or not spec:
        r.fail(key, "expected a non-empty list of coefficients (highest power of s first) or of factors")
    factors = spec if all(isinstance(q, list) for q in spec) else [spec]
    poly = sp.Integer(1)
    for i, factor in enumerate(factors):
        fkey = f"{key}[{i}]" if factor is not spec else key
        if not factor or any(isinstance(q, list) for q in factor):
            r.fail(fkey, "expected a list of coefficients")
        terms = sp.Integer(0)
        for j, c in enumerate(factor):
            ckey = f"{r.name}: {fkey}[{j}]"
            value = _exact(c, ckey)
            for q in sorted(value.free_symbols, key=lambda q: q.name):
                if q.name not in params:
                    raise InputError(ckey, f"unknown parameter {q.name} (not in [parameters])")
                used.add(q.name)
            value = value.xreplace({FortranName(k): p.symbol for k, p in params.items()})
            terms += value * s ** (len(factor) - 1 - j)
        poly *= terms
    return sp.expand(poly)


def _plant(r: _Reader, data: dict, params, used) -> tuple[PlantPath, ...]:
    raw = data.get("plant", [])
    if not isinstance(raw, list):
        r.fail("plant", "expected [[plant]] tables")
    out = []
    s = _symbols.s
    values = {p.symbol: p.value for p in params.values()}
    for i, spec in enumerate(raw):
        key = f"plant[{i}]"
        r.table(spec, key)
        r.keys(spec, key, {"title", "input", "output", "numerator", "denominator"},
               {"input", "output", "numerator", "denominator"})
        num = _coefficients(r, spec["numerator"], f"{key}.numerator", params, used)
        den = _coefficients(r, spec["denominator"], f"{key}.denominator", params, used)
        if den == 0:
            r.fail(f"{key}.denominator", "G(s) has a zero denominator")
        pn, pd = sp.Poly(num, s), sp.Poly(den, s)
        if pn.is_zero or pn.degree() >= pd.degree():
            r.fail(f"{key}.numerator", "G(s) must be nonzero and strictly proper (a direct feedthrough "
                                       "would be sampled at the instant the DAC changes)")
        if sp.Poly(den.subs(values), s).degree() != pd.degree():
            r.fail(f"{key}.denominator", "the leading coefficient vanishes at the parameter values")
        numeric = tuple(tuple(float(c) for c in coefficients_at(q, s, values)) for q in (pn, pd))
        out.append(PlantPath(r.string(spec, key, "title", default=f"G(s) from {spec['input']} to {spec['output']}"),
                             r.string(spec, key, "input").upper(), r.string(spec, key, "output").upper(),
                             sp.cancel(num / den), numeric[0], numeric[1], key))
    return tuple(out)


def _program_path(r: _Reader, key: str, rel: str, base: Path, allow_outside: bool,
                  sources: Mapping[Path, str] | None = None) -> Path:
    """A program file named relative to the configuration, kept under its directory (or its text
    given in ``sources``)."""
    path = (base / rel).resolve()
    if not allow_outside and not path.is_relative_to(base.resolve()):
        r.fail(key, f"{rel} is outside the configuration's directory ({base.name}/); move it there, "
                    "or pass --allow-outside")
    if not (sources and path in sources) and not path.is_file():
        r.fail(key, f"no such program file: {rel}")
    return path


def _source(r: _Reader, rkey: str, src: str, computers) -> str:
    """A read's source, matched as FORTRAN would: ``Plant`` is ``plant``, ``fcc`` is ``FCC``."""
    if src.lower() in ("outside", "plant"):
        return src.lower()
    if src in computers:
        return src
    matches = [c for c in computers if c.lower() == src.lower()]
    if len(matches) == 1:
        return matches[0]
    r.fail(rkey, f"unknown source {src!r}: expected outside, plant or one of {', '.join(computers)}")


def _computers(r: _Reader, data: dict, base: Path, allow_outside: bool = False,
               sources: Mapping[Path, str] | None = None) -> dict[str, Computer]:
    table = r.table(data["computer"], "computer")
    if not table:
        r.fail("computer", "at least one [computer.NAME] is needed")
    loaded: dict[Path, ProgramFile] = {}
    out = {}
    for name, spec in table.items():
        key = f"computer.{name}"
        if not _IDENT.match(name) or name.lower() in ("outside", "plant"):
            r.fail(key, "a computer's name is an identifier other than outside and plant")
        r.table(spec, key)
        r.keys(spec, key, {"title", "frame_time", "programs", "calls", "reads", "writes", "bind"},
               {"frame_time", "programs", "calls"})
        programs = []
        for j, rel in enumerate(r.strings(spec, key, "programs")):
            path = _program_path(r, f"{key}.programs[{j}]", rel, base, allow_outside, sources)
            if path not in loaded:
                loaded[path] = (parse_program(sources[path], path.name, free=path.suffix.lower() in FREE_FORM_SUFFIXES)
                                if sources and path in sources else load_program(path))
            programs.append(loaded[path])
        available = {}
        for p in programs:
            for sname, sub in p.subroutines.items():
                if sname in available:
                    r.fail(f"{key}.programs", f"subroutine {sname} is in {available[sname].file} and {p.name}")
                available[sname] = sub
        calls = []
        for j, sname in enumerate(r.strings(spec, key, "calls")):
            if sname.upper() not in available:
                r.fail(f"{key}.calls[{j}]", f"subroutine {sname.upper()} is in none of the programs "
                                            f"({', '.join(p.name for p in programs)})")
            calls.append(available[sname.upper()])
        reads = {}
        raw_reads = r.table(spec.get("reads", {}), f"{key}.reads")
        for var, src in raw_reads.items():
            rkey = f"{key}.reads.{var}"
            same, skew = False, None
            if isinstance(src, dict):
                r.keys(src, rkey, {"from", "frame", "skew"}, {"from"})
                frame = src.get("frame", "previous")
                if frame not in ("previous", "same"):
                    r.fail(f"{rkey}.frame", 'expected "previous" (the default) or "same"')
                same = frame == "same"
                skew = src.get("skew")
                src = src["from"]
            if not isinstance(src, str) or not src:
                r.fail(rkey, 'expected "outside", "plant", a computer\'s name or { from = ..., frame = ... }')
            source = _source(r, rkey, src, table)
            read = Read(var.upper(), source, same, rkey)
            if skew is not None:
                read = replace(read, skew=_skew(r, f"{rkey}.skew", skew, source))
            reads[var.upper()] = read
        writes = [w.upper() for w in r.strings(spec, key, "writes", default=[])]
        if isinstance(spec.get("frame_time"), (int, float)) and not isinstance(spec["frame_time"], bool):
            r.fail(f"{key}.frame_time", f"expected the name of a parameter, e.g. frame_time = \"DT\" with "
                                        f"DT = {{ symbol = \"T\", value = {spec['frame_time']} }} in [parameters]")
        out[name] = Computer(name, r.string(spec, key, "title", default=name), r.string(spec, key, "frame_time").upper(),
                             tuple(programs), tuple(calls), reads, tuple(writes), key, _bind(r, spec, key, calls))
    return out


def _skew(r: _Reader, key: str, raw, source: str) -> sp.Expr:
    """A read's data skew (Sec. II.C): seconds after frame start, exact as written (checked
    against the frame time in :func:`_validate`)."""
    if source not in ("outside", "plant"):
        r.fail(key, "skew applies to reads from outside or from the plant (the input multiplexer's delay)")
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        r.fail(key, "expected a number of seconds after frame start, e.g. skew = 0.000224")
    value = sp.nsimplify(repr(raw), rational=True)
    if value < 0:
        r.fail(key, "the skew must be >= 0 (the read is made that long after the frame starts)")
    return value


def _bind(r: _Reader, spec: dict, key: str, calls: list) -> dict[str, str]:
    """``bind = { DT = "DT2" }``: names the computer's programs read, each standing for a parameter
    (checked against [parameters] in :func:`_validate`)."""
    table = r.table(spec.get("bind", {}), f"{key}.bind")
    read = {n for sub in calls for q in sub.assignments for n in q.reads}
    out = {}
    for name, param in table.items():
        if not isinstance(param, str) or not _IDENT.match(param):
            r.fail(f"{key}.bind.{name}", "expected the name of a parameter, e.g. bind = { DT = \"DT2\" }")
        if name.upper() not in read:
            r.fail(f"{key}.bind.{name}", f"{name.upper()} is not read by the subroutines this computer calls")
        assigned = next((q for sub in calls for q in sub.assignments if q.target == name.upper()), None)
        if assigned is not None:
            r.fail(f"{key}.bind.{name}", f"{name.upper()} is assigned at {assigned.where}: only a name the "
                                         "programs never assign can stand for a parameter")
        out[name.upper()] = param.upper()
    return out


def _validate(r: _Reader, cfg: Configuration, used: set, multirate: bool = False, max_phases: int = 0):
    """Cross-checks between computers, programs, plant and parameters (Sec. II.D, step 1)."""
    params = cfg.parameters
    if not cfg.timing.synchronous:
        names = ', '.join(sorted(cfg.timing.parameters))
        if not multirate:
            r.fail("computer", f"frame times {names} differ: the translator "
                               "handles common, synchronous frames (multirate needs Case 4's vector switch "
                               "decomposition)")
        if cfg.timing.period is None:
            r.fail("computer", f"frame times {names} are not commensurate (their ratios are not rational): there "
                               "is no common period T; round them to a rational ratio")
        most = max(cfg.timing.phases.items(), key=lambda q: q[1])
        if max_phases and most[1] > max_phases:
            r.fail("computer", f"frame times {names} have a common period of {float(cfg.timing.period):g} s, "
                               f"{most[1]} frames of {most[0]}: more than max_phases = {max_phases}; round the "
                               "frame times to a simpler ratio, or raise max_phases to analyse the whole slip cycle")
    writers: dict[str, Computer] = {}
    plant_in = {p.input: p for p in cfg.plant}
    plant_out = {}
    for p in cfg.plant:
        if p.output in plant_out:
            r.fail(f"{p.key}.output", f"{p.output} is already the output of {plant_out[p.output].key}")
        plant_out[p.output] = p
    for c in cfg.computers.values():
        frame = params[c.frame_time].value
        for rd in c.reads.values():
            if not rd.skew < frame:
                r.fail(f"{rd.key}.skew", f"the skew must be shorter than the frame time ({c.frame_time})")
        for name, param in c.bind.items():
            if param not in params:
                r.fail(f"{c.key}.bind.{name}", f"unknown parameter {param} (not in [parameters])")
            if name in params:
                r.fail(f"{c.key}.bind.{name}", f"{name} is itself a parameter ({params[name].key}): "
                                               "binding it would make its meaning depend on the computer")
        computed = c.computed
        for name in computed:
            if name in params:
                q = computed[name]
                raise InputError(q.where, f"assigns {name}, which is a parameter ({params[name].key})")
        for w in c.writes:
            if w in writers:
                r.fail(f"{c.key}.writes", f"{w} is written by two computers: {writers[w].name} and {c.name}")
            if w not in computed:
                r.fail(f"{c.key}.writes", f"{c.name} does not compute {w}")
            writers[w] = c
        reads_in_programs = {n for q in c.assignments for n in q.reads}
        for var, rd in c.reads.items():
            if var in computed:
                r.fail(rd.key, f"{var} is read from {rd.source} but also computed by {c.name} "
                               f"({computed[var].where})")
            if var in params:
                r.fail(rd.key, f"{var} is a parameter ({params[var].key})")
            if var not in reads_in_programs:
                r.fail(rd.key, f"no subroutine called by {c.name} reads {var}")
            if rd.source == "plant":
                if var not in plant_out:
                    r.fail(rd.key, f"no [[plant]] path has output {var}")
            elif rd.source != "outside":
                if rd.source not in cfg.computers:
                    r.fail(rd.key, f"unknown source {rd.source!r}: expected outside, plant or one of "
                                   f"{', '.join(cfg.computers)}")
                if rd.source == c.name:
                    r.fail(rd.key, "a computer does not read from itself (its own values of the previous "
                                   "frame are index n without being declared)")
            elif rd.same_frame:
                r.fail(rd.key, 'frame = "same" applies to reads from another computer')
            if rd.same_frame and rd.source in cfg.computers and not cfg.timing.synchronous and \
                    cfg.computers[rd.source].frame_time != c.frame_time:
                r.fail(rd.key, f'frame = "same" needs {rd.source} and {c.name} at one frame time '
                               f'({cfg.computers[rd.source].frame_time} and {c.frame_time} differ)')
        used.update(n for n in reads_in_programs if n in params)
    for c in cfg.computers.values():
        for var, rd in c.reads.items():
            if rd.source in cfg.computers and var not in cfg.computers[rd.source].writes:
                r.fail(rd.key, f"{rd.source} does not write {var} (its writes: "
                               f"{', '.join(cfg.computers[rd.source].writes) or 'none'})")
    for p in cfg.plant:
        if p.input not in writers:
            r.fail(f"{p.key}.input", f"no computer writes {p.input}")
        if not any(rd.source == "plant" and rd.variable == p.output for c in cfg.computers.values()
                   for rd in c.reads.values()):
            r.fail(f"{p.key}.output", f"no computer reads {p.output} from the plant")
        if p.output in writers:
            r.fail(f"{p.key}.output", f"{p.output} is also written by {writers[p.output].name}")
    _same_frame_loops(r, cfg)
    for name, p in params.items():
        if name not in used:
            r.fail(p.key, f"unknown parameter: no program, plant or frame time uses {name}")
    signals = {v for c in cfg.computers.values() for v in list(c.computed) + list(c.reads)} | set(plant_out)
    for var in cfg.names:
        if var not in signals:
            r.fail(f"names.{var}", f"no program or plant has a variable {var}")
    for i, note in enumerate(cfg.notes):
        if "variable" in note and not any(note["variable"] in c.computed for c in cfg.computers.values()
                                          if note.get("computer", c.name) == c.name):
            r.fail(f"note[{i}].variable", f"no computer computes {note['variable']}")
    for w in cfg.transfer.values():
        outside = set(cfg.outside_inputs)
        computed_any = {v for c in cfg.computers.values() for v in c.computed} | set(plant_out)
        if w.output not in computed_any:
            r.fail(f"{w.key}.output", f"{w.output} is computed by no computer and no plant path")
        if w.cut is not None:
            w = _cut_at_subroutine(r, cfg, w)
            if w.cut.reader == "plant":
                if w.cut.variable not in plant_in:
                    r.fail(f"{w.key}.cut", f"no [[plant]] path has input {w.cut.variable}")
            elif cfg.subroutine_owner(w.cut.reader) is None:
                subs = [q.name for c in cfg.computers.values() for q in c.calls]
                r.fail(f"{w.key}.cut.reader", f"subroutine {w.cut.reader} is called by no computer (expected one "
                                              f"of {', '.join(subs + list(cfg.computers))} or plant)")
            elif sum(any(q.name == w.cut.reader for q in c.calls) for c in cfg.computers.values()) > 1:
                r.fail(f"{w.key}.cut.reader", f"subroutine {w.cut.reader} is called by more than one computer")
        if w.input not in outside and not (w.cut and w.input == w.cut.variable):
            r.fail(f"{w.key}.input", f"{w.input} is not an outside input ({', '.join(sorted(outside)) or 'none'})"
                                     " nor the cut variable")


def _cut_at_subroutine(r: _Reader, cfg: Configuration, w: Wanted) -> Wanted:
    """A cut that names a computer means the one subroutine of it that reads the variable."""
    computer = next((c for name, c in cfg.computers.items() if name.upper() == w.cut.reader), None)
    if computer is None or any(q.name == w.cut.reader for q in computer.calls):
        return w
    readers = [q.name for q in computer.calls if any(w.cut.variable in a.reads for a in q.assignments)]
    if len(readers) != 1:
        r.fail(f"{w.key}.cut.reader", f"computer {computer.name} has {len(readers) or 'no'} subroutines that read "
                                      f"{w.cut.variable}{': ' + ', '.join(readers) if readers else ''}; name one")
    cfg.transfer[w.name] = w = replace(w, cut=replace(w.cut, reader=readers[0]))
    return w


def _timing(r: _Reader, computers: dict[str, Computer], params: dict[str, Parameter], used: set) -> Timing:
    """Each computer's frame schedule: its frame time a known, positive parameter (Fig. 11)."""
    schedules = []
    for c in computers.values():
        if c.frame_time not in params:
            r.fail(f"{c.key}.frame_time", f"unknown parameter {c.frame_time} (not in [parameters])")
        used.add(c.frame_time)
        p = params[c.frame_time]
        if not p.value > 0:
            r.fail(f"{c.key}.frame_time", "the frame time must be positive")
        schedules.append(Schedule(c.name, c.frame_time, p.symbol, p.value, c.key))
    return Timing.of(schedules)


def _same_frame_loops(r: _Reader, cfg: Configuration):
    """A cycle of same-frame reads between computers is an algebraic loop."""
    edges = {c.name: [(rd.source, rd) for rd in c.reads.values() if rd.same_frame] for c in cfg.computers.values()}

    def visit(node, path):
        for src, rd in edges.get(node, []):
            if src in path:
                cycle = path[path.index(src):] + [src]
                links = [f"{a} reads from {b}" for a, b in zip(cycle, cycle[1:])]
                r.fail(rd.key, "algebraic loop across computers: " + ", ".join(links) +
                       ', each with frame = "same" (no frame delay anywhere around the loop)')
            visit(src, path + [src])

    for name in cfg.computers:
        visit(name, [name])


def _transfer(r: _Reader, data: dict) -> dict[str, Wanted]:
    table = r.table(data.get("transfer", {}), "transfer")
    out = {}
    for name, spec in table.items():
        key = f"transfer.{name}"
        if not _IDENT.match(name):
            r.fail(key, "a transfer function's name is an identifier")
        r.table(spec, key)
        r.keys(spec, key, {"title", "latex", "output", "input", "cut"}, {"output", "input"})
        cut = None
        if "cut" in spec:
            c = r.table(spec["cut"], f"{key}.cut")
            r.keys(c, f"{key}.cut", {"reader", "variable"}, {"reader", "variable"})
            reader = r.string(c, f"{key}.cut", "reader")
            cut = Cut("plant" if reader.lower() == "plant" else reader.upper(),
                      r.string(c, f"{key}.cut", "variable").upper())
        latex = check_latex(spec.get("latex", name), f"{r.name}: {key}.latex") if isinstance(
            spec.get("latex", name), str) else r.fail(f"{key}.latex", "expected a string")
        out[name] = Wanted(name, r.string(spec, key, "title", default=name), latex, r.string(spec, key, "output").upper(),
                           r.string(spec, key, "input").upper(), cut, key)
    if not out:
        r.fail("transfer", "no transfer functions wanted: add a [transfer.NAME] table")
    return out


def _optional_string(r: _Reader, data: dict, key: str, lines: str = "one") -> str:
    value = data.get(key, "")
    if not isinstance(value, str):
        r.fail(key, "expected a string")
    text = check_text(value, f"{r.name}: {key}", lines=lines)
    if key == "description":
        r.formulas(text, key)
    return text


def _parse(data: dict, name: str, path: Path | None, base: Path, allow_outside: bool = False,
           multirate: bool = False, sources: Mapping[Path, str] | None = None) -> Configuration:
    if "jsbsim" in data:   # a JSBSim aircraft: its front end makes the computers (derivations.program.jsbsim)
        from .jsbsim import jsbsim_configuration

        return jsbsim_configuration(data, name, path, base, allow_outside)
    r = _Reader(name)
    r.keys(data, "", {"title", "cite", "description", "tables", "parameters", "names", "computer", "plant", "max_phases",
                      "transfer", "note"}, {"title", "computer", "transfer"})
    params = _parameters(r, data)
    used: set = set()
    names = {}
    for var, latex in r.table(data.get("names", {}), "names").items():
        if not isinstance(latex, str):
            r.fail(f"names.{var}", "expected a LaTeX string")
        names[var.upper()] = check_latex(latex, f"{name}: names.{var}")
    dup = {}
    for var, latex in names.items():
        if latex in dup:
            r.fail(f"names.{var}", f"{latex!r} is also the name of {dup[latex]}")
        dup[latex] = var
    tables = r.table(data.get("tables", {}), "tables")
    r.keys(tables, "tables", {"program", "difference", "z_domain"})
    for k in tables:
        r.string(tables, "tables", k)
    notes = data.get("note", [])
    if not isinstance(notes, list):
        r.fail("note", "expected [[note]] tables")
    for i, note in enumerate(notes):
        r.table(note, f"note[{i}]")
        r.keys(note, f"note[{i}]", {"where", "printed", "variable", "computer", "form", "text"}, {"where", "text"})
        for k in ("where", "printed", "text", "computer", "variable"):
            if k in note:
                r.string(note, f"note[{i}]", k, lines="paragraph" if k == "text" else "one")
        if "printed" in note:
            # set as a formula in both formats: held to the names' grammar, as a title's $...$ is
            check_latex(note["printed"], f"{r.name}: note[{i}].printed")
        if note.get("form", "z_domain") not in ("difference", "z_domain"):
            r.fail(f"note[{i}].form", 'expected "difference" or "z_domain"')
        if "variable" in note:
            note["variable"] = str(note["variable"]).upper()
    title, cite = r.string(data, "", "title"), _optional_string(r, data, "cite")
    description = _optional_string(r, data, "description", lines="paragraph")
    computers = _computers(r, data, base, allow_outside, sources)
    plant = _plant(r, data, params, used)
    transfer = _transfer(r, data)
    cfg = Configuration(
        name=name, path=path, title=title, cite=cite, description=description, tables=dict(tables),
        parameters=params, names=names, computers=computers, plant=plant, transfer=transfer,
        timing=_timing(r, computers, params, used), notes=[dict(q) for q in notes])
    max_phases = data.get("max_phases", MAX_PHASES)
    if not isinstance(max_phases, int) or isinstance(max_phases, bool) or max_phases < 1:
        r.fail("max_phases", "expected a positive integer (frames of one computer in the common period)")
    _validate(r, cfg, used, multirate, max_phases)
    return cfg


#: Frames of one computer in the common period beyond which a multirate configuration is refused
#: (the top-level key ``max_phases`` changes it): 40 ms against 39 ms (Sec. II.A.5) needs 40.
MAX_PHASES = 400


def configuration_from_data(data: dict, name: str, base: Path, sources: Mapping[Path, str] | None = None,
                            multirate: bool = False, allow_outside: bool = False) -> Configuration:
    """A configuration from its TOML tree, as :func:`load_configuration` reads a file's: program
    paths relative to ``base``, and ``sources`` (resolved path -> text) standing for the text of
    the program files it names (a study's variant rewrites a statement, :mod:`derivations.study`).
    ``data`` is not modified."""
    return _parse(copy.deepcopy(data), name, None, Path(base).resolve(), allow_outside, multirate,
                  {Path(k).resolve(): v for k, v in (sources or {}).items()})


def load_configuration(path, allow_outside: bool = False, multirate: bool = False) -> Configuration:
    """Read and validate a configuration file (TOML); program paths are relative to it.

    Program files must lie under the configuration's directory unless ``allow_outside``
    (``--allow-outside``): an error quotes a line of the file it names.  Computers at
    different frame times are refused (the translator is single-rate) unless ``multirate``:
    then commensurate frame times are accepted (the event-driven simulator and Case 4's
    lifted loop; ``timing.period`` is the common period T).

    Raises
    ------
    InputError
        ``file.toml: key: what is wrong`` for the configuration, ``file.f:line: ...``
        for a program it names.
    """
    path = Path(path)
    data, _ = read_toml(path, path.name, "configuration")
    return _parse(data, path.name, path, path.resolve().parent, allow_outside, multirate)

