"""A sweep's axes expanded into candidates (derivations.study.axes)."""
import pytest

from derivations.core.errors import InputError
from derivations.seed.sources import CONFIGS_DIR
from derivations.study.axes import apply, axis_changes, expand
from derivations.study.variation import load_variant


def test_product_first_axis_slowest():
    a = axis_changes({"kind": "integration", "targets": ["SMART:D"], "algorithms": ["euler", 0.7]}, "a")
    b = axis_changes({"kind": "frame_time", "values": [0.025, 0.05]}, "b")
    names = [n for n, _, _ in expand("Case 3", [a, b])]
    assert names == ["Case 3: Euler, 25 ms", "Case 3: Euler, 50 ms", "Case 3: Δ=0.7, 25 ms", "Case 3: Δ=0.7, 50 ms"]


@pytest.mark.parametrize("axis, match", [
    ({"kind": "rate"}, "unknown axis 'rate'"),
    ({"kind": "integration", "targets": ["SMART:D"], "algorithms": []}, "empty sweep"),
    ({"kind": "integration", "targets": ["SMART:D"], "algorithms": ["simpson"]}, "unknown integration algorithm"),
    ({"kind": "integration", "targets": ["SMART:D", "SMART:DDOT"], "algorithms": [["adams"]]}, "one per target"),
    ({"kind": "frame_time", "values": [0]}, "seconds > 0"),
    ({"kind": "frame", "read": "SIM.DELTC", "values": ["next"]}, '"previous" or "same"'),
    ({"kind": "frame_time", "values": [0.05], "speed": 2}, "unknown key"),
])
def test_bad_axes(axis, match):
    with pytest.raises(InputError, match=match):
        axis_changes(axis, "s.toml: sweep[0].axis[0]")


def test_apply_records_each_rewrite():
    base = load_variant(CONFIGS_DIR / "case3.toml", "t", allow_outside=True)
    _, changes = axis_changes({"kind": "integration", "targets": ["SMART:DDOT", "SMART:D"],
                               "algorithms": [["rectangular", "eq13"]]}, "a")
    v = apply(base, (changes[0],), "pair")
    assert v.name == "pair" and [q.axis for q in v.rewrites] == ["integration", "integration"]
    assert apply(base, (), "x") is base
