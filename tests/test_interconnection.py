"""derivations.loops.interconnection: processors and plant joined from their own inputs."""
import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.core.ledger import Ledger
from derivations.core.symbols import z
from derivations.difference.rules import difference_equations
from derivations.difference.signals import SignalTable
from derivations.loops.interconnection import connect, plant_symbol, processor_relations, ratio
from derivations.program.model import Wanted
from derivations.transforms.z_domain import z_equations
from stage_parts import computer

ACC = """\
      SUBROUTINE ACC
      Y=Y+U
      RETURN
      END
"""


def test_plant_symbols():
    assert plant_symbol(0, 1).name == "{(GM_0)^T}"
    assert plant_symbol(1, 2).name == "{(G_{2}M_0)^T}"


def test_one_accumulator_gives_1_over_z_minus_1(tmp_path):
    acc = computer(tmp_path, "A", ACC, {"U": "outside"}, ["Y"])
    signals = SignalTable({"A": acc}, ["U"], [], {}, "sys.toml")
    ce = difference_equations(acc, {}, signals)
    ledger = Ledger("t")
    y, u = signals.computed("A", "Y").symbol, signals.outside("U").symbol
    rel = {"A": processor_relations(ledger, "A", z_equations(ce), [y], [u], [y], "c")}
    T = sp.Symbol("T", positive=True)
    solution, plants = connect(ledger, {"A": acc}, (), signals, rel, {"A": [y]}, None, T, {}, "c")
    assert plants == {} and sp.cancel(solution[y] - u / (z - 1)) == 0   # z y = y + u
    H = ratio(ledger, Wanted("H", "h", "H(z)", "Y", "U", None, "transfer.H"), solution, signals, "c")
    assert sp.cancel(H - 1 / (z - 1)) == 0
    with pytest.raises(InputError, match=r"^sys\.toml: transfer\.W\.output: Y is not a signal of this loop"):
        ratio(ledger, Wanted("W", "w", "W", "Y", "U", None, "transfer.W"), {}, signals, "c")
