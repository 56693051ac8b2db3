"""derivations.difference.execution: the frame-by-frame float executor from its own inputs."""
import numpy as np
import pytest
import sympy as sp

from derivations.core.errors import DerivationError
from derivations.difference.execution import execute, execute_computer, parameter_floats
from derivations.program.model import Parameter, PlantPath
from tests.stage_parts import computer

ACC = """\
      SUBROUTINE ACC
      Y=Y+G*U
      RETURN
      END
"""
PASS = """\
      SUBROUTINE PASS
      U=YC
      RETURN
      END
"""


def test_parameter_floats():
    p = {"G": Parameter("G", sp.Symbol("g"), sp.Rational(1, 4), "parameters.G")}
    assert parameter_floats(p) == {"G": 0.25}


def test_one_computer_accumulates_its_previous_frame(tmp_path):
    acc = computer(tmp_path, "A", ACC, {"U": "outside"})
    # recorded at frame start: y_0 = 0, then y_{n+1} = y_n + G u_n with u = impulse at 0
    out = execute_computer(acc, {"G": 0.5}, {"U": np.array([1.0, 0, 0, 0])}, 4)
    assert list(out["Y"]) == [0.0, 0.5, 0.5, 0.5]


def test_integrator_plant_behind_a_hold(tmp_path):
    # G(s) = 1/s behind a ZOH over T = 0.1: y_{n+1} = y_n + T u_n, u written at frame start
    # (the value computed in the previous frame: one frame late)
    cpu = computer(tmp_path, "CPU", PASS, {"YC": "outside"}, ["U"])
    s = sp.Symbol("s")
    plant = (PlantPath("integrator", "U", "Y", 1 / s, (1.0,), (1.0, 0.0), "plant[0]"),)
    out = execute({"CPU": cpu}, plant, {}, 0.1, 5, {"YC": np.array([1.0, 0, 0, 0, 0])})
    assert np.allclose(out[("CPU", "U")], [0, 1, 0, 0, 0])
    assert np.allclose(out[("plant", "Y")], [0, 0, 0.1, 0.1, 0.1], rtol=0, atol=1e-15)


def test_a_same_frame_cycle_is_a_derivation_error(tmp_path):
    # validation refuses such a cycle; the executor, given one anyway, names it
    a = computer(tmp_path, "A", "      SUBROUTINE SA\n      X=W\n      RETURN\n      END\n", {"W": ("B", "same")}, ["X"])
    b = computer(tmp_path, "B", "      SUBROUTINE SB\n      W=X\n      RETURN\n      END\n", {"X": ("A", "same")}, ["W"])
    with pytest.raises(DerivationError, match=r"^execution: computer\.A: algebraic loop through A"):
        execute({"A": a, "B": b}, (), {}, 0.1, 3)
