"""A study file: the system simulated, the competing implementations, how to compare them.

Layout (TOML; paths relative to the study file)::

    title = "Case 3: which integration algorithms in SMART?"
    description = "..."                    # optional: a paragraph for the report; formulas
                                           # between $ signs ($1/s^2$) are typeset, as in names

    [reference]                            # the system being simulated: one of
    configuration = "../configs/case1.toml"
    # transfer = { numerator = [1], denominator = [1, 0, 0] }   # G(s), highest power first

    [compare]
    output = "D"                           # the compared signal: output/input
    input = "DC"
    band = [0.01, 3.0]                     # rad/s, within 1e-6 .. 1e6 (BAND_LIMITS)
    criterion = "fidelity"                 # fidelity | amplitude | phase | delay | band (measure.CRITERIA)
    signal = "held"                        # optional: held (default) | sampled (Eqs. 12, 14)
    alias_frequency = 0.3                  # optional: rad/s for the first-alias attenuation
    band_limit_wT = 3.14159                # optional: where Table 2's band scan ends (omega T;
                                           # default pi held, 10 sampled as the seed's Table 2)
    margins = true                         # optional: the declared open loop's gain and phase
                                           # margins (single-rate candidates; by the translator)

    [[candidate]]                          # a configuration as it is
    name = "Case 2"
    configuration = "../configs/case2.toml"

    [[sweep]]                              # variations of one configuration (derivations.study.axes)
    name = "Case 3"
    configuration = "../configs/case3.toml"
    [[sweep.axis]]
    kind = "integration"
    targets = ["SMART:DDOT", "SMART:D"]
    algorithms = [["adams", "trapezoidal"], ["rectangular", "eq13"]]

    [[correction]]                         # optional: the advance ratios that minimise the criterion
    name = "SMART's D"
    configuration = "../configs/case3.toml"
    targets = ["SMART:D"]                  # one or two integrations whose Δ is free
    fixed = { "SMART:DDOT" = "rectangular" }   # optional: other integrations set first
    bounds = [0.0, 2.0]                    # optional

Every error names the study file and the key (``study.toml: sweep[0].axis[1].kind: ...``).
"""
from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

from ..core.errors import InputError
from ..core.files import read_toml
from ..core.text import check_text
from ..program.config import check_latex
from .axes import apply, axis_changes, expand
from .measure import CRITERIA, Candidate, Comparison, Reference, compared_model
from .variation import Variant, advance_ratio, load_variant

__all__ = ["Study", "Correction", "load_study", "MAX_CANDIDATES", "BAND_LIMITS"]

#: Keys whose text may carry formulas between $ signs (shown typeset: core.printing.Prose).
_PROSE = {"description", "name"}

#: A sweep larger than this is refused (a typo in an axis should not start a day's run).
MAX_CANDIDATES = 100_000
#: The band's bounds, rad/s: twelve decades around the seed's 0.01-3 rad/s, within which every
#: metric of a loop sampled at 1 us to 1000 s is a finite double (1e300 rad/s overflows them).
BAND_LIMITS = (1e-6, 1e6)


@dataclass(frozen=True)
class Correction:
    """Find the advance ratio(s) of ``targets`` minimising the study's criterion (Sec. IV.B)."""

    name: str
    base: Variant
    targets: tuple[str, ...]
    fixed: tuple[tuple[str, object], ...]
    bounds: tuple[float, float]
    where: str


@dataclass(frozen=True)
class Study:
    name: str
    title: str
    description: str
    reference: Reference
    comparison: Comparison
    candidates: tuple[Candidate, ...]
    corrections: tuple[Correction, ...]


class _Keys:
    def __init__(self, name: str, path: Path | None = None):
        self.name, self.path = name, path

    def fail(self, key: str, what: str):
        raise InputError(f"{self.name}: {key}" if key else self.name, what)

    def table(self, data, key: str, allowed: set, required: set = frozenset()) -> dict:
        if not isinstance(data, dict):
            self.fail(key, "expected a table")
        for k in data:
            if k not in allowed:
                self.fail(f"{key}.{k}" if key else k, f"unknown key (expected {', '.join(sorted(allowed))})")
        for k in sorted(required):
            if k not in data:
                self.fail(f"{key}.{k}" if key else k, "missing")
        return data

    def string(self, data, key: str, k: str, default=None) -> str:
        value = data.get(k, default)
        if not isinstance(value, str) or (default is None and not value):
            self.fail(f"{key}.{k}" if key else k, "expected a string")
        where = f"{self.name}: {key}.{k}" if key else f"{self.name}: {k}"
        value = check_text(value, where, lines="paragraph" if k == "description" else "one")
        if k in _PROSE:   # formulas between $ signs, each held to what a configuration's names may use
            pieces = re.split(r"(?<!\\)\$", value)
            if len(pieces) % 2 == 0:
                raise InputError(where, "an unbalanced $: formulas stand between two $ signs (write \\$ for a dollar)")
            for formula in pieces[1::2]:
                check_latex(formula, where)
        return value


