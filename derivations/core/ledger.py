"""Derivation ledgers: every algebra step recorded with its citation and verified.

A :class:`Ledger` is a sequence of :class:`Step` s.  Each step says what was done,
cites the report's equation, table or rule, and holds the resulting sympy object.
A step is verified the moment it is recorded:

``exact``
    ``result - expected`` reduces to zero (``expand``, ``cancel``, then ``simplify``).
``numeric``
    exactness out of reach: the difference is evaluated at seeded random points with
    50-digit arithmetic and must vanish to 1e-30 relative.  The exact reductions are not
    attempted at all on a difference larger than :data:`EXACT_LIMIT` (nodes of its expression
    tree, a deterministic bound): the evidence says so, and the points are evaluated by one
    compiled function.
``cross-check``
    a numeric route (e.g. scipy) agrees with the symbolic result: the whole result compared
    normwise, to a tolerance from the one table (:mod:`derivations.core.agreement`).
``printed digits``
    a value rounds to a printed literal (half a unit of its last digit).
``given``
    a premise taken from the report (a program line, an equation of motion): recorded,
    not derived, and marked as such.

A step that does not verify raises :class:`~derivations.core.errors.DerivationError` naming
the ledger and the step, which stops the build.
"""
from __future__ import annotations

import random
import zlib
from dataclasses import dataclass, field
from typing import Any

import mpmath
import numpy as np
import sympy as sp
from sympy.printing.pycode import MpmathPrinter

from .agreement import TOLERANCES, Tolerance, normwise
from .algebra import EXACT_LIMIT, tree_size, vanishes
from .errors import DerivationError
from .printing import Math, Prose, to_latex

__all__ = ["Ledger", "Step", "identical", "EXACT_LIMIT"]

_POINTS = 6
_DIGITS = 50
_RTOL = sp.Float("1e-30", _DIGITS)


@dataclass(frozen=True)
class Step:
    """One recorded step of a derivation."""

    index: int
    action: str
    cite: str
    result: Any
    check: str
    evidence: str
    #: the verification's measured difference (relative; 0.0 for an exact step) and the
    #: tolerance it was held to; ``None`` for a premise (``given``)
    measured: float | None = None
    tolerance: float | None = None

    def math(self) -> list[Math]:
        """The step's formulas as shown; ``X = X`` (a ratio that is the plant's own symbol,
        ``(GM_0)^T = (GM_0)^T``) says nothing and is left out."""
        items = self.result if isinstance(self.result, (list, tuple)) else [self.result]
        shown = [Math.of(_shown(item)) for item in items if not _says_nothing(item)]
        return shown


def _says_nothing(item) -> bool:
    return isinstance(item, sp.Equality) and to_latex(item.lhs) == to_latex(item.rhs)


_VARIABLES = {sp.Symbol("z"), sp.Symbol("s")}


def _shown(obj):
    """What a step displays: numeric results with 6 significant digits, the rest as derived.

    Exact numeric results carry twenty-digit rationals and exact exponentials; the
    verification uses them, a reader needs the numbers (a rational function of z is shown
    with a monic denominator).
    """
    if isinstance(obj, sp.Equality):
        return sp.Eq(_shown(obj.lhs), _shown(obj.rhs), evaluate=False)
    if not isinstance(obj, sp.Expr) or isinstance(obj, (sp.Symbol, sp.core.function.AppliedUndef)) \
            or not obj.free_symbols <= _VARIABLES \
            or not obj.atoms(sp.exp, sp.Rational) - {sp.Integer(k) for k in range(-9, 10)} - {sp.S.Half}:
        return obj
    num, den = sp.fraction(sp.cancel(sp.together(obj)))
    variables = sorted(den.free_symbols, key=str)
    lead = sp.Poly(den, *variables).LC() if variables else den
    return sp.N(sp.expand(num / lead), 6) / sp.N(sp.expand(den / lead), 6)


def _parts(obj) -> list:
    """Flatten equations, matrices and sequences into comparable scalar expressions."""
    if isinstance(obj, (list, tuple)):
        return [q for item in obj for q in _parts(item)]
    if isinstance(obj, sp.Equality):
        return [obj.lhs, obj.rhs]
    if isinstance(obj, sp.MatrixBase):
        return list(obj)
    return [sp.sympify(obj)]


def _exactly_zero(diff: sp.Expr) -> bool:
    if diff == 0:
        return True
    # a rational function first, as one fraction over the polynomial ring (cheap, exact); then
    # the reductions that know relations among transcendental atoms
    verdict = vanishes(diff)
    if verdict is not None:
        return verdict
    for reduce in (sp.expand, lambda e: sp.cancel(sp.together(e)), sp.simplify):
        if reduce(diff) == 0:
            return True
    return False


def _sample(sym: sp.Symbol, rng: random.Random):
    if sym.is_integer:
        return rng.randint(1, 7)
    if sym.is_positive:
        return sp.Rational(rng.randint(100, 2000), 1000)
    if sym.is_real:
        return sp.Rational(rng.randint(-2000, 2000), 1000)
    return sp.Rational(rng.randint(-1500, 1500), 1000) + sp.I * sp.Rational(rng.randint(-1500, 1500), 1000)


