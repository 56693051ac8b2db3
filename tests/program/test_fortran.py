"""derivations.program.fortran: FORTRAN read as the compiler reads it (issue 8, item 4)."""
import pytest

from derivations.core.errors import InputError
from derivations.program.fortran import fixed_form, load_program, parse_program


def _program(*statements: str) -> str:
    return "\n".join(["      SUBROUTINE FOO", *statements, "      RETURN", "      END", ""])


def _assignments(program):
    return {a.target: a for s in program.subroutines.values() for a in s.assignments}


def test_sequence_field_is_ignored_with_a_note():
    line = "      X=Y+1.".ljust(72) + "*Z"       # a compiler reads X=Y+1.
    prog = parse_program(_program(line), "seq.f")
    x = _assignments(prog)["X"]
    assert x.reads == ["Y"]
    assert prog.notes == ("seq.f:2: columns 73-74 ignored (sequence field): *Z",)


def test_blank_sequence_field_gives_no_note():
    prog = parse_program(_program("      X=Y".ljust(90)), "blank.f")
    assert prog.notes == ()


def test_long_comment_lines_are_not_truncated_or_noted():
    prog = parse_program(_program("C " + "x" * 100, "      X=Y"), "c.f")
    assert prog.notes == ()


@pytest.mark.parametrize("mark", ["C", "c", "*", "!"])
def test_comment_styles(mark):
    prog = parse_program(_program(f"{mark}     a comment X=1", "      X=Y"), "c.f")
    assert list(_assignments(prog)) == ["X"]


@pytest.mark.parametrize("mark", ["1", "&", "+", "$"])
def test_continuation_marks_in_column_6(mark):
    prog = parse_program(_program("      X=Y+", f"     {mark}Z"), "k.f")
    assert set(_assignments(prog)["X"].reads) == {"Y", "Z"}


def test_statement_before_column_7_is_refused_with_fixed_form_message():
    with pytest.raises(InputError, match=r"^early\.f:2: text in column 1: fixed-form FORTRAN is expected"):
        parse_program(_program("X=Y"), "early.f")


def test_label_in_columns_1_to_5_is_accepted():
    prog = parse_program(_program("   10 X=Y"), "label.f")
    assert list(_assignments(prog)) == ["X"]


def test_tab_in_the_label_field_is_refused():
    with pytest.raises(InputError, match=r"^tab\.f:2: a tab in columns 1-6"):
        parse_program(_program("\tX=Y"), "tab.f")


def test_integer_division_is_computed_as_fortran_does_and_noted():
    prog = parse_program(_program("      U2=1/2*U1"), "int.f")
    assert _assignments(prog)["U2"].value == 0
    assert prog.notes == ("int.f:2: integer division 1/2 truncates to 0 (FORTRAN; write a real literal such "
                          "as 1./2. for the quotient)",)


def test_exact_integer_division_is_not_noted():
    prog = parse_program(_program("      U2=4/2*U1"), "int.f")
    assert prog.notes == ()


def test_free_form_file_is_read_as_free_form(tmp_path):
    path = tmp_path / "pi.f90"
    path.write_text("subroutine pi\n  e = yc - ym  ! error\n  u = rkp*e + &\n      s\nreturn\nend subroutine pi\n")
    prog = load_program(path)
    u = _assignments(prog)["U"]
    assert (u.line, u.last_line) == (3, 4)
    assert set(u.reads) == {"E", "RKP", "S"}


def test_free_form_text_in_a_fixed_form_file_is_refused(tmp_path):
    path = tmp_path / "pi.f"
    path.write_text("subroutine pi\n  e = yc - ym\nend subroutine pi\n")
    with pytest.raises(InputError, match=r"^pi\.f:1: text in column 1: fixed-form FORTRAN is expected.*\.f90"):
        load_program(path)


def test_non_utf8_file_names_the_line(tmp_path):
    path = tmp_path / "latin.f"
    path.write_bytes(b"      SUBROUTINE FOO\nC caf\xe9\n      X=Y\n      END\n")
    with pytest.raises(InputError, match=r"^latin\.f:2: not UTF-8 text \(byte 0xe9\)"):
        load_program(path)


def test_very_long_statement_is_a_clean_error():
    terms = "+".join(f"X{k}" for k in range(400))
    lines = ["      Y=" + terms[:60]] + [f"     1{terms[k:k + 60]}" for k in range(60, len(terms), 60)]
    with pytest.raises(InputError, match=r"^long\.f:\d+: .*(nests too deeply|continuation)"):
        parse_program(_program(*lines), "long.f")


def test_fixed_form_keeps_line_numbers():
    text, notes = fixed_form("C x\n      X=Y\n", "f.f")
    assert text.splitlines()[1] == "      X=Y" and notes == ()


@pytest.mark.parametrize("text", ["9.0**9**9", "2**65", "0.5**(-100)", "2.**(3**5)"])
def test_exponent_towers_are_refused_not_computed(text):
    from derivations.program.fortran import parse_expression

    with pytest.raises(InputError, match=r"^cfg: k: exponent -?\d+ is beyond the limit of 64"):
        parse_expression(text, "cfg: k")


@pytest.mark.parametrize("text, value", [("2**64", 2**64), ("1**1000", 1), ("2.0**0.5", None)])
def test_moderate_powers_are_exact(text, value):
    import sympy as sp

    from derivations.program.fortran import parse_expression

    result = parse_expression(text, "cfg: k")
    assert result == (sp.sqrt(2) if value is None else value)


def test_a_character_the_report_cannot_set_is_refused_at_its_line_and_column():
    with pytest.raises(InputError, match=r"^u\.f:2: character U\+2014 EM DASH in column 9 cannot be set"):
        parse_program(_program("C     X \u2014 Y", "      X=Y"), "u.f")


def test_latin1_and_declared_symbols_in_comments_are_accepted():
    prog = parse_program(_program("C     caf\u00e9, \u0394 = 0.5, \u03c9T < \u03c0", "      X=Y"), "ok.f")
    assert list(_assignments(prog)) == ["X"]


def test_a_control_character_is_refused():
    with pytest.raises(InputError, match=r"^cc\.f:2: control character U\+0007"):
        parse_program(_program("C     bell \x07", "      X=Y"), "cc.f")


def test_a_parse_is_memoized_and_an_error_is_raised_again():
    # a study parses the same texts for every candidate: one parse per process, its result frozen;
    # a refused text is refused every time (an error is never what the memo holds)
    text = "      SUBROUTINE A\n      X = Y + 1\n      END\n"
    assert parse_program(text, "a.f") is parse_program(text, "a.f")
    assert parse_program(text, "b.f") is not parse_program(text, "a.f")   # errors name their file
    bad = "      SUBROUTINE A\n      X = Y +\n      END\n"
    for _ in range(2):
        with pytest.raises(InputError, match=r"a\.f:2"):
            parse_program(bad, "a.f")
