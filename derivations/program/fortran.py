"""Program text: fixed-form FORTRAN subroutines parsed by fparser into sympy assignments.

Section II.D, step 1 takes the program instructions as given (Fig. 10, Tables 9 and
12).  This module reads them with fparser's Fortran 2003 parser and walks the parse
tree into sympy; the source text itself is never evaluated.  The supported language is
what the seed's listings use and what has a transfer function:

* ``SUBROUTINE name`` (no dummy arguments: variables are shared by name, as in the
  listings), assignments, ``RETURN`` as the last statement, ``END``;
* ``+ - * / **``, parentheses, integer and real literals (read as exact rationals,
  ``D`` exponents included, integer division truncated as FORTRAN does);
* the intrinsics EXP, SQRT, SIN, COS, TAN, ATAN, LOG, LOG10, ABS, SINH, COSH, TANH
  (and their D/A-prefixed specific names), REAL, FLOAT, DBLE.

Everything else (IF, GOTO, DO, CALL, I/O, COMMON, declarations ...) is refused with an
:class:`~derivations.core.errors.InputError` naming ``file:line``.  Variables are
:class:`FortranName` symbols that print as ``\\mathtt{NAME}``; names starting with I-N
are refused because FORTRAN's implicit typing makes them INTEGER (integer arithmetic
truncates; the seed writes ``RK`` for the gain K for this reason).

A comment line ``C     CORRECTED: text`` records an OCR correction made to the
transcription's listing (:attr:`ProgramFile.corrections`), so the files and the report
cannot disagree about what was changed.

The text is read as the compiler reads it.  A ``.f`` (``.for``, ``.f77``) file is fixed
form: a ``C``, ``c``, ``*`` or ``!`` in column 1 (or a blank line) is a comment, columns
1-5 hold a statement label, a character other than blank or ``0`` in column 6 continues
the previous statement, the statement stands in columns 7-72, and columns 73 and beyond
(the sequence field of punched cards) are ignored, with a note
(:attr:`ProgramFile.notes`) when text stands there.  A ``.f90`` (``.f95``, ``.f03``,
``.f08``) file is free form.  Integer division, which truncates (``1/2`` is 0), is
computed as FORTRAN does and noted at its line.
"""
from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field
from decimal import Decimal, InvalidOperation
from pathlib import Path

import sympy as sp

from ..core.errors import InputError
from ..core.files import read_input
from ..core.text import check_text

__all__ = ["FortranName", "Assignment", "Subroutine", "ProgramFile", "parse_program",
           "load_program", "parse_expression", "fixed_form", "INTRINSICS", "FREE_FORM_SUFFIXES",
           "MAX_EXPONENT"]


_CORRECTED = re.compile(r"^[Cc*!]\s*CORRECTED:\s*(.*\S)\s*$")


class FortranName(sp.Symbol):
    """A program variable as written in the FORTRAN text (upper case)."""

    def _latex(self, printer):
        # thin spaces keep products of names apart: RK*TL prints as RK TL, not RKTL
        return r"\,\mathtt{%s}\," % self.name.replace("_", r"\_")


#: Intrinsic functions accepted (generic and specific names) and their sympy meaning.
INTRINSICS = {
    **dict.fromkeys(("EXP", "DEXP"), sp.exp),
    **dict.fromkeys(("SQRT", "DSQRT"), sp.sqrt),
    **dict.fromkeys(("SIN", "DSIN"), sp.sin),
    **dict.fromkeys(("COS", "DCOS"), sp.cos),
    **dict.fromkeys(("TAN", "DTAN"), sp.tan),
    **dict.fromkeys(("ATAN", "DATAN"), sp.atan),
    **dict.fromkeys(("LOG", "ALOG", "DLOG"), sp.log),
    **dict.fromkeys(("LOG10", "ALOG10", "DLOG10"), lambda x: sp.log(x, 10)),
    **dict.fromkeys(("ABS", "DABS"), sp.Abs),
    **dict.fromkeys(("SINH", "DSINH"), sp.sinh),
    **dict.fromkeys(("COSH", "DCOSH"), sp.cosh),
    **dict.fromkeys(("TANH", "DTANH"), sp.tanh),
    **dict.fromkeys(("REAL", "FLOAT", "DBLE", "SNGL"), lambda x: x),
}


