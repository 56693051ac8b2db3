"""A configuration's ``[parameters]``: FORTRAN names, their report symbols and exact values.

A parameter's ``symbol`` is one of the report's names (:data:`REPORT_NAMES`, given the report's
assumptions) or a new name (created real; ``positive = true`` makes it positive); its value a
number or a FORTRAN constant expression, which may name other parameters (``2*PI*F``; a circle
is refused).
"""
from __future__ import annotations

import re

import sympy as sp

from .config_reader import Reader, check_magnitude, exact_value
from .model import Parameter
from ..core import symbols as _symbols

__all__ = ["REPORT_NAMES", "REPORT_SYMBOLS", "read_parameters"]


def _report(name: str, positive: bool) -> sp.Symbol:
    return sp.Symbol(name, positive=True) if positive else sp.Symbol(name, real=True)


#: The central example's names a parameter may take, each with whether the report has it positive
#: (List of Symbols): the symbols made from them equal :mod:`derivations.seed.symbols`' by name and
#: assumptions.  With the method's T and Delta (:mod:`derivations.core.symbols`) they are
#: :data:`REPORT_SYMBOLS`; other names are created real.
REPORT_NAMES = {"K": True, "T_L": True, "a": True, "Z_w": False, "Z_deltaT": False}
REPORT_SYMBOLS = {"T": _symbols.T, "Delta": _symbols.Delta,
                  **{name: _report(name, positive) for name, positive in REPORT_NAMES.items()}}
REPORT_SYMBOLS["Z_dT"] = REPORT_SYMBOLS["Z_deltaT"]
_RESERVED = {"s", "z", "n", "p"}
_SYMBOL_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9]*(_[A-Za-z0-9]+)?$")
_FORTRAN_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def _resolve(r: Reader, raw: dict[str, sp.Expr]) -> dict[str, sp.Expr]:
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


def read_parameters(r: Reader, data: dict) -> dict[str, Parameter]:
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
        raw[upper] = exact_value(spec["value"], f"{r.name}: {key}.value")
    values = _resolve(r, raw)
    out, by_symbol = {}, {}
    for upper, (key, spec) in specs.items():
        sym_name = r.string(spec, key, "symbol")
        if not _SYMBOL_NAME.match(sym_name) or sym_name in _RESERVED:
            r.fail(f"{key}.symbol", "expected a symbol name like K, T_L or omega_n (not s, z, n, p)")
        value = values[upper]
        if not value.is_real:
            r.fail(f"{key}.value", "not a real number")
        check_magnitude(value, f"{r.name}: {key}.value")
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