def _configuration(r: _Keys, spec: dict, key: str, base: Path, allow_outside: bool) -> Variant:
    rel = r.string(spec, key, "configuration")
    path = (base / rel).resolve()
    if not allow_outside and not path.is_relative_to(base.resolve()):
        r.fail(f"{key}.configuration", f"{rel} is outside the study's directory; move it there, or pass --allow-outside")
    if not path.is_file():
        r.fail(f"{key}.configuration", f"no such configuration file: {rel}")
    if r.path is not None and path == r.path.resolve():
        r.fail(f"{key}.configuration", f"{rel} is this study itself: expected a configuration file")
    variant = load_variant(path, f"{r.name}: {key}.configuration", allow_outside)
    variant.configuration()   # a bad configuration fails here, named as its own file names it
    return variant


def _numbers(r: _Keys, value, key: str) -> tuple[float, ...]:
    if not isinstance(value, list) or not value or not all(
            isinstance(q, (int, float)) and not isinstance(q, bool) for q in value):
        r.fail(key, "expected a list of numbers")
    try:
        numbers = tuple(float(q) for q in value)
    except OverflowError:   # a TOML integer beyond a float
        r.fail(key, "a number too large for double precision")
    if not all(math.isfinite(q) for q in numbers):
        r.fail(key, "expected finite numbers (not inf or nan)")
    return numbers


def _reference(r: _Keys, data: dict, base: Path, allow_outside: bool) -> Reference:
    spec = r.table(data.get("reference"), "reference", {"configuration", "transfer", "name"})
    if ("configuration" in spec) == ("transfer" in spec):
        r.fail("reference", "expected exactly one of configuration = \"...\" or transfer = { numerator, denominator }")
    if "configuration" in spec:
        variant = _configuration(r, spec, "reference", base, allow_outside)
        return Reference(r.string(spec, "reference", "name", default="") or variant.configuration().title,
                         variant)
    tf = r.table(spec["transfer"], "reference.transfer", {"numerator", "denominator"}, {"numerator", "denominator"})
    num = _numbers(r, tf["numerator"], "reference.transfer.numerator")
    den = _numbers(r, tf["denominator"], "reference.transfer.denominator")
    if not any(den):
        r.fail("reference.transfer.denominator", "the denominator is zero")
    return Reference(r.string(spec, "reference", "name", default="") or "the continuous system $G(s)$", None, num, den)


def _comparison(r: _Keys, data: dict) -> Comparison:
    spec = r.table(data.get("compare"), "compare",
                   {"output", "input", "band", "criterion", "signal", "alias_frequency", "points", "band_limit_wT", "margins"},
                   {"output", "input", "band"})
    band = _numbers(r, spec["band"], "compare.band")
    if len(band) != 2 or not BAND_LIMITS[0] <= band[0] < band[1] <= BAND_LIMITS[1]:
        r.fail("compare.band", f"expected [low, high] rad/s with {BAND_LIMITS[0]:g} <= low < high <= "
                               f"{BAND_LIMITS[1]:g}")
    criterion = spec.get("criterion", "fidelity")
    if criterion not in CRITERIA:
        r.fail("compare.criterion", f"unknown criterion {criterion!r}: expected one of {', '.join(CRITERIA)}")
    signal = spec.get("signal", "held")
    if signal not in ("held", "sampled"):
        r.fail("compare.signal", 'expected "held" (the continuous output) or "sampled" (at frame starts)')
    alias = spec.get("alias_frequency")
    if alias is not None and (isinstance(alias, bool) or not isinstance(alias, (int, float)) or alias <= 0):
        r.fail("compare.alias_frequency", "expected a frequency in rad/s > 0")
    points = spec.get("points", 200)
    if isinstance(points, bool) or not isinstance(points, int) or not 10 <= points <= 100_000:
        r.fail("compare.points", "expected an integer from 10 to 100000")
    limit = spec.get("band_limit_wT")
    if limit is not None and (isinstance(limit, bool) or not isinstance(limit, (int, float)) or limit <= 0):
        r.fail("compare.band_limit_wT", "expected omega T > 0 (where Table 2's scan ends)")
    margins = spec.get("margins", False)
    if not isinstance(margins, bool):
        r.fail("compare.margins", "expected true or false")
    return Comparison(r.string(spec, "compare", "output").upper(), r.string(spec, "compare", "input").upper(),
                      (band[0], band[1]), criterion, signal, float(alias) if alias else None, points,
                      float(limit) if limit else None, margins)


