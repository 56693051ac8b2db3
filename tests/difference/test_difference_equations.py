"""Rules (a)-(d) of Sec. II.D: the difference equations of Tables 10 and 13, and bad programs."""
import textwrap

import pytest
import sympy as sp

from derivations.program.config import load_configuration
from derivations.core.errors import InputError
from derivations.difference.signals import n
from derivations.core.symbols import T
from derivations.seed.symbols import K, T_L, Z_dT, Z_w, a
from derivations.loops.translate import translate
from tests.translation_cache import translated


def _bases(tr, computer, names):
    out = {}
    for name in names:
        try:
            out[name] = tr.signals.computed(computer, name).base
        except KeyError:
            out[name] = tr.signals.read(computer, name).base
    return out


def _same(got, want):
    assert len(got) == len(want)
    for g, w in zip(got, want):
        assert g.lhs == w.lhs, (g, w)
        assert sp.expand(g.rhs - w.rhs) == 0, (g, w)


def _simulation(v, delta_Tc_index):
    """The simulation computer's rows of Tables 10 and 13 (ENGINE, AERO, SMART), typed from the seed."""
    E = sp.exp(-a * T)
    return [
        sp.Eq(v["DELT"][n + 1], E * v["DELT"][n] + (1 - E) * v["DELTC"][delta_Tc_index]),
        sp.Eq(v["DDDOT"][n + 1], Z_w * v["DDOT"][n] - Z_dT * v["DELT"][n + 1]),
        sp.Eq(v["TIME"][n + 1], v["TIME"][n] + T),
        sp.Eq(v["DDOT"][n + 1], v["DDOT"][n] + T / 2 * (3 * v["DDDOT"][n + 1] - v["DDDOTP"][n])),
        sp.Eq(v["DDDOTP"][n + 1], v["DDDOT"][n + 1]),
        sp.Eq(v["D"][n + 1], v["D"][n] + T / 2 * (v["DDOT"][n + 1] + v["DDOTP"][n])),
        sp.Eq(v["DDOTP"][n + 1], v["DDOT"][n + 1]),
    ]


def _control(v):
    """Sec. II.D's difference equations for Fig. 10 (and Tables 10, 13, first rows)."""
    return [
        sp.Eq(v["E"][n + 1], v["DC"][n] - v["D"][n]),
        sp.Eq(v["EDOTHT"][n + 1], (v["E"][n + 1] - v["EP"][n]) / T),
        sp.Eq(v["EP"][n + 1], v["E"][n + 1]),
        sp.Eq(v["DELTC"][n + 1], K * (T_L * v["EDOTHT"][n + 1] + v["E"][n + 1])),
    ]


SIM_NAMES = ["DELT", "DELTC", "DDDOT", "DDOT", "TIME", "DDDOTP", "D", "DDOTP"]
FCC_NAMES = ["E", "DC", "D", "EDOTHT", "EP", "DELTC"]


def test_table_10_case_2_one_computer():
    tr = translated("case2")
    v = _bases(tr, "SIM", SIM_NAMES + FCC_NAMES)
    # ENGINE runs after CONTROL in the same frame: delta_Tc is this frame's, n+1
    _same(tr.difference_equations["SIM"], _control(v) + _simulation(v, n + 1))


def test_table_13_case_3_two_computers():
    tr = translated("case3")
    v = _bases(tr, "FCC", FCC_NAMES)
    _same(tr.difference_equations["FCC"], _control(v))
    w = _bases(tr, "SIM", SIM_NAMES)
    # "Note that delta_Tc is passed from the previous frame!" (Table 13): index n
    _same(tr.difference_equations["SIM"], _simulation(w, n))
    assert v["D"] == w["D"] and v["DELTC"] == w["DELTC"]   # one signal per variable across computers


