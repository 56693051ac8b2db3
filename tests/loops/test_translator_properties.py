"""Property: the translated transfer function is what the program does, frame by frame.

Random well-formed linear programs on one or two computers, with random timing (reads
from the other computer in the previous or, one way, the same frame), are translated; the
impulse response of the transfer function (expanded in powers of 1/z) must equal the one
obtained by executing the same assignments frame by frame with floats under the seed's
timing rules.  The executor below is deliberately tiny and independent: it shares nothing
with the translator but the parsed assignments.
"""
import textwrap

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings, strategies as st

from derivations.program.config import load_configuration
from derivations.program.fortran import FortranName
from derivations.loops.translate import translate
from derivations.core.numeric import impulse_coefficients

FRAMES = 25
COEFFICIENTS = ["1", "-1", "0.5", "-0.5", "0.25", "0.75", "G", "-G", "DT"]
VALUES = {"G": 0.5, "DT": 0.1}


def execute(cfg, output, frames, impulse=True):
    """Each computer: its own memory; at frame start read inputs (outside: the impulse at
    frame 0; another computer: the value it had at frame start, or after its frame for a
    same-frame read); then run the statements in order.  Record values at frame start.

    Returns the output's values and the largest magnitude any variable reached."""
    memory = {c: {} for c in cfg.computers}
    largest = 1.0
    order = sorted(cfg.computers, key=lambda c: any(r.same_frame for r in cfg.computers[c].reads.values()))
    out = []
    owner = cfg.writer(output).name
    for k in range(frames):
        start = {c: dict(m) for c, m in memory.items()}
        out.append(start[owner].get(output, 0.0))
        for c in order:
            computer = cfg.computers[c]
            env = {}
            for var, rd in computer.reads.items():
                if rd.source == "outside":
                    env[var] = 1.0 if k == 0 and impulse else 0.0
                else:
                    env[var] = (memory if rd.same_frame else start)[rd.source].get(var, 0.0)
            for sub in computer.calls:
                for asg in sub.assignments:
                    values = {FortranName(q): env.get(q, VALUES.get(q, memory[c].get(q, 0.0))) for q in asg.reads}
                    memory[c][asg.target] = float(asg.value.xreplace(values))
                    largest = max(largest, abs(memory[c][asg.target]))
    return np.array(out), largest


@st.composite
def systems(draw):
    """A configuration (TOML text, program texts) and the output it asks for."""
    two = draw(st.booleans())
    names = {"CA": ["XA", "YA", "WA", "Q"], "CB": ["XB", "YB", "WB", "Q"]}
    computers = ["CA", "CB"] if two else ["CA"]
    targets = {c: draw(st.lists(st.sampled_from(names[c]), min_size=1, max_size=4, unique=True)) for c in computers}
    written = {c: [t for t in targets[c] if t != "Q"] for c in computers}
    if two and not (written["CA"] and written["CB"]):
        two, computers = False, ["CA"]
    if not written["CA"]:
        targets["CA"].insert(0, "XA")
        written["CA"] = ["XA"]
    same = two and draw(st.booleans())
    programs, reads, uses_G = {}, {}, False
    for c in computers:
        other = "CB" if c == "CA" else "CA"
        readable = list(targets[c]) + (["U"] if c == "CA" else []) + (written[other] if two else [])
        lines, read = [], set()
        for i, target in enumerate(targets[c]):
            terms = draw(st.lists(st.tuples(st.sampled_from(COEFFICIENTS), st.sampled_from(readable)),
                                  min_size=1, max_size=3))
            if c == "CA" and i == 0:
                terms.append(("1", "U"))   # the input reaches the programs
            rhs = "+".join(f"({k})*{v}" for k, v in terms)
            if draw(st.booleans()) and draw(st.booleans()):
                rhs += "+0.125"            # a constant: an operating point, not a signal
            lines.append(f"      {target}={rhs}")
            read |= {v for _, v in terms}
            uses_G |= any("G" in k for k, _ in terms)
        calls = [f"S{c}1"] if len(lines) < 2 or not draw(st.booleans()) else [f"S{c}1", f"S{c}2"]
        cut = len(lines) // 2 if len(calls) == 2 else len(lines)
        text = f"      SUBROUTINE S{c}1\n" + "\n".join(lines[:cut]) + "\n      RETURN\n      END\n"
        if len(calls) == 2:
            text += f"      SUBROUTINE S{c}2\n" + "\n".join(lines[cut:]) + "\n      RETURN\n      END\n"
        programs[c] = (text, calls)
        reads[c] = {}
        for v in sorted(read - set(targets[c])):
            if v == "U":
                reads[c][v] = '"outside"'
            elif c == "CB" and same:
                reads[c][v] = '{ from = "CA", frame = "same" }'
            else:
                reads[c][v] = f'"{other}"'
    output = draw(st.sampled_from(written[computers[-1]]))
    config = ['title = "random"', "[parameters]", 'DT = { symbol = "T", value = 0.1 }']
    if uses_G:
        config.append('G = { symbol = "g", value = 0.5 }')
    for c in computers:
        r = ", ".join(f"{k} = {v}" for k, v in reads[c].items())
        config += [f"[computer.{c}]", 'frame_time = "DT"', f'programs = ["{c}.f"]',
                   f"calls = [{', '.join(repr(q) for q in programs[c][1])}]".replace("'", '"'),
                   f"reads = {{ {r} }}", f"writes = [{', '.join(chr(34) + q + chr(34) for q in written[c])}]"]
    config += ["[transfer.H]", f'output = "{output}"', 'input = "U"']
    return "\n".join(config) + "\n", {c: programs[c][0] for c in computers}, output


