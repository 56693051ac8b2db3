"""Configurations: the built-in cases load, and every kind of bad input is named exactly."""
import re
import textwrap

import pytest
import sympy as sp

from derivations.core import symbols as S
from derivations.seed import symbols as C
from derivations.program.config import load_configuration
from derivations.seed.sources import BUILTIN, builtin_configuration
from derivations.core.errors import InputError
from derivations.loops.translate import translate

CONTROL = """\
      SUBROUTINE CONTROL
      E=DC-D
      DELTC=RK*E
      RETURN
      END
"""
PLANT = """\
      SUBROUTINE PLANT
      D=D+DT*DELTC
      RETURN
      END
"""
BASE = """\
title = "two computers"
[parameters]
RK = { symbol = "K", value = "0.5" }
DT = { symbol = "T", value = 0.1 }
[computer.FCC]
frame_time = "DT"
programs = ["control.f"]
calls = ["CONTROL"]
reads = { DC = "outside", D = "SIM" }
writes = ["DELTC"]
[computer.SIM]
frame_time = "DT"
programs = ["plant.f"]
calls = ["PLANT"]
reads = { DELTC = "FCC" }
writes = ["D"]
[transfer.closed]
output = "D"
input = "DC"
"""


def write(tmp_path, config=BASE, control=CONTROL, plant=PLANT, name="system.toml"):
    (tmp_path / "control.f").write_text(control)
    (tmp_path / "plant.f").write_text(plant)
    (tmp_path / name).write_text(textwrap.dedent(config))
    return tmp_path / name


@pytest.mark.parametrize("name", BUILTIN)
def test_builtin_configurations_load(name):
    cfg = builtin_configuration(name)
    assert cfg.parameters["RK"].symbol is C.K and cfg.parameters["ZDT"].symbol is C.Z_dT
    assert cfg.timing.frame_time is S.T and cfg.timing.synchronous
    assert cfg.parameters["RK"].value == sp.Rational(9, 100) * sp.sqrt(2)
    assert cfg.names["DELTC"] == r"\delta_{T_c}"


def test_case3_timing_is_read_as_declared():
    cfg = builtin_configuration("case3")
    assert list(cfg.computers) == ["FCC", "SIM"]
    fcc, sim = cfg.computers.values()
    assert [s.name for s in sim.calls] == ["ENGINE", "AERO", "SMART"]
    assert fcc.reads["D"].source == "SIM" and not fcc.reads["D"].same_frame
    assert sim.reads["DELTC"].source == "FCC" and sim.writes == ("D",)
    assert cfg.transfer["G"].cut.reader == "CONTROL" and cfg.transfer["G"].cut.variable == "D"


def test_a_small_two_computer_configuration_translates(tmp_path):
    tr = translate(load_configuration(write(tmp_path)))
    z, K, T = S.z, C.K, S.T
    # e = (d_c - d)/z, delta_Tc = K e, d = T delta_Tc/(z - 1): one frame of delay per computer
    G = K * T / (z * (z - 1))
    assert sp.cancel(tr.transfer_functions["closed"] - G / (1 + G)) == 0


# --------------------------------------------------------------------------- bad input

def test_syntax_error_in_a_program(tmp_path):
    path = write(tmp_path, control=CONTROL.replace("E=DC-D", "E=DC-(D"))
    with pytest.raises(InputError, match=r"^control\.f:2: syntax error: E=DC-\(D$"):
        load_configuration(path)


def test_subroutine_in_the_timing_but_absent(tmp_path):
    path = write(tmp_path, BASE.replace('calls = ["PLANT"]', 'calls = ["PLNAT"]'))
    with pytest.raises(InputError, match=r"^system\.toml: computer\.SIM\.calls\[0\]: subroutine PLNAT is in "
                                         r"none of the programs \(plant\.f\)$"):
        load_configuration(path)