def test_case_1_controller_reads_the_sampled_plant():
    tr = translated("case1")
    v = _bases(tr, "FCC", FCC_NAMES)
    _same(tr.difference_equations["FCC"], _control(v))
    assert tr.signals.read("FCC", "D").kind == "plant"


def test_source_lines_are_kept():
    tr = translated("case2")
    rows = tr.computers[0].equations.equations
    assert [q.assignment.where for q in rows[:5]] == ["control.f:8", "control.f:9", "control.f:10",
                                                     "control.f:11", "engine.f:6"]
    assert "DELT=EXP(-A*DT)*DELT+(1-EXP(-A*DT))*DELTC" in tr.sources["engine.f"]


# --------------------------------------------------------------------------- bad programs

CONFIG = """\
title = "one computer"
[parameters]
G = { symbol = "g", value = "0.5" }
DT = { symbol = "T", value = 0.1 }
[computer.C]
frame_time = "DT"
programs = ["p.f"]
calls = ["P"]
reads = { U = "outside" }
writes = ["Y"]
[transfer.H]
output = "Y"
input = "U"
"""


def _translate(tmp_path, body, config=CONFIG):
    (tmp_path / "p.f").write_text("      SUBROUTINE P\n" + "".join(f"      {q}\n" for q in body) + "      END\n")
    (tmp_path / "c.toml").write_text(textwrap.dedent(config))
    return translate(load_configuration(tmp_path / "c.toml"))


def test_a_state_is_the_previous_frames_value(tmp_path):
    tr = _translate(tmp_path, ["X=DT*(U-Y)", "Y=Y+G*X"])
    z, g = sp.Symbol("z"), sp.Symbol("g", real=True)
    assert sp.cancel(tr.transfer_functions["H"] - g * T / (z - 1 + g * T)) == 0


def test_undefined_variable(tmp_path):
    with pytest.raises(InputError, match=r"^p\.f:3: YY is read but never assigned by C, and is neither an input "
                                         r"of it \(c\.toml: computer\.C\.reads\) nor a parameter"):
        _translate(tmp_path, ["X=U", "Y=YY+G*X"])


def test_assigned_twice_in_a_frame(tmp_path):
    with pytest.raises(InputError, match=r"^p\.f:4: Y is assigned twice in one frame \(first at p\.f:2\)"):
        _translate(tmp_path, ["Y=U", "X=Y", "Y=X*G"])


@pytest.mark.parametrize("statement", ["Y=G*U*Y", "Y=G*U/Y", "Y=G*EXP(U)", "Y=G*U*Y**2"])
def test_nonlinear_statements_are_refused(tmp_path, statement):
    with pytest.raises(InputError, match=r"^p\.f:2: not linear in the signals: "):
        _translate(tmp_path, [statement])


def test_intrinsics_of_parameters_are_constants(tmp_path):
    tr = _translate(tmp_path, ["Y=EXP(-G*DT)*Y+SQRT(G)*U"])
    z, g = sp.Symbol("z"), sp.Symbol("g", real=True)
    assert sp.cancel(tr.transfer_functions["H"] - sp.sqrt(g) / (z - sp.exp(-g * T))) == 0


def test_a_cut_that_reads_nothing(tmp_path):
    config = CONFIG + '[transfer.L]\noutput = "Y"\ninput = "U"\ncut = { reader = "P", variable = "Q" }\n'
    with pytest.raises(InputError, match=r"^c\.toml: transfer\.L\.cut: subroutine P does not read Q$"):
        _translate(tmp_path, ["Y=G*U"], config)


def test_assigning_a_parameter_or_an_input(tmp_path):
    with pytest.raises(InputError, match=r"^p\.f:2: assigns G, which is a parameter"):
        _translate(tmp_path, ["G=U", "Y=G"])
    with pytest.raises(InputError, match=r"^c\.toml: computer\.C\.reads\.U: U is read from outside but also "
                                         r"computed by C \(p\.f:3\)"):
        _translate(tmp_path, ["Y=G*U", "U=Y"])