def _check(tmp_path_factory, system):
    config, programs, output = system
    root = tmp_path_factory.mktemp("random")
    for c, text in programs.items():
        (root / f"{c}.f").write_text(text)
    (root / "system.toml").write_text(config)
    cfg = load_configuration(root / "system.toml")
    H = translate(cfg).transfer_functions["H"]
    h = impulse_coefficients(H.subs(cfg.values), FRAMES)
    (run, largest), (rest, _) = execute(cfg, output, FRAMES), execute(cfg, output, FRAMES, impulse=False)
    run = run - rest   # less the operating point that constants set
    # float rounding in the executed program scales with its largest value
    assert np.allclose(h, run, rtol=0, atol=1e-9 * largest), (config, programs, h, run)


@settings(max_examples=20, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(systems())
def test_transfer_function_is_the_frame_by_frame_response(tmp_path_factory, system):
    _check(tmp_path_factory, system)


@pytest.mark.slow
@settings(max_examples=300, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(systems())
def test_transfer_function_is_the_frame_by_frame_response_many(tmp_path_factory, system):
    _check(tmp_path_factory, system)


def test_the_executor_sees_a_one_frame_delay_per_computer(tmp_path):
    """The independent route itself, on a case small enough to check by hand."""
    (tmp_path / "a.f").write_text("      SUBROUTINE A\n      X=U\n      END\n")
    (tmp_path / "b.f").write_text("      SUBROUTINE B\n      Y=X\n      END\n")
    (tmp_path / "s.toml").write_text(textwrap.dedent("""\
        title = "delays"
        [parameters]
        DT = { symbol = "T", value = 0.1 }
        [computer.A]
        frame_time = "DT"
        programs = ["a.f"]
        calls = ["A"]
        reads = { U = "outside" }
        writes = ["X"]
        [computer.B]
        frame_time = "DT"
        programs = ["b.f"]
        calls = ["B"]
        reads = { X = "A" }
        writes = ["Y"]
        [transfer.H]
        output = "Y"
        input = "U"
        """))
    cfg = load_configuration(tmp_path / "s.toml")
    assert list(execute(cfg, "Y", 4)[0]) == [0.0, 0.0, 1.0, 0.0]
    assert sp.simplify(translate(cfg).transfer_functions["H"] - sp.Symbol("z") ** -2) == 0
