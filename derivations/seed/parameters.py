"""The central example's parameters (Sec. III, Case 1) and the inference of T_L (Fig. 6).

The values are stored once, in the seed's Case 1 configuration
(``configs/case1.toml``, ``[parameters]``), exactly as the text states them
(K = 0.3^2 sqrt(2), not the printed 0.127: the Case 2 gain check needs the unrounded
value).  Cases 2 and 3 repeat them, because a configuration is self-contained; they are
checked here to agree.  The hand route works in exact rationals, so an irrational value
(K) is replaced by the double nearest it, written as its shortest decimal; floats appear
only when a caller asks for :func:`numeric`.

T_L is drawn only in Fig. 6, which the transcription lacks: the configurations use
T_L = 1 s, and :func:`infer_T_L` shows that the printed controller zeros require it.

Examples
--------
>>> from derivations.core.symbols import T
>>> from derivations.seed.symbols import K
>>> values = seed_parameters()
>>> values[T], values[K]
(1/20, 2545584412271571/20000000000000000)
"""
from __future__ import annotations

from decimal import Decimal
from functools import lru_cache

import sympy as sp

from ..checks.registry import load_registry
from ..core.errors import InputError
from ..core.ledger import Ledger
from ..core.symbols import T
from .symbols import K, T_L, Z_dT, Z_w, a
from .sources import BUILTIN, REGISTRY_DIR, builtin_configuration

__all__ = ["seed_parameters", "numeric", "infer_T_L", "CONTROLLER_ZEROS", "printed_controller_zeros"]

#: The order the text states the values in (Sec. III, Case 1), then the inferred T_L.
_ORDER = (K, a, Z_dT, Z_w, T, T_L)
#: Registry entries (``data/published/cases_1_3.toml``) that print the controller's zero
#: (T_L/T)/(1 + T_L/T): the zero of G(z) and of G/(1 + G) in Cases 2 and 3.
CONTROLLER_ZEROS = ("case2.G.zero1", "case2.CL.zero1", "case3.G.zero1", "case3.CL.zero1")


def _rational(value: sp.Expr) -> sp.Rational:
    return value if value.is_Rational else sp.Rational(repr(float(value)))


@lru_cache(maxsize=1)
def _values() -> tuple[tuple[sp.Symbol, sp.Rational], ...]:
    first, *others = (builtin_configuration(name) for name in BUILTIN)
    for cfg in others:
        for p in cfg.parameters.values():
            if p.symbol in first.values and p.value != first.values[p.symbol]:
                raise InputError(f"{cfg.name}: {p.key}.value",
                                 f"{p.value} differs from {first.name}'s {first.values[p.symbol]}")
    return tuple((sym, _rational(first.values[sym])) for sym in _ORDER)


def seed_parameters() -> dict[sp.Symbol, sp.Rational]:
    """Case 1 parameters and T_L, as exact rationals keyed by symbol, in the text's order."""
    return dict(_values())


def numeric(expr, values=None) -> sp.Expr:
    """``expr`` with the parameters substituted (exact rationals; exponentials stay exact)."""
    return sp.sympify(expr).subs(values or seed_parameters())


def printed_controller_zeros() -> list[str]:
    """The distinct printed texts of the controller zero, in registry order (e.g. ``0.95238``)."""
    entries = {e.id: e for e in load_registry(REGISTRY_DIR / "cases_1_3.toml")}
    texts = []
    for id in CONTROLLER_ZEROS:
        if id not in entries:
            raise InputError(f"cases_1_3.toml: {id}", "no such entry (the controller zero is read from it)")
        text = entries[id].printed.replace(" ", "").removeprefix("(z-").removesuffix(")")
        if text not in texts:
            texts.append(text)
    return texts


def infer_T_L(printed_zeros: list[str] | None = None) -> tuple[Ledger, list[tuple[str, float, float]]]:
    """Infer T_L from printed controller zeros z = (T_L/T)/(1 + T_L/T) (Case 2 and 3 G(z)).

    Each printed zero r, known to half a unit of its last digit, bounds
    T_L = T r/(1 - r) to an interval; returns the ledger and ``(printed, low, high)`` rows.
    ``printed_zeros`` defaults to the registry's (:func:`printed_controller_zeros`).
    """
    if printed_zeros is None:
        printed_zeros = printed_controller_zeros()
    r = sp.Symbol("r", positive=True)
    ledger = Ledger("Inference of T_L from the printed controller zero", "Fig. 6 (missing); Case 2, 3 G(z)")
    zero = ledger.given("controller zero of G_1(z)", "Sec. II.D, Case 1", sp.Eq(r, (T_L / T) / (1 + T_L / T)))
    solved = sp.solve(zero, T_L)[0]
    ledger.step("solve for T_L", "algebra", sp.Eq(T_L, T * r / (1 - r)), sp.Eq(T_L, solved))
    T_value = seed_parameters()[T]
    rows = []
    for text in printed_zeros:
        half = Decimal(5) * Decimal(10) ** (-len(text.split(".")[1]) - 1)
        low, high = (float((T * r / (1 - r)).subs({T: T_value, r: sp.Rational(str(Decimal(text) + d))}))
                     for d in (-half, half))
        rows.append((text, low, high))
    return ledger, rows
