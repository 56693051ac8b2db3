"""Interconnection: processors joined by samplers and holds, then the wanted ratios (Fig. 12).

Section II.D, steps 3 and 4: each processor's z-domain transfer relations (solved per
processor, "one-computer-at-a-time") get an I/O description -- a sampler on each input
(ADC) and a sample-and-zero-order-hold on each output (DAC) -- and the block diagram is
manipulated into the ratios wanted.  Between two synchronous computers the hold is
sampled at the instants it changes, so (M_0)^T = 1 and the reader's index-n value is the
writer's (Fig. 19's note); a continuous plant enters as (GM_0)^T = (1 - z^{-1}) Z{G(s)/s}
(Eq. 15, by residues in :func:`derivations.transforms.zoh.zoh_residues`).
"""
from __future__ import annotations

import sympy as sp

from collections.abc import Mapping

from ..program.model import Computer, Cut, PlantPath, Wanted
from ..core.errors import DerivationError, InputError
from ..core.ledger import Ledger
from .algebra import frequency_values, unit_circle_points
from ..difference.signals import SignalTable
from ..core.symbols import s, z
from ..core.algebra import EXACT_LIMIT, canonical, factored, presented, tree_size
from ..transforms.z_domain import ZEquation
from .solve import linear_part, solve_linear

__all__ = ["processor_relations", "plant_symbol", "plant_discrete", "plant_at_values", "joined", "connect",
           "ratio", "HOLD_SAMPLED"]

#: The symbol printed for a hold sampled at its own instants.
HOLD_SAMPLED = sp.Symbol("(M_0)^T")


def processor_relations(ledger: Ledger, computer: str, zs: list[ZEquation], unknowns: list[sp.Symbol],
                        inputs: list[sp.Symbol], show: list[sp.Symbol], cite: str) -> dict:
    """One processor's computed signals in terms of its inputs (Sec. II.D, step 2).

    ``zs`` are its z-domain equations (Tables 11, 14), ``unknowns`` the signals it
    computes and ``inputs`` those it reads (z-domain symbols).
    """
    lin = [linear_part(q.equation, unknowns + inputs) for q in zs]
    return solve_linear(ledger, lin, unknowns, [q for q in show if q in unknowns],
                        f"{computer}: solve its z-domain equations (linear parts) for its signals "
                        f"in terms of its inputs", cite)


def plant_symbol(index: int, count: int) -> sp.Symbol:
    """The symbol for the (GM_0)^T of plant path ``index`` of ``count`` in the loop algebra (Eq. 15)."""
    if count == 1:
        return sp.Symbol("{(GM_0)^T}")
    return sp.Symbol("{(G_{%d}M_0)^T}" % (index + 1))


