"""The seed's own hand-derived z-domain transfer functions, entered as printed.

These are the foundation's reference route for Cases 1-3 (Section II.D, Tables 11 and
14, "after making substitutions"): each factor is typed from the report, then the
translator (which derives them from the FORTRAN text) must reproduce them exactly.
"""
import sympy as sp

from ..core.symbols import T, z

from .symbols import K, T_L, Z_dT, Z_w, a

__all__ = ["controller_G1", "engine_case2", "engine_case3", "aero", "adams", "trapezoidal",
           "G_case2", "G_case3"]


def controller_G1():
    """delta_Tc/(d_c - d) of subroutine CONTROL (Sec. II.D; Case 1 text; Tables 11, 14)."""
    return K * (T_L / T + 1) * (z - (T_L / T) / (1 + T_L / T)) / z**2


def engine_case2():
    """delta_T/delta_Tc of ENGINE when DELTC is computed in the same frame (Table 11)."""
    return (1 - sp.exp(-a * T)) * z / (z - sp.exp(-a * T))


def engine_case3():
    """delta_T/delta_Tc of ENGINE when DELTC comes from the other computer's last frame (Table 14)."""
    return (1 - sp.exp(-a * T)) / (z - sp.exp(-a * T))


def aero():
    """d''/delta_T of AERO with SMART's Adams-Bashforth rate feedback (Tables 11, 14)."""
    return -Z_dT * z * (z - 1) / (z * (z - 1) - Z_w * T / 2 * (3 * z - 1))


def adams():
    """d'/d'' of SMART's second-order Adams integration (Tables 11, 14)."""
    return T / 2 * (3 * z - 1) / (z - 1)


def trapezoidal():
    """d/d' of SMART's trapezoidal integration (Tables 11, 14)."""
    return T / 2 * (z + 1) / (z - 1)


def G_case2():
    """Case 2 open loop G(z) = d/(d_c - d), the product printed after Table 11."""
    return controller_G1() * engine_case2() * aero() * adams() * trapezoidal()


def G_case3():
    """Case 3 open loop G(z) = G_2^T M_0^T G_1^T, the product printed after Table 14."""
    return controller_G1() * engine_case3() * aero() * adams() * trapezoidal()
