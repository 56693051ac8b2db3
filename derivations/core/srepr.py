"""sympy's ``srepr`` text read back without ``eval``: a restricted reader for stored expressions.

``sympy.srepr(e)`` writes an expression as the call tree that builds it
(``Add(Symbol('x'), Integer(1))``).  ``eval`` of that text, or ``sympify`` (which evals),
would run whatever a stored text says; this reader parses it with :mod:`ast` and builds only
the sympy classes of :data:`CLASSES` (and the constants of :data:`CONSTANTS`), from literal
arguments of the kinds each accepts.  Strings are accepted only where sympy takes a name
(``Symbol('x')``, ``Function('G')``) or a decimal literal (``Float('0.05', precision=53)``):
nowhere would a constructor hand a string to ``sympify``.  Anything else (an attribute, a
subscript, a lambda, an unknown name, a string where an expression belongs) is refused with
:class:`UnreadableExpression`.

Each node is built unevaluated (``sympy.core.parameters.evaluate(False)``), so the result has
the arguments the text lists, in its order: written with ``srepr(e, order="none")`` (the
arguments as ``e.args`` holds them, not sorted for printing), it is ``e`` itself, evaluated or not.

>>> import sympy as sp
>>> x = sp.Symbol("x", positive=True)
>>> e = sp.Add(sp.exp(-x), sp.Rational(1, 3) * sp.Function("G")(x), evaluate=False)
>>> read_srepr(sp.srepr(e, order="none")) == e
True
>>> read_srepr("__import__('os').system('true')")
Traceback (most recent call last):
    ...
derivations.core.srepr.UnreadableExpression: not an allowed sympy call: __import__('os').system
"""
from __future__ import annotations

import ast
import re

import sympy as sp
from sympy.core.parameters import evaluate

__all__ = ["read_srepr", "UnreadableExpression", "CLASSES", "CONSTANTS"]


class UnreadableExpression(ValueError):
    """Text that is not the ``srepr`` of an expression built from :data:`CLASSES`."""


def _classes(*names: str) -> dict[str, type]:
    return {name: getattr(sp, name) for name in names}


#: The classes a stored expression may be built from: numbers, symbols, arithmetic, the
#: elementary functions, relations, containers, derivatives and dense matrices.
CLASSES = _classes(
    "Symbol", "Dummy", "Integer", "Rational", "Float", "Add", "Mul", "Pow", "exp", "log", "sin", "cos", "tan",
    "atan", "atan2", "sinh", "cosh", "tanh", "Abs", "re", "im", "arg", "sign", "conjugate", "Min", "Max",
    "floor", "ceiling", "Equality", "Unequality", "StrictLessThan", "LessThan", "StrictGreaterThan",
    "GreaterThan", "Tuple", "Derivative", "UnevaluatedExpr", "ImmutableDenseMatrix", "MutableDenseMatrix")
#: Names that stand alone in ``srepr`` text.
CONSTANTS = {"pi": sp.pi, "E": sp.E, "I": sp.I, "oo": sp.oo, "zoo": sp.zoo, "nan": sp.nan, "true": sp.true,
             "false": sp.false, "EulerGamma": sp.EulerGamma}
#: Where a string argument is allowed: the first positional argument of these, as a name or a number.
_NAMED = {"Symbol", "Dummy", "Function"}
_DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?|[+-]?inf|nan", re.IGNORECASE)
#: Keyword arguments: Float's precision, a Dummy's index and the assumptions (booleans).
_NUMERIC_KEYWORDS = {"precision", "dummy_index"}
_NAME = re.compile(r"[^\x00-\x1f]{1,200}")
#: A stored expression nests no deeper than this (the seed's deepest is about 30).
MAX_DEPTH = 400


def read_srepr(text: str):
    """The sympy object whose ``srepr`` is ``text``, built only from :data:`CLASSES`."""
    if not isinstance(text, str) or len(text) > 50_000_000:
        raise UnreadableExpression("not srepr text")
    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        raise UnreadableExpression(f"not an expression: {type(exc).__name__}") from None
    with evaluate(False):
        try:
            return _build(tree.body, 0)
        except RecursionError:
            raise UnreadableExpression("nested too deeply") from None
        except UnreadableExpression:
            raise
        except (TypeError, ValueError, AttributeError, ArithmeticError, sp.SympifyError) as exc:
            raise UnreadableExpression(f"a call sympy refused: {type(exc).__name__}: {exc}") from None


def _literal(node: ast.expr):
    """An int or a bool (``Integer(-3)`` is ``Integer`` of ``-3``: a unary minus on a constant)."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant) \
            and type(node.operand.value) is int:
        return -node.operand.value
    if isinstance(node, ast.Constant) and type(node.value) in (int, bool):
        return node.value
    raise UnreadableExpression(f"not an allowed literal: {ast.dump(node)[:80]}")


def _function(node: ast.Call):
    """``Function('G')``: an undefined function's class, named by a string."""
    if node.keywords or len(node.args) != 1 or not isinstance(node.args[0], ast.Constant) \
            or not isinstance(node.args[0].value, str) or not _NAME.fullmatch(node.args[0].value):
        raise UnreadableExpression("Function takes one name")
    return sp.Function(node.args[0].value)


def _build(node: ast.expr, depth: int):
    if depth > MAX_DEPTH:
        raise UnreadableExpression("nested too deeply")
    if isinstance(node, ast.Name):
        if node.id not in CONSTANTS:
            raise UnreadableExpression(f"not an allowed sympy name: {node.id}")
        return CONSTANTS[node.id]
    if isinstance(node, ast.List):
        return [_build(q, depth + 1) for q in node.elts]
    if not isinstance(node, ast.Call):
        if isinstance(node, (ast.Constant, ast.UnaryOp)):
            return _literal(node)
        raise UnreadableExpression(f"not an allowed expression: {type(node).__name__}")
    if isinstance(node.func, ast.Call):   # Function('G')(Symbol('s')): an undefined function applied
        if not (isinstance(node.func.func, ast.Name) and node.func.func.id == "Function") or node.keywords:
            raise UnreadableExpression("only Function('name') is called as a function")
        return _function(node.func)(*(_build(q, depth + 1) for q in node.args))
    name = node.func.id if isinstance(node.func, ast.Name) else None
    if name not in CLASSES:
        raise UnreadableExpression(f"not an allowed sympy call: {name or ast.unparse(node.func)[:60]}")
    args = []
    for k, q in enumerate(node.args):
        if isinstance(q, ast.Constant) and isinstance(q.value, str):
            allowed = (name in _NAMED and _NAME.fullmatch(q.value)) or (name == "Float" and _DECIMAL.fullmatch(q.value))
            if k != 0 or not allowed:
                raise UnreadableExpression(f"a string where {name} takes none")
            args.append(q.value)
        else:
            args.append(_build(q, depth + 1))
    keywords = {}
    for q in node.keywords:
        value = _literal(q.value)
        if q.arg is None or (q.arg in _NUMERIC_KEYWORDS) == (type(value) is bool) or not q.arg.isidentifier():
            raise UnreadableExpression(f"not an allowed keyword of {name}: {q.arg}")
        keywords[q.arg] = value
    if name in _NAMED and (not args or not isinstance(args[0], str)):
        raise UnreadableExpression(f"{name} takes a name first")
    cls = CLASSES[name]
    value = cls(*args, **keywords)
    if not isinstance(value, (sp.Basic, sp.MatrixBase)):
        raise UnreadableExpression(f"{name} built no sympy object")
    return value
