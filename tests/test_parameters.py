"""derivations.seed.parameters: the stated values, and T_L inferred from printed zeros."""
import math

import sympy as sp

from derivations.seed.parameters import infer_T_L, seed_parameters
from derivations.core.symbols import K, T, T_L


def test_K_is_the_unrounded_value():
    assert abs(float(seed_parameters()[K]) - 0.3**2 * math.sqrt(2)) < 1e-16


def test_T_L_inference_brackets_one_second():
    ledger, rows = infer_T_L(["0.95238", "0.952381"])
    assert all(lo < 1.0 < hi for _, lo, hi in rows)
    assert rows[1][2] - rows[1][1] < rows[0][2] - rows[0][1]  # more digits, narrower interval
    assert seed_parameters()[T_L] == 1
    # a zero the seed did not print would not bracket 1 s
    _, (row,) = infer_T_L(["0.95300"])
    assert not row[1] < 1.0 < row[2]
