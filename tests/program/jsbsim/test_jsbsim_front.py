"""derivations.program.jsbsim: an aircraft's flight control system as the toolkit's configuration.

Needs the jsbsim package (the operating point is JSBSim's); skipped, saying so, without it.
"""
import re
import subprocess
import sys
from pathlib import Path

import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.program.config import configuration_from_data, load_configuration
from derivations.program.fortran import FortranName
from derivations.program.jsbsim import rules
from derivations.program.jsbsim.front import JSBSimConfiguration

from tests.jsbsim_aircraft import HERE, configuration, write_aircraft

jsbsim = pytest.importorskip("jsbsim", reason="the JSBSim front end needs the jsbsim package (pip install .[jsbsim])")

ROOT = Path(__file__).resolve().parents[3]
ALTITUDE = HERE / "c172x_altitude_hold" / "xml.toml"


@pytest.fixture(scope="module")
def c172x():
    """The c172x altitude hold, from the setpoint to the elevator position: autopilot and FCS."""
    return configuration_from_data({"jsbsim": {
        "aircraft": "c172x", "input": "ap/altitude_setpoint", "output": "fcs/elevator-pos-rad",
        "trim": {"altitude_ft": 4000, "speed_kts": 100},
        "properties": {"ap/altitude_hold": 1, "ap/altitude_setpoint": 4000}}}, "c172x.toml", HERE)


def test_the_c172x_altitude_hold_path(c172x):
    assert isinstance(c172x, JSBSimConfiguration)
    fe = c172x.jsbsim
    assert fe.channels == (("Pitch altitude hold", "autopilot", 1), ("Pitch", "flight_control", 1))
    (fcs,) = c172x.computers.values()
    assert [s.name for s in fcs.calls] == ["PITCH_ALTITUDE_HOLD", "PITCH"]
    assert set(fcs.reads) == {"AP_ALTITUDE_SETPOINT"} and fcs.reads["AP_ALTITUDE_SETPOINT"].source == "outside"
    # airframe properties the path reads are held at the operating point
    assert {"position/h-sl-ft", "velocities/h-dot-fps", "position/h-agl-ft"} <= set(fe.held)
    lag = next(a for a in fcs.assignments if a.target == "FCS_ALT_ERROR_LAG")
    assert lag.where.startswith("c172x/c172ap.xml:")


def test_every_nonlinearity_is_listed_with_its_range(c172x):
    by = {(q.component, q.part): q for q in c172x.jsbsim.linearized}
    hysteresis = by[("fcs/elevator-actuator", "hysteresis_width")]
    assert hysteresis.where.startswith("c172x/c172x.xml:") and "0.025" in hysteresis.holds
    assert "does not move the output" in hysteresis.holds
    assert by[("fcs/elevator-actuator", "clipto")].slope.startswith("1: inside")
    assert "[-0.34, 0.34]" in by[("fcs/elevator-actuator", "clipto")].holds
    assert by[("fcs/hdot-command", "table")].slope == "frozen at the operating point: 0.093"
    assert "ap/altitude_hold == 1" in by[("fcs/ap-alt-hold-switch", "switch")].holds
    assert by[("fcs/altitude-hold-pid", "trigger")].slope.startswith("integrating")
    assert by[("fcs/windup-trigger", "deadband")].slope.startswith("0: inside the band")


def test_the_front_end_data_is_plain(c172x):
    import json

    data = json.loads(json.dumps(c172x.jsbsim.to_data()))
    assert data["input"] == "ap/altitude_setpoint" and data["dt"] == "1/120"
    assert data["held"]["position/h-sl-ft"] == 4000.0
    assert {"component": "fcs/elevator-actuator", "part": "hysteresis_width"}.items() <= next(
        q for q in data["linearized"] if q["part"] == "hysteresis_width").items()


def test_the_statements_are_jsbsims_equations(c172x):
    values = {a.target: a.value for a in c172x.computers["FCS"].assignments}
    x, x1, y = (FortranName(q) for q in ("FCS_ALTITUDE_ERROR", "FCS_ALT_ERROR_LAG__INPUT_1", "FCS_ALT_ERROR_LAG"))
    ca, cb = rules.lag_coefficients(sp.Rational(1, 120), 1)
    assert sp.expand(values["FCS_ALT_ERROR_LAG"] - (ca * (x + x1) + cb * y)) == 0
    # the actuator lag is the lag filter's rule with C1 = 60
    ca, cb = rules.lag_coefficients(sp.Rational(1, 120), 60)
    lag = values["FCS_ELEVATOR_ACTUATOR__LAG"]
    assert {float(c) for c in lag.as_coefficients_dict().values()} == {float(ca), float(cb)}
    # the elevator in degrees is the same value (FGFCS::SetDePos)
    assert values["FCS_ELEVATOR_POS_DEG"] == sp.Rational(repr(180 / 3.141592653589793)) * FortranName("FCS_ELEVATOR_POS_RAD")


