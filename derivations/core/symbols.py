"""The report's symbols, defined once with their assumptions (List of Symbols, p. vii).

Exact work uses these symbols and rationals; floats appear only at the numeric
boundary (:mod:`derivations.seed.parameters`).
"""
import sympy as sp

__all__ = ["n", "t", "s", "z", "p", "T", "a", "K", "T_L", "Z_w", "Z_dT", "Delta", "omega",
           "LATEX_NAMES"]

#: The frame index n of the difference equations (Sec. II.D rule (a): x_n, x_{n+1}).
n = sp.Symbol("n", integer=True)
#: Continuous time t, s; positive because every use is after the start: the step response
#: f(t) for t > 0 (residues of F(s) e^{st}), the equations of motion, the time within a frame.
t = sp.Symbol("t", positive=True)

#: Laplace variable and the discrete transform variable z = e^{sT}.
s = sp.Symbol("s")
z = sp.Symbol("z")
#: Case 4's p = z^6 (common period of the 3:2 frame ratio); kept for the multirate work.
p = sp.Symbol("p")

#: Frame time (sampling period) T, s.
T = sp.Symbol("T", positive=True)
#: Engine response constant a, 1/s.
a = sp.Symbol("a", positive=True)
#: Gain in the flight control computer.
K = sp.Symbol("K", positive=True)
#: Lead time constant of the controller, drawn only in Fig. 6.
T_L = sp.Symbol("T_L", positive=True)
#: Aerodynamic heave damping derivative and throttle control derivative.
Z_w = sp.Symbol("Z_w", real=True)
Z_dT = sp.Symbol("Z_deltaT", real=True)
#: Numerical advance ratio (Eq. 9).
Delta = sp.Symbol("Delta", real=True)
#: Frequency, rad/s.
omega = sp.Symbol("omega", positive=True)

#: How the report writes the symbols whose names sympy cannot spell on its own.
LATEX_NAMES = {Z_dT: r"Z_{\delta_T}", T_L: r"T_{L}", Delta: r"\Delta"}
