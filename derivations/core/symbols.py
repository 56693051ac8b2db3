"""The method's symbols, defined once with their assumptions (List of Symbols, p. vii).

These are the procedure's own (frame index, time, s, z, frame time, advance ratio, frequency);
the central example's parameters (a, K, T_L, Z_w, Z_deltaT) are the seed's,
:mod:`derivations.seed.symbols`.  Exact work uses symbols and rationals; floats appear only at
the numeric boundary.
"""
import sympy as sp

__all__ = ["n", "t", "s", "z", "p", "T", "Delta", "omega", "LATEX_NAMES"]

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
#: Numerical advance ratio (Eq. 9).
Delta = sp.Symbol("Delta", real=True)
#: Frequency, rad/s.
omega = sp.Symbol("omega", positive=True)

#: How the report writes the symbol names sympy cannot spell on its own, by name: the seed's
#: Z_deltaT, or a configuration's symbol of that name, is Z_{\delta_T} whatever its assumptions.
LATEX_NAMES = {"Z_deltaT": r"Z_{\delta_T}", "T_L": r"T_{L}", "Delta": r"\Delta"}