@dataclass(frozen=True)
class Assignment:
    """One assignment statement: ``target = value`` at ``file:line``.

    ``value`` is a sympy expression in :class:`FortranName` symbols and exact numbers.
    """

    target: str
    value: sp.Expr
    file: str
    line: int
    last_line: int
    text: str
    subroutine: str
    names: tuple[str, ...] = ()

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"

    @property
    def reads(self) -> list[str]:
        """Names the statement reads, in a stable order (as written: ``U-U`` reads U)."""
        return sorted(set(self.names) | {q.name for q in self.value.free_symbols if isinstance(q, FortranName)})

    def equation(self) -> sp.Eq:
        """The statement as an equation in the program's own names (printing, ledgers)."""
        return sp.Eq(FortranName(self.target), self.value, evaluate=False)


@dataclass(frozen=True)
class Subroutine:
    """A parsed ``SUBROUTINE``: its assignments in the order written."""

    name: str
    file: str
    line: int
    assignments: tuple[Assignment, ...]

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"


@dataclass(frozen=True)
class ProgramFile:
    """A program file: its text (for listings), subroutines and recorded corrections."""

    name: str
    text: str
    subroutines: dict[str, Subroutine]
    corrections: tuple[str, ...] = field(default=())
    #: what the compiler reads differently from the eye: ``file:line: note`` lines
    notes: tuple[str, ...] = field(default=())

    @property
    def lines(self) -> list[str]:
        return self.text.splitlines()


@functools.lru_cache(maxsize=1)
def _parser():
    from fparser.two.parser import ParserFactory

    return ParserFactory().create(std="f2003")


def _reader(text: str, free: bool = False):
    from fparser.common.readfortran import FortranStringReader
    from fparser.common.sourceinfo import FortranFormat

    reader = FortranStringReader(text, ignore_comments=True)
    reader.set_format(FortranFormat(free, False))  # fixed form, as the listings, unless .f90
    return reader


#: The largest |exponent| of a numeric power: exact rationals grow with it.
MAX_EXPONENT = 64

#: File suffixes read as free-form source; every other suffix is fixed form.
FREE_FORM_SUFFIXES = (".f90", ".f95", ".f03", ".f08")
_COMMENT_MARKS = "Cc*!"
_LAST_COLUMN = 72


def fixed_form(text: str, name: str) -> tuple[str, tuple[str, ...]]:
    """The text a FORTRAN 77 compiler reads from a fixed-form file, and notes on the rest.

    Columns 73 and beyond of a statement line are the sequence field: dropped, with a
    note where text stands there.  A statement line whose columns 1-5 hold anything but a
    label (digits) is refused: fixed form puts statements in columns 7-72.

    >>> text, notes = fixed_form("      X=Y" + " " * 63 + "SEQ00010", "p.f")
    >>> text.rstrip(), notes
    ('      X=Y', ('p.f:1: columns 73-80 ignored (sequence field): SEQ00010',))
    """
    out, notes = [], []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line[0] in _COMMENT_MARKS:
            out.append(line)
            continue
        if "\t" in line[:6]:
            raise InputError(f"{name}:{number}", "a tab in columns 1-6: fixed form expects blanks there "
                                                 "(label in 1-5, continuation mark in 6, statement from column 7)")
        label = line[:5].strip()
        if label and not label.isdigit():
            column = next(k for k, c in enumerate(line, start=1) if not c.isspace())
            raise InputError(f"{name}:{number}", f"text in column {column}: fixed-form FORTRAN is expected "
                                                 "(statements start in column 7; columns 1-5 hold labels, "
                                                 "column 6 continuation marks; name the file .f90 for free form)")
        if len(line) > _LAST_COLUMN:
            rest = line[_LAST_COLUMN:]
            if rest.strip():
                notes.append(f"{name}:{number}: columns 73-{len(line)} ignored (sequence field): {rest.strip()}")
            line = line[:_LAST_COLUMN]
        out.append(line)
    return "\n".join(out), tuple(notes)