def test_variable_written_by_two_computers(tmp_path):
    plant = PLANT.replace("      RETURN", "      DELTC=D\n      RETURN")
    config = BASE.replace('writes = ["D"]', 'writes = ["D", "DELTC"]').replace(
        'reads = { DELTC = "FCC" }', 'reads = { }').replace("D=D+DT*DELTC", "D=D+DT*DELTC")
    path = write(tmp_path, config, plant=plant.replace("D=D+DT*DELTC", "D=D+DT*D"))
    with pytest.raises(InputError, match=r"^system\.toml: computer\.SIM\.writes: DELTC is written by two "
                                         r"computers: FCC and SIM$"):
        load_configuration(path)


def test_algebraic_loop_across_computers(tmp_path):
    config = BASE.replace('D = "SIM" }', 'D = { from = "SIM", frame = "same" } }').replace(
        'reads = { DELTC = "FCC" }', 'reads = { DELTC = { from = "FCC", frame = "same" } }')
    with pytest.raises(InputError, match=r"^system\.toml: computer\.\w+\.reads\.\w+: algebraic loop across "
                                         r"computers: (FCC reads from SIM, SIM reads from FCC|SIM reads from FCC, FCC reads from SIM), "
                                         r'each with frame = "same"'):
        load_configuration(write(tmp_path, config))


def test_one_same_frame_read_is_no_loop(tmp_path):
    config = BASE.replace('reads = { DELTC = "FCC" }', 'reads = { DELTC = { from = "FCC", frame = "same" } }')
    tr = translate(load_configuration(write(tmp_path, config)))
    z, K, T = S.z, C.K, S.T
    G = K * T / (z - 1)   # SIM waits for FCC within the frame: one delay fewer
    assert sp.cancel(tr.transfer_functions["closed"] - G / (1 + G)) == 0


def test_unknown_parameter_unused(tmp_path):
    config = BASE.replace('[computer.FCC]', 'TLL = { symbol = "T_L", value = 1 }\n[computer.FCC]')
    with pytest.raises(InputError, match=r"^system\.toml: parameters\.TLL: unknown parameter: no program, "
                                         r"plant or frame time uses TLL$"):
        load_configuration(write(tmp_path, config))


def test_unknown_parameter_in_a_plant_and_a_frame_time(tmp_path):
    config = BASE + '[[plant]]\ninput = "DELTC"\noutput = "Y"\nnumerator = ["AA"]\ndenominator = [1, 1]\n'
    with pytest.raises(InputError, match=r"^system\.toml: plant\[0\]\.numerator\[0\]: unknown parameter AA "
                                         r"\(not in \[parameters\]\)$"):
        load_configuration(write(tmp_path, config))
    with pytest.raises(InputError, match=r"^system\.toml: computer\.SIM\.frame_time: unknown parameter DTT"):
        load_configuration(write(tmp_path, BASE.replace('frame_time = "DT"\nprograms = ["plant.f"]',
                                                        'frame_time = "DTT"\nprograms = ["plant.f"]')))


@pytest.mark.parametrize("change, message", [
    (('frame_time = "DT"\nprograms = ["plant.f"]', 'frametime = "DT"\nprograms = ["plant.f"]'),
     r"computer\.SIM\.frametime: unknown key"),
    (('D = "SIM" }', 'D = "SIMULATOR" }'), r"computer\.FCC\.reads\.D: unknown source 'SIMULATOR'"),
    (('reads = { DELTC = "FCC" }', 'reads = { DELTC = "FCC", X = "outside" }'),
     r"computer\.SIM\.reads\.X: no subroutine called by SIM reads X"),
    (('writes = ["DELTC"]', 'writes = []'), r"computer\.SIM\.reads\.DELTC: FCC does not write DELTC"),
    (('writes = ["D"]', 'writes = ["D", "E"]'), r"computer\.SIM\.writes: SIM does not compute E"),
    (('programs = ["plant.f"]', 'programs = ["plnt.f"]'), r"computer\.SIM\.programs\[0\]: no such program file"),
    (('value = 0.1', 'value = "0.1*X"'), r"parameters\.DT\.value: X is neither a number nor a parameter"),
    (('symbol = "K"', 'symbol = "s"'), r"parameters\.RK\.symbol: expected a symbol name"),
    (('input = "DC"', 'input = "E"'), r"transfer\.closed\.input: E is not an outside input"),
    (('title = "two computers"', 'title = "x"\n[names]\nD = "\\\\input{x}"'),
     r"names\.D: LaTeX command \\input not allowed in a name"),
])
def test_configuration_errors_name_the_key(tmp_path, change, message):
    old, new = change
    assert old in BASE
    with pytest.raises(InputError, match=r"^system\.toml: " + message):
        load_configuration(write(tmp_path, BASE.replace(old, new, 1)))


