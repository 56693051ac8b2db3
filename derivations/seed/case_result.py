"""What a case's derivation hands to the checks and the report."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..checks.registry import CheckResult
from ..core.ledger import Ledger
from ..core.notation import SeedForm, seed_form
from ..report.cache_codec import register

__all__ = ["CaseResult", "computed_from_form"]


@dataclass
class CaseResult:
    """Ledgers, seed-notation results, computed quantities and formula checks of one case."""

    key: str
    ledgers: list[Ledger] = field(default_factory=list)
    forms: dict[str, SeedForm] = field(default_factory=dict)
    computed: dict = field(default_factory=dict)
    formula_checks: list[CheckResult] = field(default_factory=list)
    expressions: dict = field(default_factory=dict)
    #: ``(name, label)`` of the closed loop the case derives, as given to :meth:`add_form`
    closed_loop: tuple[str, str] | None = None

    def add_form(self, name: str, label: str, num, den, closed_loop: bool = False) -> None:
        """Factor ``num/den`` and record the quantities the registry's ``source`` keys name.

        ``closed_loop`` marks the form as the case's closed loop (its pole-zero figure).
        """
        form = seed_form(num, den)
        self.forms[label] = form
        if closed_loop:
            self.closed_loop = (name, label)
        self.computed.update(computed_from_form(f"{self.key}.{name}", form, num, den))


register(CaseResult)   # cached as data (report.cache_codec)


def computed_from_form(prefix: str, form: SeedForm, num=None, den=None) -> dict:
    polynomials = {f"{prefix}.zeros:polynomial": num, f"{prefix}.poles:polynomial": den}
    return {**{k: v for k, v in polynomials.items() if v is not None},f"{prefix}.gain": form.gain, f"{prefix}.zeros": list(form.zeros),
            f"{prefix}.poles": list(form.poles), f"{prefix}.zero_pairs": list(form.zero_pairs),
            f"{prefix}.pole_pairs": list(form.pole_pairs),
            f"{prefix}.zeros_at_origin": form.zeros_at_origin,
            f"{prefix}.poles_at_origin": form.poles_at_origin}