def _numerically_zero(diff: sp.Expr, scale: sp.Expr, seed: str, compiled: bool = False) -> tuple[bool, str, float]:
    """Whether ``diff`` vanishes, relative to ``scale``, at seeded random points (50 digits).

    ``compiled``: each side evaluated by a function that :func:`sympy.lambdify` writes once for
    mpmath at 50 digits, rather than by ``subs`` and ``N`` per point, whose walk of the tree at each
    point is what costs on a difference beyond :data:`EXACT_LIMIT` (the fourth-order plant's step
    was still evaluating after a minute; compiled, the whole step takes 1.8 s).
    """
    rng = random.Random(zlib.crc32(seed.encode()))
    symbols = sorted(diff.free_symbols | scale.free_symbols, key=lambda q: q.name)
    if compiled:
        at = [_at_points(e, symbols) for e in (diff, scale)]
    else:
        at = [lambda point, e=e: sp.N(e.subs(point), _DIGITS) for e in (diff, scale)]
    worst = sp.Float(0)
    for _ in range(_POINTS):
        point = {q: _sample(q, rng) for q in symbols}
        d = abs(at[0](point))
        # an equation's label side (G(s)) has no value; it scales nothing
        scaled = abs(at[1](point))
        m = max(scaled, sp.Float(1)) if scaled.is_number else sp.Float(1)
        if not d.is_number:
            return False, "not a number at a sample point", float("nan")
        if not d.is_finite:
            return False, "not finite at a sample point", float("inf")
        worst = max(worst, d / m)
    return (bool(worst <= _RTOL), f"max rel. difference {float(worst):.1e} at {_POINTS} seeded random points",
            float(worst))


class _FlatPrinter(MpmathPrinter):
    """mpmath code with each sum and product one call on a list (``fsum``, ``fprod``): a sum of
    thousands of terms printed as ``a + b + ...`` is a nesting too deep for Python's compiler."""

    def _print_Add(self, expr, order=None):
        return f"{self._module_format('mpmath.fsum')}([{', '.join(self._print(q) for q in expr.args)}])"

    def _print_Mul(self, expr):
        return f"{self._module_format('mpmath.fprod')}([{', '.join(self._print(q) for q in expr.args)}])"


def _at_points(expr: sp.Expr, symbols: list):
    """``point -> expr`` at the point (50-digit mpmath, as a sympy number), compiled once; an
    expression with an undefined function (a label side, G(s)) by ``subs``."""
    if expr.atoms(sp.core.function.AppliedUndef):
        return lambda point: sp.N(expr.subs(point), _DIGITS)
    fn = sp.lambdify(symbols, expr, [{"mpmath": mpmath}, "mpmath"], printer=_FlatPrinter, dummify=True)

    def at(point):
        with mpmath.workdps(_DIGITS):
            args = [mpmath.mpmathify(sp.N(point[q], _DIGITS)) for q in symbols]
            return sp.sympify(fn(*args))
    return at


def identical(result, expected, seed: str = "identical") -> tuple[str, str] | None:
    """Compare two sympy objects; return ``(check, evidence)`` or ``None`` if they differ."""
    verdict = _verdict(result, expected, seed)
    return None if verdict is None else verdict[:2]


def _verdict(result, expected, seed: str) -> tuple[str, str, float, float] | None:
    """:func:`identical` with the measured difference and its tolerance (0 and 0 when exact)."""
    got, want = _parts(result), _parts(expected)
    if len(got) != len(want):
        return None
    diffs = [sp.sympify(g) - sp.sympify(w) for g, w in zip(got, want)]
    bounded = all(tree_size(d, EXACT_LIMIT) <= EXACT_LIMIT for d in diffs)
    if bounded and all(_exactly_zero(d) for d in diffs):
        return "exact", "result - expected reduces to 0", 0.0, 0.0
    evidence, worst = [], 0.0
    for k, (d, w) in enumerate(zip(diffs, want)):
        ok, text, measured = _numerically_zero(d, sp.sympify(w), f"{seed}/{k}", compiled=not bounded)
        if not ok:
            return None
        evidence.append(text)
        worst = max(worst, measured)
    text = evidence[0] if len(evidence) == 1 else "; ".join(sorted(set(evidence)))
    if not bounded:
        text = (f"exact reduction not attempted, the difference having more than {EXACT_LIMIT:,} nodes "
                f"(the ledger's bound); {text}")
    return "numeric", text, worst, float(_RTOL)


