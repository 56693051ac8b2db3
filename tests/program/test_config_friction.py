"""Friction removed from the configuration format (issue 8, item 5): each fix pins its message."""
import shutil
from pathlib import Path

import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.loops.translate import translate
from derivations.program.config import check_latex, load_configuration

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pi_euler"


def _config(tmp_path, *changes):
    shutil.copytree(EXAMPLE, tmp_path / "ex")
    path = tmp_path / "ex" / "system.toml"
    text = path.read_text()
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new, 1)
    path.write_text(text)
    return path


def test_frame_time_as_a_number_says_it_wants_a_parameter(tmp_path):
    path = _config(tmp_path, ('frame_time = "DT"', "frame_time = 0.04"))
    with pytest.raises(InputError, match=r'^system\.toml: computer\.CPU\.frame_time: expected the name of a '
                                         r'parameter, e\.g\. frame_time = "DT" with DT = \{ symbol = "T", '
                                         r'value = 0\.04 \}'):
        load_configuration(path)


def test_a_value_may_be_an_expression_of_other_parameters(tmp_path):
    path = _config(tmp_path, ('GI = { symbol = "K_I", value = "0.5" }',
                              'GI = { symbol = "K_I", value = "GP/3." }'))
    cfg = load_configuration(path)
    assert cfg.parameters["GI"].value == sp.Rational(1, 2)


def test_parameters_defined_in_a_circle_are_refused(tmp_path):
    path = _config(tmp_path, ('GP = { symbol = "K_P", value = "1.5" }', 'GP = { symbol = "K_P", value = "GI*2." }'),
                   ('GI = { symbol = "K_I", value = "0.5" }', 'GI = { symbol = "K_I", value = "GP/3." }'))
    with pytest.raises(InputError, match=r"^system\.toml: parameters\.G[IP]\.value: parameters defined in a circle: "):
        load_configuration(path)


def test_the_name_of_a_positive_report_symbol_does_not_forbid_a_negative_value(tmp_path):
    # K is positive in the seed; a user's K may be -2 unless the file says positive = true
    path = _config(tmp_path, ('GP = { symbol = "K_P", value = "1.5" }', 'GP = { symbol = "K", value = "-2." }'))
    cfg = load_configuration(path)
    assert cfg.parameters["GP"].value == -2 and not cfg.parameters["GP"].symbol.is_positive
    assert translate(cfg).transfer_functions


def test_positive_true_still_refuses_a_negative_value(tmp_path):
    path = _config(tmp_path, ('GP = { symbol = "K_P", value = "1.5" }',
                              'GP = { symbol = "K", value = "-2.", positive = true }'))
    with pytest.raises(InputError, match=r"^system\.toml: parameters\.GP\.value: K is a positive symbol; -2 is not"):
        load_configuration(path)


def test_integer_division_in_a_value_says_it_truncates(tmp_path):
    path = _config(tmp_path, ('DT = { symbol = "T", value = "0.1" }', 'DT = { symbol = "T", value = "1/25" }'))
    with pytest.raises(InputError, match=r"^system\.toml: parameters\.DT\.value: integer division 1/25 truncates "
                                         r"to 0 \(FORTRAN; write a real literal such as 1\./25\. for the quotient\)"):
        load_configuration(path)


def test_a_cut_may_name_the_computer(tmp_path):
    path = _config(tmp_path, ('cut = { reader = "PI", variable = "Y" }', 'cut = { reader = "CPU", variable = "Y" }'))
    cfg = load_configuration(path)
    assert cfg.transfer["C"].cut.reader == "PI"


def test_an_unknown_cut_reader_lists_the_valid_names(tmp_path):
    path = _config(tmp_path, ('cut = { reader = "PI", variable = "Y" }', 'cut = { reader = "PX", variable = "Y" }'))
    with pytest.raises(InputError, match=r"^system\.toml: transfer\.C\.cut\.reader: subroutine PX is called by no "
                                         r"computer \(expected one of PI, CPU or plant\)"):
        load_configuration(path)


def test_sources_are_case_insensitive(tmp_path):
    path = _config(tmp_path, ('reads = { YC = "outside", Y = "plant" }', 'reads = { YC = "Outside", Y = "Plant" }'))
    cfg = load_configuration(path)
    assert {r.source for r in cfg.computers["CPU"].reads.values()} == {"outside", "plant"}


def test_a_program_outside_the_configurations_directory_is_refused(tmp_path):
    outside = tmp_path / "elsewhere.f"
    shutil.copy(EXAMPLE / "pi.f", outside)
    path = _config(tmp_path, ('programs = ["pi.f"]', 'programs = ["../elsewhere.f"]'))
    with pytest.raises(InputError, match=r"^system\.toml: computer\.CPU\.programs\[0\]: \.\./elsewhere\.f is "
                                         r"outside the configuration's directory \(ex/\); move it there, or pass "
                                         r"--allow-outside"):
        load_configuration(path)
    assert load_configuration(path, allow_outside=True).computers["CPU"].programs


@pytest.mark.parametrize("name, message", [
    ("u^^5cinput", r"'\^\^' \(TeX's character escape\) not allowed"),
    (r"\left( u", r"\\left without \\right"),
    ("y_c_d", r"double subscript"),
    (r"\frac{y}", r"\\frac needs 2 argument"),
    (r"\dot", r"\\dot needs 1 argument"),
])
def test_names_follow_the_grammar(name, message):
    with pytest.raises(InputError, match="^w: " + message):
        check_latex(name, "w")


@pytest.mark.parametrize("name", [r"\hat{\dot{e}}", r"\delta_{T_c}", r"{e}^{(FCC)}", r"\ddot{d}_p", r"(GM_0)^T",
                                  r"\frac{y}{y_c}", r"\left(u\right)", r"y_{c}^{2}", r"\mathrm{cut}\,x"])
def test_names_the_seed_and_the_examples_use_pass(name):
    assert check_latex(name, "w") == name