def plant_discrete(ledger: Ledger, path: PlantPath, T: sp.Symbol, values: dict, cite: str,
                   symbol: sp.Symbol, where: str) -> sp.Expr:
    """(GM_0)^T of a plant path by residues, cross-checked with scipy's ZOH discretization.

    The ledger shows it in partial fractions (the layout of the seed's Case 1 result).
    ``where`` names the path for errors (``system.toml: plant[0]``).

    Raises
    ------
    DerivationError
        The residues need the poles of G(s) in closed form, and sympy finds none.
    """
    from ..core.agreement import evaluation_tolerance
    from ..core.numeric import coefficients, tf_eval
    from ..transforms.zoh import zoh_partial_fractions, zoh_residues, zoh_scipy

    # a title's $...$ are formulas (checked when the configuration was read): the action is Prose
    ledger.given(f"continuous plant from {path.input} to {path.output}: {path.title}", cite,
                 sp.Eq(sp.Symbol("G(s)"), sp.factor(path.G), evaluate=False))
    try:
        H = zoh_residues(path.G, s, z, T)
    except ValueError as exc:   # the residue engine's contract: G(s) validated, so only its poles can fail
        raise DerivationError(where, f"(GM_0)^T by residues: {exc}") from None
    ledger.step("zero-order hold and sampler: $(GM_0)^T = (1 - z^{-1})\\,\\mathcal{Z}\\{G(s)/s\\}$, residues at the poles "
                "of $G(s)/s$, in partial fractions", "Eq. 15; Fig. 12",
                sp.Eq(symbol, sp.Add(*zoh_partial_fractions(path.G, s, z, T), evaluate=False), evaluate=False),
                sp.Eq(symbol, H, evaluate=False))
    points = unit_circle_points()
    numz, denz = zoh_scipy(path.numerator, path.denominator, float(sp.N(sp.sympify(T).subs(values))))
    at_values = H.subs(values)
    if at_values.has(sp.I):
        # complex poles: an exact cancel over their exponentials at the values is a multivariate gcd
        # (minutes on a pair and a lag, issue 22 item 0); the residue route's N/D are coprime, so
        # their coefficients are evaluated (30 digits) as they stand
        num, den = coefficients(at_values, cancel=False, monic=True)
        at_values = (sp.Poly([sp.Float(c, 15) for c in num], z).as_expr()
                     / sp.Poly([sp.Float(c, 15) for c in den], z).as_expr())
    else:
        at_values = sp.cancel(at_values)
    ledger.cross_check("$(GM_0)^T$ at the parameter values on the unit circle", "Eq. 15",
                       sp.Eq(symbol, at_values, evaluate=False), frequency_values(at_values, points),
                       tf_eval(numz, denz, points), evaluation_tolerance(numz, denz, points),
                       "scipy.signal.cont2discrete (zoh)")
    return H


def plant_at_values(H: sp.Expr, values: dict) -> sp.Expr:
    """(GM_0)^T of :func:`plant_discrete` at the parameter ``values``: N/D in z as the residue
    route writes it (coprime, so not cancelled), each coefficient evaluated with 30 digits
    (:func:`~derivations.core.numeric.sides_at`, D monic) and taken as the exact rational of that
    value, so that a loop joined with it is cancelled over the rationals, in milliseconds.
    """
    import mpmath

    from ..core.numeric import sides_at

    with mpmath.workdps(30):
        num, den = sides_at(H, values, z, 30)
    return (sp.Poly([sp.Rational(sp.Float(c, 30)) for c in num] or [0], z).as_expr()
            / sp.Poly([sp.Rational(sp.Float(c, 30)) for c in den], z).as_expr())


def joined(compact: sp.Expr, plants: dict, values: dict) -> tuple[sp.Expr, bool]:
    """A ratio of the loop algebra with each plant's (GM_0)^T written out in z, and whether it is
    taken at the parameter values.

    ``compact`` is the ratio in the symbols (GM_0)^T (:func:`ratio`), ``plants`` maps them to
    their expressions (:func:`plant_discrete`).  In the symbols when the joined expression has at
    most :data:`~derivations.core.algebra.EXACT_LIMIT` nodes: one cancelled fraction
    (:func:`~derivations.core.algebra.canonical`).  Beyond it (a PID on a fourth-order plant with two
    symbolic damping ratios: the plant alone has 38,393 nodes over twelve exponentials, and the
    closed loop's cancel did not finish in ten minutes, issue 22 item 0) the ratio is joined at the
    parameter values: ``compact`` (exact in the symbols, and so in the ledger) with the values
    substituted and each plant at its 30-digit values (:func:`plant_at_values`), cancelled over the
    rationals.  A figure, a table, a frequency response need the numbers; the symbolic fraction
    would be one no one reads.  The translator verifies either form against the programs executed
    frame by frame, and its step says which form it holds; its transfer function is then this
    fraction in z alone (``results.json``'s ``symbolic`` shows it so), the compact ratio the
    symbolic one.
    """
    if not plants:
        return compact, False
    written = compact.xreplace(plants)
    if tree_size(written, EXACT_LIMIT) <= EXACT_LIMIT:
        return canonical(written), False
    return canonical(compact.subs(values).xreplace({P: plant_at_values(H, values) for P, H in plants.items()})), True


