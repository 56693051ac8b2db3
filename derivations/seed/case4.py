"""Case 4: plant on the EAI 8400 at T/2 = 75 ms, CONTROL on the Sperry 1819 at T/3 = 50 ms
(Sec. III, Case 4; Fig. 24; Table 15), formulated by vector switch decomposition.

The seven elements, each a :class:`~derivations.core.ledger.Ledger`:

* the buffer registers (1), (2): (W_{3*} M_2 W_2)^T and (W_{2*} M_3 W_3)^T, from the
  hold-and-sample timing of issue 11 item 3 (both clocks start at t = 0; a computer starting
  a frame first writes, every reader at that instant reads after the writes), checked
  against the sampled shifted hold (:mod:`derivations.transforms.vector_switch`);
* CONTROL (3) at T/3, ENGINE (4), AERO (5) and the integrations (6) at T/2, each the
  transfer function the translator derives from the seed's FORTRAN in a single-rate
  configuration at its own frame time (``configs/case4_*.toml``, T = 150 ms the common
  period), then lifted to [W_{n*} G W_n]^T by the method of residues (Table 15) and checked
  against the direct polyphase sum of its impulse response.

Frame read delay.  A computer reads its inputs at frame start (Sec. II.D rule: index n) and
its results carry index n+1, so the translator's element from an input read from outside is
z_n^{-1} times the seed's Case 4 element for CONTROL, ENGINE and AERO: the seed's G_1^{T/3},
G_2^{T/2}, G_3^{T/2} take the input at index n+1, as Case 2 does for a signal computed in
the same frame (Table 11).  Both forms are derived and lifted; the printed forms are
compared with both (:func:`checks`).  The 8400's whole chain from the translator,
d/delta_Tc = z_2^{-1} G_2 G_3 G_4 G_5 in the seed's forms, is the cross-check that one read
delay, not four, belongs to the 8400 (``configs/case4_sim.toml``).
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from functools import lru_cache

import sympy as sp
from sympy.parsing.sympy_parser import parse_expr

from ..checks.registry import CheckResult, check_formula, misreadings
from ..core.errors import InputError
from ..core.ledger import Ledger
from ..core.symbols import T, p, s, z
from .symbols import K, T_L, Z_dT, Z_w, a
from ..loops.translate import translate
from ..program.config import load_configuration
from ..transforms.vector_switch import (
    CONVENTIONS, advance_vector, delay_vector, hold_sample_matrix, hold_sample_shifted,
    lifted_polyphase, lifted_residues)
from .sources import CONFIGS_DIR, REGISTRY_DIR

__all__ = ["Element", "z2", "z3", "a0", "a1", "b1", "b2", "ELEMENTS", "element", "buffer_register",
           "chain_ledger", "derived_forms", "BUFFER_TAGS", "load_printed", "formula_misreadings", "checks", "REGISTRY_FILE"]

z2, z3 = sp.Symbol("z_2"), sp.Symbol("z_3")
#: the transcription's shorthands (Case 4 (3), (5)): a_0, a_1 of CONTROL, b_1, b_2 the poles of G_3
a0, a1, b1, b2 = sp.symbols("a_0 a_1 b_1 b_2")
A0, A1 = K * (3 * T_L / T + 1), K * 3 * T_L / T
ZN = {2: z2, 3: z3}
#: the buffer registers (n_write, n_read) by the computer they feed, as the registry names them
BUFFER_TAGS = {(2, 3): "buffer8400", (3, 2): "buffer1819"}

REGISTRY_FILE = REGISTRY_DIR / "case4.toml"

#: element -> (configuration, transfer function(s), phases n, whether the seed's form is z_n x the translator's)
ELEMENTS = {
    "G1": ("case4_control", ("G1",), 3, True, "Case 4 (3), CONTROL at T/3"),
    "G2": ("case4_engine", ("G2",), 2, True, "Case 4 (4), ENGINE at T/2"),
    "G3": ("case4_aero", ("G3",), 2, True, "Case 4 (5), AERO at T/2 (with the Adams loop through d')"),
    "G4": ("case4_aero", ("DDOT", "G3"), 2, False, "Case 4 (6), Adams-Bashforth d'/d'' at T/2"),
    "G5": ("case4_aero", ("D", "DDOT"), 2, False, "Case 4 (6), trapezoidal d/d' at T/2"),
}


@dataclass
class Element:
    """One Case 4 element: its ledger, the translator's G(z_n), the seed's form, both lifts."""

    name: str
    n: int
    ledger: Ledger
    translated: sp.Expr
    seed_form: sp.Expr
    lifted: sp.Matrix
    lifted_translated: sp.Matrix
    extra: dict = field(default_factory=dict)


@lru_cache(maxsize=None)
def _translation(config: str):
    return translate(load_configuration(CONFIGS_DIR / f"{config}.toml", allow_outside=True))


def _lift(ledger: Ledger, what: str, G, n: int, zn, whose: str = "") -> sp.Matrix:
    """``what``: the element in LaTeX; ``whose``: words after it."""
    residues = lifted_residues(G, n, zn, p)
    return ledger.step(f"${{[W_{n}^* {what} W_{n}]^T}}${whose} by the method of residues (poles of the entries over $z_{n}$); "
                       "checked against the direct polyphase sum of the impulse response",
                       "Table 15; Sec. II.A Eqs. 4-7", residues, lifted_polyphase(G, n, zn, p))


@lru_cache(maxsize=None)
def element(name: str) -> Element:
    """The element ``G1`` .. ``G5`` from the translator, at its frame time T/n, lifted."""
    config, transfers, n, delayed, title = ELEMENTS[name]
    tr, zn = _translation(config), ZN[n]
    ledger = Ledger(f"Case 4 element ${name[0]}_{name[1]}^{{T/{n}}}$: {title}", f"Sec. III, Case 4; configs/{config}.toml")
    frame = {T: T / n, z: zn}
    given = [ledger.given(f"the translator's {t} at frame time $T$ (configs/{config}.toml)", "Sec. II.D; Table 12",
                         sp.Eq(sp.Symbol(t), tr.transfer_functions[t])) for t in transfers]
    raw = given[0].rhs if len(given) == 1 else given[0].rhs / given[1].rhs
    G = ledger.step(f"frame time $T/{n}$ of the common period $T$ = 150 ms; $z = z_{n} = e^{{sT/{n}}}$",
                    "Sec. III, Case 4", sp.factor(sp.cancel(raw.xreplace(frame))), raw.xreplace(frame))
    # the translator's form at T/n (the registry's <name>.translated); without the read delay
    # it is also the seed's form (<name>.seed)
    ledger.mark(f"case4.{name}.switched" if delayed else f"case4.{name}")
    seed = G
    if delayed:
        seed = ledger.step(f"the seed's form: the input at index $n+1$ ($z_{n}$ times the translator's, whose input "
                           "is read at frame start, index n)", "Sec. III, Case 4; cf. Table 11",
                           sp.factor(sp.cancel(zn * G)), zn * G)
        ledger.mark(f"case4.{name}")  # the seed's form, <name>.seed
    extra = {}
    if name == "G1":
        ledger.step("with $a_0 = K(3T_L/T + 1)$, $a_1 = 3K T_L/T$: $G_1 = (a_0 z_3 - a_1)/z_3$", "Case 4 (3)",
                    ((a0 * z3 - a1) / z3).subs({a0: A0, a1: A1}), seed)
        ledger.mark("case4.G1.a0", "case4.G1.a1")
    if name == "G3":
        num, den = sp.fraction(sp.cancel(seed))
        lead = sp.Poly(den, zn).LC()
        monic = sp.Poly(sp.expand(den / lead), zn).all_coeffs()
        sums = {"b_1 + b_2": -monic[1], "b_1 b_2": monic[2]}
        ledger.step("denominator $(z_2 - b_1)(z_2 - b_2)$: $b_1 + b_2$ and $b_1 b_2$", "Case 4 (5)",
                    [zn**2 - sums["b_1 + b_2"] * zn + sums["b_1 b_2"]], [sp.expand(den / lead)])
        extra["sums"] = sums
        extra["numerator"] = sp.factor(num / lead)
        seed_b = ledger.given("$G_3$ with its poles named $b_1$, $b_2$ (the lift is then free of radicals)", "Case 4 (5)",
                              extra["numerator"] / ((zn - b1) * (zn - b2)))
        lifted = _lift(ledger, "G_3", seed_b, n, zn)
        ledger.mark(f"case4.{name}.lifted")
        lifted_tr = _lift(ledger, "z_2^{-1} G_3", seed_b / zn, n, zn, " (the translator's)")
    else:
        lifted = _lift(ledger, f"G_{name[1]}", seed, n, zn)
        ledger.mark(f"case4.{name}.lifted")
        lifted_tr = _lift(ledger, f"G_{name[1]}", G, n, zn, " (the translator's)") if delayed else lifted
    return Element(name, n, ledger, G, seed, lifted, lifted_tr, extra)


@lru_cache(maxsize=None)
def buffer_register(n_write: int, n_read: int, convention: str = "write-first") -> tuple[Ledger, sp.Matrix, sp.Matrix]:
    """(W_{n_r*} M_{n_w} W_{n_w})^T: (ledger, the matrix before sampling in s, the sampled matrix)."""
    ledger = Ledger(f"Case 4 buffer register $(W_{n_read}^* M_{n_write} W_{n_write})^T$ ({convention})",
                    "Sec. III, Case 4 (1), (2); issue 11 item 3")
    hold = (1 - sp.exp(-s * T / n_write)) / s
    shifted = (advance_vector(n_read, z3 if n_read == 3 else z2) * hold
               * delay_vector(n_write, z2 if n_write == 2 else z3))
    shifted = shifted.subs({z2: sp.exp(s * T / 2), z3: sp.exp(s * T / 3)})
    shifted = ledger.given(f"the $T/{n_write}$ hold advanced by $iT/{n_read}$ and delayed by $kT/{n_write}$",
                           "Case 4 (1), (2); Eqs. 4-7", shifted.applyfunc(sp.powsimp))
    tag = f"case4.{BUFFER_TAGS[n_write, n_read]}"
    if convention == "write-first":  # the registry's convention (the other ledger is shown beside it)
        ledger.mark(f"{tag}.shifted")
    sampled = ledger.step(f"from the timing: at read instant $iT/{n_read}$ the value written last "
                          f"({convention}); checked against the unit pulses sampled at $t = mT$",
                          "issue 11 item 3", hold_sample_matrix(n_write, n_read, p, convention),
                          hold_sample_shifted(n_write, n_read, p, convention))
    if convention == "write-first":
        ledger.mark(f"{tag}.sampled")
    return ledger, shifted, sampled


@lru_cache(maxsize=None)
def chain_ledger() -> Ledger:
    """The 8400 at T/2 from the translator: d/delta_Tc = z_2^{-1} G_2 G_3 G_4 G_5 (seed's forms)."""
    tr = _translation("case4_sim")
    ledger = Ledger("Case 4: the simulation computer's chain", "Sec. III, Case 4; configs/case4_sim.toml")
    chain = ledger.given("the translator's $d/\\delta_{T_c}$ at frame time $T$", "Sec. II.D; Table 12",
                         tr.transfer_functions["chain"])
    product = sp.Mul(*[element(k).seed_form for k in ("G2", "G3", "G4", "G5")]) / z2
    ledger.step("equals $z_2^{-1} G_2 G_3 G_4 G_5$ at $T/2$: one frame read delay for the computer",
                "Case 4 (4)-(6)", chain.xreplace({T: T / 2, z: z2}), product)
    return ledger


def derived_forms() -> dict:
    """Every derived quantity the registry's ``source`` names, as sympy objects."""
    out = {}
    for name in ELEMENTS:
        e = element(name)
        out[f"{name}.seed"] = e.seed_form
        out[f"{name}.translated"] = e.translated
        for i in range(e.n):
            for k in range(e.n):
                out[f"{name}.lifted[{i},{k}]"] = e.lifted[i, k]
                out[f"{name}.lifted_translated[{i},{k}]"] = e.lifted_translated[i, k]
    out["G1.a0"], out["G1.a1"] = A0, A1
    for (nw, nr), tag in BUFFER_TAGS.items():
        for convention in CONVENTIONS:
            _, shifted, sampled = buffer_register(nw, nr, convention)
            for i in range(nr):
                for k in range(nw):
                    out[f"{tag}.shifted[{i},{k}]"] = shifted[i, k]
                    out[f"{tag}.{convention}[{i},{k}]"] = sampled[i, k]
    return out


#: names a printed formula may use (the registry's ``printed``; parse_expr with these only)
_NAMES = {"p": p, "s": s, "T": T, "a": a, "K": K, "T_L": T_L, "Z_w": Z_w, "Z_deltaT": Z_dT,
          "z_2": z2, "z_3": z3, "a_0": a0, "a_1": a1, "b_1": b1, "b_2": b2, "exp": sp.exp}


def _parse(text: str, where: str):
    try:
        return parse_expr(text, local_dict=dict(_NAMES), global_dict={"Integer": sp.Integer, "Float": sp.Float,
                                                                      "Rational": sp.Rational, "Symbol": sp.Symbol})
    except Exception as exc:  # noqa: BLE001 - any parse failure is the registry's error
        raise InputError(where, f"cannot read {text!r} as a formula: {exc}") from None


def load_printed(path=REGISTRY_FILE) -> list[dict]:
    """The ``[[formula]]`` entries of ``case4.toml``, each validated and its formula parsed."""
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    out = []
    for k, raw in enumerate(data.get("formula", [])):
        key = f"{path.name}: formula[{k}]"
        for name in ("id", "where", "quantity", "printed", "source"):
            if not isinstance(raw.get(name), str):
                raise InputError(f"{key}.{name}", "missing or not a string")
        out.append({**raw, "expr": _parse(raw["printed"], f"{key}.printed")})
    return out


def _in_terms_of_parameters(expr):
    """The printed shorthands a_0, a_1 by their printed definitions; b_1, b_2 stay symbols."""
    return sp.sympify(expr).subs({a0: A0, a1: A1})


def formula_misreadings(printed: str) -> list[tuple[str, str]]:
    """The fixed misreadings of a printed formula: the whole entry's leading sign lost (an
    unsigned entry may have lost its '-', as the registry allows an unsigned pair component),
    then the registry's list (:func:`derivations.checks.registry.misreadings`)."""
    return [(f"-({printed})", "leading sign lost"), *misreadings(printed)]


def _may_be_identical(expr, target) -> bool:
    """False only if expr - target is clearly nonzero at one fixed point (30 digits): a reading
    so refuted cannot pass :func:`derivations.core.ledger.identical`, whose exact reductions
    are slow on exponentials; anything else goes to it."""
    diff = sp.sympify(expr) - sp.sympify(target)
    names = sorted(diff.free_symbols | sp.sympify(target).free_symbols, key=str)
    point = {q: sp.Rational(37 + 11 * k, 97) for k, q in enumerate(names)}
    try:
        value = complex(sp.N(diff.subs(point), 30))
        scale = max(1.0, abs(complex(sp.N(sp.sympify(target).subs(point), 30))))
    except (TypeError, ValueError, ZeroDivisionError):
        return True
    return not abs(value) > 1e-20 * scale


def checks(path=REGISTRY_FILE) -> list[CheckResult]:
    """Every printed Case 4 formula against the derived one: agrees / transcription / disagrees.

    The misreadings are the registry's fixed list applied to the printed text
    (:func:`derivations.checks.registry.misreadings`: each sign flipped, each OCR-confusable
    digit), then any reading the entry states; the first identical one decides.
    """
    derived = derived_forms()
    out = []
    for entry in load_printed(path):
        if entry["source"] not in derived:
            raise InputError(f"{path.name}: {entry['id']}.source", f"no derived quantity {entry['source']!r}")
        target = derived[entry["source"]]
        readings = []
        for text, why in [*((r["text"], r["why"]) for r in entry.get("readings", [])), *formula_misreadings(entry["printed"])]:
            try:
                reading = _in_terms_of_parameters(_parse(text, entry["id"]))
            except InputError:
                continue
            if _may_be_identical(reading, target):  # the ledger's identity test decides; this only skips
                readings.append((reading, f"{text!r} ({why})"))
        result = check_formula(entry["id"], entry["where"], entry["quantity"],
                               _in_terms_of_parameters(entry["expr"]), target, tuple(readings))
        if entry.get("note"):
            result = CheckResult(**{**{k: getattr(result, k) for k in ("id", "where", "quantity", "published",
                                                                       "computed", "status", "formulas")},
                                    "note": "; ".join(filter(None, [result.note, entry["note"]]))})
        out.append(result)
    return out
