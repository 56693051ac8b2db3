"""The program translator: FORTRAN and frame timing -> difference equations -> z-domain -> G(z).

:func:`translate` applies Section II.D mechanically to a configuration
(:mod:`derivations.program.config`):

1. per processor, rules (a)-(d) give the difference equations
   (:mod:`derivations.difference.rules`; Tables 10, 13), cross-checked against a
   frame-by-frame execution of the statements (:mod:`derivations.difference.execution`);
2. the index labels give the z-domain equations (:mod:`derivations.transforms.z_domain`; Tables
   11, 14), cross-checked against the difference equations iterated;
3. per loop (closed, or opened at a wanted transfer function's cut), each processor's
   equations are solved for its signals in terms of its inputs, then the processors and
   the plant are joined by samplers and holds (:mod:`derivations.loops.interconnection`;
   Fig. 12) and the wanted ratios taken; each is cross-checked against the impulse
   response of the executed programs, and each closed loop against the open loop
   closed by hand (Eq. 15; Fig. 16).

Every step is a :class:`~derivations.core.ledger.Ledger` step.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from ..program.model import Computer, Configuration, Cut
from ..difference.rules import ComputerEquations, difference_equations, iterate
from ..core.errors import InputError, NoUniqueSolution
from ..difference.execution import execute, execute_computer, parameter_floats
from .interconnection import connect, joined, processor_relations, ratio
from ..core.ledger import Ledger
from ..difference.signals import SignalTable
from ..core.algebra import EXACT_LIMIT, canonical, presented
from ..core.symbols import z
from ..core.numeric import impulse_coefficients
from ..transforms.z_domain import ZEquation, z_equations
from .solve import linear_part, solve_numeric

__all__ = ["Translation", "ComputerTranslation", "LoopTranslation", "translate", "FRAMES"]

#: Frames compared between the translation and the executed programs.
FRAMES = 40


@dataclass
class ComputerTranslation:
    """One processor: its difference and z-domain equations and their ledger."""

    computer: Computer
    equations: ComputerEquations
    z_equations: list[ZEquation]
    ledger: Ledger


@dataclass
class LoopTranslation:
    """One loop (closed, or opened at ``cut``): its ledger and solution."""

    cut: Cut | None
    ledger: Ledger
    solution: dict


@dataclass
class Translation:
    """The translated configuration (see :func:`translate`)."""

    configuration: Configuration
    signals: SignalTable
    computers: list[ComputerTranslation]
    loops: list[LoopTranslation]
    transfer_functions: dict[str, sp.Expr]
    #: the same in terms of the plant's (GM_0)^T where there is a plant (Eq. 15's form)
    compact: dict[str, sp.Expr]
    #: each plant path's symbol (GM_0)^T -> its expression in z
    plant_symbols: dict[sp.Symbol, sp.Expr]

    @property
    def ledgers(self) -> list[Ledger]:
        return [c.ledger for c in self.computers] + [q.ledger for q in self.loops]

    @property
    def difference_equations(self) -> dict[str, list[sp.Eq]]:
        """Per computer, the difference equations (indexed names), in frame order."""
        return {c.computer.name: [q.equation for q in c.equations.equations] for c in self.computers}

    @property
    def z_domain_equations(self) -> dict[str, list[sp.Eq]]:
        """Per computer, the z-domain equations, in frame order."""
        return {c.computer.name: [q.equation for q in c.z_equations] for c in self.computers}

    @property
    def sources(self) -> dict[str, str]:
        """Program file name -> text."""
        return {p.name: p.text for p in self.configuration.programs}


def _joined(pairs):
    """(value, reference) responses concatenated, for one normwise comparison."""
    if not pairs:
        return np.zeros(0), np.zeros(0)
    return (np.concatenate([np.asarray(v, dtype=float) for v, _ in pairs]),
            np.concatenate([np.asarray(r, dtype=float) for _, r in pairs]))


def _table(cfg: Configuration, key: str) -> str:
    return cfg.tables.get(key, "") or cfg.cite


def _cite(*parts: str) -> str:
    return "; ".join(dict.fromkeys(q for q in parts if q))


def _computer(cfg: Configuration, signals: SignalTable, computer: Computer, floats: dict) -> ComputerTranslation:
    ce = difference_equations(computer, cfg.symbols, signals)
    zs = z_equations(ce)
    ledger = Ledger(f"{computer.name}: program to difference and z-domain equations",
                    _cite("Sec. II.D", _table(cfg, "difference"), _table(cfg, "z_domain")))
    ledger.given(f"the program instructions of one frame, in the order called ({', '.join(s.name for s in computer.calls)})",
                 _table(cfg, "program") or "program text", [q.equation() for q in computer.assignments])
    # the impulse comes at frame 1, so that a same-frame read (index n+1) sees it too
    impulse = np.zeros(FRAMES + 1)
    impulse[1] = 1.0
    runs = [None] + list(ce.inputs)
    pairs, baseline = [], None
    for sig in runs:
        drive = {} if sig is None else {sig: impulse}
        by_eq = iterate(ce, drive, FRAMES, cfg.values)
        by_run = execute_computer(computer, floats, {} if sig is None else {sig.name: impulse}, FRAMES)
        pairs += [(by_eq[q.signal], by_run[q.signal.name]) for q in ce.equations]
        if sig is None:
            baseline = by_eq
    value, reference = _joined(pairs)
    ledger.cross_check("difference equations by rules (a)-(d): inputs to the frame and values computed in "
                       "the previous frame are index n, the frame's computations n+1",
                       _cite("Sec. II.D rules (a)-(d)", _table(cfg, "difference")),
                       [q.equation for q in ce.equations], value, reference, "series",
                       f"the FORTRAN statements executed frame by frame ({FRAMES} frames; no input, and an "
                       "impulse at frame 1 on each input; relative to the largest response, at least 1)", floor=1.0)
    unknowns = [q.symbol for q in ce.unknowns]
    inputs = [q.symbol for q in ce.inputs]
    lin = [linear_part(q.equation, unknowns + inputs) for q in zs]
    pairs = []
    if inputs:
        solved = solve_numeric([sp.Eq(q.lhs.subs(cfg.values), q.rhs.subs(cfg.values), evaluate=False) for q in lin],
                               unknowns)
        for sig in ce.inputs:
            response = iterate(ce, {sig: impulse}, FRAMES, cfg.values)
            for q, x in zip(ce.equations, solved):
                h = impulse_coefficients(sp.diff(x, sig.symbol), FRAMES - 1)
                pairs.append((np.concatenate([[0.0], h]), response[q.signal] - baseline[q.signal]))
    value, reference = _joined(pairs)
    ledger.cross_check("z-domain equations by the index labels: $n+1 \\to z$, $n \\to z^0$ (zero initial values)",
                       _cite("Sec. II.D step 2", _table(cfg, "z_domain")), [q.equation for q in zs], value, reference,
                       "series", "the difference equations iterated from rest; the z-domain equations solved at the "
                       "parameter values and expanded in powers of 1/z (relative to the largest response, "
                       "at least 1)", floor=1.0)
    changed = [(q, l) for q, l in zip(zs, lin) if sp.simplify(q.equation.rhs - l.rhs) != 0]
    if changed:
        ledger.step("keep the linear parts: terms free of signals (the frame clock's +T) set an operating point, "
                    "not a signal path", "superposition",
                    [l for _, l in changed],
                    [sp.Eq(q.equation.lhs, q.equation.rhs - sp.Poly(q.equation.rhs, *(unknowns + inputs))
                           .coeff_monomial(1), evaluate=False) for q, _ in changed])
    return ComputerTranslation(computer, ce, zs, ledger)


def _loop_title(cut: Cut | None) -> str:
    return "the closed loop" if cut is None else f"the loop opened at {cut.describe()}"


def _cut_equations(cfg, signals, ledger, base: ComputerTranslation, cut: Cut,
                   key: str) -> tuple[ComputerEquations, list[ZEquation]]:
    """A processor's equations with the loop opened at ``cut``, and their z-domain form."""
    ce = difference_equations(base.computer, cfg.symbols, signals, cut)
    if not ce.cut_used:
        raise InputError(cfg.where(f"{key}.cut"), f"subroutine {cut.reader} does not read {cut.variable}")
    read = base.computer.reads.get(cut.variable)
    original = (signals.read(base.computer.name, cut.variable) if read is not None
                else signals.computed(base.computer.name, cut.variable)).symbol
    new = signals.cut(cut).symbol
    # the reader sees the cut signal in place of the value it read: for a frame = "same"
    # read that value is the writer's of this frame (index n + 1, z x), for any other read x
    seen = z * original if read is not None and read.same_frame else original
    zs = z_equations(ce)
    changed = [(old, q) for old, q in zip(base.z_equations, zs) if q.source.assignment.subroutine == cut.reader
               and old.equation.rhs.has(original)]
    ledger.step(f"open the loop: in {cut.reader} the reads of {cut.variable} see an independent signal"
                + (" (a same-frame read: the signal stands for the writer's value of this frame)"
                   if seen != original else ""),
                "Sec. II.D step 4", [q.equation for _, q in changed],
                [sp.Eq(old.equation.lhs, old.equation.rhs.subs(original, new * original / seen), evaluate=False)
                 for old, _ in changed])
    return ce, zs


