"""The central example's symbols (List of Symbols, p. vii), with their assumptions.

A configuration that names one of them as a parameter's ``symbol`` (``K``, ``T_L``, ``a``, ``Z_w``,
``Z_deltaT``) is given a symbol of that name with these assumptions by the configuration reader
(:data:`derivations.program.config_parameters.REPORT_NAMES`), and sympy's symbols are equal by
name and assumptions: the seed's derivations and its configurations' translations meet on them.
"""
import sympy as sp

__all__ = ["a", "K", "T_L", "Z_w", "Z_dT"]

#: Engine response constant a, 1/s.
a = sp.Symbol("a", positive=True)
#: Gain in the flight control computer.
K = sp.Symbol("K", positive=True)
#: Lead time constant of the controller, drawn only in Fig. 6.
T_L = sp.Symbol("T_L", positive=True)
#: Aerodynamic heave damping derivative and throttle control derivative.
Z_w = sp.Symbol("Z_w", real=True)
Z_dT = sp.Symbol("Z_deltaT", real=True)