def _span(node) -> tuple[int, int] | None:
    """First and last source line of a parse-tree node (``None`` if it has none)."""
    item = getattr(node, "item", None)
    if item is not None and getattr(item, "span", None):
        return tuple(item.span)
    first = last = None
    for child in getattr(node, "children", ()) or ():
        sp_ = _span(child) if child is not None and not isinstance(child, str) else None
        if sp_:
            first = sp_[0] if first is None else first
            last = sp_[1]
    return (first, last) if first is not None else None


class _Walker:
    """fparser expression tree -> (sympy expression, is_integer), FORTRAN semantics."""

    def __init__(self, where: str):
        self.where = where
        self.notes: list[str] = []   # what the compiler does that the eye may not expect
        self.names: list[str] = []   # every name read, even where terms cancel

    def refuse(self, node, why: str = "expression not supported"):
        raise InputError(self.where, f"{why}: {node}")

    def __call__(self, node):
        from fparser.two import Fortran2003 as F

        if isinstance(node, F.Name):
            return self.name(str(node)), False
        if isinstance(node, F.Int_Literal_Constant):
            return sp.Integer(int(node.items[0])), True
        if isinstance(node, F.Real_Literal_Constant):
            text = node.items[0].upper().replace("D", "E").replace("Q", "E")
            try:
                return sp.Rational(str(Decimal(text))), False
            except (InvalidOperation, ValueError):
                self.refuse(node, "not a number")
        if isinstance(node, F.Parenthesis):
            return self(node.items[1])
        if isinstance(node, F.Level_2_Unary_Expr):
            value, integer = self(node.items[1])
            return (-value if node.items[0] == "-" else value), integer
        if isinstance(node, F.Level_2_Expr) and node.items[1] in ("+", "-"):
            (a, ia), (b, ib) = self(node.items[0]), self(node.items[2])
            return (a + b if node.items[1] == "+" else a - b), ia and ib
        if isinstance(node, F.Add_Operand) and node.items[1] in ("*", "/"):
            (a, ia), (b, ib) = self(node.items[0]), self(node.items[2])
            if node.items[1] == "*":
                return a * b, ia and ib
            if b == 0:
                self.refuse(node, "division by zero")
            if ia and ib:  # both INTEGER: FORTRAN truncates toward zero
                truncated = sp.Integer(int(a / b))
                if truncated != a / b:
                    self.notes.append(f"integer division {a}/{b} truncates to {truncated} (FORTRAN; write "
                                      f"a real literal such as {a}./{b}. for the quotient)")
                return truncated, True
            return a / b, False
        if isinstance(node, F.Mult_Operand) and node.items[1] == "**":
            (a, ia), (b, ib) = self(node.items[0]), self(node.items[2])
            if b.is_Number and abs(b) > MAX_EXPONENT and not (a.is_Number and abs(a) in (0, 1)):
                # exact arithmetic would build a number of millions of digits (9.0**9**9)
                self.refuse(node, f"exponent {b} is beyond the limit of {MAX_EXPONENT} for exact arithmetic")
            if ia and ib and b < 0:
                if a == 0:
                    self.refuse(node, "division by zero")
                return sp.Integer(int(sp.Integer(1) / a ** (-b))), True
            return a ** b, ia and ib
        if isinstance(node, F.Intrinsic_Function_Reference):
            name = str(node.items[0]).upper()
            if name not in INTRINSICS:
                self.refuse(node, f"intrinsic {name} not supported")
            args = node.items[1].items if node.items[1] is not None else ()
            if len(args) != 1 or isinstance(args[0], F.Actual_Arg_Spec):
                self.refuse(node, f"{name} takes one positional argument here")
            value, integer = self(args[0])
            if name in ("REAL", "FLOAT", "DBLE", "SNGL"):
                return value, False
            if name in ("ABS", "DABS"):
                return sp.Abs(value), integer
            return INTRINSICS[name](value), False
        if isinstance(node, (F.Part_Ref, F.Function_Reference)):
            self.refuse(node, "arrays and functions other than the intrinsics are not supported")
        self.refuse(node)

    def name(self, text: str) -> FortranName:
        upper = text.upper()
        if upper[0] in "IJKLMN":
            raise InputError(self.where, f"{upper} is INTEGER by FORTRAN's implicit typing (names "
                                         "starting I-N); integer arithmetic truncates and has no "
                                         "transfer function: rename it (the seed writes RK for K)")
        self.names.append(upper)
        return FortranName(upper)