def _check_against_execution(cfg, ledger, wanted, H, explicit, signals, cite, floats, frame_time,
                             at_values: bool = False):
    impulse = np.zeros(FRAMES)
    impulse[0] = 1.0
    rest = np.zeros(FRAMES)
    system = (cfg.computers, cfg.plant, floats, frame_time, FRAMES)
    if wanted.cut is None:
        run, base = (execute(*system, {wanted.input: u}) for u in (impulse, rest))
    elif wanted.input == wanted.cut.variable:
        run, base = (execute(*system, {}, wanted.cut, u) for u in (impulse, rest))
    else:
        run, base = (execute(*system, {wanted.input: u}, wanted.cut, rest) for u in (impulse, rest))
    out = signals.output(wanted.output)
    # the response to the impulse less the response to no input (constants set an operating point)
    reference = run[(out.owner, out.name)] - base[(out.owner, out.name)]
    value = impulse_coefficients(explicit.subs(cfg.values), FRAMES)
    # rounding in the executed programs scales with their largest signal, not with the output's
    largest = max([1.0] + [float(np.max(np.abs(q - base[k]))) for k, q in run.items()])
    held = (f" (its $(GM_0)^T$ written out at the parameter values: in the symbols the joined ratio has more "
            f"than {EXACT_LIMIT:,} nodes, the ledger's bound for an exact reduction)") if at_values else ""
    ledger.cross_check(f"{wanted.name}: impulse response at the parameter values{held}", cite,
                       presented(sp.Symbol("{%s}" % wanted.latex), H),
                       value, reference, "series", f"the programs executed frame by frame under the timing ({FRAMES} frames"
                       f"{', the plant by its matrix exponential' if cfg.plant else ''}; less the response to no input; "
                       "relative to the largest signal, at least 1)", floor=largest)


