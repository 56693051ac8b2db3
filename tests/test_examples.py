"""The worked example of a user's own configuration (examples/pi_euler)."""
from pathlib import Path

import sympy as sp

from derivations.program.config import load_configuration
from derivations.core.symbols import T, s, z
from derivations.loops.translate import translate
from derivations.transforms.zoh import zoh_residues

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "pi_euler" / "system.toml"


def test_pi_euler_translates():
    cfg = load_configuration(EXAMPLE)
    tr = translate(cfg)
    K_P, K_I, a_m = (cfg.parameters[q].symbol for q in ("GP", "GI", "AM"))
    # by hand from pi.f and the timing: z e = y_c - y, z x_I = x_I + T z e, z u = K_P z e + K_I z x_I
    C = (K_P + K_I * T * z / (z - 1)) / z
    P = zoh_residues(a_m / (s * (s + a_m)), s, z, T)
    tf = tr.transfer_functions
    assert sp.cancel(tf["C"] - C) == 0
    assert sp.cancel(tf["P"] - P) == 0
    assert sp.cancel(tf["L"] - C * P) == 0
    assert sp.cancel(tf["closed"] - C * P / (1 + C * P)) == 0
    assert [q.check for l in tr.ledgers for q in l.steps].count("cross-check") >= 5
