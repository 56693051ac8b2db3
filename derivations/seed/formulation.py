"""Section II.D: the formulation procedure applied by hand to subroutine CONTROL (Fig. 10).

Rules (a)-(d) label frame inputs n and the frame's computations n+1; the z-transform
by the labels (n+1 -> z, n -> z^0) gives the z-domain equations, and a linear solve the
controller's transfer function G_1(z).  This is the hand route the translator
(:mod:`derivations.loops.translate` pipeline) must reproduce mechanically.
"""
from __future__ import annotations

import sympy as sp

from .hand_equations import controller_G1
from ..core.ledger import Ledger
from ..core.symbols import T, n, z
from .symbols import K, T_L

__all__ = ["control_ledger", "SIGNALS"]

e, ehat, ep, dTc, dc, d = (sp.IndexedBase(name) for name in ("e", r"\hat{e}", "e_p", r"\delta_{T_c}", "d_c", "d"))
#: z-domain signals of CONTROL, named as the report names them.
SIGNALS = dict(zip(("e", "ehat", "ep", "dTc", "dc", "d"),
                   sp.symbols(r"e \hat{e} e_p \delta_{T_c} d_c d")))


def control_ledger() -> Ledger:
    """Fig. 10 -> difference equations -> z-domain -> G_1(z) = delta_Tc/(d_c - d)."""
    S = SIGNALS
    ledger = Ledger("CONTROL by the rules of Sec. II.D", "Fig. 10; rules (a)-(d); Case 1 text")
    ledger.given("difference equations: inputs and last frame's values are n, this frame's computations n+1",
                 "rules (a)-(c)", [
                     sp.Eq(e[n + 1], dc[n] - d[n]),
                     sp.Eq(ehat[n + 1], (e[n + 1] - ep[n]) / T),
                     sp.Eq(ep[n + 1], e[n + 1]),
                     sp.Eq(dTc[n + 1], K * (T_L * ehat[n + 1] + e[n + 1]))])
    equations = [
        sp.Eq(z * S["e"], S["dc"] - S["d"]),
        sp.Eq(z * S["ehat"], (z * S["e"] - S["ep"]) / T),
        sp.Eq(z * S["ep"], z * S["e"]),
        sp.Eq(z * S["dTc"], K * (T_L * z * S["ehat"] + z * S["e"]))]
    ledger.given("z-transform by the labels: $n+1 \\to z$, $n \\to z^0$", "Sec. II.D step 2", equations)
    unknowns = [S["e"], S["ehat"], S["ep"], S["dTc"]]
    G1 = sp.Function("G_1")(z)
    # Two eliminations (sympy's solve and Gauss-Jordan linsolve) must give the same ratio.
    by_solve = sp.solve(equations, unknowns, dict=True)[0][S["dTc"]]
    by_linsolve = next(iter(sp.linsolve(equations, unknowns)))[3]
    ratio = sp.cancel(by_solve.subs(S["d"], 0) / S["dc"])
    ledger.step("solve the linear z-domain equations for $\\delta_{T_c}/(d_c - d)$", "Sec. II.D step 2",
                sp.Eq(G1, ratio), sp.Eq(G1, by_linsolve.subs(S["d"], 0) / S["dc"]))
    ledger.step("factor as the report prints it", "Case 1, G_1",
                sp.Eq(G1, controller_G1()), sp.Eq(G1, ratio))
    return ledger