def _closing_check(cfg, loops: dict, signals, cite):
    """A closed-loop ratio equals the opened loop closed by hand (Eq. 15, Fig. 16)."""
    if None not in loops:
        return
    closed = loops[None]
    for w in cfg.transfer.values():
        if w.cut is not None or w.name not in closed["H"]:
            continue
        for cut, loop in loops.items():
            if cut is None:
                continue
            owner = cfg.computers[cfg.owners[cut.reader]] if cut.reader != "plant" else None
            read = None
            if owner is not None:
                read = owner.reads.get(cut.variable)
                v_sig = (signals.read(owner.name, cut.variable) if read is not None
                         else signals.computed(owner.name, cut.variable))
            else:
                v_sig = signals.computed(signals.writer(cut.variable), cut.variable)
            y = signals.output(w.output).symbol
            if y not in loop["solution"] or v_sig.symbol not in loop["solution"]:
                continue
            u, c = signals.outside(w.input).symbol, signals.cut(cut).symbol
            Y, V = loop["solution"][y], loop["solution"][v_sig.symbol]
            if read is not None and read.same_frame:
                V = z * V   # what the reader sees: the writer's value of this frame
            Yu, Yc, Vu, Vc = sp.diff(Y, u), sp.diff(Y, c), sp.diff(V, u), sp.diff(V, c)
            closed["ledger"].step(f"{w.name}: the same ratio from {_loop_title(cut)}, closed by hand: "
                                  "$y/u = Y_u + Y_c V_u/(1 - V_c)$", "Eq. 15; Fig. 16 (the closed loop)",
                                  presented(sp.Symbol("{%s}" % w.latex), closed["H"][w.name]),
                                  presented(sp.Symbol("{%s}" % w.latex), canonical(Yu + Yc * Vu / (1 - Vc))))
            break


