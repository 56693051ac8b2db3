"""derivations.checks.registry: reading printed values, the misreading list, and every pinned status.

The statuses pinned in derivations/seed/data/pinned_statuses.toml are decisions: a change in
the derivation or the registry that moves any of them fails here and must be made visibly.
"""
from decimal import Decimal

import pytest

from derivations.seed.sources import REGISTRY_DIR
from derivations.checks.registry import (Published, check, check_all, load_registry,
                                misreadings, parse_printed)
from derivations.core.errors import InputError
from derivations.seed.pinned import load_pinned
from tests import seed_cases

pytestmark = seed_cases.GROUP

# the pinned statuses (their reasons are comments in the file): a status that moves fails here
PINNED = {key: status for key, status in load_pinned().items()
          if key.startswith("case") and not key.startswith("case4.")}  # Case 4: tests/seed/test_case4.py


@pytest.fixture(scope="module")
def results():
    computed, formulas = {}, []
    for r in seed_cases.derived().values():
        computed.update(r.computed)
        formulas += r.formula_checks
    return check_all(load_registry(REGISTRY_DIR / "cases_1_3.toml"), computed) + formulas


def test_every_status_is_pinned(results):
    assert {r.id: r.status for r in results} == PINNED


def test_parse_printed_precision():
    assert parse_printed("0.26498e-4", "number") == [(Decimal("0.000026498"), Decimal("5E-10"))]
    assert parse_printed("(z + 3.6720)", "factor") == [(Decimal("-3.6720"), Decimal("0.00005"))]
    (a, _), (b, hb) = parse_printed("[-0.99987; 0.99275]", "pair")
    assert (a, b, hb) == (Decimal("-0.99987"), Decimal("0.99275"), Decimal("0.000005"))
    with pytest.raises(ValueError, match="cannot read"):
        parse_printed("(z - x)", "factor")


def test_half_unit_boundary_is_strict():
    e = Published("x", "w", "q", "0.95142", "number", "v")
    assert check(e, {"v": 0.951415}).status == "agrees"
    assert check(e, {"v": 0.9514149}).status == "disagrees"


def test_misreadings_are_the_fixed_kinds():
    kinds = {why.split(" (")[0].split(";")[0] for _, why in misreadings("(z - 0.0076133)")}
    assert kinds == {"sign lost", "OCR digit confusion", "one digit dropped"}
    assert ("(z + 0.0076133)", "sign lost") in misreadings("(z - 0.0076133)")


def test_a_non_confusable_last_digit_is_not_excused():
    # 2 and 1 are not OCR-confusable, so a one-unit difference stays a disagreement
    e = Published("x", "w", "q", "(z - 0.95142)", "factor", "v")
    assert check(e, {"v": [0.951411]}).status == "disagrees"


def test_registry_errors_name_the_file_and_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[[value]]\nid = "x"\nwhere = "w"\nquantity = "q"\nprinted = "(z - y)"\n'
                   'kind = "factor"\nsource = "s"\n')
    with pytest.raises(InputError, match=r"bad.toml: value\[0\].printed: cannot read"):
        load_registry(bad)
    bad.write_text('[[value]]\nid = "x"\n')
    with pytest.raises(InputError, match=r"bad.toml: value\[0\].where: missing"):
        load_registry(bad)
