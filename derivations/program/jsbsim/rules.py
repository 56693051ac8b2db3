"""JSBSim's own discretizations of its linear components, each derived as a verified ledger.

JSBSim computes every linear flight-control component as a difference equation whose
coefficients it fixes, from the channel's frame time ``dt``, when the model loads
(``FGFCSComponent::FGFCSComponent`` reads ``dt = fcs->GetChannelDeltaT()``, the frame time
times the channel's ``execrate``; src/models/flight_control/FGFCSComponent.cpp).  The
formulas, as written in the JSBSim source (the git mirror of JSBSim-Team/jsbsim, master
0b688c80 of 2026-07-13, version 1.3.2.dev1; the installed jsbsim 1.3.3 is later, and has
pull request 1481's ``simulation/models/NAME/enabled`` properties, which that master lacks;
``tests/responses/test_jsbsim_proof.py`` confirms every formula against 1.3.3 itself):

==================  ==========================================================================
component           difference equation (x the input, y the output, n the frame)
==================  ==========================================================================
``lag_filter``      y_n = ca (x_n + x_{n-1}) + cb y_{n-1}, ca = dt C1/(2 + dt C1),
                    cb = (2 - dt C1)/(2 + dt C1)  (FGFilter.cpp, ``CalculateDynamicFilters``, eLag)
``lead_lag_filter`` y_n = ca x_n + cb x_{n-1} + cc y_{n-1}, ca = (2 C1 + dt C2)/d,
                    cb = (dt C2 - 2 C1)/d, cc = (2 C3 - dt C4)/d, d = 2 C3 + dt C4  (eLeadLag)
``washout_filter``  y_n = ca x_n - ca x_{n-1} + cb y_{n-1}, ca = 2/(2 + dt C1),
                    cb = (2 - dt C1)/(2 + dt C1)  (eWashout)
``second_order``    y_n = ca x_n + cb x_{n-1} + cc x_{n-2} - cd y_{n-1} - ce y_{n-2},
                    d = 4 C4 + 2 C5 dt + C6 dt^2, ca = (4 C1 + 2 C2 dt + C3 dt^2)/d,
                    cb = (2 C3 dt^2 - 8 C1)/d, cc = (4 C1 - 2 C2 dt + C3 dt^2)/d,
                    cd = (2 C6 dt^2 - 8 C4)/d, ce = (4 C4 - 2 C5 dt + C6 dt^2)/d  (eOrder2)
``pid``             I_n = I_{n-1} + Ki dt delta_n, D_n = (x_n - x_{n-1})/dt,
                    y_n = Kp x_n + I_n + Kd D_n (``type="standard"``: Kp (x_n + I_n + Kd D_n));
                    delta_n = x_n (``rect``), (x_n + x_{n-1})/2 (``trap``),
                    1.5 x_n - 0.5 x_{n-1} (``ab2``, and any other or no ``type``),
                    (23 x_n - 16 x_{n-1} + 5 x_{n-2})/12 (``ab3``)  (FGPID.cpp, ``FGPID::Run``)
``integrator``      a ``pid`` with Ki = C1 and ``trap`` unless C1 says otherwise
                    (FGFCS.cpp, ``FGFCS::Load``: "<integrator> is equivalent to <pid type="trap">")
actuator ``lag``    the lag filter's equation and coefficients (FGActuator.cpp, ``Lag`` and
                    ``InitializeLagCoefficients``)
sensor ``lag``      the same (FGSensor.cpp, constructor and ``Lag``)
``delay``           y_n = x_{n-D+1} for D = (unsigned int)(delay/dt) >= 1 (FGFCSComponent.cpp,
                    ``Delay``: a ring buffer of D whose index advances before it is read)
==================  ==========================================================================

Each ledger below takes JSBSim's equation as its premise, derives its z-domain transfer
function (shift theorem, zero initial values), and shows it equal, exactly, to the
transform its coefficients implement: the Tustin (bilinear) transform
s = (2/T)(z - 1)/(z + 1) of the filter's continuous transfer function; for the integrators,
weights that integrate over one frame the polynomial through the last inputs
(Adams-Bashforth), the seed's Eq. 9 G(z, Delta) at Delta = 1, 1/2 and 3/2, and the backward
difference for the derivative.  A cross-check iterates JSBSim's equation numerically and
compares it with the transfer function's impulse response.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from ...core.ledger import Ledger
from ...core.numeric import impulse_coefficients
from ...core.symbols import T, n, s, t, z

__all__ = ["lag_coefficients", "lead_lag_coefficients", "washout_coefficients", "second_order_coefficients",
           "INTEGRATOR_WEIGHTS", "DEFAULT_PID_INTEGRATOR", "INTEGRATOR_DEFAULT", "integrator_type",
           "filter_transfer", "pid_transfer", "tustin", "eq9", "rule_ledgers", "SOURCE", "CONTINUOUS",
           "FILTER_COEFFICIENTS"]

#: Where the formulas are read (the JSBSim git mirror's master; see the module docstring).
SOURCE = "JSBSim master 0b688c80 (1.3.2.dev1)"

C1, C2, C3, C4, C5, C6 = sp.symbols("C_1:7", real=True)
K_p, K_i, K_d = sp.symbols("K_p K_i K_d", real=True)
_x, _y = sp.IndexedBase("x"), sp.IndexedBase("y")
_X, _Y = sp.symbols("X Y")


def lag_coefficients(dt, c1):
    """(ca, cb) of ``lag_filter``, FGFilter.cpp ``CalculateDynamicFilters`` (eLag)."""
    denom = 2 + dt * c1
    return dt * c1 / denom, (2 - dt * c1) / denom


def lead_lag_coefficients(dt, c1, c2, c3, c4):
    """(ca, cb, cc) of ``lead_lag_filter`` (eLeadLag)."""
    denom = 2 * c3 + dt * c4
    return (2 * c1 + dt * c2) / denom, (dt * c2 - 2 * c1) / denom, (2 * c3 - dt * c4) / denom


def washout_coefficients(dt, c1):
    """(ca, cb) of ``washout_filter`` (eWashout)."""
    denom = 2 + dt * c1
    return 2 / denom, (2 - dt * c1) / denom


def second_order_coefficients(dt, c1, c2, c3, c4, c5, c6):
    """(ca, cb, cc, cd, ce) of ``second_order_filter`` (eOrder2)."""
    denom = 4 * c4 + 2 * c5 * dt + c6 * dt * dt
    return ((4 * c1 + 2 * c2 * dt + c3 * dt * dt) / denom, (2 * c3 * dt * dt - 8 * c1) / denom,
            (4 * c1 - 2 * c2 * dt + c3 * dt * dt) / denom, (2 * c6 * dt * dt - 8 * c4) / denom,
            (4 * c4 - 2 * c5 * dt + c6 * dt * dt) / denom)


#: The weights of x_n, x_{n-1}, x_{n-2} in one frame's integral increment, per integrator
#: type of FGPID::Run (``rect``, ``trap``, ``ab2``, ``ab3``).
INTEGRATOR_WEIGHTS = {
    "rect": (sp.Integer(1),),
    "trap": (sp.Rational(1, 2), sp.Rational(1, 2)),
    "ab2": (sp.Rational(3, 2), sp.Rational(-1, 2)),
    "ab3": (sp.Rational(23, 12), sp.Rational(-16, 12), sp.Rational(5, 12)),
}
#: A ``<ki>`` with no ``type`` (or one FGPID does not know) integrates by ``ab2``.
DEFAULT_PID_INTEGRATOR = "ab2"
#: ``<integrator>``'s default (FGFCS::Load adds ``type="trap"`` to its ``<c1>``).
INTEGRATOR_DEFAULT = "trap"


def integrator_type(attribute: str | None, default: str = DEFAULT_PID_INTEGRATOR) -> str:
    """FGPID's integrator for a ``<ki type=...>``: the named one, else (absent or unknown) AB2.

    ``<integrator>`` passes ``default="trap"``: FGFCS::Load adds ``type="trap"`` only where
    ``<c1>`` has no ``type``, so an unknown ``type`` there is AB2 too.
    """
    if attribute is None:
        return default
    return attribute if attribute in INTEGRATOR_WEIGHTS else DEFAULT_PID_INTEGRATOR


def tustin(G):
    """G(s) under the bilinear transform s = (2/T)(z - 1)/(z + 1)."""
    return sp.cancel(G.subs(s, 2 * (z - 1) / (T * (z + 1))))


def _solve_shift(equation):
    """Y/X of a difference equation in x_{n-k}, y_{n-k} (zero initial values: x_{n-k} -> z^-k X)."""
    shifts = {}
    for a in equation.atoms(sp.Indexed):
        k = sp.simplify(a.indices[0] - n)
        shifts[a] = (_X if a.base == _x else _Y) * z ** k
    Y = sp.solve(sp.Eq(equation.lhs.xreplace(shifts), equation.rhs.xreplace(shifts)), _Y)[0]
    return sp.cancel(Y / _X)


def _discrete(kind: str, k):
    """Y/X of a JSBSim filter from its coefficients ``k`` (ca, cb, ...), as FGFilter::Run uses them."""
    if kind == "lag":
        return k[0] * (z + 1) / (z - k[1])
    if kind == "lead_lag":
        return (k[0] * z + k[1]) / (z - k[2])
    if kind == "washout":
        return k[0] * (z - 1) / (z - k[1])
    if kind == "second_order":
        return (k[0] * z**2 + k[1] * z + k[2]) / (z**2 + k[3] * z + k[4])
    raise ValueError(f"unknown filter {kind!r}")


def filter_transfer(kind: str, dt=T, c=(C1, C2, C3, C4, C5, C6)):
    """The z-domain transfer function of a JSBSim filter at frame time ``dt``, coefficients ``c``."""
    name, count = _COEFFICIENTS[kind]
    return _discrete(kind, globals()[name](dt, *c[:count]))


def pid_transfer(integrator: str | None, kp=K_p, ki=K_i, kd=K_d, dt=T, standard: bool = False):
    """The z-domain transfer function of FGPID::Run (``integrator`` None: no ``<ki>``)."""
    integral = 0
    if integrator is not None:
        w = INTEGRATOR_WEIGHTS[integrator]
        integral = ki * dt * sum(q * z**-k for k, q in enumerate(w)) / (1 - 1 / z)
    derivative = kd * (1 - 1 / z) / dt
    return sp.cancel(kp * (1 + integral + derivative) if standard else kp + integral + derivative)


# --------------------------------------------------------------------------- ledgers

_JSB_EQUATIONS = {
    "lag": lambda ca: sp.Eq(_y[n], ca[0] * (_x[n] + _x[n - 1]) + ca[1] * _y[n - 1]),
    "lead_lag": lambda ca: sp.Eq(_y[n], ca[0] * _x[n] + ca[1] * _x[n - 1] + ca[2] * _y[n - 1]),
    "washout": lambda ca: sp.Eq(_y[n], ca[0] * _x[n] - ca[0] * _x[n - 1] + ca[1] * _y[n - 1]),
    "second_order": lambda ca: sp.Eq(_y[n], ca[0] * _x[n] + ca[1] * _x[n - 1] + ca[2] * _x[n - 2]
                                     - ca[3] * _y[n - 1] - ca[4] * _y[n - 2]),
}
CONTINUOUS = {
    "lag": C1 / (s + C1),
    "lead_lag": (C1 * s + C2) / (C3 * s + C4),
    "washout": s / (s + C1),
    "second_order": (C1 * s**2 + C2 * s + C3) / (C4 * s**2 + C5 * s + C6),
}
#: The symbols of the filters' coefficients in :data:`CONTINUOUS`, C1 ... C6.
FILTER_COEFFICIENTS = (C1, C2, C3, C4, C5, C6)
#: The coefficient function of each filter (looked up when used) and its number of C's.
_COEFFICIENTS = {"lag": ("lag_coefficients", 1), "lead_lag": ("lead_lag_coefficients", 4),
                 "washout": ("washout_coefficients", 1), "second_order": ("second_order_coefficients", 6)}
_NAMES = {"lag": "ca cb", "lead_lag": "ca cb cc", "washout": "ca cb", "second_order": "ca cb cc cd ce"}
#: Coefficient values of the numeric cross-check (a stable, well-damped instance of each).
_SAMPLE = {C1: sp.Rational(3, 2), C2: sp.Rational(7, 2), C3: sp.Integer(2), C4: sp.Integer(1),
           C5: sp.Rational(9, 5), C6: sp.Integer(4), T: sp.Rational(1, 20),
           K_p: sp.Rational(1, 2), K_i: sp.Rational(3, 10), K_d: sp.Rational(1, 20)}
_FRAMES = 30


def _iterate(equation, frames: int, values: dict) -> np.ndarray:
    """y_0 ... y_{frames-1} of a difference equation driven by a unit impulse at n = 0."""
    eq = equation.rhs.xreplace({k: sp.Float(v, 30) for k, v in values.items()})
    atoms = sorted(eq.atoms(sp.Indexed), key=sp.default_sort_key)
    f = sp.lambdify(atoms, eq, modules="math", dummify=True)
    xs, ys = np.zeros(frames), np.zeros(frames)
    xs[0] = 1.0

    def at(a, k):
        j = k + int(a.indices[0] - n)
        return 0.0 if j < 0 else (xs if a.base == _x else ys)[j]

    for k in range(frames):
        ys[k] = float(f(*[at(a, k) for a in atoms]))
    return ys


def _filter_ledger(kind: str) -> Ledger:
    name, count = _COEFFICIENTS[kind]
    make = globals()[name]
    cs = (C1, C2, C3, C4, C5, C6)[:count]
    names = sp.symbols(_NAMES[kind])
    L = Ledger(f"JSBSim {kind.replace('_', '-')} filter: its difference equation and z-domain form",
               f"{SOURCE}: src/models/flight_control/FGFilter.cpp")
    coefficients = make(T, *cs)
    equation = _JSB_EQUATIONS[kind](names)
    L.given(f"FGFilter::Run computes the {kind.replace('_', '-')} filter so, its coefficients fixed by "
            "CalculateDynamicFilters from the channel's frame time $T$ (dt)",
            "FGFilter.cpp, FGFilter::Run and CalculateDynamicFilters",
            [equation] + [sp.Eq(q, v, evaluate=False) for q, v in zip(names, coefficients)])
    H = _solve_shift(equation)
    closed = _discrete(kind, names)
    L.step("its z-transform, zero initial values ($x_{n-k} \\to z^{-k}X$): $H(z) = Y/X$",
           "shift theorem", sp.Eq(sp.Symbol("H(z)"), closed), sp.Eq(sp.Symbol("H(z)"), H))
    at_coefficients = sp.cancel(closed.subs(dict(zip(names, coefficients))))
    L.step(f"with JSBSim's coefficients it is the Tustin transform $s = (2/T)(z-1)/(z+1)$ of "
           f"${sp.latex(CONTINUOUS[kind])}$, exactly", "bilinear transform",
           sp.Eq(sp.Symbol("H(z)"), at_coefficients), sp.Eq(sp.Symbol("H(z)"), tustin(CONTINUOUS[kind])))
    values = dict(_SAMPLE)
    numeric = equation.subs({q: v.subs(values) for q, v in zip(names, coefficients)})
    L.cross_check("JSBSim's equation iterated against the transfer function's impulse response",
                  "FGFilter::Run", at_coefficients,
                  impulse_coefficients(at_coefficients.subs(values), _FRAMES),
                  _iterate(numeric, _FRAMES, {}), "series",
                  f"{_FRAMES} frames at T = 1/20 s, C = (3/2, 7/2, 2, 1, 9/5, 4) (relative to the largest "
                  "response, at least 1)", floor=1.0)
    return L


def _lagrange_weights(k: int, lo, hi):
    """The weights of x_n ... x_{n-k+1} in (1/T) times the integral over [lo, hi] of the
    polynomial through (0, x_n), (-T, x_{n-1}), ...: over [0, T], Adams-Bashforth of order k
    (k = 1: the rectangle of x_n); k = 2 over [-T, 0], the trapezoid."""
    nodes = [-j * T for j in range(k)]
    weights = []
    for j in range(k):
        basis = sp.prod([(t - q) / (nodes[j] - q) for i, q in enumerate(nodes) if i != j])
        weights.append(sp.simplify(sp.integrate(basis, (t, lo, hi)) / T))
    return tuple(weights)


def eq9(delta):
    """The seed's Eq. 9 as printed, G(z, Delta) = T[Delta z + (1 - Delta)]/(z - 1): the
    integrator of Table 1's family (tests/program/jsbsim/test_jsbsim_rules.py checks it is the seed's)."""
    return T * (delta * z + (1 - delta)) / (z - 1)


def _pid_ledger() -> Ledger:
    L = Ledger("JSBSim PID and integrator: difference equations and z-domain forms",
               f"{SOURCE}: src/models/flight_control/FGPID.cpp, src/models/FGFCS.cpp")
    I, D, dl = sp.IndexedBase("I"), sp.IndexedBase("D"), sp.Symbol("delta_n")
    L.given("FGPID::Run: the integral grows by $K_i T \\delta_n$ each frame, the derivative is the backward "
            "difference, the output their sum with $K_p x_n$ ($K_p(x_n + I_n + K_d D_n)$ for type standard)",
            "FGPID.cpp, FGPID::Run",
            [sp.Eq(I[n], I[n - 1] + K_i * T * dl), sp.Eq(D[n], (_x[n] - _x[n - 1]) / T),
             sp.Eq(_y[n], K_p * _x[n] + I[n] + K_d * D[n])])
    increments = {"rect": _x[n], "trap": (_x[n] + _x[n - 1]) / 2, "ab2": sp.Rational(3, 2) * _x[n] - _x[n - 1] / 2,
                  "ab3": (23 * _x[n] - 16 * _x[n - 1] + 5 * _x[n - 2]) / 12}
    L.given("$\\delta_n$ per integrator type: rect, trap, ab2 (also any other or no type on <ki>), ab3; "
            "<integrator> is a pid with $K_i = C_1$, trap by default",
            "FGPID.cpp, FGPID::FGPID and FGPID::Run; FGFCS.cpp, FGFCS::Load",
            [sp.Eq(sp.Symbol(f"delta_{{{k}}}"), v) for k, v in increments.items()])
    for kind, order in (("rect", 1), ("trap", 2), ("ab2", 2), ("ab3", 3)):
        weights = INTEGRATOR_WEIGHTS[kind]
        expected = _lagrange_weights(order, -T, 0) if kind == "trap" else _lagrange_weights(order, 0, T)
        where = ("the rectangle of $x_n$ over one frame" if kind == "rect" else
                 "the trapezoid between $x_{n-1}$ and $x_n$" if kind == "trap" else
                 f"Adams-Bashforth of order {order}: the polynomial through the last {order} inputs, "
                 "integrated over the next frame")
        L.step(f"{kind}: the weights of $x_n, x_{{n-1}}, \\dots$ are {where}", "Lagrange interpolation",
               list(weights), list(expected))
    for kind, delta in (("rect", 1), ("trap", sp.Rational(1, 2)), ("ab2", sp.Rational(3, 2))):
        integral = pid_transfer(kind, 0, K_i, 0)
        L.step(f"{kind}: the integral part is the seed's Eq. 9 $G(z, \\Delta)$ at $\\Delta = {sp.latex(delta)}$, "
               "times $K_i$", "Eq. 9; FGPID::Run", sp.Eq(sp.Symbol(f"H_{{{kind}}}(z)"), integral),
               sp.Eq(sp.Symbol(f"H_{{{kind}}}(z)"), sp.cancel(K_i * eq9(delta))))
    L.step("trap: the integral part is the Tustin transform of $K_i/s$", "bilinear transform",
           sp.Eq(sp.Symbol("H_{trap}(z)"), pid_transfer("trap", 0, K_i, 0)),
           sp.Eq(sp.Symbol("H_{trap}(z)"), tustin(K_i / s)))
    L.step("rect: the integral part is the backward difference $s = (z-1)/(Tz)$ of $K_i/s$, and so is the "
           "derivative of $K_d s$", "backward Euler",
           [pid_transfer("rect", 0, K_i, 0), pid_transfer(None, 0, 0, K_d)],
           [sp.cancel((K_i / s).subs(s, (z - 1) / (T * z))), sp.cancel((K_d * s).subs(s, (z - 1) / (T * z)))])
    ab3 = pid_transfer("ab3", K_p, K_i, K_d)
    equations = [sp.Eq(I[n], I[n - 1] + K_i * T * increments["ab3"]),
                 sp.Eq(_y[n], K_p * _x[n] + I[n] + K_d * (_x[n] - _x[n - 1]) / T)]
    shifted = {I[n]: sp.Symbol("I_z"), I[n - 1]: sp.Symbol("I_z") / z}
    for k in range(3):
        shifted[_x[n - k]] = _X * z**-k
    Iz = sp.solve(equations[0].lhs.xreplace(shifted) - equations[0].rhs.xreplace(shifted), sp.Symbol("I_z"))[0]
    Yz = equations[1].rhs.xreplace(shifted).subs(sp.Symbol("I_z"), Iz)
    L.step("ab3 with $K_p$ and $K_d$: the transfer function of the whole PID", "shift theorem",
           sp.Eq(sp.Symbol("H_{ab3}(z)"), ab3), sp.Eq(sp.Symbol("H_{ab3}(z)"), sp.cancel(Yz / _X)))
    values = dict(_SAMPLE)
    iterated = _iterate_pid(values)
    L.cross_check("the default (ab2) PID iterated frame by frame against its transfer function's impulse response",
                  "FGPID::Run", pid_transfer("ab2"),
                  impulse_coefficients(pid_transfer("ab2").subs(values), _FRAMES), iterated, "series",
                  f"{_FRAMES} frames at T = 1/20 s, Kp = 1/2, Ki = 3/10, Kd = 1/20 (relative to the largest "
                  "response, at least 1)", floor=1.0)
    return L


def _iterate_pid(values) -> np.ndarray:
    """FGPID::Run's statements (ab2) executed in floats, driven by a unit impulse."""
    kp, ki, kd, dt = (float(values[q]) for q in (K_p, K_i, K_d, T))
    total, previous, out = 0.0, 0.0, []
    for k in range(_FRAMES):
        x = 1.0 if k == 0 else 0.0
        d = (x - previous) / dt
        total += ki * dt * (1.5 * x - 0.5 * previous)
        out.append(kp * x + total + kd * d)
        previous = x
    return np.array(out)


