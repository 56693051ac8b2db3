"""derivations.seed.pinned: the pinned statuses file, and the comparison `build.py check` makes."""
import pytest

from derivations.checks.registry import CheckResult, load_registry
from derivations.core.errors import InputError
from derivations.seed.pinned import STATUSES, load_pinned, status_changes
from derivations.seed.sources import REGISTRY_DIR


def _result(id, status):
    return CheckResult(id=id, where="w", quantity="q", published="1", computed="1", status=status, note="")


def test_every_registry_entry_is_pinned():
    pinned = load_pinned()
    ids = {e.id for name in ("cases_1_3.toml", "table2.toml") for e in load_registry(REGISTRY_DIR / name)}
    assert ids <= set(pinned) and set(pinned.values()) <= set(STATUSES)


def test_changes_name_each_moved_new_and_missing_status():
    pinned = {"a": "agrees", "b": "disagrees", "gone": "agrees"}
    checks = [_result("a", "agrees"), _result("b", "transcription"), _result("new", "agrees")]
    assert status_changes(checks, pinned) == ["b: pinned disagrees, now transcription", "new: not pinned, now agrees",
                                              "gone: pinned agrees, no longer checked"]
    assert status_changes([_result("a", "agrees")], {"a": "agrees"}) == []


@pytest.mark.parametrize("text, message", [
    ('[status]\n"x" = "fine"\n', r"p\.toml: status\.x: 'fine' is not one of agrees, transcription, disagrees"),
    ('status = 3\n', r"p\.toml: status: missing"),
    ('[status\n', r"p\.toml:1:8: not valid TOML"),
])
def test_a_bad_pinned_file_names_the_key(tmp_path, text, message):
    (tmp_path / "p.toml").write_text(text)
    with pytest.raises(InputError, match=message):
        load_pinned(tmp_path / "p.toml")
