"""Case 4's lifted loop: A^T and B^T of the mixed-domain expression, and its closed-loop poles.

Fig. 24 is lost in the transcription; the loop is assembled from the elements of
:mod:`derivations.seed.case4` and the timing of issue 11 item 3.  Per common period T, with
lifted vectors of the values each computer writes (D: the 8400's two d values, at 0 and T/2)
and reads (d_c read by the 1819 at 0, T/3, 2T/3):

    Delta_Tc = L_1 (D_c - B_83 D)        L_1: the 1819's CONTROL, [W_3* G_1 W_3]^T (translator's G_1)
    D        = L_S B_18 Delta_Tc          L_S: the 8400's chain, [W_2* z_2^-1 G_2 G_3 G_4 G_5 W_2]^T

with B_83 = (W_3* M_2 W_2)^T and B_18 = (W_2* M_3 W_3)^T the buffer registers.  Hence

    A^T D = B^T D_c,   A^T = I + L_S B_18 L_1 B_83 (2 x 2),   B^T = L_S B_18 L_1 (2 x 3),

the matrices of the seed's d/d_c = (M_2 W_2/T) [A^T]^{-1} B^T W_3* (Sec. III, Case 4).  The
translator's elements are used (each computer reads at frame start, its results are written
at the next frame start), so each computer's frame delay appears once.  L_S is the product of
the lifts of the 8400's elements (lifting a single-rate chain is a homomorphism), checked
against the lift of the translator's whole-computer d/delta_Tc at numeric values.

Closed-loop poles: the roots in p of det A^T's numerator (:func:`closed_loop_poles`), and,
independently, the eigenvalues of the one-period state map of the two computers stepped
tick by tick at T/6 with the same convention (:func:`period_map_poles`).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import sympy as sp
from scipy import signal

from ..core.agreement import ordered, paired
from ..core.errors import DerivationError
from ..core.ledger import Ledger
from ..core.symbols import T, p, z
from ..core.numeric import coefficients, compiled
from ..responses.lifted import characteristic_roots
from ..transforms.vector_switch import lifted_residues
from . import case4
from .case4 import b1, b2, z2
from .sources import builtin_configuration

__all__ = ["VALUES", "numeric_values", "lifted_loop", "open_loop_denominator", "closed_loop_poles", "period_map_poles", "verified_loop"]

#: Case 3's parameter values (configs/case3.toml) with the common period T = 150 ms.
VALUES = {**{k: v for k, v in builtin_configuration("case3").values.items() if k != T}, T: sp.Rational(3, 20)}


def numeric_values() -> dict:
    """VALUES with b_1, b_2 (the poles of G_3, b_1 > b_2) in 30 digits."""
    sums = {k: v.subs(VALUES) for k, v in case4.element("G3").extra["sums"].items()}
    r = sorted(sp.Poly(z2**2 - sums["b_1 + b_2"] * z2 + sums["b_1 b_2"], z2).nroots(n=30), key=float)
    return {**VALUES, b1: r[1], b2: r[0]}


@lru_cache(maxsize=None)
def lifted_loop() -> tuple[Ledger, sp.Matrix, sp.Matrix]:
    """(ledger, A^T, B^T), exact in the report's symbols and b_1, b_2."""
    ledger = Ledger("Case 4: $A^T$ and $B^T$ of the lifted loop", "Sec. III, Case 4; Fig. 24 (lost); issue 11 item 3")
    L1 = ledger.given("$L_1 = [W_3^* G_1 W_3]^T$, the translator's CONTROL at $T/3$", "Case 4 (3)",
                      case4.element("G1").lifted_translated)
    delay = ledger.given("$D_2 = [W_2^* z_2^{-1} W_2]^T$: the 8400's frame read delay", "Case 4 (4); Sec. II.D",
                         lifted_residues(1 / z2, 2, z2, p))
    LS = delay
    for k in ("G2", "G3", "G4", "G5"):
        LS = LS * case4.element(k).lifted
    B83 = ledger.given("$B_{83} = (W_3^* M_2 W_2)^T$", "Case 4 (1)", case4.buffer_register(2, 3)[2])
    B18 = ledger.given("$B_{18} = (W_2^* M_3 W_3)^T$", "Case 4 (2)", case4.buffer_register(3, 2)[2])
    BT, AT = LS * B18 * L1, sp.eye(2) + LS * B18 * L1 * B83
    # The products are assembled, not simplified (a gcd over the exponentials takes minutes),
    # and their entries (about 2,300 characters each) are recorded by their structure; the
    # assembly is verified by the independent period-map route (:func:`verified_loop`) and by
    # the simulator (derivations.seed.case4_response).
    M = sp.MatrixSymbol
    names = {"L_S": M("L_S", 2, 2), "L_1": M("L_1", 3, 3), "B_18": M("B_{18}", 2, 3), "B_83": M("B_{83}", 3, 2)}
    ledger.given("$L_S$, the 8400's chain: its read delay $D_2$ times the lifts $L_k = [W_2^* G_k W_2]^T$, "
                 "$k = 2 \\ldots 5$ (entries not printed: their products are long)", "Case 4 (4)-(6)",
                 sp.Eq(names["L_S"], sp.MatMul(*[M(q, 2, 2) for q in ("D_2", "L_2", "L_3", "L_4", "L_5")]),
                       evaluate=False))
    ledger.given("$B^T$, assembled from the elements (entries not printed)", "Case 4, mixed-domain expression",
                 sp.Eq(M("B^{T}", 2, 3), names["L_S"] * names["B_18"] * names["L_1"], evaluate=False))
    ledger.given("$A^T$, assembled from the elements (entries not printed)", "Case 4, mixed-domain expression",
                 sp.Eq(M("A^{T}", 2, 2), sp.Identity(2) + names["L_S"] * names["B_18"] * names["L_1"] * names["B_83"],
                       evaluate=False))
    return ledger, AT, BT


