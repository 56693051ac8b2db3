"""Case 3: plant simulated, controlled by a second computer, frame times common (Table 12).

As Case 2 but ENGINE receives DELTC from the control computer's previous frame (Table 13
note), which puts one more z in the denominator: G = G_2^T M_0^T G_1^T (after Table 14).
"""
from .case_result import CaseResult
from .digital_loop import derive_unity_loop
from .hand_equations import adams, aero, controller_G1, engine_case3, trapezoidal

__all__ = ["derive", "FACTORS"]

FACTORS = [(r"\frac{\delta_{T_c}}{d_c - d}", controller_G1()), (r"\frac{\delta_T}{\delta_{T_c}}", engine_case3()),
           (r"\frac{\ddot{d}}{\delta_T}", aero()), (r"\frac{\dot{d}}{\ddot{d}}", adams()),
           (r"\frac{d}{\dot{d}}", trapezoidal())]


def derive() -> CaseResult:
    """Case 3's G(z) and G/(1+G) (after Table 14)."""
    return derive_unity_loop("case3", "Case 3", FACTORS, "Table 14, 'after making substitutions'")