#: A configuration's value nests at most this many parentheses (the seed's deepest: 2); fparser's
#: recursive matcher would exhaust Python's stack on a few hundred.
MAX_NESTING = 100
#: A configuration's value is at most this long (the seed's longest: 30 characters); fparser's
#: matcher recurses once per operator: 250 terms (1000 characters) exhaust the stack.
MAX_EXPRESSION_CHARS = 500


def _nesting(text: str) -> int:
    depth = deepest = 0
    for c in text:
        depth += (c == "(") - (c == ")")
        deepest = max(deepest, depth)
    return deepest


def parse_expression(text: str, where: str, integer_division: str = "truncate") -> sp.Expr:
    """One FORTRAN expression (a configuration's coefficient or value) parsed to sympy.

    Used for numbers and parameter expressions in configuration files (``-A*ZDT``,
    ``0.3**2*SQRT(2.)``) so that they, too, are parsed and never evaluated.  FORTRAN's
    integer division truncates (``1/25`` is 0); with ``integer_division="refuse"`` a
    division that truncates is an error that says so, since a configuration's value is
    never meant to be 0 that way.
    """
    from fparser.two import Fortran2003 as F
    from fparser.two.utils import FparserException

    _parser()  # the class tables must be set up before Expr can match
    depth = _nesting(str(text))
    if depth > MAX_NESTING:
        raise InputError(where, f"the expression nests {depth} parentheses deep, more than {MAX_NESTING}")
    if len(str(text)) > MAX_EXPRESSION_CHARS:
        raise InputError(where, f"the expression has {len(str(text))} characters, more than {MAX_EXPRESSION_CHARS}")
    try:
        node = F.Expr(str(text).strip())
    except (FparserException, ValueError, TypeError):
        node = None
    except RecursionError:
        raise InputError(where, "the expression nests too deeply") from None
    if node is None:
        raise InputError(where, f"not a FORTRAN expression: {text!r}")
    walker = _Walker(where)
    try:
        value = walker(node)[0]
    except RecursionError:
        raise InputError(where, "the expression nests too deeply") from None
    if walker.notes and integer_division == "refuse":
        raise InputError(where, walker.notes[0])
    return value


def _statement_text(lines: list[str], span: tuple[int, int]) -> str:
    return "\n".join(q.rstrip() for q in lines[span[0] - 1:span[1]])


def parse_program(text: str, name: str, free: bool = False) -> ProgramFile:
    """Parse a FORTRAN file's subroutines (fixed form unless ``free``).

    Parameters
    ----------
    text : str
        The file's contents.
    name : str
        How errors name the file (``name:line``).
    free : bool
        Free-form source (``.f90``); otherwise fixed form, read by :func:`fixed_form`.

    Raises
    ------
    InputError
        A syntax error or a statement outside the supported subset, at ``name:line``.
    """
    # a study parses the same few texts for every candidate it rewrites and measures: the parse
    # is memoized by its inputs (the result is frozen; an error is raised again, never stored)
    return _parse_program(text, name, bool(free))