def translate(cfg: Configuration) -> "Translation":
    """Translate a configuration's programs and timing into its transfer functions.

    Returns
    -------
    Translation
        ``difference_equations`` and ``z_domain_equations`` per computer,
        ``transfer_functions`` (name -> sympy expression in z and the report's
        symbols), ``ledgers`` and ``sources``.

    Raises
    ------
    InputError
        A program or configuration error (``file:line: ...``, ``config.toml: key: ...``).
    NoUniqueSolution
        ``config.toml: computer: the z-domain equations of ... have no unique solution``.
    DerivationError
        A step that does not verify, or a plant whose (GM_0)^T cannot be derived.
    """
    if cfg.skewed:
        rd = cfg.skewed[0]
        raise InputError(cfg.where(f"{rd.key}.skew"), "the translation (difference equations, z-domain) has no "
                                                      "data skew: the report and `response` solve a skewed "
                                                      "configuration by the transition matrix")
    signals = SignalTable(cfg.computers, cfg.outside_inputs, [p.output for p in cfg.plant], cfg.names, cfg.name)
    # synchronous frames, one T: the configuration refused others by the same timing object
    T, frame_value = cfg.timing.frame_time, cfg.timing.frame_value
    floats = parameter_floats(cfg.parameters)
    frame_time = float(sp.N(frame_value, 30))
    computers = [_computer(cfg, signals, c, floats) for c in cfg.computers.values()]
    by_name = {c.computer.name: c for c in computers}
    cuts: list = []
    for w in cfg.transfer.values():
        if w.cut not in cuts:
            cuts.append(w.cut)
    loops, tfs, compact, data, all_plants = [], {}, {}, {}, {}
    for cut in cuts:
        cite = cfg.cite or "Sec. II.D"
        ledger = Ledger(f"{cfg.title}: {_loop_title(cut)}", _cite("Sec. II.D steps 2-4", cfg.cite))
        wanted = [w for w in cfg.transfer.values() if w.cut == cut]
        ces = {}
        for name, base in by_name.items():
            if cut is not None and cut.reader != "plant" and any(s.name == cut.reader for s in base.computer.calls):
                ces[name] = _cut_equations(cfg, signals, ledger, base, cut, wanted[0].key)
            else:
                ces[name] = base.equations, base.z_equations
        boundary = {}
        for name, c in cfg.computers.items():
            syms = [signals.computed(name, v).symbol for v in c.writes]
            for w in wanted:
                out = signals.output(w.output)
                if out.kind == "computed" and out.owner == name and out.symbol not in syms:
                    syms.append(out.symbol)
            boundary[name] = syms
        try:
            relations = {name: processor_relations(ledger, name, zs, [q.symbol for q in ce.unknowns],
                                                   [q.symbol for q in ce.inputs], boundary[name], cite)
                         for name, (ce, zs) in ces.items()}
            solution, plants = connect(ledger, cfg.computers, cfg.plant, signals, relations, boundary, cut, T,
                                       cfg.values, cite)
        except NoUniqueSolution as exc:
            raise NoUniqueSolution(cfg.where("computer"), f"the z-domain equations of {_loop_title(cut)} have "
                                                          f"no unique solution ({exc})") from None
        H = {}
        for w in wanted:
            H[w.name] = ratio(ledger, w, solution, signals, cite)
            explicit, at_values = joined(H[w.name], plants, cfg.values)
            _check_against_execution(cfg, ledger, w, H[w.name], explicit, signals, cite, floats, frame_time,
                                     at_values)
            tfs[w.name], compact[w.name] = explicit, H[w.name]
        all_plants.update(plants)
        data[cut] = {"ledger": ledger, "solution": solution, "H": H}
        loops.append(LoopTranslation(cut, ledger, solution))
    _closing_check(cfg, data, signals, cfg.cite or "Sec. II.D")
    return Translation(cfg, signals, computers, loops, {w: tfs[w] for w in cfg.transfer},
                       {w: compact[w] for w in cfg.transfer}, all_plants)
