"""JSBSim's flight-control components as program statements, linearized about an operating point.

Each component becomes the statements JSBSim executes for it every time its channel runs
(the difference equations of :mod:`derivations.program.jsbsim.rules`, with the channel's
frame time), in the program's names: its input read as the property stands when it runs
(an ``<input>`` written ``-name`` is negated, FGPropertyValue), its internal memory
(``PreviousInput1`` ...) as variables of its own, and its output property (and every
``<output>``) assigned.  Statements are the small-signal program: the part linear in the
signals about the operating point.  Constants -- biases, the operating point's own
values, a saturated output's bound -- set the operating point, not the response, and are
left out by superposition.

The nonlinear parts are linearized about the operating point, each recorded as a
:class:`Linearized` with the slope taken and the range of its input over which it holds:

* ``<clipto>`` (FGFCSComponent::Clip): slope 1 strictly inside [min, max], 0 at a bound
  (saturated); a filter's recursion runs unclipped (FGFilter::Run stores its output before
  ``Clip``), so only the output property is clipped;
* actuator rate limit (FGActuator::RateLimit): slope 1, while the input's rate stays
  within the limit (a sinusoid of amplitude A at w rad/s: A w below it);
* actuator ``hysteresis_width`` w (FGActuator::Hysteresis): slope 1, the tracking branch,
  which holds for input amplitudes large against w/2 (the output stays within w/2 of the
  input); an input that moves less than w does not move the output at all;
* actuator ``deadband_width``, ``<deadband>`` (FGDeadBand::Run): 0 inside the band, the
  gain outside, as the input at the operating point lies;
* ``<switch>`` (FGSwitch::Run): the branch its tests choose at the operating point, while
  the tested properties keep the tests' outcomes;
* ``aerosurface_scale`` (FGGain::Run): the slope of the side of zero the input is on
  (zero-centred: OutMax/InMax above, OutMin/InMin below; at exactly 0, their mean, the
  exact fundamental of a sinusoid centred there);
* ``scheduled_gain`` tables, property gains and ``fcs_function``: first order in every
  signal they read (:mod:`derivations.program.jsbsim.values`), the schedule frozen at the
  operating point where it reads no signal;
* PID ``<trigger>`` (anti-windup): integrating while |trigger| < 1e-6 at the operating
  point, else the integral is held (or reset, trigger < 0) and drops out;
* sensor noise and drift (random, and independent of the input) are left out; quantization
  is slope 1, within one step (span/2^bits) of the input.

Each component also gives its **analog prototype** (:attr:`Translated.analog`), the continuous
transfer its difference equation approximates, in the Laplace variable s: the filters'
C1/(s + C1), (C1 s + C2)/(C3 s + C4), s/(s + C1) and the quadratic ratio (of which JSBSim's
coefficients are the Tustin transforms, :mod:`~derivations.program.jsbsim.rules`), a PID's
Kp + Ki/s + Kd s, a lag's lag/(s + lag); a static component is its own prototype, and a
``<delay>``'s prototype is no delay (listed in :attr:`Translated.analog_notes`).  They make the
reference loop, the flight control system as an analog system.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import sympy as sp

from ...core.errors import InputError
from ...core.symbols import s
from . import rules
from .values import Affine, Environment, condition, exact, function_value, is_number, split_sign, table_value
from .xmlfile import Node

__all__ = ["Linearized", "Statement", "Translated", "Context", "translate_component", "references",
           "component_property", "TRANSLATED", "TRIGGER_THRESHOLD"]

#: FGPID integrates while |trigger| is below this (FGPID::Run).
TRIGGER_THRESHOLD = 0.000001


@dataclass(frozen=True)
class Linearized:
    """A nonlinear part linearized about the operating point, and where the linearization holds."""

    component: str       # the component's property
    type: str            # its element (actuator, switch ...)
    where: str           # file:line
    part: str            # what was linearized (clipto, hysteresis_width ...)
    slope: str           # the branch and slope taken
    holds: str           # the range of its input over which that holds
    signal: str = ""     # the property whose amplitude the range is about, when it is one property
    width: float = 0.0   # a hysteresis's width, for the amplitude range it affects

    def to_json(self) -> dict:
        return {k: getattr(self, k) for k in ("component", "type", "where", "part", "slope", "holds")}


@dataclass(frozen=True)
class Statement:
    """``target = value``: one of a component's statements (``value`` in the program's names)."""

    target: str          # a property or an internal variable (front end's name for it)
    value: sp.Expr       # in :class:`~derivations.program.fortran.FortranName` symbols
    node: Node


@dataclass
class Translated:
    """A component's statements, the linearizations made for it, and its analog prototype:
    (output property, its continuous value in s and the program's names)."""

    statements: list[Statement] = field(default_factory=list)
    linearized: list[Linearized] = field(default_factory=list)
    analog: list[tuple[str, sp.Expr]] = field(default_factory=list)
    analog_notes: list[str] = field(default_factory=list)


@dataclass
class Context:
    """What a component's translation needs from the front end.

    ``dt`` is the channel's frame time (exact), ``dt_float`` JSBSim's (the executive's dt
    times the execrate, in doubles); ``env`` the operating point; ``symbol(name)`` the
    program variable of a property or internal variable; ``state(component, what)`` a fresh
    internal variable's name.
    """

    dt: sp.Rational
    dt_float: float
    env: Environment
    symbol: Callable[[str], sp.Expr]
    state: Callable[[str, str], str]


def component_property(node: Node) -> str:
    """The property a component's output is bound to (FGFCSComponent::bind): its name, or
    ``fcs/`` + the name lower-cased with blanks as ``-`` (mkPropertyName) when it has no ``/``;
    a component without a name has a placeholder no other property can be."""
    name = node.get("name")
    if not name:
        # JSBSim binds such a component to "fcs/" itself; only its <output>s are of use
        return f"fcs/(unnamed {node.tag} at {node.where})"
    if "/" in name:
        return split_sign(name)[1]
    return "fcs/" + "".join("-" if c.isspace() else c.lower() for c in name)


def _outputs(node: Node) -> list[str]:
    return [component_property(node)] + [split_sign(q.value())[1] for q in node.findall("output")]


#: Children whose text is an FGParameterValue (a number or a property) in some component.
_PARAMETERS = ("gain", "c1", "c2", "c3", "c4", "c5", "c6", "kp", "ki", "kd", "width", "lag", "rate_limit")


def references(node: Node) -> tuple[set[str], list[str]]:
    """(properties a component reads, properties it writes), for the signal graph: every
    property it names, whether or not the linearization will find a slope for it."""
    reads = set()
    for q in node.iter():
        if q is node:
            continue
        if q.tag in ("input", "property", "p", "independentVar", "pvdot", "trigger") and q.data:
            reads.add(split_sign(q.value())[1])
        elif q.tag in _PARAMETERS + ("min", "max") and len(q.data) == 1 and not is_number(q.data[0]):
            reads.add(split_sign(q.data[0])[1])
        elif q.tag in ("test", "default"):
            value = q.get("value")
            if value and not is_number(value):
                reads.add(split_sign(value)[1])
            for line in q.data:
                parts = line.split()
                for token in (parts[0], parts[2]) if len(parts) == 3 else ():
                    if not is_number(token):
                        reads.add(split_sign(token)[1])
    return reads, _outputs(node)


class _Component:
    """One component's translation: its names, its input and the helpers every type uses."""

    def __init__(self, node: Node, ctx: Context):
        self.node, self.ctx, self.out = node, ctx, Translated()
        self.name = component_property(node)
        self.outputs = _outputs(node)

    # -- reading
    def inputs(self, low: int = 1, high: int = 1) -> list[Affine]:
        nodes = self.node.findall("input")
        if not low <= len(nodes) <= high:
            raise InputError(self.node.where, f"<{self.node.tag}> takes {low if low == high else f'{low} to {high}'} "
                                              f"<input>, found {len(nodes)}")
        return [self.ctx.env.property(q.value(), q.where) for q in nodes]

    def expr(self, a: Affine) -> sp.Expr:
        return a.expression(self.ctx.symbol)

    def constant(self, tag: str, default=None) -> sp.Rational | None:
        """A parameter that must not carry a signal (a filter's C1, a PID's Kp ...): its value
        at the operating point; a property's value is frozen there."""
        q = self.node.find(tag)
        if q is None:
            if default is None:
                raise InputError(self.node.where, f"<{self.node.tag}> needs <{tag}>")
            return default
        a = self.ctx.env.parameter(q.value(), q.where)
        if a.slopes:
            raise InputError(q.where, f"<{tag}> {q.value()} carries a signal: a coefficient that varies with the "
                                      "signal is not linear (freeze it, or cut the path)")
        return a.value

    def number(self, tag: str, default=sp.Integer(0)) -> sp.Rational:
        """``FindElementValueAsNumber``: a plain number."""
        q = self.node.find(tag)
        return default if q is None else exact(q.value(), q.where)

    def note(self, part: str, slope: str, holds: str, where: str | None = None, signal: str = "", width=0.0):
        self.out.linearized.append(Linearized(self.name, self.node.tag, where or self.node.where, part, slope, holds,
                                              signal, float(width)))

    def kinks(self, a: Affine):
        for text in a.kinks:
            self.note("kink", text, "a sinusoid centred on the kink (its harmonics are not modelled)")

    # -- writing
    def assign(self, target: str, value) -> sp.Expr:
        self.out.statements.append(Statement(target, sp.sympify(value), self.node))
        return self.ctx.symbol(target)

    def state(self, what: str) -> str:
        return self.ctx.state(self.name, what)

    def finish(self, value: sp.Expr, is_output_state: bool = False, analog: sp.Expr | None = None):
        """Clip (FGFCSComponent::Clip), then every output property takes the value; ``analog``
        is the output's analog prototype (default: ``value``, a static component's)."""
        slope = self.clip_slope()
        value = value * slope
        self.out.analog.append((self.outputs[0], (value if analog is None else analog * slope)))
        if not is_output_state:
            self.assign(self.outputs[0], value)
        for extra in self.outputs[1:]:
            self.assign(extra, self.ctx.symbol(self.outputs[0]))
            self.out.analog.append((extra, self.ctx.symbol(self.outputs[0])))

    def clip_slope(self):
        clip = self.node.find("clipto")
        if clip is None or clip.find("min") is None or clip.find("max") is None:
            return 1   # FGFCSComponent ignores a <clipto> without <min> or <max>
        low, high = (self.ctx.env.parameter(clip.find(k).value(), clip.find(k).where) for k in ("min", "max"))
        y = self.ctx.env.property(self.name, self.node.where).value
        if high.value < low.value:
            self.note("clipto", "ignored: max < min (JSBSim logs an error and does not clip)", "always", clip.where)
            return 1
        if clip.get("type") == "cyclic":
            self.note("clipto (cyclic)", "1: the output wraps from max to min", "while the output does not wrap "
                      f"(it is {float(y):.6g} in [{float(low.value):.6g}, {float(high.value):.6g}))", clip.where)
            return 1
        if low.value < y < high.value:
            self.note("clipto", f"1: inside the limits (output {float(y):.6g})",
                      f"while the output stays in [{float(low.value):.6g}, {float(high.value):.6g}] (margins "
                      f"{float(y - low.value):.6g} below, {float(high.value - y):.6g} above)", clip.where)
            return 1
        bound = "min" if y <= low.value else "max"
        self.note("clipto", f"0: saturated at its {bound} ({float(y):.6g})",
                  f"while the unclipped output stays beyond {float(y):.6g}", clip.where)
        return 0

    def delay(self, value: sp.Expr) -> sp.Expr:
        """FGFCSComponent::Delay: with D = (unsigned int)(delay/dt) (type time) or delay (type
        frames), the ring buffer returns the value stored D - 1 runs before (index advances
        before the read), so D frames of ``<delay>`` are D - 1 frames late."""
        q = self.node.find("delay")
        if q is None:
            return value
        amount = self.ctx.env.parameter(q.value(), q.where)
        kind = q.get("type") or "time"
        if kind not in ("time", "frames"):
            raise InputError(q.where, f"delay type {kind!r} (time or frames)")
        d = int(float(amount.value) / self.ctx.dt_float) if kind == "time" else int(float(amount.value))
        if d <= 1:
            return value
        self.out.analog_notes.append(f"{self.name} ({self.node.where}): its <delay> of {d} frames has no delay in "
                                     "the analog prototype")
        # a shift register of D - 1 stages, read before it shifts: the oldest value leaves first
        stages = [self.state(f"delay_{k}") for k in range(1, d)]
        out = self.assign(self.state("delayed"), self.ctx.symbol(stages[-1]))
        for later, earlier in zip(stages[::-1], stages[-2::-1]):
            self.assign(later, self.ctx.symbol(earlier))
        self.assign(stages[0], value)
        return out


# --------------------------------------------------------------------------- the types

_FILTERS = {"lag_filter": ("lag", 1), "lead_lag_filter": ("lead_lag", 4), "washout_filter": ("washout", 1),
            "second_order_filter": ("second_order", 6)}


def _filter(c: _Component):
    """FGFilter::Run (rules: eLag, eLeadLag, eWashout, eOrder2)."""
    kind, count = _FILTERS[c.node.tag]
    (u,) = c.inputs()
    x = c.expr(u)
    cs = [c.constant(f"c{k}") for k in range(1, count + 1)]
    clipped = c.node.find("clipto") is not None
    y = c.state("unclipped") if clipped else c.outputs[0]
    Y = c.ctx.symbol(y)
    x1 = c.state("input_1")
    X1 = c.ctx.symbol(x1)
    if kind == "lag":
        ca, cb = rules.lag_coefficients(c.ctx.dt, *cs)
        c.assign(y, ca * (x + X1) + cb * Y)
    elif kind == "lead_lag":
        ca, cb, cc = rules.lead_lag_coefficients(c.ctx.dt, *cs)
        c.assign(y, ca * x + cb * X1 + cc * Y)
    elif kind == "washout":
        ca, cb = rules.washout_coefficients(c.ctx.dt, *cs)
        c.assign(y, ca * x - ca * X1 + cb * Y)
    else:
        ca, cb, cc, cd, ce = rules.second_order_coefficients(c.ctx.dt, *cs)
        x2, y1, y2 = c.state("input_2"), c.state("output_1"), c.state("output_2")
        c.assign(y, ca * x + cb * X1 + cc * c.ctx.symbol(x2) - cd * c.ctx.symbol(y1) - ce * c.ctx.symbol(y2))
        c.assign(y2, c.ctx.symbol(y1))
        c.assign(y1, Y)
        c.assign(x2, X1)
    c.assign(x1, x)
    prototype = rules.CONTINUOUS[kind].subs(dict(zip(rules.FILTER_COEFFICIENTS, cs)))
    c.finish(Y, is_output_state=not clipped, analog=prototype * x)


def _pid(c: _Component, integrator_default: str):
    """FGPID::Run; ``<integrator>`` is a PID whose <c1> is <ki>, trap by default (FGFCS::Load)."""
    (u,) = c.inputs()
    x = c.expr(u)
    ki_tag = "c1" if c.node.tag == "integrator" else "ki"
    ki_node = c.node.find(ki_tag)
    kp, kd = c.constant("kp", sp.Integer(0)), c.constant("kd", sp.Integer(0))
    ki = c.constant(ki_tag, sp.Integer(0))
    kind = None if ki_node is None else rules.integrator_type(ki_node.get("type"), integrator_default)
    x1, x2 = c.state("input_1"), c.state("input_2")
    X1, X2 = c.ctx.symbol(x1), c.ctx.symbol(x2)
    integrating = kind is not None and ki != 0
    trigger = c.node.find("trigger")
    if trigger is not None and integrating:
        test = c.ctx.env.property(trigger.value(), trigger.where).value
        if abs(test) < TRIGGER_THRESHOLD:
            c.note("trigger", f"integrating (trigger {trigger.value()} = {float(test):.6g})",
                   f"while |{trigger.value()}| < {TRIGGER_THRESHOLD:g}", trigger.where)
        else:
            integrating = False
            c.note("trigger", f"the integral is {'reset to 0' if test < 0 else 'held'} (trigger {trigger.value()} = "
                   f"{float(test):.6g}): it drops out", f"while {trigger.value()} stays "
                   f"{'below' if test < 0 else 'at or above'} {'0' if test < 0 else f'{TRIGGER_THRESHOLD:g}'}",
                   trigger.where)
    total = sp.Integer(0)
    if integrating:
        weights = rules.INTEGRATOR_WEIGHTS[kind]
        increment = sum(w * q for w, q in zip(weights, (x, X1, X2)))
        i = c.state("integral")
        total = c.assign(i, c.ctx.symbol(i) + ki * c.ctx.dt * increment)
    pvdot = c.node.find("pvdot")
    derivative = c.expr(c.ctx.env.property(pvdot.value(), pvdot.where)) if pvdot is not None else (x - X1) / c.ctx.dt
    if c.node.get("type") == "standard":
        value = kp * (x + total + kd * derivative)
    else:
        value = kp * x + total + kd * derivative
    integral = ki * x / s if integrating else sp.Integer(0)
    rate = c.expr(c.ctx.env.property(pvdot.value(), pvdot.where)) if pvdot is not None else s * x
    analog = kp * (x + integral + kd * rate) if c.node.get("type") == "standard" else kp * x + integral + kd * rate
    c.finish(value, analog=analog)
    if integrating and kind == "ab3":
        c.assign(x2, X1)
    if (integrating and kind != "rect") or (kd != 0 and pvdot is None):
        c.assign(x1, x)


def _gain(c: _Component):
    """FGGain::Run: pure_gain, scheduled_gain (the table times the gain), aerosurface_scale."""
    (u,) = c.inputs()
    g_node = c.node.find("gain")
    gain = c.ctx.env.parameter(g_node.value(), g_node.where) if g_node is not None else Affine(sp.Integer(1))
    if c.node.tag == "pure_gain":
        out = gain * u
    elif c.node.tag == "scheduled_gain":
        table = c.node.find("table")
        if table is None:
            raise InputError(c.node.where, "a scheduled_gain needs a <table>")
        schedule = table_value(table, c.ctx.env)
        if not schedule.slopes:
            c.note("table", f"frozen at the operating point: {float(schedule.value):.6g}",
                   "while its independent variables stay where they are (none carries a signal)", table.where)
        else:
            c.note("table", f"first order in {', '.join(sorted(schedule.slopes))} (the gain {float(schedule.value):.6g} "
                   f"and its slope times the input's operating value {float(u.value):.6g})",
                   "for small deviations of the input and of the table's variables (their product is left out)",
                   table.where)
        out = gain * schedule * u
        c.kinks(schedule)
    else:
        out = gain * u.scaled(_scale_slope(c, u.value))
    if gain.slopes:
        c.note("gain", f"first order in the gain {g_node.value()} (value {float(gain.value):.6g}) and the input",
               "for small deviations of both (their product)", g_node.where)
    c.finish(c.expr(out))


def _scale_slope(c: _Component, x) -> sp.Rational:
    """aerosurface_scale's slope at input ``x`` (FGGain::Run; domain default [-1, 1])."""
    domain, rng = c.node.find("domain"), c.node.find("range")
    if rng is None or rng.find("min") is None or rng.find("max") is None:
        raise InputError(c.node.where, "an aerosurface_scale needs <range> with <min> and <max>")
    in_min, in_max = sp.Integer(-1), sp.Integer(1)
    if domain is not None and domain.find("min") is not None and domain.find("max") is not None:
        in_min, in_max = (exact(domain.find(k).value(), domain.find(k).where) for k in ("min", "max"))
    out_min, out_max = (exact(rng.find(k).value(), rng.find(k).where) for k in ("min", "max"))
    zc = c.node.find("zero_centered")
    centred = zc is None or zc.value() not in ("0", "false")
    if not centred:
        return (out_max - out_min) / (in_max - in_min)
    above, below = out_max / in_max, out_min / in_min
    if x > 0 or (x == 0 and above == below):
        slope, side = above, "above 0"
    elif x < 0:
        slope, side = below, "below 0"
    else:
        slope, side = (above + below) / 2, KINK_AT_ZERO
    if above != below:
        c.note("aerosurface_scale", f"{float(slope):.6g} per unit input ({side})",
               "for any amplitude while the input keeps its side of 0" if x != 0 else
               "for a sinusoid centred on 0 (the slopes are "
               f"{float(above):.6g} above and {float(below):.6g} below: the even harmonics are not modelled)")
    return slope


KINK_AT_ZERO = "at 0, the mean of the slopes above and below"


def _summer(c: _Component):
    """FGSummer::Run: the sum of the inputs (and a bias, a constant)."""
    inputs = c.inputs(1, 10**6)
    c.finish(c.expr(sum(inputs[1:], inputs[0])))


def _deadband(c: _Component):
    """FGDeadBand::Run: 0 within +-width/2, gain*(input -+ width/2) outside."""
    (u,) = c.inputs()
    half = c.constant("width", sp.Integer(0)) / 2
    gain = c.number("gain", sp.Integer(1))
    if -half <= u.value <= half:
        c.note("deadband", f"0: inside the band (input {float(u.value):.6g})",
               f"while the input stays within +-{float(half):.6g}")
        c.finish(sp.Integer(0))
    else:
        c.note("deadband", f"{float(gain):.6g}: outside the band (input {float(u.value):.6g})",
               f"while the input stays {'above' if u.value > 0 else 'below'} {float(half if u.value > 0 else -half):.6g}")
        c.finish(c.expr(u.scaled(gain)))


def _switch(c: _Component):
    """FGSwitch::Run: the first <test> that passes gives the output, else the <default>."""
    chosen, lines, failed = None, [], []
    default = c.node.find("default")
    for test in c.node.findall("test"):
        here = []
        if condition(test, c.ctx.env, here):
            chosen, lines = test, here
            break
        failed += here
    if chosen is None:
        chosen = default
    if chosen is None:
        value, text = sp.Integer(0), "no test passes and there is no <default>: 0"
    else:
        spec = chosen.get("value")
        if spec is None:
            raise InputError(chosen.where, "a switch test without value")
        picked = c.ctx.env.parameter(spec, chosen.where)
        value, text = c.expr(picked), f"the {'default' if chosen is default else 'test'} at line {chosen.line}: {spec}"
    conditions = "; ".join(lines + [f"not: {q}" for q in failed]) or "always (no test is tried)"
    c.note("switch", text, f"while the tests keep their outcomes: {conditions}")
    c.finish(c.delay(value), analog=value)


def _function(c: _Component):
    """FGFCSFunction::Run: the function's value, times the input if there is one."""
    f = c.node.find("function")
    body = [q for q in f if q.tag != "description"] if f is not None else []
    if len(body) != 1:
        raise InputError(c.node.where, "an fcs_function needs a <function> of one operation")
    value = function_value(body[0], c.ctx.env)
    inputs = c.inputs(0, 1)
    if inputs:
        value = value * inputs[0]
    c.kinks(value)
    if value.slopes and any(q.tag not in ("property", "p", "value", "v") for q in body[0].iter()):
        c.note("fcs_function", "first order about the operating point",
               f"for small deviations of {', '.join(sorted(value.slopes))} (value {float(value.value):.6g})")
    c.finish(c.expr(value))


def _malfunctioning(c: _Component, flags: tuple[str, ...]) -> bool:
    """A set malfunction flag (FGActuator's, FGSensor's): the output does not follow the input;
    noted, and the component finished at slope 0."""
    failed = next((flag for flag in flags if c.ctx.env.values.get(f"{c.name}/malfunction/{flag}", 0.0)), None)
    if failed:
        c.note("malfunction", f"{failed} is set: the output does not follow the input (slope 0)",
               f"while {c.name}/malfunction/{failed} is set")
        c.finish(sp.Integer(0))
    return failed is not None


def _lag_stage(c: _Component, value: sp.Expr, lag) -> sp.Expr:
    """FGActuator::Lag and FGSensor::Lag: the lag filter's equation (rules: the shared coefficients)."""
    ca, cb = rules.lag_coefficients(c.ctx.dt, lag)
    y, x1 = c.state("lag"), c.state("lag_input_1")
    Y = c.assign(y, ca * (value + c.ctx.symbol(x1)) + cb * c.ctx.symbol(y))
    c.assign(x1, value)
    return Y


def _actuator(c: _Component):
    """FGActuator::Run: lag, rate limit, deadband, hysteresis, bias, delay, then clip."""
    (u,) = c.inputs()
    if _malfunctioning(c, ("fail_zero", "fail_hardover", "fail_stuck")):
        return
    value = analog = c.expr(u)
    if c.node.find("lag") is not None:
        lag = c.constant("lag")
        value, analog = _lag_stage(c, value, lag), analog * lag / (s + lag)
    limits = c.node.findall("rate_limit")
    if limits:
        rates = ", ".join(f"{q.get('sense') or 'both'} {q.value()}" for q in limits)
        c.note("rate_limit", "1: not limiting", f"while the input's rate stays within the limit ({rates} per "
               "second; a sinusoid of amplitude A at w rad/s: A w below it)", limits[0].where)
    width = c.number("deadband_width")
    if width != 0:
        x = u.value
        if abs(x) <= width / 2:
            c.note("deadband_width", f"0: inside the band (input {float(x):.6g}, the lag settled)",
                   f"while the input stays within +-{float(width / 2):.6g}")
            value = analog = sp.Integer(0)
        else:
            c.note("deadband_width", f"1: outside the band (input {float(x):.6g}, the lag settled)",
                   f"while the input stays {'above' if x > 0 else 'below'} {float(width / 2 * (1 if x > 0 else -1)):.6g}")
    width = c.number("hysteresis_width")
    if width != 0:
        single = [k for k, v in u.slopes.items() if v != 0]
        c.note("hysteresis_width", "1: tracking (the output follows the input, within half the width)",
               f"for input amplitudes large against {float(width / 2):.6g}; an input that moves less than "
               f"{float(width):.6g} does not move the output at all (slope 0)",
               signal=single[0] if len(single) == 1 else "", width=width)
    c.finish(c.delay(value), analog=analog)


def _sensor(c: _Component):
    """FGSensor::ProcessSensorSignal: lag, noise, drift, gain, bias, delay, quantization, clip."""
    (u,) = c.inputs()
    if _malfunctioning(c, ("fail_stuck", "fail_low", "fail_high")):
        return
    value = analog = c.expr(u)
    lag = c.number("lag")
    if lag != 0:
        value, analog = _lag_stage(c, value, lag), analog * lag / (s + lag)
    if c.node.find("noise") is not None:
        c.note("noise", "left out: a random sequence, zero mean, independent of the input",
               "for the response's mean (JSBSim adds the noise to every sample)", c.node.find("noise").where)
    if c.number("drift_rate") != 0:
        c.note("drift_rate", "left out: a ramp independent of the input", "for the response to the input")
    gain = c.number("gain")
    if gain != 0:   # FGSensor applies its gain only when it is not 0
        value, analog = gain * value, gain * analog
    value = c.delay(value)
    quant = c.node.find("quantization")
    if quant is not None:
        def read(tag):
            q = quant.find(tag)
            return sp.Integer(0) if q is None else exact(q.value(), q.where)

        bits, low, high = int(read("bits")), read("min"), read("max")
        step = (high - low) / 2**bits
        c.note("quantization", f"1: within one step ({float(step):.6g}) of the input",
               f"for amplitudes large against the step {float(step):.6g}, inside [{float(low):.6g}, {float(high):.6g}]",
               quant.where)
    c.finish(value, analog=analog)


#: The component types translated, and how.
TRANSLATED = {
    **dict.fromkeys(_FILTERS, _filter),
    "pid": lambda c: _pid(c, rules.DEFAULT_PID_INTEGRATOR),
    "integrator": lambda c: _pid(c, rules.INTEGRATOR_DEFAULT),
    **dict.fromkeys(("pure_gain", "scheduled_gain", "aerosurface_scale"), _gain),
    "summer": _summer,
    "deadband": _deadband,
    "switch": _switch,
    "fcs_function": _function,
    "actuator": _actuator,
    "sensor": _sensor,
}


def translate_component(node: Node, ctx: Context) -> Translated:
    """The statements and linearizations of one component (see the module docstring)."""
    rule = TRANSLATED.get(node.tag)
    if rule is None:
        raise InputError(node.where, f"<{node.tag}> {component_property(node)} lies between the input and the "
                                     f"output, and is not translated (translated: {', '.join(sorted(TRANSLATED))})")
    c = _Component(node, ctx)
    delay = node.find("delay")
    if delay is not None and node.tag not in ("actuator", "sensor", "switch"):
        c.note("delay", "ignored: JSBSim reads <delay> here but applies it only in actuators, sensors and "
               "switches (FGFCSComponent::Delay is called there alone)", "always", delay.where)
    rule(c)
    return c.out