@dataclass
class Ledger:
    """A derivation as data: a title, the report's place it regenerates, and its steps.

    Examples
    --------
    >>> from derivations.core.symbols import z
    >>> ledger = Ledger("demo", "Eq. 1")
    >>> premise = ledger.given("premise", "Eq. 1", (z - 1) * (z + 1))
    >>> ledger.step("expand", "algebra", z**2 - 1, premise)
    z**2 - 1
    >>> ledger.steps[-1].check
    'exact'
    >>> ledger.step("expand", "algebra", z**2 + 1, premise)
    Traceback (most recent call last):
    ...
    derivations.core.errors.DerivationError: demo: step 3 (expand, algebra) does not verify: z**2 + 1 != (z - 1)*(z + 1)
    """

    title: str
    cite: str = ""
    steps: list[Step] = field(default_factory=list)
    #: check-id prefixes (``case1.gm0``) -> the index of the step that produces the checked
    #: value: the report links each check row to its step (:meth:`mark`)
    marks: dict[str, int] = field(default_factory=dict)

    def _add(self, action, cite, result, check, evidence, measured=None, tolerance=None):
        self.steps.append(Step(len(self.steps) + 1, action, cite, result, check, evidence, measured, tolerance))
        return result

    def given(self, action: str, cite: str, result):
        """Record a premise (a report equation, a program line); it is marked ``given``, not derived."""
        return self._add(action, cite, result, "given", "premise: stated, not derived")

    def step(self, action: str, cite: str, result, expected):
        """Record ``result`` and verify that it equals ``expected`` (an independent form).

        ``expected`` is what the previous steps imply (e.g. the earlier expression with the
        substitution applied); ``result`` is the new form (factored, collected, solved...).
        """
        verdict = _verdict(result, expected, seed=f"{self.title}/{len(self.steps) + 1}/{action}")
        if verdict is None:
            raise DerivationError(
                f"{self.title}: step {len(self.steps) + 1} ({action}, {cite}) does not verify: "
                f"{sp.sstr(result)[:200]} != {sp.sstr(expected)[:200]}")
        return self._add(action, cite, result, *verdict)

    def cross_check(self, action: str, cite: str, result, value, reference, tolerance: Tolerance | str,
                    route: str, floor: float = 0.0):
        """Record a numeric route's agreement: ``value`` against ``reference``, the whole result
        compared by :func:`~derivations.core.agreement.normwise` and held to ``tolerance`` (a
        :class:`~derivations.core.agreement.Tolerance` or its name in
        :data:`~derivations.core.agreement.TOLERANCES`: the one table); ``floor`` is the scale below
        which differences count as absolute."""
        tolerance = TOLERANCES[tolerance] if isinstance(tolerance, str) else tolerance
        if not isinstance(tolerance, Tolerance):
            raise TypeError(f"{self.title}: a cross-check's tolerance comes from core.agreement.TOLERANCES, "
                            f"got {tolerance!r}")
        rel = normwise(value, reference, floor)
        if not rel <= tolerance.value:
            raise DerivationError(
                f"{self.title}: step {len(self.steps) + 1} ({action}, {cite}): {route} disagrees, "
                f"normwise rel. difference {rel:.2e} > {tolerance.value:.0e} ({tolerance.name})")
        return self._add(action, cite, result, "cross-check",
                         f"{route}: normwise rel. difference {rel:.1e} (<= {tolerance.value:.0e}, {tolerance.name})",
                         rel, tolerance.value)

    def digits_check(self, action: str, cite: str, result, value: float, printed: str):
        """Record a value's agreement with a printed literal to half a unit of its last digit.

        Not a route's agreement: the bound is the literal's precision, and the margin is whatever
        the printed digits leave (:data:`~derivations.core.agreement.MARGIN` does not apply).
        """
        decimals = len(printed.split(".")[1]) if "." in printed else 0
        bound = 0.5 * 10.0 ** -decimals
        difference = abs(float(value) - float(printed))
        if not difference <= bound:
            raise DerivationError(
                f"{self.title}: step {len(self.steps) + 1} ({action}, {cite}): {float(value):.10g} does not "
                f"round to the printed {printed} (difference {difference:.2e} > {bound:.0e})")
        return self._add(action, cite, result, "printed digits",
                         f"{float(value):.10g} against the printed {printed}: difference {difference:.1e} "
                         f"(<= {bound:.0e}, half a unit of its last digit)", difference, bound)

    @property
    def result(self):
        return self.steps[-1].result

    def mark(self, *prefixes: str) -> None:
        """Name the latest step as the one whose result the checks ``prefix`` and ``prefix.*``
        compare with a printed value (the report links their rows to it)."""
        if not self.steps:
            raise ValueError(f"{self.title}: no step to mark")
        for prefix in prefixes:
            self.marks[prefix] = self.steps[-1].index

    def to_data(self) -> dict:
        """The ledger as plain data for the templates (formulas as :class:`Math`; the title and
        each action as :class:`Prose`, their ``$...$`` spans typeset; ``marks`` as :meth:`mark`)."""
        return {
            "title": Prose(self.title), "cite": self.cite, "marks": dict(self.marks),
            "steps": [{"index": q.index, "action": Prose(q.action), "cite": q.cite, "check": q.check,
                       "evidence": q.evidence, "measured": q.measured, "tolerance": q.tolerance,
                       "math": q.math()} for q in self.steps],
        }
