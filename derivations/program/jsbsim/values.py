"""JSBSim's values at an operating point and their local slopes: numbers, properties,
lookup tables, conditions and ``<function>`` trees.

Every quantity a component computes from properties is evaluated here as an
:class:`Affine`: its value at the operating point and its slope with respect to each
property that carries a signal, the first-order part of its Taylor series.  Piecewise
pieces (a table's segments, ``abs``, ``min``) take the slope of the segment the operating
point is on; exactly on a kink, where the segments' slopes differ, the mean of the two,
which is the exact fundamental of a small sinusoid centred on the kink (each half-period
sees one slope), and the kink is reported.

The semantics are JSBSim's: ``FGPropertyValue`` (a leading ``-`` negates,
src/math/FGPropertyValue.cpp), ``FGParameterValue`` (a number if the text reads as one,
else a property, src/math/FGParameterValue.h), ``FGTable::GetValue`` (linear
interpolation, the end values beyond the ends, src/math/FGTable.cpp), ``FGCondition``
(``property OP value`` lines joined by ``logic="AND"`` (the default) or ``"OR"``, nested
groups, src/math/FGCondition.cpp) and ``FGFunction`` (src/math/FGFunction.cpp).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from decimal import Decimal, InvalidOperation
from typing import Callable

import sympy as sp

from ...core.errors import InputError
from .xmlfile import Node

__all__ = ["Affine", "Environment", "exact", "is_number", "split_sign", "normalize", "table_value", "condition",
           "function_value", "KINK"]

#: The phrase that marks a slope taken at a kink.
KINK = "on a kink: the mean of the two slopes"


def is_number(text: str) -> bool:
    """Whether FGParameterValue reads ``text`` as a number (``atof_locale_c`` succeeds)."""
    try:
        float(text)
    except ValueError:
        return False
    return text.strip().lower().lstrip("+-") not in ("inf", "infinity", "nan")


def exact(text: str, where: str) -> sp.Rational:
    """A number written in the XML, exactly as its decimal text says (0.05 is 1/20)."""
    try:
        return sp.Rational(str(Decimal(text.strip())))
    except (InvalidOperation, ValueError):
        raise InputError(where, f"{text!r} is not a number") from None


def normalize(name: str) -> str:
    """A property path as JSBSim's property tree resolves it: no leading ``/``, ``[0]`` implicit."""
    return name.strip().lstrip("/").replace("[0]", "")


def split_sign(text: str) -> tuple[int, str]:
    """FGPropertyValue's sign: ``-name`` is -1 times ``name``."""
    text = text.strip()
    return (-1, normalize(text[1:])) if text.startswith("-") else (1, normalize(text))


def _q(value: float) -> sp.Rational:
    """An operating-point value (a double from JSBSim) as the exact rational it is."""
    if not math.isfinite(value):
        raise ValueError(f"not finite: {value}")
    return sp.Rational(repr(float(value)))


@dataclass(frozen=True)
class Affine:
    """A value at the operating point and its slopes with respect to signal properties."""

    value: sp.Rational
    slopes: dict = field(default_factory=dict)
    kinks: tuple[str, ...] = ()

    def __add__(self, other: "Affine") -> "Affine":
        slopes = dict(self.slopes)
        for k, v in other.slopes.items():
            slopes[k] = slopes.get(k, 0) + v
        return Affine(self.value + other.value, slopes, self.kinks + other.kinks)

    def scaled(self, factor) -> "Affine":
        return Affine(self.value * factor, {k: v * factor for k, v in self.slopes.items()}, self.kinks)

    def __neg__(self) -> "Affine":
        return self.scaled(-1)

    def __sub__(self, other: "Affine") -> "Affine":
        return self + (-other)

    def __mul__(self, other: "Affine") -> "Affine":
        # the product rule: d(ab) = a0 db + b0 da
        return Affine(self.value * other.value, (self.scaled(other.value) + other.scaled(self.value)).slopes,
                      self.kinks + other.kinks)

    def apply(self, f: Callable[[float], float], df: Callable[[float], float]) -> "Affine":
        """f of this value, its slope f'(value) times this one's (the chain rule), in doubles."""
        x = float(self.value)
        return Affine(_q(f(x)), {k: v * _q(df(x)) for k, v in self.slopes.items()}, self.kinks)

    def expression(self, symbol: Callable[[str], sp.Expr]) -> sp.Expr:
        """The first-order part sum(slope * d property) in the program's names."""
        return sp.Add(*[v * symbol(k) for k, v in sorted(self.slopes.items()) if v != 0])


class Environment:
    """The operating point (property -> value) and which properties carry a signal."""

    def __init__(self, values: dict[str, float], signals: set[str]):
        self.values = values
        self.signals = signals

    def property(self, text: str, where: str) -> Affine:
        sign, name = split_sign(text)
        if name not in self.values:
            raise InputError(where, f"property {name} has no value at the operating point (JSBSim has no such "
                                    "property)")
        slopes = {name: sp.Integer(sign)} if name in self.signals else {}
        return Affine(sign * _q(self.values[name]), slopes)

    def parameter(self, text: str, where: str) -> Affine:
        """FGParameterValue: a number, or a (signed) property."""
        return Affine(exact(text, where)) if is_number(text) else self.property(text, where)


