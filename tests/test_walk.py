"""tools/walk.py: the walk from ``build.py --config`` to the report (issue 23: fewer than 20 climbs back)."""
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _walk_module():
    spec = importlib.util.spec_from_file_location("walk", ROOT / "tools" / "walk.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_call_up_the_stack_is_a_climb_back():
    layer = _walk_module()._layer
    assert layer("derivations.core.numeric") < layer("derivations.responses.fidelity") < layer("derivations.cli")
    assert layer("derivations.loops.translate") == layer("derivations.loops.solve")


@pytest.mark.slow
def test_pi_euler_is_translated_once_and_its_walk_climbs_back_fewer_than_20_times():
    found = _walk_module().walk(ROOT / "examples" / "pi_euler" / "system.toml")
    assert found["translations"] == 1
    assert len(found["calls"]) > 50                       # the walk was recorded at all
    assert len(found["climbs"]) < 20, sorted(found["climbs"])
