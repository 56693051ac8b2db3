"""Program text: the seed's FORTRAN parsed to exact sympy, and everything else refused."""
import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.seed.sources import PROGRAMS_DIR
from derivations.program.fortran import (FortranName, load_program, parse_expression,
                                      parse_program)

F = FortranName


def _sub(text):
    return "      SUBROUTINE S\n" + "".join(f"      {line}\n" for line in text) + "      RETURN\n      END\n"


def test_control_as_printed_in_fig_10():
    prog = load_program(PROGRAMS_DIR / "control.f")
    sub = prog.subroutines["CONTROL"]
    assert [a.target for a in sub.assignments] == ["E", "EDOTHT", "EP", "DELTC"]
    assert [a.line for a in sub.assignments] == [8, 9, 10, 11]
    assert sub.assignments[1].value == (F("E") - F("EP")) / F("DT")
    assert sub.assignments[3].value == F("RK") * (F("TL") * F("EDOTHT") + F("E"))
    assert sub.assignments[3].text.strip() == "DELTC=RK*(TL*EDOTHT+E)"
    assert sub.assignments[0].where == "control.f:8"


def test_seed_programs_and_their_corrections():
    subs = {}
    for name in ("control.f", "engine.f", "aero.f", "smart.f"):
        prog = load_program(PROGRAMS_DIR / name)
        subs.update(prog.subroutines)
        assert prog.corrections, f"{name} records no correction"
    assert list(subs) == ["CONTROL", "ENGINE", "AERO", "SMART"]
    assert [a.target for a in subs["SMART"].assignments] == ["TIME", "DDOT", "DDDOTP", "D", "DDOTP"]
    engine = subs["ENGINE"].assignments[0].value
    assert engine == sp.exp(-F("A") * F("DT")) * F("DELT") + (1 - sp.exp(-F("A") * F("DT"))) * F("DELTC")
    corrections = " ".join(load_program(PROGRAMS_DIR / "control.f").corrections)
    assert "EDOTHT-" in corrections and "DELIC" in corrections and "E=DC-DEDOTHT" in corrections


def test_numbers_are_exact_and_integer_division_truncates():
    prog = parse_program(_sub(["X=1.5D-3+.5+2.+7/2+(-7)/2+2**(-1)+2.0**(-1)+3.E2"]), "n.f")
    value = prog.subroutines["S"].assignments[0].value
    assert value == sp.Rational(3, 2000) + sp.Rational(1, 2) + 2 + 3 - 3 + 0 + sp.Rational(1, 2) + 300
    assert parse_expression("0.3**2*SQRT(2.)", "k") == sp.Rational(9, 100) * sp.sqrt(2)


def test_intrinsics_of_constants():
    value = parse_program(_sub(["X=SQRT(A)+COS(B)+DEXP(C)+ALOG(D)+ABS(E)"]), "i.f").subroutines["S"].assignments[0].value
    assert value == sp.sqrt(F("A")) + sp.cos(F("B")) + sp.exp(F("C")) + sp.log(F("D")) + sp.Abs(F("E"))


def test_continuation_lines_keep_the_first_line():
    prog = parse_program("C comment\n      SUBROUTINE S\n      X=1+\n     1Y\n      END\n", "c.f")
    a = prog.subroutines["S"].assignments[0]
    assert (a.line, a.last_line, a.value) == (3, 4, F("Y") + 1)


def test_syntax_error_names_file_and_line():
    # the transcription's own slip (Table 12): EDOTHT- for EDOTHT=
    with pytest.raises(InputError, match=r"^ctl\.f:3: syntax error: EDOTHT- \(E-EP\)/DT$"):
        parse_program(_sub(["E=DC-D", "EDOTHT- (E-EP)/DT"]), "ctl.f")
    with pytest.raises(InputError, match=r"^ctl\.f:2: syntax error"):
        parse_program(_sub(["E=DC-DEDOTHT=(E-EP)/DT"]), "ctl.f")


@pytest.mark.parametrize("statement, shown", [
    ("IF (X .GT. 1) Y=2", "IF (X .GT. 1) Y=2"),
    ("GOTO 10", "GOTO 10"),
    ("CALL FOO", "CALL FOO"),
    ("WRITE(6,*) X", "WRITE(6,*) X"),
    ("CONTINUE", "CONTINUE"),
])
def test_unsupported_statements_are_refused(statement, shown):
    with pytest.raises(InputError, match=r"^u\.f:3: statement not supported: " + __import__("re").escape(shown)):
        parse_program(_sub(["X=1", statement]), "u.f")


def test_block_constructs_declarations_and_units_are_refused():
    with pytest.raises(InputError, match=r"^b\.f:2: statement not supported: DO 20 I=1,3$"):
        parse_program("      SUBROUTINE S\n      DO 20 I=1,3\n   20 X=1\n      END\n", "b.f")
    with pytest.raises(InputError, match=r"^b\.f:2: statement not supported: COMMON /B/ X"):
        parse_program("      SUBROUTINE S\n      COMMON /B/ X\n      X=1\n      END\n", "b.f")
    with pytest.raises(InputError, match=r"^b\.f:1: program unit not supported"):
        parse_program("      PROGRAM P\n      X=1\n      END\n", "b.f")
    with pytest.raises(InputError, match=r"^b\.f:1: dummy arguments not supported"):
        parse_program("      SUBROUTINE S(X)\n      X=1\n      END\n", "b.f")
    with pytest.raises(InputError, match=r"^b\.f:3: statement after RETURN"):
        parse_program("      SUBROUTINE S\n      RETURN\n      X=1\n      END\n", "b.f")


def test_arrays_functions_and_integer_names_are_refused():
    with pytest.raises(InputError, match=r"^a\.f:2: arrays and functions"):
        parse_program(_sub(["X=Y(2)"]), "a.f")
    with pytest.raises(InputError, match=r"^a\.f:2: KP is INTEGER by FORTRAN's implicit typing"):
        parse_program(_sub(["X=KP*2."]), "a.f")
    with pytest.raises(InputError, match=r"^a\.f:2: intrinsic MAX not supported"):
        parse_program(_sub(["X=MAX(A,B)"]), "a.f")


def test_expressions_are_parsed_not_evaluated():
    with pytest.raises(InputError, match=r"^k: not a FORTRAN expression"):
        parse_expression("__import__('os').system('true')", "k")
    with pytest.raises(InputError, match=r"^k: "):
        parse_expression("A .AND. B", "k")