@functools.lru_cache(maxsize=64)
def _parse_program(text: str, name: str, free: bool) -> ProgramFile:
    from fparser.two import Fortran2003 as F
    from fparser.two.utils import FparserException

    # the listing is printed in the report: every character must be one it can set
    check_text(text.replace("\r\n", "\n"), name, lines="many", located=True)
    original, lines = text, text.splitlines()
    notes: list[str] = []
    if not free:
        text, column_notes = fixed_form(text, name)
        notes += column_notes
        lines = text.splitlines()
    try:
        tree = _parser()(_reader(text, free))
    except RecursionError:
        raise InputError(f"{name}:1", "a statement nests too deeply for the parser: split it into shorter "
                                      "statements") from None
    except FparserException as exc:
        match = re.search(r"at line (\d+)", str(exc))
        line = int(match.group(1)) if match else len(lines)
        shown = lines[line - 1].strip() if 0 < line <= len(lines) else ""
        raise InputError(f"{name}:{line}", f"syntax error: {shown}" if shown else "syntax error") from None
    if tree is None:
        raise InputError(f"{name}:1", "not FORTRAN")

    def where(node) -> str:
        span = _span(node)
        return f"{name}:{span[0] if span else 1}"

    def refuse(node, what="statement not supported"):
        span = _span(node)
        shown = lines[span[0] - 1].strip() if span else str(node)  # a construct: its first line
        raise InputError(where(node), f"{what}: {' '.join(shown.split())}")

    subroutines: dict[str, Subroutine] = {}
    for unit in tree.children:
        if not isinstance(unit, F.Subroutine_Subprogram):
            refuse(unit, "program unit not supported (only SUBROUTINE)")
        head = unit.children[0]
        sub_name = str(head.items[1]).upper()
        if head.items[2] is not None:
            refuse(head, "dummy arguments not supported (variables are shared by name, as in the seed's listings)")
        if sub_name in subroutines:
            refuse(head, f"subroutine {sub_name} defined twice (first at {subroutines[sub_name].where})")
        assignments = []
        returned = None
        for part in unit.children[1:]:
            if isinstance(part, F.End_Subroutine_Stmt):
                continue
            if not isinstance(part, F.Execution_Part):
                statements = [c for c in part.children if c is not None] or [part]
                refuse(statements[0])
            for stmt in part.children:
                if returned is not None:
                    refuse(stmt, f"statement after RETURN ({name}:{returned}) not supported")
                if isinstance(stmt, F.Return_Stmt):
                    if stmt.items[0] is not None:
                        refuse(stmt, "alternate RETURN not supported")
                    returned = _span(stmt)[0]
                    continue
                if not isinstance(stmt, F.Assignment_Stmt):
                    refuse(stmt)
                span = _span(stmt)
                here = f"{name}:{span[0]}"
                target = stmt.items[0]
                if not isinstance(target, F.Name):
                    refuse(stmt, "assignment to an array element not supported")
                walker = _Walker(here)
                try:
                    value, _ = walker(stmt.items[2])
                except RecursionError:
                    raise InputError(here, "the statement nests too deeply: split it into shorter "
                                           "statements") from None
                notes += [f"{here}: {q}" for q in walker.notes]
                names = tuple(dict.fromkeys(walker.names))
                assignments.append(Assignment(walker.name(str(target)).name, value, name, span[0], span[1],
                                              _statement_text(lines, span), sub_name, names))
        span = _span(head)
        subroutines[sub_name] = Subroutine(sub_name, name, span[0] if span else 1, tuple(assignments))
    corrections = tuple(m.group(1) for m in map(_CORRECTED.match, lines) if m)
    return ProgramFile(name, original, subroutines, corrections, tuple(notes))


def load_program(path: Path, name: str | None = None) -> ProgramFile:
    """Read and parse a program file; errors name it by ``name`` (default: its file name)."""
    path = Path(path)
    label = name or path.name
    data = read_input(path, label, "program")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise InputError(f"{label}:{line}", f"not UTF-8 text (byte 0x{data[exc.start]:02x}); save the file "
                                            "as UTF-8 or ASCII") from None
    return parse_program(text, label, free=path.suffix.lower() in FREE_FORM_SUFFIXES)
