"""derivations.program.config_plant: a ``[[plant]]`` by coefficients or by a state space (A, B, C, D)."""
import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
import sympy as sp

import derivations as da
from derivations.core.errors import InputError

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pi_euler"
COEFFICIENTS = 'numerator = ["AM"]\ndenominator = [[1, 0], [1, "AM"]]'
#: the servo a_m/(s (s + a_m)) of examples/pi_euler as a state space: position and velocity
SERVO = 'A = [[0, 1], [0, "-AM"]]\nB = [[0], ["AM"]]\nC = [[1, 0]]'


def _config(tmp_path: Path, plant: str, parameters: str = "") -> Path:
    shutil.copy(EXAMPLE / "pi.f", tmp_path / "pi.f")
    text = (EXAMPLE / "system.toml").read_text()
    assert COEFFICIENTS in text
    text = text.replace(COEFFICIENTS, plant)
    if parameters:
        text = text.replace("[parameters]\n", "[parameters]\n" + parameters + "\n")
    (tmp_path / "system.toml").write_text(text)
    return tmp_path / "system.toml"


def test_a_state_space_is_read_as_its_transfer_function(tmp_path):
    by_coefficients = da.load(EXAMPLE / "system.toml").plant[0]
    by_state_space = da.load(_config(tmp_path, SERVO + "\nD = [[0]]")).plant[0]
    assert sp.cancel(by_coefficients.G - by_state_space.G) == 0
    assert (by_state_space.numerator, by_state_space.denominator) == (by_coefficients.numerator,
                                                                      by_coefficients.denominator)


def test_the_loop_is_the_same_by_either_form(tmp_path):
    ours = da.analyse(da.load(_config(tmp_path, SERVO)))
    reference = da.analyse(da.load(EXAMPLE / "system.toml"))
    for name, tf in reference.transfer_functions.items():
        other = ours.transfer_functions[name]
        assert np.allclose(other.num, tf.num, rtol=1e-12, atol=0) and np.allclose(other.den, tf.den, rtol=1e-12, atol=0)


def test_a_third_order_state_space_agrees_with_scipy(tmp_path):
    # a mass-spring-damper driven through an actuator lag a_m, symbolic entries; scipy's ss2tf is
    # the independent route (numeric: the poles from A's eigenvalues, the zeros likewise)
    plant = ('A = [[0, 1, 0], ["-WN*WN", "-2*ZETA*WN", 1], [0, 0, "-AM"]]\n'
             'B = [[0], [0], ["AM"]]\nC = [["WN*WN", 0, 0]]')
    cfg = da.load(_config(tmp_path, plant, 'WN = { symbol = "omega_n", value = "3" }\n'
                                           'ZETA = { symbol = "zeta", value = "0.4" }'))
    path = cfg.plant[0]
    A = np.array([[0, 1, 0], [-9, -2.4, 1], [0, 0, -2.0]])   # a_m = 2: the lag
    num, den = scipy.signal.ss2tf(A, np.array([[0], [0], [2.0]]), np.array([[9.0, 0, 0]]), np.array([[0.0]]))
    num = np.trim_zeros(num[0], "f")
    assert np.allclose(path.denominator, den, rtol=1e-12, atol=1e-12)
    assert np.allclose(path.numerator, num, rtol=1e-10, atol=1e-12)   # ss2tf's numerator by eigenvalues


@pytest.mark.parametrize("plant, match", [
    ('A = [[0, 1]]\nB = [[0], [1]]\nC = [[1, 0]]', r"plant\[0\]\.A: expected a square matrix, got 1 x 2"),
    ('A = [[0, 1], [0, 0]]\nB = [[0, 1], [1, 0]]\nC = [[1, 0]]', r"plant\[0\]\.B: expected 2 rows of one entry"),
    ('A = [[0, 1], [0, 0]]\nB = [[0], [1]]\nC = [[1], [0]]', r"plant\[0\]\.C: expected one row of 2 entries"),
    ('A = [[0, 1], [0]]\nB = [[0], [1]]\nC = [[1, 0]]', r"plant\[0\]\.A: its rows have different lengths \(2, 1\)"),
    ('A = [0, 1]\nB = [[0], [1]]\nC = [[1, 0]]', r"plant\[0\]\.A: expected a matrix"),
    (SERVO + "\nD = [[1]]", r"plant\[0\]\.D: G\(s\) must be strictly proper"),
    (SERVO + "\nD = [[0, 0]]", r"plant\[0\]\.D: expected \[\[d\]\]"),
    ('A = [[0, 1], [0, "-AM"]]\nB = [[0], ["AM"]]', r"plant\[0\]\.C: missing"),
    (SERVO + '\nnumerator = ["AM"]', r"plant\[0\]: give G\(s\) either by numerator and denominator or by a state space"),
    ('A = [[0, 1], [0, "-QQ"]]\nB = [[0], ["AM"]]\nC = [[1, 0]]', r"plant\[0\]\.A\[1\]\[1\]: unknown parameter QQ"),
    ('A = [[0, 1], [0, "-AM"]]\nB = [[0], ["AM"]]\nC = [[0, 0]]', r"plant\[0\]\.C: G\(s\) must be nonzero"),
    # the second state is never reached from the input: its pole -a_m would vanish from G(s)
    ('A = [[-1, 0], [0, "-AM"]]\nB = [[1], [0]]\nC = [[1, 1]]',
     r"plant\[0\]\.A: the state space has a mode that the input does not reach or the output does not see"),
])
def test_a_bad_state_space_is_refused_in_one_line_naming_its_key(tmp_path, plant, match):
    with pytest.raises(InputError, match=r"system\.toml: " + match):
        da.load(_config(tmp_path, plant))


def test_a_mode_hidden_only_at_the_parameter_values_is_refused(tmp_path):
    # poles -1 and -a_m, both seen: G(s) = (2 s + 1 + a_m)/((s + 1)(s + a_m)), minimal for a_m != 1
    plant = 'A = [[-1, 0], [0, "-AM"]]\nB = [[1], [1]]\nC = [[1, 1]]'
    assert da.load(_config(tmp_path, plant)).plant[0].denominator == (1.0, 3.0, 2.0)
    path = _config(tmp_path, plant)
    path.write_text(path.read_text().replace('AM = { symbol = "a_m", value = "2.0"', 'AM = { symbol = "a_m", value = "1.0"'))
    with pytest.raises(InputError, match=r"plant\[0\]\.A: the state space has a mode at the parameter values that"):
        da.load(path)
