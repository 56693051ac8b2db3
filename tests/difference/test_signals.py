"""derivations.difference.signals: the signal table from its own inputs (no Configuration)."""
import pytest

from derivations.core.errors import InputError
from derivations.difference.signals import SignalTable
from derivations.program.model import Cut
from tests.stage_parts import computer

CTRL = """\
      SUBROUTINE CTRL
      E=YC-Y
      U=E
      RETURN
      END
"""
MON = """\
      SUBROUTINE MON
      E=U
      RETURN
      END
"""


def test_signals_of_two_computers(tmp_path):
    a = computer(tmp_path, "A", CTRL, {"YC": "outside", "Y": "plant"}, ["U"])
    b = computer(tmp_path, "B", MON, {"U": "A"})
    table = SignalTable({"A": a, "B": b}, ["YC"], ["Y"], {"YC": "y_c"}, "sys.toml")
    assert table.outside("YC").symbol.name == "{y_c}{}"
    assert table.plant("Y").symbol.name == r"{\mathrm{Y}}{}"
    # E is computed by both: each computer's own memory, marked with its name
    assert table.computed("A", "E").symbol.name == r"{{\mathrm{E}}{}}^{\mathrm{(A)}}{}"
    assert table.read("B", "U") is table.computed("A", "U")
    assert table.writer("U") == "A" and table.output("U") is table.computed("A", "U")
    cut = table.cut(Cut("CTRL", "Y"))
    assert cut.kind == "cut" and cut is table.cut(Cut("CTRL", "Y"))
    with pytest.raises(InputError, match=r"^sys\.toml: transfer: E is computed by A, B"):
        table.output("E")


def test_two_variables_under_one_name_are_refused(tmp_path):
    a = computer(tmp_path, "A", CTRL, {"YC": "outside", "Y": "plant"}, ["U"])
    with pytest.raises(InputError, match=r"^sys\.toml: names\.(E|U): '\{e\}\{\}' names both"):
        SignalTable({"A": a}, ["YC"], ["Y"], {"E": "e", "U": "e"}, "sys.toml")