def test_a_channel_at_execrate_4_is_a_computer_of_its_own():
    cfg = configuration("test/mr-in", "test/mr-out")
    assert list(cfg.computers) == ["FCS1", "FCS2", "FCS3"]
    assert [c.frame_time for c in cfg.computers.values()] == ["DT", "DT4", "DT"]
    assert cfg.parameters["DT4"].value == sp.Rational(4, 120)
    assert not cfg.timing.synchronous and cfg.timing.period == sp.Rational(4, 120)
    reads = {(c.name, v): (r.source, r.same_frame) for c in cfg.computers.values() for v, r in c.reads.items()}
    assert reads == {("FCS1", "TEST_MR_IN"): ("outside", False), ("FCS1", "TEST_MR_BACK"): ("FCS3", False),
                     ("FCS2", "TEST_MR_PRE"): ("FCS1", True), ("FCS3", "TEST_MR_SLOW"): ("FCS2", True)}


def test_a_later_slower_writer_is_refused(tmp_path):
    write_aircraft(tmp_path, "slow_back", """
  <system name="s">
    <property value="0"> test/in </property>
    <channel name="fast">
      <summer name="test/a"> <input> test/in </input> <input> test/c </input> </summer>
    </channel>
    <channel name="slow" execrate="2">
      <pure_gain name="test/c"> <input> test/a </input> <gain> 0.5 </gain> </pure_gain>
    </channel>
  </system>""")
    with pytest.raises(InputError, match=r"slow_back/slow_back.xml:\d+: TEST_C is read here before channel group "
                                         r"FCS2 \(execrate 2\) computes it"):
        configuration("test/in", "test/c", aircraft="slow_back/slow_back.xml", base=tmp_path)


def test_the_section_order_is_jsbsims_not_the_files():
    cfg = configuration("test/in", "test/fcs-out", aircraft="aircraft/fcs_order/fcs_order.xml")
    assert [s.name for s in cfg.computers["FCS"].calls] == ["SYSTEM", "AUTOPILOT", "FLIGHT_CONTROL"]


@pytest.mark.parametrize("table, key, what", [
    ({"aircraft": "c172x", "input": "a", "output": "b", "plant": 1}, "jsbsim.plant", "unknown key"),
    ({"aircraft": "c999", "input": "a", "output": "b"}, "jsbsim.aircraft", "no aircraft 'c999' in the jsbsim package"),
    ({"aircraft": "nowhere/x.xml", "input": "a", "output": "b"}, "jsbsim.aircraft", "no such file"),
    ({"aircraft": "c172x", "input": "a", "output": "a"}, "jsbsim.output", "the output is the input"),
    ({"aircraft": "c172x", "input": "a", "output": "b", "dt": "zero"}, "jsbsim.dt", "not a frame time"),
    ({"aircraft": "c172x", "input": "a", "output": "b", "dt": -0.1}, "jsbsim.dt", "must be positive"),
    ({"aircraft": "c172x", "input": "ap/altitude_setpoint", "output": "fcs/nothing"}, "jsbsim.output",
     "no component of the selected channels writes fcs/nothing"),
    ({"aircraft": "c172x", "input": "ap/altitude_setpoint", "output": "fcs/elevator-pos-rad", "channels": ["Pitch"]},
     "jsbsim.output", "does not depend on ap/altitude_setpoint"),
    ({"aircraft": "c172x", "input": "ap/altitude_setpoint", "output": "fcs/elevator-pos-rad", "channels": ["Nope"]},
     "jsbsim.channels", "no channel 'Nope'"),
    ({"aircraft": "c172x", "input": "a", "output": "b", "trim": {"altitude_m": 1}}, "jsbsim.trim.altitude_m",
     "unknown key"),
    ({"aircraft": "c172x", "input": "ap/altitude_setpoint", "output": "ap/elevator_cmd",
      "properties": {"ap/no-such-thing": 1}}, "jsbsim.properties.ap/no-such-thing", "JSBSim has no such property"),
])
def test_bad_tables_name_the_key(table, key, what):
    with pytest.raises(InputError, match=rf"^bad.toml: {re.escape(key)}: .*{re.escape(what)}"):
        configuration_from_data({"jsbsim": table}, "bad.toml", HERE)


