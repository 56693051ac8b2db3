"""derivations.checks.status: one Status type, used by every check."""
import pytest

from derivations.checks.registry import CheckResult
from derivations.checks.status import Status, count_statuses


def test_a_check_result_holds_a_status_and_refuses_other_words():
    row = CheckResult("x", "Table 0", "q", "1.0", "1.0", "agrees", "")
    assert row.status is Status.AGREES and row.to_json()["status"] == "agrees"
    assert type(row.to_json()["status"]) is str
    with pytest.raises(ValueError, match="'agree' is not a valid Status"):
        CheckResult("x", "Table 0", "q", "1.0", "1.0", "agree", "")


def test_counts_cover_every_status_in_order():
    assert list(count_statuses([])) == [s.value for s in Status]
    with pytest.raises(ValueError, match="'unknown' is not a valid Status"):
        count_statuses(["unknown"])


def test_no_module_spells_the_status_words_as_a_tuple():
    """The order is defined once: no other module lists the three words together."""
    import pathlib

    import derivations

    root = pathlib.Path(derivations.__file__).parent
    spelled = [p for p in root.rglob("*.py") if p.name != "status.py"
               and all(f'"{s.value}"' in p.read_text() for s in Status)]
    assert spelled == []
