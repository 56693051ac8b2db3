"""Fuzzing (issue 9, item 5): the parser and the configuration reader never fail uncleanly.

Hypothesis mutates valid inputs (the worked example's program and configuration) by
inserting, deleting and replacing characters and tokens. Every outcome must be a parse
or an :class:`InputError`; any other exception is a bug. The full run (about 10,000
examples) is marked ``slow`` and runs in CI; a short run with the same strategies runs
always, so that the strategies themselves are exercised.
"""
import copy
import json
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from derivations.core.errors import InputError
from derivations.program.config import load_configuration
from derivations.program.fortran import parse_program

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pi_euler"
PROGRAM = (EXAMPLE / "pi.f").read_text()
CONFIG = (EXAMPLE / "system.toml").read_text()

FORTRAN_TOKENS = ["IF", "GOTO 10", "DO 10 I=1,2", "CALL X", "(", ")", "**", "*", "/", "+", "-", "=", ",",
                  ".", "1", "0", "1.E999", "1/2", "2**99", "9.0**9**9", "EXP(", "SQRT(", "X", "I", "\n",
                  "\n     1", "\nC ", "\n   10 ", "\t", "RETURN\n", "END\n", "SUBROUTINE Q\n", "'", '"',
                  "!", "&", "é", "\u2014", "\x00", " " * 70, "COMMON /A/ X", "REAL X", "Y(1)"]
TOML_TOKENS = ["[", "]", "{", "}", "=", '"', "'", ",", "\n", "[[plant]]", "[computer.X]", "frame_time",
               "reads", "writes", "cut", "same", "previous", "outside", "plant", "0", "-1", "1e-308", "nan",
               "inf", "true", "9.0**9**9", "\\", "\\left(", "^^5c", "../", "/etc/passwd", "é", "\u4e2d",
               "\x07", "CPU", "PI", "DT", "U", "Y", "YC", "numerator", "denominator", "title"]


@st.composite
def mutated(draw, text: str, tokens: list[str], max_edits: int = 4):
    """``text`` with a few random edits: a token inserted, a span deleted or replaced."""
    for _ in range(draw(st.integers(1, max_edits))):
        at = draw(st.integers(0, len(text)))
        kind = draw(st.sampled_from(["insert", "delete", "replace", "char"]))
        if kind == "insert":
            text = text[:at] + draw(st.sampled_from(tokens)) + text[at:]
        elif kind == "delete":
            text = text[:at] + text[at + draw(st.integers(1, 12)):]
        elif kind == "replace":
            text = text[:at] + draw(st.sampled_from(tokens)) + text[at + draw(st.integers(1, 6)):]
        else:
            text = text[:at] + draw(st.characters(codec="utf-8")) + text[at:]
    return text


def toml_text(value, top: bool = True) -> str:
    """A TOML document (inline tables throughout) for a dict of TOML values."""
    if isinstance(value, dict):
        items = [f"{json.dumps(str(k))} = {toml_text(v, False)}" for k, v in value.items()]
        return "\n".join(items) + "\n" if top else "{ " + ", ".join(items) + " }"
    if isinstance(value, list):
        return "[" + ", ".join(toml_text(v, False) for v in value) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if value != value else ("inf" if value == float("inf") else "-inf" if value == float("-inf")
                                              else repr(value))
    if isinstance(value, int):
        return str(value)
    return json.dumps(value)


LEAVES = st.one_of(st.sampled_from(TOML_TOKENS), st.text(max_size=12), st.integers(-10**6, 10**6),
                   st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
                   st.lists(st.sampled_from(TOML_TOKENS + [0, 1, -1]), max_size=3),
                   st.dictionaries(st.sampled_from(TOML_TOKENS), st.sampled_from(TOML_TOKENS), max_size=2))


def _paths(value, prefix=()):
    yield prefix
    if isinstance(value, dict):
        for k, v in value.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _paths(v, prefix + (i,))


@st.composite
def restructured(draw, data: dict, max_edits: int = 3):
    """The parsed configuration with values replaced, keys deleted or added anywhere."""
    data = copy.deepcopy(data)
    for _ in range(draw(st.integers(1, max_edits))):
        path = draw(st.sampled_from(list(_paths(data))[1:]))
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["replace", "delete", "add"]))
        if action == "delete":
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[draw(st.sampled_from(TOML_TOKENS))] = draw(LEAVES)
        else:
            parent[path[-1]] = draw(LEAVES)
    return toml_text(data)


CONFIG_DATA = tomllib.loads(CONFIG)


def _parse_program(text: str):
    try:
        parse_program(text, "fuzz.f")
    except InputError as exc:
        assert str(exc).startswith("fuzz.f:"), str(exc)


def _load_configuration(tmp: Path, text: str):
    path = tmp / "system.toml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load_configuration(path)
    except InputError as exc:
        assert str(exc).startswith(("system.toml", "pi.f")), str(exc)


_FAST = settings(max_examples=60, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
_FULL = settings(max_examples=6000, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
_FULL_CONFIG = settings(_FULL, max_examples=2000)


@pytest.fixture
def workdir(tmp_path):
    (tmp_path / "pi.f").write_text(PROGRAM)
    return tmp_path


@_FAST
@given(mutated(PROGRAM, FORTRAN_TOKENS))
def test_parser_fails_cleanly(text):
    _parse_program(text)


@_FAST
@given(text=mutated(CONFIG, TOML_TOKENS))
def test_configuration_reader_fails_cleanly(workdir, text):
    _load_configuration(workdir, text)


@_FAST
@given(text=restructured(CONFIG_DATA))
def test_configuration_values_fail_cleanly(workdir, text):
    _load_configuration(workdir, text)


def test_the_serializer_round_trips():
    assert tomllib.loads(toml_text(CONFIG_DATA)) == CONFIG_DATA


@pytest.mark.slow
@_FULL
@given(mutated(PROGRAM, FORTRAN_TOKENS, max_edits=8))
def test_parser_fails_cleanly_full(text):
    _parse_program(text)


@pytest.mark.slow
@_FULL_CONFIG
@given(text=mutated(CONFIG, TOML_TOKENS, max_edits=8))
def test_configuration_reader_fails_cleanly_full(workdir, text):
    _load_configuration(workdir, text)


@pytest.mark.slow
@_FULL_CONFIG
@given(text=restructured(CONFIG_DATA, max_edits=5))
def test_configuration_values_fail_cleanly_full(workdir, text):
    _load_configuration(workdir, text)
