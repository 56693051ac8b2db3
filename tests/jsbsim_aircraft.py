"""Small JSBSim aircraft and [jsbsim] configurations made in tests (not a test module itself).

The aircraft are tests/jsbsim/aircraft/*: written for these tests, not JSBSim's.
"""
from pathlib import Path

from derivations.program.config import configuration_from_data

HERE = Path(__file__).resolve().parent / "jsbsim"
PROOF = "aircraft/fcs_proof/fcs_proof.xml"
ORDER = "aircraft/fcs_order/fcs_order.xml"

#: (input, output) of each channel of fcs_proof, one per linear component type, and the chain
#: with a channel at execrate 4.
CASES = {
    "lag": ("test/lag-in", "test/lag-out"), "lead_lag": ("test/leadlag-in", "test/leadlag-out"),
    "washout": ("test/washout-in", "test/washout-out"), "second_order": ("test/order2-in", "test/order2-out"),
    "integrator": ("test/integrator-in", "test/integrator-out"),
    **{f"pid_{k}": ("test/pid-in", f"test/pid-{k}") for k in ("default", "rect", "trap", "ab2", "ab3", "standard")},
    "pure_gain": ("test/gain-in", "test/gain-out"), "summer": ("test/gain-in", "test/summer-out"),
    "actuator_lag": ("test/actuator-in", "test/actuator-out"), "sensor_lag": ("test/sensor-in", "test/sensor-out"),
    "delay": ("test/delay-in", "test/delay-out"), "scheduled_gain": ("test/sched-in", "test/sched-out"),
    "execrate": ("test/mr-in", "test/mr-out"),
}


def configuration(input, output, aircraft=PROOF, base=HERE, name="test.toml", **more):
    """The configuration of ``aircraft`` (relative to ``base``) from ``input`` to ``output``."""
    return configuration_from_data({"jsbsim": {"aircraft": aircraft, "input": input, "output": output, **more}},
                                   name, base)


def write_aircraft(directory: Path, name: str, sections: str) -> Path:
    """An aircraft NAME/NAME.xml under ``directory``: fcs_proof's airframe with ``sections``."""
    text = (HERE / PROOF).read_text()
    head = text[:text.index('  <system name="proof">')].replace('name="fcs_proof"', f'name="{name}"')
    path = directory / name / f"{name}.xml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(head + sections + "\n</fdm_config>\n")
    return path
