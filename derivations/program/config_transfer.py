"""A configuration's wanted transfer functions: ``[transfer.NAME]``, output over input, with a cut.

Without ``cut`` the ratio is the closed loop's; with one, the reads of ``variable`` in ``reader``
(a subroutine, a computer standing for its one subroutine that reads it, or ``"plant"``) see
an independent signal (:mod:`derivations.program.config` says which ratio is formed).
"""
from __future__ import annotations

from dataclasses import replace

from .config_reader import IDENT, Reader
from .latex_names import check_latex
from .model import Configuration, Cut, Wanted

__all__ = ["read_transfer", "cut_at_subroutine"]


def read_transfer(r: Reader, data: dict) -> dict[str, Wanted]:
    """The ``[transfer.NAME]`` tables: the transfer functions wanted, each with its optional cut."""
    table = r.table(data.get("transfer", {}), "transfer")
    out = {}
    for name, spec in table.items():
        key = f"transfer.{name}"
        if not IDENT.match(name):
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


def cut_at_subroutine(r: Reader, cfg: Configuration, w: Wanted) -> Wanted:
    """A cut that names a computer means the one subroutine of it that reads the variable: ``w``
    with its cut resolved (``w`` itself when it names a subroutine or the plant)."""
    computer = next((c for name, c in cfg.computers.items() if name.upper() == w.cut.reader), None)
    if computer is None or any(q.name == w.cut.reader for q in computer.calls):
        return w
    readers = [q.name for q in computer.calls if any(w.cut.variable in a.reads for a in q.assignments)]
    if len(readers) != 1:
        r.fail(f"{w.key}.cut.reader", f"computer {computer.name} has {len(readers) or 'no'} subroutines that read "
                                      f"{w.cut.variable}{': ' + ', '.join(readers) if readers else ''}; name one")
    return replace(w, cut=replace(w.cut, reader=readers[0]))