def _slope_at(xs, ys, key) -> tuple[sp.Expr, sp.Expr, bool]:
    """FGTable's 1-D interpolation: (value, slope, on a kink) at ``key``, ends held."""
    n = len(xs)
    slopes = [sp.Integer(0)] + [(ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]) for i in range(n - 1)] + [sp.Integer(0)]
    if key <= xs[0]:
        value, segment = ys[0], 0
    elif key >= xs[-1]:
        value, segment = ys[-1], n
    else:
        r = next(i for i in range(1, n) if xs[i] >= key)
        factor = (key - xs[r - 1]) / (xs[r] - xs[r - 1])
        value, segment = factor * (ys[r] - ys[r - 1]) + ys[r - 1], r
    if key in xs:   # a breakpoint: the segments left (index j) and right (j + 1) of it
        j = xs.index(key)
        left, right = slopes[j], slopes[j + 1]
        return value, (left + right) / 2, left != right
    return value, slopes[segment], False


def table_value(node: Node, env: Environment) -> Affine:
    """An FGTable (1-D, or 2-D with ``lookup="column"``) at the operating point, with slopes."""
    axes = {}
    for var in node.findall("independentVar"):
        lookup = var.get("lookup") or "row"
        axes[{"row": 0, "axis1": 0, "column": 1, "axis2": 1}.get(lookup, lookup)] = env.property(var.value(), var.where)
    datas = node.findall("tableData")
    if len(datas) != 1 or not set(axes) <= {0, 1} or 0 not in axes:
        raise InputError(node.where, "only 1-D and 2-D tables (one <tableData>, row and column lookups) are "
                                     "read here")
    rows = [[exact(q, datas[0].where) for q in line.split()] for line in datas[0].data]
    kinks = ()
    if 1 not in axes:
        if any(len(r) != 2 for r in rows):
            raise InputError(datas[0].where, "a 1-D table has two numbers a line")
        xs, ys = [r[0] for r in rows], [r[1] for r in rows]
        key = axes[0]
        value, slope, kink = _slope_at(xs, ys, key.value)
        kinks = (f"table at {node.where}: {KINK}",) if kink and key.slopes else ()
        return Affine(value, key.scaled(slope).slopes, key.kinks + kinks)
    columns, body = rows[0], rows[1:]
    if any(len(r) != len(columns) + 1 for r in body):
        raise InputError(datas[0].where, "a 2-D table has its column keys on the first line, then a row key and "
                                         "one value per column on each line")
    row_keys = [r[0] for r in body]
    row, col = axes[0], axes[1]
    # interpolate along the rows in each column, then along the column keys (bilinear, ends held)
    at_columns = [_slope_at(row_keys, [r[1 + j] for r in body], row.value) for j in range(len(columns))]
    value, d_col, kink_c = _slope_at(columns, [q[0] for q in at_columns], col.value)
    _, d_row, _ = _slope_at(columns, [q[1] for q in at_columns], col.value)
    kink_r = any(q[2] for q in at_columns)
    out = row.scaled(d_row) + col.scaled(d_col)
    kinks = tuple(f"table at {node.where}: {KINK}" for flag, axis in ((kink_r, row), (kink_c, col))
                  if flag and axis.slopes)
    return Affine(value, out.slopes, row.kinks + col.kinks + kinks)


_COMPARE = {"==": lambda a, b: a == b, "!=": lambda a, b: a != b, "<": lambda a, b: a < b,
            "<=": lambda a, b: a <= b, ">": lambda a, b: a > b, ">=": lambda a, b: a >= b}
for _word, _op in (("EQ", "=="), ("NE", "!="), ("LT", "<"), ("LE", "<="), ("GT", ">"), ("GE", ">=")):
    _COMPARE[_word] = _COMPARE[_word.lower()] = _COMPARE[_op]


def condition(node: Node, env: Environment, lines: list[str]) -> bool:
    """FGCondition::Evaluate at the operating point; ``lines`` collects each comparison as
    ``prop OP value (prop = x)`` for the report (how far the branch is from switching)."""
    logic = node.get("logic") or "AND"
    if logic not in ("AND", "OR"):
        raise InputError(node.where, f"unrecognized logic {logic!r} (AND or OR)")
    results = []
    for text in node.data:
        parts = text.split()
        if len(parts) != 3 or parts[1] not in _COMPARE:
            raise InputError(node.where, f"a condition is 'property OP value', not {text!r}")
        a = env.property(parts[0], node.where)
        b = env.parameter(parts[2], node.where)
        outcome = _COMPARE[parts[1]](a.value, b.value)
        lines.append(f"{text} ({parts[0]} = {float(a.value):.6g} at the operating point: "
                     f"{'true' if outcome else 'false'})")
        results.append(outcome)
    for child in node:
        if child.tag != node.tag:
            raise InputError(child.where, f"<{child.tag}> in a condition (only nested <{node.tag}>)")
        results.append(condition(child, env, lines))
    if not results:
        raise InputError(node.where, "an empty condition")
    return all(results) if logic == "AND" else any(results)