def open_loop_denominator(values: dict) -> sp.Poly:
    """Delta(p) = prod (p - q^n) over the poles q of each computer's translator transfer
    function (G_1 at T/3, n = 3; the 8400's d/delta_Tc at T/2, n = 2): the resultant
    res_z(den(z), p - z^n), the lifted loop's open-loop characteristic polynomial."""
    out = sp.Integer(1)
    for config, name, n in (("case4_control", "G1", 3), ("case4_sim", "chain", 2)):
        G = case4._translation(config).transfer_functions[name].subs({**values, T: values[T] / n})
        den = sp.fraction(sp.cancel(sp.together(sp.N(G, 30))))[1]
        lead = sp.Poly(den, z).LC()
        out *= sp.resultant(sp.Poly(den / lead, z), sp.Poly(p - z**n, z))
    return sp.Poly(sp.expand(out), p)


def closed_loop_poles(values: dict | None = None) -> np.ndarray:
    """Roots in p of chi(p) = det A^T(p) Delta(p), the closed-loop characteristic polynomial
    (:func:`derivations.responses.lifted.characteristic_roots`: det A^T sampled on a circle,
    chi's coefficients by FFT, the vanishing of those above Delta's degree checked)."""
    values = numeric_values() if values is None else values
    _, AT, _ = lifted_loop()
    e = [[compiled(AT[i, k], p, values=values) for k in range(2)] for i in range(2)]
    delta = np.array([complex(c) for c in open_loop_denominator(values).all_coeffs()])
    return characteristic_roots(lambda q: e[0][0](q) * e[1][1](q) - e[0][1](q) * e[1][0](q), delta)


def _state_space(G, var, values):
    num, den = coefficients(G.subs(values), var)
    return signal.tf2ss(num, den)


def period_map_poles(values: dict | None = None) -> np.ndarray:
    """Eigenvalues of the map of the two computers' states over one period T (d_c = 0).

    Each computer is its translator transfer function at its own frame time as a state space
    (x' = A x + B u, written output y = C x: strictly proper, so a frame's output is its
    state at frame start).  Ticks of T/6: the 1819 starts frames at ticks 0, 2, 4, the 8400 at
    0, 3; at a tick every computer starting a frame first writes y = C x, then reads the
    other's register and steps its state (issue 11 item 3).
    """
    values = numeric_values() if values is None else values
    frame = lambda n: {**values, T: values[T] / n}
    G1 = case4._translation("case4_control").transfer_functions["G1"]
    chain = case4._translation("case4_sim").transfer_functions["chain"]
    A1, B1, C1, D1 = _state_space(G1, z, frame(3))
    A2, B2, C2, D2 = _state_space(chain, z, frame(2))
    if np.any(D1) or np.any(D2):
        raise ValueError("a computer's transfer function must be strictly proper (its output written next frame)")
    n1, n2 = A1.shape[0], A2.shape[0]
    columns = []
    for j in range(n1 + n2):
        x = np.zeros(n1 + n2)
        x[j] = 1.0
        x1, x2 = x[:n1].copy(), x[n1:].copy()
        reg_dtc, reg_d = 0.0, 0.0
        for tick in range(6):
            fcc, sim = tick % 2 == 0, tick % 3 == 0
            if fcc:
                reg_dtc = float((C1 @ x1)[0])
            if sim:
                reg_d = float((C2 @ x2)[0])
            if fcc:
                x1 = A1 @ x1 + B1[:, 0] * (0.0 - reg_d)
            if sim:
                x2 = A2 @ x2 + B2[:, 0] * reg_dtc
        columns.append(np.concatenate([x1, x2]))
    return np.linalg.eigvals(np.array(columns).T)


@lru_cache(maxsize=None)
def verified_loop() -> tuple[Ledger, sp.Matrix, sp.Matrix, np.ndarray]:
    """:func:`lifted_loop` with its closed-loop poles cross-checked against the period map.

    The two routes' poles are paired by assignment (:func:`~derivations.core.agreement.paired`).
    Those of modulus above 1e-3 (the loop's dynamics) must agree normwise to the eigenvalues'
    tolerance; the cluster at p ~ 0 (the frame delays, a multiple root, ill-conditioned in the
    FFT route) to 1e-5 absolute.
    """
    ledger, AT, BT = lifted_loop()
    lifted, stepped = np.asarray(closed_loop_poles(), dtype=complex), np.asarray(period_map_poles(), dtype=complex)
    if lifted.shape != stepped.shape:
        raise DerivationError(f"Case 4: {len(lifted)} poles from det A^T, {len(stepped)} from the period map")
    stepped, lifted = paired(stepped, lifted)
    big = np.abs(stepped) > 1e-3
    if np.any(np.abs(lifted[~big] - stepped[~big]) > 1e-5):
        raise DerivationError("Case 4: the poles near p = 0 disagree between det A^T and the period map")
    ledger.cross_check("closed-loop poles: roots of $\\det A^T(p)\\,\\Delta(p)$, against the eigenvalues of the "
                       "two computers' state map over one period (ticks of $T/6$, writes before reads)",
                       "issue 11 items 3, 4", sp.Matrix([complex(r) for r in lifted[big]]),
                       lifted[big], stepped[big], "eigenvalues", "one-period state map")
    return ledger, AT, BT, ordered(stepped)