def test_multirate_is_refused(tmp_path):
    config = BASE.replace('[computer.FCC]', 'DT2 = { symbol = "T_2", value = 0.05, positive = true }\n[computer.FCC]')
    config = config.replace('frame_time = "DT"\nprograms = ["plant.f"]', 'frame_time = "DT2"\nprograms = ["plant.f"]')
    with pytest.raises(InputError, match=r"^system\.toml: computer: frame times DT, DT2 differ"):
        load_configuration(write(tmp_path, config))


def test_not_toml(tmp_path):
    with pytest.raises(InputError, match=r"^system\.toml:1:9: not valid TOML"):
        load_configuration(write(tmp_path, "title = \n"))


def test_error_message_is_one_line(tmp_path):
    with pytest.raises(InputError) as info:
        load_configuration(write(tmp_path, BASE.replace('calls = ["PLANT"]', 'calls = ["NONE"]')))
    assert "\n" not in str(info.value) and re.match(r"^[^:]+: [^:]+: ", str(info.value))


def test_case4_frame_times_are_scheduled_then_refused(tmp_path, monkeypatch):
    # Case 4's 75 ms and 50 ms: the timing object knows the 150 ms period; the translator
    # (synchronous frames only) refuses through it, with the same message as before
    config = BASE.replace('DT = { symbol = "T", value = 0.1 }',
                          'DT = { symbol = "T_1", value = 0.075 }\nDT2 = { symbol = "T_2", value = 0.05 }')
    config = config.replace('frame_time = "DT"\nprograms = ["plant.f"]', 'frame_time = "DT2"\nprograms = ["plant.f"]')
    with pytest.raises(InputError, match=r"^system\.toml: computer: frame times DT, DT2 differ: the translator "
                                         r"handles common, synchronous frames"):
        load_configuration(write(tmp_path, config))
    import derivations.program.config as config_module

    seen = []
    monkeypatch.setattr(config_module, "_validate", lambda r, cfg, used, *rest: seen.append(cfg))
    load_configuration(write(tmp_path, config))
    timing = seen[0].timing
    assert timing.period == sp.Rational(3, 20) and timing.phases == {"FCC": 2, "SIM": 3}


def test_every_existing_configuration_still_loads():
    # item 8: the format does not change -- the seed's configurations and the example load as written
    from pathlib import Path

    from derivations.seed.sources import CONFIGS_DIR

    files = sorted(Path(CONFIGS_DIR).glob("*.toml")) + [Path(__file__).resolve().parents[2] / "examples"
                                                        / "pi_euler" / "system.toml"]
    # Cases 1-3, Case 4 and its four element configurations, 50/70 ms, frame slip, the double
    # integration (issue 13's study), the example
    assert len(files) == 12
    for path in files:
        # the seed's configurations name its programs in seed/programs/, beside configs/
        multirate = path.name in ("case4.toml", "case3_50_70.toml", "frame_slip.toml")
        cfg = load_configuration(path, allow_outside=path.parent == Path(CONFIGS_DIR), multirate=multirate)
        assert cfg.timing.synchronous != multirate and cfg.transfer


