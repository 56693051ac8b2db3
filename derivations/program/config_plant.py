"""A configuration's continuous plant: ``[[plant]]`` paths G(s), DAC (zero-order hold) in, ADC out.

Each path's G(s) is given by coefficients (highest power of s first) or a list of factors, or
by a state space (A, B, C, D) with one input and one output, in exact numbers and parameters;
it must be nonzero and strictly proper at the parameter values.  A state space is read as its
transfer function G(s) = C (sI - A)^{-1} B + D, which is all that the loop algebra (Eq. 15's
(GM_0)^T) sees; a realization with a mode that the input does not reach or the output does not
see is refused, since that mode would vanish from every result.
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


def _value(c, where: str, params: dict[str, Parameter], used: set[str]) -> sp.Expr:
    """One coefficient or matrix entry: exact, its parameters replaced by their symbols (and noted)."""
    value = exact_value(c, where)
    for q in sorted(value.free_symbols, key=lambda q: q.name):
        if q.name not in params:
            raise InputError(where, f"unknown parameter {q.name} (not in [parameters])")
        used.add(q.name)
    return value.xreplace({FortranName(k): p.symbol for k, p in params.items()})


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
            terms += _value(c, f"{r.name}: {fkey}[{j}]", params, used) * s ** (len(factor) - 1 - j)
        poly *= terms
    return sp.expand(poly), used


def _matrix(r: Reader, spec, key: str, params: dict[str, Parameter], used: set[str]) -> sp.Matrix:
    """A matrix from a list of rows, each a list of numbers or FORTRAN expressions of parameters."""
    if (not isinstance(spec, list) or not spec
            or not all(isinstance(row, list) and row and not any(isinstance(q, list) for q in row) for row in spec)):
        r.fail(key, "expected a matrix: a non-empty list of rows, each a non-empty list of numbers or expressions")
    if len({len(row) for row in spec}) != 1:
        r.fail(key, f"its rows have different lengths ({', '.join(str(len(row)) for row in spec)})")
    return sp.Matrix([[_value(c, f"{r.name}: {key}[{i}][{j}]", params, used) for j, c in enumerate(row)]
                      for i, row in enumerate(spec)])


def _state_space(r: Reader, spec: dict, key: str, params: dict[str, Parameter],
                 values: dict) -> tuple[sp.Expr, sp.Expr, set[str]]:
    """(numerator, denominator, parameters named) of C (sI - A)^{-1} B from a ``[[plant]]``'s A, B, C, D:
    det(sI - A) and C adj(sI - A) B, refused when they share a factor (a hidden mode)."""
    s, used = _symbols.s, set()
    A = _matrix(r, spec["A"], f"{key}.A", params, used)
    n = A.rows
    if A.cols != n:
        r.fail(f"{key}.A", f"expected a square matrix, got {A.rows} x {A.cols}")
    B = _matrix(r, spec["B"], f"{key}.B", params, used)
    if B.shape != (n, 1):
        r.fail(f"{key}.B", f"expected {n} rows of one entry (one input, the DAC's), got {B.rows} x {B.cols}")
    C = _matrix(r, spec["C"], f"{key}.C", params, used)
    if C.shape != (1, n):
        r.fail(f"{key}.C", f"expected one row of {n} entries (one output, the ADC's), got {C.rows} x {C.cols}")
    if "D" in spec:
        D = _matrix(r, spec["D"], f"{key}.D", params, used)
        if D.shape != (1, 1):
            r.fail(f"{key}.D", f"expected [[d]], one row of one entry, got {D.rows} x {D.cols}")
        if D[0] != 0:
            r.fail(f"{key}.D", "G(s) must be strictly proper: D must be [[0]] (a direct feedthrough would be "
                               "sampled at the instant the DAC changes)")
    resolvent = s * sp.eye(n) - A
    den = sp.expand(resolvent.det(method="berkowitz"))
    num = sp.expand((C * resolvent.adjugate(method="berkowitz") * B)[0])
    for shared, at in ((sp.gcd(num, den), ""), (sp.gcd(num.subs(values), den.subs(values)), " at the parameter values")):
        if num != 0 and sp.degree(shared, s) > 0:
            r.fail(f"{key}.A", f"the state space has a mode{at} that the input does not reach or the output does "
                               f"not see (det(sI - A) and C adj(sI - A) B share the factor {sp.factor(shared)}): "
                               f"give a minimal realization")
    return num, den, used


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
        state_space = {"A", "B", "C", "D"} & set(spec)
        r.keys(spec, key, {"title", "input", "output", "numerator", "denominator", "A", "B", "C", "D"},
               {"input", "output"} if state_space else {"input", "output", "numerator", "denominator"})
        if state_space:
            if {"numerator", "denominator"} & set(spec):
                r.fail(key, "give G(s) either by numerator and denominator or by a state space A, B, C, D, not both")
            for q in ("A", "B", "C"):
                if q not in spec:
                    r.fail(f"{key}.{q}", "missing (a state space needs A, B and C; D is optional and must be [[0]])")
            num, den, named = _state_space(r, spec, key, params, values)
        else:
            num, in_num = _coefficients(r, spec["numerator"], f"{key}.numerator", params)
            den, in_den = _coefficients(r, spec["denominator"], f"{key}.denominator", params)
            named = in_num | in_den
        used |= named
        if den == 0:
            r.fail(f"{key}.denominator", "G(s) has a zero denominator")
        pn, pd = sp.Poly(num, s), sp.Poly(den, s)
        if pn.is_zero or pn.degree() >= pd.degree():
            r.fail(f"{key}.C" if state_space else f"{key}.numerator", "G(s) must be nonzero and strictly proper (a direct feedthrough "
                                       "would be sampled at the instant the DAC changes)")
        if sp.Poly(den.subs(values), s).degree() != pd.degree():
            r.fail(f"{key}.denominator", "the leading coefficient vanishes at the parameter values")
        numeric = tuple(tuple(float(c) for c in coefficients_at(q, s, values)) for q in (pn, pd))
        out.append(PlantPath(r.string(spec, key, "title", default=f"G(s) from {spec['input']} to {spec['output']}"),
                             r.string(spec, key, "input").upper(), r.string(spec, key, "output").upper(),
                             sp.cancel(num / den), numeric[0], numeric[1], key))
    return tuple(out), used
