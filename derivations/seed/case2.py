"""Case 2: controller and plant simulated in a single digital computer (Table 9, Fig. 16).

The open loop is the product printed after Table 11, in which ENGINE uses the DELTC
computed in the same frame; the loop closes on d from the previous frame.
"""
from .case_result import CaseResult
from .digital_loop import derive_unity_loop
from .hand_equations import adams, aero, controller_G1, engine_case2, trapezoidal

__all__ = ["derive", "FACTORS"]

FACTORS = [(r"\frac{\delta_{T_c}}{d_c - d}", controller_G1()), (r"\frac{\delta_T}{\delta_{T_c}}", engine_case2()),
           (r"\frac{\ddot{d}}{\delta_T}", aero()), (r"\frac{\dot{d}}{\ddot{d}}", adams()),
           (r"\frac{d}{\dot{d}}", trapezoidal())]


def derive() -> CaseResult:
    """Case 2's G(z) and G/(1+G) (after Table 11)."""
    return derive_unity_loop("case2", "Case 2", FACTORS, "Table 11, 'after making substitutions'")
