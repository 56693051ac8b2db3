"""Small JSBSim aircraft and [jsbsim] configurations made in tests (not a test module itself).

The aircraft are tests/jsbsim/aircraft/*: written for these tests, not JSBSim's.
"""
from pathlib import Path

from derivations.program.config import configuration_from_data

HERE = Path(__file__).resolve().parent / "jsbsim"
PROOF = "aircraft/fcs_proof/fcs_proof.xml"
ORDER = "aircraft/fcs_order/fcs_order.xml"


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