def test_other_tables_beside_jsbsim_are_refused():
    with pytest.raises(InputError, match=r"^bad.toml: computer: not read beside \[jsbsim\]"):
        configuration_from_data({"jsbsim": {}, "computer": {}}, "bad.toml", HERE)


def test_an_untranslated_component_on_the_path_names_its_line():
    # the c172x flaps are a <kinematic> (a rate-limited traverse), not linearized
    with pytest.raises(InputError, match=r"^c172x/c172x\.xml:\d+: <kinematic> fcs/flaps-control lies between the "
                                         r"input and the output"):
        configuration_from_data({"jsbsim": {"aircraft": "c172x", "input": "fcs/flap-cmd-norm",
                                            "output": "fcs/flap-pos-deg"}}, "flaps.toml", HERE)


def test_a_driven_property_must_not_be_written():
    with pytest.raises(InputError, match=r"fcs_proof.xml:\d+: test/lag-out writes the input test/lag-out"):
        configuration("test/lag-out", "test/lag-in")


def test_bad_xml_names_the_file_and_line(tmp_path):
    path = write_aircraft(tmp_path, "broken", "  <system name='s'>\n    <channel name='c'>\n  </system>")
    with pytest.raises(InputError, match=rf"^broken/broken.xml:\d+: not well-formed XML \(mismatched tag\)$"):
        configuration("a", "b", aircraft="broken/broken.xml", base=tmp_path)
    assert path.exists()


def test_without_jsbsim_a_jsbsim_configuration_is_refused_in_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "jsbsim", None)      # import jsbsim now raises ImportError
    with pytest.raises(InputError, match=r"^x.toml: jsbsim: a \[jsbsim\] configuration needs the jsbsim package "
                                         r"\(1.3.3 or later\): pip install \.\[jsbsim\]$"):
        configuration_from_data({"jsbsim": {"aircraft": "c172x", "input": "a", "output": "b"}}, "x.toml", HERE)


def test_without_jsbsim_the_command_line_exits_2(tmp_path):
    prelude = "import sys; sys.modules['jsbsim'] = None"
    command = [sys.executable, "-c", prelude + "\nfrom derivations.cli import main\nsys.exit(main(sys.argv[1:]))",
               "--config", str(ALTITUDE), "--out", str(tmp_path / "out"), "--format", "html"]
    result = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().splitlines() == [
        "xml.toml: jsbsim: a [jsbsim] configuration needs the jsbsim package (1.3.3 or later): pip install .[jsbsim]"]
    assert not (tmp_path / "out").exists()


def test_the_configuration_loads_from_a_file():
    cfg = load_configuration(ALTITUDE)
    assert cfg.jsbsim.channels == (("Pitch altitude hold", "autopilot", 1),)
    assert cfg.title == "c172x altitude hold, read from JSBSim's XML"


def test_an_aircraft_outside_the_configurations_directory_needs_allow_outside(tmp_path):
    here = tmp_path / "configs"
    here.mkdir()
    (here / "x.toml").write_text('[jsbsim]\naircraft = "../ac/fcs_proof/fcs_proof.xml"\n'
                                 'input = "test/lag-in"\noutput = "test/lag-out"\n')
    target = tmp_path / "ac" / "fcs_proof"
    target.mkdir(parents=True)
    (target / "fcs_proof.xml").write_text((HERE / "aircraft" / "fcs_proof" / "fcs_proof.xml").read_text())
    with pytest.raises(InputError, match=r"^x.toml: jsbsim.aircraft: \.\./ac/fcs_proof/fcs_proof.xml is outside the "
                                         r"configuration's directory \(configs/\)"):
        load_configuration(here / "x.toml")
    assert load_configuration(here / "x.toml", allow_outside=True).jsbsim.channels == (("Lag", "system", 1),)


def test_a_section_file_outside_the_aircraft_is_refused(tmp_path):
    (tmp_path / "elsewhere.xml").write_text("<system name='x'/>")
    write_aircraft(tmp_path, "sneaky", '  <system file="../elsewhere"/>')
    with pytest.raises(InputError, match=r"sneaky/sneaky.xml:\d+: <system file='../elsewhere'>: .* is outside the "
                                         r"aircraft's directory"):
        configuration("a", "b", aircraft="sneaky/sneaky.xml", base=tmp_path)
