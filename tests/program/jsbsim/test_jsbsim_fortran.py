"""A JSBSim channel transcribed into FORTRAN, through the FORTRAN front end, agrees with the
JSBSim front end's reading of the XML exactly (issue 24, item 4).

examples/jsbsim_c172x_altitude_hold/althold.f is the c172x autopilot's Pitch altitude hold channel
written by hand (the example's althold.toml); tests/jsbsim/c172x_altitude_hold/xml.toml reads the
same channel from jsbsim's own file at the same operating point.  Needs the jsbsim package (the XML route's operating point); skipped without it.
"""
import pytest
import sympy as sp

from derivations.loops.translate import translate
from derivations.program.config import load_configuration

from tests.jsbsim_aircraft import HERE

#: The transcription ships with the example, whose report shows it equal to the XML route.
EXAMPLE = HERE.parents[1] / "examples" / "jsbsim_c172x_altitude_hold"

pytest.importorskip("jsbsim", reason="the XML route needs the jsbsim package (pip install .[jsbsim])")


def test_the_fortran_transcription_is_the_xml_channel_exactly():
    fortran = load_configuration(EXAMPLE / "althold.toml")
    xml = load_configuration(HERE / "c172x_altitude_hold" / "xml.toml")
    by_fortran = translate(fortran).transfer_functions["H"]
    by_xml = translate(xml).transfer_functions["H"]
    assert by_fortran.free_symbols > {sp.Symbol("z")}          # symbolic in T, K_p ... as written
    assert sp.cancel(sp.together(by_fortran.subs(fortran.values) - by_xml)) == 0


def test_a_transcription_with_the_trapezoid_would_not_agree(tmp_path):
    # FGPID's default is Adams-Bashforth 2; the trapezoid, its usual reading, differs
    (tmp_path / "althold.f").write_text((EXAMPLE / "althold.f").read_text().replace(
        "(1.5*SWOUT - 0.5*SWPREV)", "(0.5*SWOUT + 0.5*SWPREV)"))
    (tmp_path / "system.toml").write_text((EXAMPLE / "althold.toml").read_text())
    fortran = load_configuration(tmp_path / "system.toml")
    xml = load_configuration(HERE / "c172x_altitude_hold" / "xml.toml")
    difference = sp.cancel(sp.together(translate(fortran).transfer_functions["H"].subs(fortran.values)
                                       - translate(xml).transfer_functions["H"]))
    assert difference != 0