_UNARY = {
    "sin": (math.sin, math.cos), "cos": (math.cos, lambda x: -math.sin(x)),
    "tan": (math.tan, lambda x: 1 / math.cos(x) ** 2), "asin": (math.asin, lambda x: 1 / math.sqrt(1 - x * x)),
    "acos": (math.acos, lambda x: -1 / math.sqrt(1 - x * x)), "atan": (math.atan, lambda x: 1 / (1 + x * x)),
    "exp": (math.exp, math.exp), "ln": (math.log, lambda x: 1 / x), "log10": (math.log10, lambda x: 1 / (x * math.log(10))),
    "log2": (math.log2, lambda x: 1 / (x * math.log(2))), "sqrt": (math.sqrt, lambda x: 0.5 / math.sqrt(x)),
}
_ANGLE = {"toradians": sp.pi / 180, "todegrees": 180 / sp.pi}


def function_value(node: Node, env: Environment) -> Affine:
    """An FGFunction element (``<function>``'s child or any operation) at the operating point."""
    op, args = node.tag, [q for q in node if q.tag not in ("description",)]
    if op in ("property", "p"):
        return env.property(node.value(), node.where)
    if op in ("value", "v"):
        return Affine(exact(node.value(), node.where))
    if op == "pi":
        return Affine(_q(math.pi))
    if op in ("table", "t"):
        return table_value(node, env)
    values = [function_value(q, env) for q in args]
    if op in ("sum", "product", "difference", "avg", "min", "max") and not values:
        raise InputError(node.where, f"<{op}> without arguments")
    if op == "sum":
        return sum(values[1:], values[0])
    if op == "avg":
        return sum(values[1:], values[0]).scaled(sp.Rational(1, len(values)))
    if op == "difference":
        return values[0] - sum(values[2:], values[1]) if len(values) > 1 else values[0]
    if op == "product":
        out = values[0]
        for q in values[1:]:
            out = out * q
        return out
    if op in ("quotient", "pow") and len(values) != 2:
        raise InputError(node.where, f"<{op}> takes two arguments")
    if op == "quotient":
        a, b = values
        if b.value == 0:
            raise InputError(node.where, "a quotient by zero at the operating point (JSBSim returns HUGE_VAL)")
        inverse = b.apply(lambda x: 1 / x, lambda x: -1 / x**2)
        return a * inverse
    if op == "pow":
        a, b = values
        base = a.apply(lambda x: x ** float(b.value), lambda x: float(b.value) * x ** (float(b.value) - 1))
        if b.slopes:
            base = base + b.apply(lambda y: 0.0, lambda y: float(a.value) ** y * math.log(float(a.value)))
        return base
    if op in _ANGLE and len(values) == 1:
        factor = _q(float(_ANGLE[op]))
        return values[0].scaled(factor)
    if op in _UNARY and len(values) == 1:
        f, df = _UNARY[op]
        return values[0].apply(f, df)
    if op == "abs" and len(values) == 1:
        x = values[0]
        if x.value == 0 and x.slopes:
            return Affine(sp.Integer(0), {}, x.kinks + (f"abs at {node.where}: {KINK} (0)",))
        return x.scaled(1 if x.value > 0 else -1) if x.value != 0 else x
    if op in ("min", "max"):
        pick = min if op == "min" else max
        best = pick(q.value for q in values)
        chosen = [q for q in values if q.value == best]
        out = chosen[0]
        if len(chosen) > 1 and any(q.slopes != out.slopes for q in chosen):
            out = sum(chosen[1:], chosen[0]).scaled(sp.Rational(1, len(chosen)))
            out = Affine(best, out.slopes, out.kinks + (f"{op} at {node.where}: {KINK}s",))
        return out
    if op in ("sign", "floor", "ceil", "integer", "lt", "le", "gt", "ge", "eq", "nq", "and", "or", "not") and values:
        # piecewise constant: slope 0 wherever it is defined
        return Affine(_q(_STEP[op](*[float(q.value) for q in values])), {}, sum((q.kinks for q in values), ()))
    raise InputError(node.where, f"<{op}> in a function is not linearized here (supported: property, value, pi, "
                                 "table, sum, difference, product, quotient, pow, avg, min, max, abs, sin, cos, tan, "
                                 "asin, acos, atan, exp, ln, log2, log10, sqrt, toradians, todegrees, and the "
                                 "piecewise-constant sign, floor, ceil, integer, comparisons and logic)")


_STEP = {"sign": lambda x: math.copysign(1.0, x) if x != 0 else 1.0, "floor": math.floor, "ceil": math.ceil,
         "integer": lambda x: float(int(x)), "lt": lambda a, b: float(a < b), "le": lambda a, b: float(a <= b),
         "gt": lambda a, b: float(a > b), "ge": lambda a, b: float(a >= b), "eq": lambda a, b: float(a == b),
         "nq": lambda a, b: float(a != b), "and": lambda *a: float(all(a)), "or": lambda *a: float(any(a)),
         "not": lambda a: float(not a)}