def _two_rates(fcc: str, sim: str) -> str:
    config = BASE.replace('DT = { symbol = "T", value = 0.1 }',
                          f'DT1 = {{ symbol = "T_1", value = {fcc} }}\nDT2 = {{ symbol = "T_2", value = {sim} }}')
    config = config.replace('frame_time = "DT"\nprograms = ["control.f"]', 'frame_time = "DT1"\nprograms = ["control.f"]')
    return config.replace('frame_time = "DT"\nprograms = ["plant.f"]',
                          'frame_time = "DT2"\nbind = { DT = "DT2" }\nprograms = ["plant.f"]')


def test_multirate_loads_when_asked_and_binds_each_computers_names(tmp_path):
    cfg = load_configuration(write(tmp_path, _two_rates("0.05", "0.075")), multirate=True)
    assert cfg.timing.period == sp.Rational(3, 20) and cfg.timing.phases == {"FCC": 3, "SIM": 2}
    # PLANT's DT is the simulation computer's own frame time
    assert [q.reads for q in cfg.computers["SIM"].assignments] == [["D", "DELTC", "DT2"]]
    with pytest.raises(InputError, match=r"^system\.toml: computer: frame times DT1, DT2 differ: the translator"):
        load_configuration(write(tmp_path, _two_rates("0.05", "0.075")))


def test_incommensurate_frame_times_are_refused(tmp_path):
    with pytest.raises(InputError, match=r"^system\.toml: computer: frame times DT1, DT2 are not commensurate"):
        load_configuration(write(tmp_path, _two_rates("0.05", '"0.05*SQRT(2.)"')), multirate=True)


def test_same_frame_reads_need_one_rate(tmp_path):
    config = _two_rates("0.05", "0.075").replace('reads = { DC = "outside", D = "SIM" }',
                                                 'reads = { DC = "outside", D = { from = "SIM", frame = "same" } }')
    with pytest.raises(InputError, match=r'computer\.FCC\.reads\.D: frame = "same" needs SIM and FCC at one frame time'):
        load_configuration(write(tmp_path, config), multirate=True)


def test_a_common_period_of_too_many_frames_is_refused(tmp_path):
    # 50 ms against 50.1 ms: 501 frames in a 25.05 s period
    with pytest.raises(InputError, match=r"^system\.toml: computer: frame times DT1, DT2 have a common period of "
                                         r"25\.05 s, 501 frames of FCC: more than max_phases = 400; round"):
        load_configuration(write(tmp_path, _two_rates("0.05", "0.0501")), multirate=True)
    cfg = load_configuration(write(tmp_path, "max_phases = 600\n" + _two_rates("0.05", "0.0501")), multirate=True)
    assert cfg.timing.phases == {"FCC": 501, "SIM": 500}
    with pytest.raises(InputError, match=r"^system\.toml: max_phases: expected a positive integer"):
        load_configuration(write(tmp_path, "max_phases = 0\n" + _two_rates("0.05", "0.075")), multirate=True)


def test_a_title_carries_its_formulas_between_dollars_checked_when_read(tmp_path):
    from derivations.core.printing import Prose, configured

    good = BASE.replace('title = "two computers"', 'title = "two computers, $d/d_c$ at $T_{fcc}$"')
    cfg = load_configuration(write(tmp_path, good))
    assert isinstance(configured(cfg.title), Prose) and r"\(d/d_c\)" in configured(cfg.title).tex
    with pytest.raises(InputError, match=r"^system\.toml: title: unpaired '\$': a formula is written between two"):
        load_configuration(write(tmp_path, BASE.replace('title = "two computers"', 'title = "costs $5"')))
    with pytest.raises(InputError, match=r"^system\.toml: title: LaTeX command \\input not allowed in a name$"):
        load_configuration(write(tmp_path, BASE.replace('title = "two computers"',
                                                        'title = "x $\\\\input{secret}$"')))


def test_every_seed_symbol_is_the_symbol_its_name_gives_a_configuration():
    # the reader does not import the seed (a lower layer): it makes the same symbols from the names
    from derivations.program.config_parameters import REPORT_SYMBOLS

    for name in C.__all__:
        seed = getattr(C, name)
        assert REPORT_SYMBOLS[seed.name] is seed, name
    assert REPORT_SYMBOLS["Z_dT"] is C.Z_dT
