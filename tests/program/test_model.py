"""derivations.program.model: the configuration's dataclasses and the data derived once from them."""
from pathlib import Path

import sympy as sp

from derivations.core import symbols as S
from derivations.seed import symbols as C
from derivations.program.fortran import FortranName
from derivations.program.model import Computer, Cut
from derivations.seed.sources import builtin_configuration

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pi_euler" / "system.toml"


def test_computer_assignments_follow_the_calls():
    sim = builtin_configuration("case3").computers["SIM"]
    # case3.toml: calls = ["ENGINE", "AERO", "SMART"]; the frame runs them in that order
    subs = [q.subroutine for q in sim.assignments]
    assert subs == sorted(subs, key=["ENGINE", "AERO", "SMART"].index)
    assert set(sim.computed) == {q.target for q in sim.assignments}
    assert all(sim.computed[q.target] is next(a for a in sim.assignments if a.target == q.target)
               for q in sim.assignments)


def test_derived_fields_of_case3_as_its_file_declares():
    cfg = builtin_configuration("case3")
    # case3.toml: FCC reads DC from outside and writes DELTC; SIM writes D
    assert cfg.outside_inputs == ["DC"]
    assert cfg.writers == {"DELTC": "FCC", "D": "SIM"}
    assert cfg.owners == {"CONTROL": "FCC", "ENGINE": "SIM", "AERO": "SIM", "SMART": "SIM"}
    assert cfg.writer("D").name == "SIM" and cfg.writer("E") is None
    assert cfg.subroutine_owner("AERO").name == "SIM" and cfg.subroutine_owner("NONE") is None
    assert [p.name for p in cfg.programs] == ["control.f", "engine.f", "aero.f", "smart.f"]
    assert cfg.symbols[FortranName("RK")] is C.K and cfg.symbols[FortranName("DT")] is S.T
    assert cfg.values[C.K] == sp.Rational(9, 100) * sp.sqrt(2)


def test_cut_describes_its_reader():
    assert Cut("PI", "Y").describe() == "Y as read by PI"
    assert Cut("plant", "U").describe() == "U as read by the plant"


def test_a_computer_is_plain_data():
    from derivations.program.config import load_configuration

    cpu = load_configuration(EXAMPLE).computers["CPU"]
    again = Computer(cpu.name, cpu.title, cpu.frame_time, cpu.programs, cpu.calls, cpu.reads, cpu.writes, cpu.key)
    assert again == cpu and again.assignments == cpu.assignments