def _lag_shared_ledger() -> Ledger:
    L = Ledger("JSBSim actuator and sensor lags: the lag filter's coefficients",
               f"{SOURCE}: src/models/flight_control/FGActuator.cpp, FGSensor.cpp")
    lag = sp.Symbol("lag", positive=True)
    actuator = (T * lag / (2 + T * lag), (2 - T * lag) / (2 + T * lag))
    L.given("FGActuator::InitializeLagCoefficients and FGSensor's constructor: $ca = T\\,lag/(2 + T\\,lag)$, "
            "$cb = (2 - T\\,lag)/(2 + T\\,lag)$; Lag(): $y_n = ca(x_n + x_{n-1}) + cb\\,y_{n-1}$",
            "FGActuator.cpp, FGSensor.cpp", [sp.Eq(sp.Symbol("ca"), actuator[0]), sp.Eq(sp.Symbol("cb"), actuator[1])])
    L.step("the same coefficients as the lag filter's with $C_1 = lag$: the Tustin transform of $lag/(s + lag)$",
           "FGFilter.cpp, eLag", list(actuator), list(lag_coefficients(T, lag)))
    return L


def _delay_ledger() -> Ledger:
    L = Ledger("JSBSim component delay: a ring buffer of D, D - 1 frames late",
               f"{SOURCE}: src/models/flight_control/FGFCSComponent.cpp")
    D = sp.Symbol("D", positive=True, integer=True)
    L.given("FGFCSComponent::Delay: output_array[index] = Output; index advances modulo D; Output = "
            "output_array[index]: the slot written D - 1 runs before (D = 1 returns the value just stored); "
            "D = (unsigned int)(delay/dt) for type time (the default), the delay itself for type frames",
            "FGFCSComponent.cpp, Delay", sp.Eq(_y[n], _x[n - D + 1]))
    L.step("its z-transform, zero initial values", "shift theorem", sp.Eq(sp.Symbol("H(z)"), z**(1 - D)),
           sp.Eq(sp.Symbol("H(z)"), _solve_shift(sp.Eq(_y[n], _x[n - D + 1]))))
    return L


def rule_ledgers() -> list[Ledger]:
    """One verified ledger per linear component type (the module docstring's table)."""
    return ([_filter_ledger(kind) for kind in ("lag", "lead_lag", "washout", "second_order")]
            + [_pid_ledger(), _lag_shared_ledger(), _delay_ledger()])