def connect(ledger: Ledger, computers: Mapping[str, Computer], plant: tuple[PlantPath, ...], signals: SignalTable,
            relations: dict[str, dict], boundary: dict[str, list[sp.Symbol]], cut: Cut | None, T: sp.Symbol,
            values: dict, cite: str) -> tuple[dict, dict]:
    """Join the processors (and the plant) and solve for the boundary signals.

    ``computers`` and ``plant`` are the processors (their reads from one another) and
    the continuous paths; ``relations[computer]`` is :func:`processor_relations`'
    solution; ``boundary[computer]`` the signals that leave it (writes, wanted outputs);
    ``T`` the common frame time and ``values`` the parameter values (report symbols).
    Returns the solution -- every boundary signal and plant output in terms of the
    outside inputs, the cut signal and the symbols (GM_0)^T -- and the map from those
    symbols to their expressions in z.
    """
    from ..transforms.zoh import zoh_residues

    links = [(c, rd) for c in computers.values() for rd in c.reads.values() if rd.source in computers]
    if links:
        ledger.step("between synchronous computers a hold is sampled at the instants it changes: the "
                    "reader's index-n value is the writer's", "Fig. 12; Fig. 19 note",
                    sp.Eq(HOLD_SAMPLED, 1, evaluate=False),
                    sp.Eq(HOLD_SAMPLED, zoh_residues(sp.Integer(1), s, z, T), evaluate=False))
    equations, unknowns, plants = [], [], {}
    for c, syms in boundary.items():
        for q in syms:
            equations.append(sp.Eq(q, relations[c][q], evaluate=False))
            unknowns.append(q)
    for k, path in enumerate(plant):
        P = plant_symbol(k, len(plant))
        plants[P] = plant_discrete(ledger, path, T, values, cite, P, signals.where(path.key))
        if cut is not None and cut.reader == "plant" and cut.variable == path.input:
            u = signals.cut(cut).symbol
        else:
            u = signals.computed(signals.writer(path.input), path.input).symbol
        y = signals.plant(path.output).symbol
        equations.append(sp.Eq(y, P * u, evaluate=False))
        unknowns.append(y)
    if not links and not plant:
        return {q.lhs: q.rhs for q in equations}, plants
    return solve_linear(ledger, equations, unknowns, unknowns,
                        "interconnection: solve the processors' relations and the plant together", cite), plants


def ratio(ledger: Ledger, wanted: Wanted, solution: dict, signals: SignalTable, cite: str) -> sp.Expr:
    """The wanted transfer function from the loop's solution (linear in the inputs).

    Without a cut: output/input.  With a cut at the input's variable: output/cut signal.
    Otherwise output/(input - cut signal), checked: the output must depend on the
    difference alone (the seed's G(z) = d/(d_c - d)).
    """
    out = signals.output(wanted.output).symbol
    if out not in solution:
        raise InputError(signals.where(f"{wanted.key}.output"), f"{wanted.output} is not a signal of this loop")
    expr = solution[out]
    name = sp.Symbol("{%s}" % wanted.latex)
    if wanted.cut is None:
        H = sp.diff(expr, signals.outside(wanted.input).symbol)
    elif wanted.input == wanted.cut.variable:
        H = sp.diff(expr, signals.cut(wanted.cut).symbol)
    else:
        u, v = signals.outside(wanted.input).symbol, signals.cut(wanted.cut).symbol
        H = sp.diff(expr, u)
        try:
            ledger.step(f"{wanted.name}: {wanted.output} depends on {wanted.input} and the cut signal "
                        "only through their difference", cite, presented(name, H),
                        presented(name, -sp.diff(expr, v)))
        except DerivationError:
            raise InputError(signals.where(f"{wanted.key}.cut"),
                             f"{wanted.output} is not a function of {wanted.input} - {wanted.cut.variable} "
                             f"alone: give input = \"{wanted.cut.variable}\" for the ratio to the cut "
                             "signal") from None
    # cancelled with the atoms held as symbols (e^{aT} and e^{-aT} one symbol), so that the ledger,
    # the display and the returned form factor one fraction, once
    H = canonical(H)
    # an untitled ratio's title is its name: say it once
    ledger.step(wanted.name if wanted.title == wanted.name else f"{wanted.name}: {wanted.title}", cite, presented(name, factored(H)), presented(name, H))
    return factored(H)
