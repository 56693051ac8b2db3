"""derivations.report.pole_zero: the z-plane map's data (computed and printed roots) and artifacts."""
import numpy as np

from derivations.checks.registry import Published
from derivations.core.notation import seed_form
from derivations.report.pole_zero import pole_zero_artifacts, pole_zero_data

# (z - 0.5) z / ((z - 0.9)(z^2 - 1.2 z + 0.61)): a real zero, a zero at the origin, a real pole, a pair
NUM = np.polymul([1.0, -0.5], [1.0, 0.0])
DEN = np.polymul([1.0, -0.9], [1.0, -1.2, 0.61])


def _printed():
    return [Published("x.z", "w", "zero", "(z - 0.50)", "factor", "x.zeros"),
            Published("x.p", "w", "pole", "(z - 0.90)", "factor", "x.poles"),
            Published("x.pp", "w", "pole pair", "[-0.76822; 0.78102]", "pair", "x.pole_pairs"),
            Published("y.p", "w", "another case's pole", "(z + 0.3)", "factor", "y.poles")]


def test_computed_roots_are_the_polynomials_roots():
    data = pole_zero_data(seed_form(NUM, DEN), [], "x")
    assert np.allclose(np.sort_complex(data["zeros"]), np.sort_complex(np.roots(NUM)))
    assert np.allclose(np.sort_complex(data["poles"]), np.sort_complex(np.roots(DEN)))


def test_printed_roots_are_read_from_the_cases_entries_only():
    data = pole_zero_data(seed_form(NUM, DEN), _printed(), "x")
    assert np.allclose(data["printed_zeros"], [0.5])
    # [a; b]_z = z^2 + 2ab z + b^2 with a = -0.76822, b = 0.78102: z^2 - 1.2 z + 0.61 to the printed digits
    assert np.allclose(np.sort_complex(data["printed_poles"]), np.sort_complex([0.9, *np.roots([1, -1.2, 0.61])]),
                       atol=1e-4)


def test_artifacts_and_template_data():
    figure, artifacts = pole_zero_artifacts(seed_form(NUM, DEN), _printed(), "x", "caption", "x_pz")
    assert figure == {"pdf": "figures/x_pz.pdf", "svg": "figures/x_pz.svg", "caption": "caption"}
    assert {a.name for a in artifacts} >= {"figures/x_pz.pdf", "figures/x_pz.svg"}