def _list(r: _Keys, data: dict, key: str) -> list:
    value = data.get(key, [])
    if not isinstance(value, list):
        r.fail(key, f"expected [[{key}]] tables")
    return value


def load_study(path, allow_outside: bool = False) -> Study:
    """Read and validate a study (module docstring); configurations are read and checked too.

    Raises
    ------
    InputError
        ``study.toml: key: what is wrong`` (or the configuration's own ``file: key``).
    """
    path = Path(path)
    r = _Keys(path.name, path)
    data, _ = read_toml(path, path.name, "study")
    r.table(data, "", {"title", "description", "reference", "compare", "candidate", "sweep", "correction"},
            {"title", "reference", "compare"})
    base = path.resolve().parent
    reference = _reference(r, data, base, allow_outside)
    comparison = _comparison(r, data)
    try:
        compared_model(reference.variant, comparison, "reference") if reference.variant else None
    except InputError as exc:
        r.fail("reference", f"{exc.what}: the reference has no compared signal {comparison.output}/{comparison.input}")
    candidates: list[Candidate] = []
    for i, spec in enumerate(_list(r, data, "candidate")):
        key = f"candidate[{i}]"
        r.table(spec, key, {"name", "configuration"}, {"configuration"})
        variant = _configuration(r, spec, key, base, allow_outside)
        candidates.append(Candidate(r.string(spec, key, "name", default="") or variant.configuration().title,
                                    variant))
    for i, spec in enumerate(_list(r, data, "sweep")):
        key = f"sweep[{i}]"
        r.table(spec, key, {"name", "configuration", "axis"}, {"configuration", "axis"})
        variant = _configuration(r, spec, key, base, allow_outside)
        axes = spec["axis"]
        if not isinstance(axes, list) or not axes:
            r.fail(f"{key}.axis", "an empty sweep: expected one or more [[sweep.axis]] tables")
        named = [axis_changes(a, f"{r.name}: {key}.axis[{j}]") for j, a in enumerate(axes)]
        size = 1
        for _, changes in named:
            size *= len(changes)
        if size > MAX_CANDIDATES:
            r.fail(key, f"{size} variants: more than {MAX_CANDIDATES}; split the sweep")
        prefix = r.string(spec, key, "name", default="") or variant.configuration().title
        expanded = expand(prefix, named)
        # each axis's first value is applied once here: a target the programs lack fails now, in one line
        for _, changes in named:
            apply(variant, (changes[0],), "check")
        candidates += [Candidate(name, variant, changes, labels) for name, changes, labels in expanded]
    if not candidates:
        r.fail("candidate", "no candidates: add [[candidate]] or [[sweep]] tables")
    dup = sorted(n for n, k in Counter(c.name for c in candidates).items() if k > 1)   # linear: 100 000 names
    if dup:
        r.fail("candidate", f"two candidates are named {dup[0]!r}: give them distinct names")
    corrections = []
    for i, spec in enumerate(_list(r, data, "correction")):
        key = f"correction[{i}]"
        r.table(spec, key, {"name", "configuration", "targets", "fixed", "bounds"}, {"configuration", "targets"})
        variant = _configuration(r, spec, key, base, allow_outside)
        targets = spec["targets"]
        if not isinstance(targets, list) or not 1 <= len(targets) <= 2 or not all(
                isinstance(t, str) and ":" in t for t in targets):
            r.fail(f"{key}.targets", 'expected one or two "SUBROUTINE:VARIABLE" integrations')
        fixed = r.table(spec.get("fixed", {}), f"{key}.fixed", set(spec.get("fixed", {})))
        for t, a in fixed.items():
            advance_ratio(a, f"{r.name}: {key}.fixed.{t}")
        bounds = _numbers(r, spec.get("bounds", [0.0, 2.0]), f"{key}.bounds")
        if len(bounds) != 2 or not bounds[0] < bounds[1]:
            r.fail(f"{key}.bounds", "expected [low, high] with low < high")
        changes = [("integration", f"{r.name}: {key}", (t.upper(),), (1,)) for t in targets]
        changes += [("integration", f"{r.name}: {key}.fixed", (t.upper(),), (a,)) for t, a in fixed.items()]
        apply(variant, tuple(changes), "check")
        corrections.append(Correction(r.string(spec, key, "name", default="") or ", ".join(targets), variant,
                                      tuple(t.upper() for t in targets),
                                      tuple((t.upper(), a) for t, a in fixed.items()), (bounds[0], bounds[1]),
                                      f"{r.name}: {key}"))
    return Study(path.stem, r.string(data, "", "title"), r.string(data, "", "description", default=""),
                 reference, comparison, tuple(candidates), tuple(corrections))
