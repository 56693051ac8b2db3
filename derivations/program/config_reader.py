"""Reading a configuration's TOML tree: typed access that names ``file: key`` in every error.

:class:`Reader` checks a table's keys and its strings (one line, or a paragraph, with paired
``$...$`` formulas); :func:`exact_value` turns a TOML number or a FORTRAN constant expression into
an exact sympy number, held to the magnitudes the numeric routes can take (:func:`check_magnitude`).
The layout the keys belong to is :mod:`derivations.program.config`'s.
"""
from __future__ import annotations

import re
from decimal import Decimal

import sympy as sp

from ..core.errors import InputError
from ..core.text import check_text
from .fortran import parse_expression
from .latex_names import check_latex

__all__ = ["Reader", "IDENT", "exact_value", "check_magnitude", "optional_string"]

#: A computer's, a transfer function's or a bound parameter's name.
IDENT = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


class Reader:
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


def exact_value(value, where: str) -> sp.Expr:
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


def check_magnitude(value: sp.Expr, where: str):
    magnitude = abs(value)
    if magnitude > _LARGEST:
        raise InputError(where, f"{sp.N(value, 6)} is too large for the numeric routes (at most 1e100)")
    if magnitude != 0 and magnitude < _SMALLEST:
        raise InputError(where, f"{sp.N(value, 6)} is too small: the numeric results would underflow "
                                "(at least 1e-100 in magnitude, or 0)")


def optional_string(r: Reader, data: dict, key: str, lines: str = "one") -> str:
    value = data.get(key, "")
    if not isinstance(value, str):
        r.fail(key, "expected a string")
    text = check_text(value, f"{r.name}: {key}", lines=lines)
    if key == "description":
        r.formulas(text, key)
    return text
