"""The central example's parameters (Sec. III, Case 1) and the inference of T_L (Fig. 6).

Values are read from ``data/seed.toml`` as exact rationals; floats appear only when a
caller asks for :func:`numeric`.
"""
from __future__ import annotations

import tomllib
from decimal import Decimal
from pathlib import Path

import sympy as sp

from ..core.ledger import Ledger
from ..core.symbols import K, T, T_L, Z_dT, Z_w, a

__all__ = ["SEED_FILE", "seed_parameters", "numeric", "infer_T_L"]

SEED_FILE = Path(__file__).resolve().parent / "data" / "seed.toml"
_SYMBOLS = {"K": K, "a": a, "Z_deltaT": Z_dT, "Z_w": Z_w, "T": T, "T_L": T_L}


def seed_parameters() -> dict[sp.Symbol, sp.Rational]:
    """Case 1 parameters plus the inferred T_L, as exact rationals keyed by symbol."""
    data = tomllib.loads(SEED_FILE.read_text(encoding="utf-8"))
    values = {**data["parameters"], **data["inferred"]}
    return {_SYMBOLS[name]: sp.Rational(text) for name, text in values.items()}


def numeric(expr, values=None) -> sp.Expr:
    """``expr`` with the parameters substituted (exact rationals; exponentials stay exact)."""
    return sp.sympify(expr).subs(values or seed_parameters())


def infer_T_L(printed_zeros: list[str]) -> tuple[Ledger, list[tuple[str, float, float]]]:
    """Infer T_L from printed controller zeros z = (T_L/T)/(1 + T_L/T) (Case 2 and 3 G(z)).

    Each printed zero r, known to half a unit of its last digit, bounds
    T_L = T r/(1 - r) to an interval; returns the ledger and ``(printed, low, high)`` rows.
    """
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
