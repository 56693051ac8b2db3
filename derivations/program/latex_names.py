"""Names in the report's LaTeX: the grammar a configuration's names and formulas are held to.

A name (``[names]``, a transfer function's ``latex``, a title's ``$...$``, a note's ``printed``)
may use letters, digits, sub- and superscripts, braces and a short list of LaTeX commands
(Greek letters, accents, ``\\mathrm`` ...), nothing that could break or reach outside the
report's LaTeX (:func:`check_latex`).
"""
from __future__ import annotations

import re
from typing import TYPE_CHECKING

from ..core.errors import InputError

if TYPE_CHECKING:
    from .config_reader import Reader

__all__ = ["check_latex", "read_names"]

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


def read_names(r: Reader, data: dict) -> dict[str, str]:
    """``[names]``: FORTRAN variable -> its name in the report, each held to :func:`check_latex`
    and none the name of two variables."""
    names = {}
    for var, latex in r.table(data.get("names", {}), "names").items():
        if not isinstance(latex, str):
            r.fail(f"names.{var}", "expected a LaTeX string")
        names[var.upper()] = check_latex(latex, f"{r.name}: names.{var}")
    dup = {}
    for var, latex in names.items():
        if latex in dup:
            r.fail(f"names.{var}", f"{latex!r} is also the name of {dup[latex]}")
        dup[latex] = var
    return names
