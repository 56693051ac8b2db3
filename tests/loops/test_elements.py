"""The elements of a multirate loop (derivations.loops.elements) and the vector switch route built on them."""
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations.core.agreement import MARGIN, TOLERANCES, normwise, paired_poles
from derivations.core.errors import InputError
from derivations.core.symbols import T, z
from derivations.loops.elements import computer_configuration, computer_transfers
from derivations.program.config import load_configuration
from derivations.responses.lifted import vector_switch_model
from derivations.responses.transition import transition_model
from derivations.seed import case4, case4_response
from derivations.seed.sources import CONFIGS_DIR, builtin_configuration

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_each_computer_alone_is_the_seeds_element():
    # the 1819's DELTC/DC from case4.toml split is the translator's G_1 at T/3 (configs/case4_control.toml)
    cfg = case4_response.simulation_configuration()
    fcc = computer_configuration(cfg, "FCC")
    assert list(fcc.computers) == ["FCC"] and set(fcc.outside_inputs) == {"DC", "D"} and fcc.timing.synchronous
    G1 = computer_transfers(cfg)["FCC"].entries[("DELTC", "DC")]
    element = case4.element("G1").translated  # at T/3 in z_3
    T3 = cfg.timing.schedules["FCC"].symbol
    at = {T3: T / 3, z: case4.z3}
    assert sp.cancel(G1.xreplace(at) - element) == 0


@pytest.mark.parametrize("where", ["case4", "case3_50_70", "three_computers"])
def test_vector_switch_route_agrees_with_the_transition_matrix(where):
    # issue 14 item 2: two routes sharing only the parser and the model; poles 1e-9, responses 1e-9
    path = CONFIGS_DIR / f"{where}.toml" if where == "case4" else EXAMPLES / where / "system.toml"
    cfg = load_configuration(path, allow_outside=where == "case4", multirate=True)
    ours, theirs = vector_switch_model(cfg), transition_model(cfg)
    assert ours.T == pytest.approx(theirs.T, abs=1e-15)
    # paired by assignment: sorting sets a conjugate pair's halves in a processor-dependent order
    assert normwise(*paired_poles(ours.poles, theirs.poles)) < MARGIN * TOLERANCES["routes"].value
    b = np.geomspace(0.01, np.pi / theirs.T, 7)
    a, c = ours.response(b, 3).coefficients, theirs.response(b, 3).coefficients
    assert normwise(a, c) < MARGIN * TOLERANCES["routes"].value


def test_case4_general_route_is_the_seeds_lifted_loop():
    b = np.geomspace(0.01, 20.0, 7)
    general = vector_switch_model(case4_response.simulation_configuration()).response(b, 2).coefficients
    seed = case4_response.model().response(b, 2).coefficients
    assert np.max(np.abs(general - seed) / np.abs(seed[:, 2:3])) < 1e-9


def test_a_plant_path_is_left_to_the_transition_matrix():
    with pytest.raises(InputError, match=r"^case1\.toml: plant: the vector switch route splits computers only"):
        computer_configuration(builtin_configuration("case1"), "FCC")
