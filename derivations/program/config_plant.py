"""A configuration's continuous plant: ``[[plant]]`` paths G(s), DAC (zero-order hold) in, ADC out.

Each path's G(s) is given by coefficients (highest power of s first) or a list of factors, in
exact numbers and parameters; it must be nonzero and strictly proper at the parameter values.
"""
from __future__ import annotations

import sympy as sp

from ..core.errors import InputError
from ..core.numeric import coefficients_at
from .config_reader import Reader, exact_value
from .fortran import FortranName
from .model import Parameter, PlantPath
from ..core import symbols as _symbols

__all__ = ["read_plant"]


def _coefficients(r: Reader, spec, key: str, params: dict[str, Parameter]) -> tuple[sp.Expr, set[str]]:
    """A polynomial in s from a coefficient list or a list of factor lists, and the parameters it names."""
    s = _symbols.s
    if not isinstance(spec, list) or not spec:
        r.fail(key, "expected a non-empty list of coefficients (highest power of s first) or of factors")
    factors = spec if all(isinstance(q, list) for q in spec) else [spec]
    poly, used = sp.Integer(1), set()
    for i, factor in enumerate(factors):
        fkey = f"{key}[{i}]" if factor is not spec else key
        if not factor or any(isinstance(q, list) for q in factor):
            r.fail(fkey, "expected a list of coefficients")
        terms = sp.Integer(0)
        for j, c in enumerate(factor):
            ckey = f"{r.name}: {fkey}[{j}]"
            value = exact_value(c, ckey)
            for q in sorted(value.free_symbols, key=lambda q: q.name):
                if q.name not in params:
                    raise InputError(ckey, f"unknown parameter {q.name} (not in [parameters])")
                used.add(q.name)
            value = value.xreplace({FortranName(k): p.symbol for k, p in params.items()})
            terms += value * s ** (len(factor) - 1 - j)
        poly *= terms
    return sp.expand(poly), used


def read_plant(r: Reader, data: dict, params) -> tuple[tuple[PlantPath, ...], set[str]]:
    """The ``[[plant]]`` paths, G(s) strictly proper, and the parameters their coefficients name."""
    raw = data.get("plant", [])
    if not isinstance(raw, list):
        r.fail("plant", "expected [[plant]] tables")
    out, used = [], set()
    s = _symbols.s
    values = {p.symbol: p.value for p in params.values()}
    for i, spec in enumerate(raw):
        key = f"plant[{i}]"
        r.table(spec, key)
        r.keys(spec, key, {"title", "input", "output", "numerator", "denominator"},
               {"input", "output", "numerator", "denominator"})
        num, in_num = _coefficients(r, spec["numerator"], f"{key}.numerator", params)
        den, in_den = _coefficients(r, spec["denominator"], f"{key}.denominator", params)
        used |= in_num | in_den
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
    return tuple(out), used
