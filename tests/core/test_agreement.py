"""derivations.core.agreement: the one metric between routes, its tolerances, poles paired by assignment."""
import numpy as np
import pytest

from derivations.core.agreement import (MARGIN, TOLERANCES, Tolerance, evaluation_tolerance, normwise, ordered,
                                        paired, paired_poles, ratio)


def test_normwise_compares_the_whole_vector_not_each_entry():
    # issue 19: a coefficient formed by cancellation (2e-5 among ones) carries the large ones' rounding
    a = np.array([1.0, -2.0, 2e-5])
    b = a + np.array([0.0, 0.0, 4e-15])
    assert np.max(np.abs(a - b) / np.abs(b)) > 1e-10      # entrywise: a hairline at the last bit
    assert normwise(a, b) == pytest.approx(2e-15, rel=1e-6)


def test_normwise_can_fail_and_handles_zero_and_shape():
    assert normwise([1.0, 2.0], [1.0, 2.2]) == pytest.approx(0.2 / 2.2)
    assert normwise([0.0, 0.0], [0.0, 0.0]) == 0.0
    assert normwise([1e-3], [0.0]) == 1e-3                  # an absolute difference when the reference is 0
    assert normwise([1.0, 2.0], [1.0]) == float("inf")
    assert normwise([np.nan], [1.0]) == float("inf")
    assert normwise([1.0 + 1e-3], [1.0], floor=10.0) == pytest.approx(1e-4)


def test_every_tolerance_says_why_and_the_table_is_one():
    # two routes to one result agree to rounding; a linearization against the nonlinear simulator
    # it linearizes (JSBSim's closed loop and airframe, issue 24) differs by the neglected terms
    approximations = {"jsbsim closed loop", "jsbsim airframe"}
    assert all(isinstance(q, Tolerance) and q.why and 0 < q.value < 1e-5 + 1e-6
               for name, q in TOLERANCES.items() if name not in approximations)
    assert all(0 < TOLERANCES[name].value <= 1e-2 and "trim" in TOLERANCES[name].why for name in approximations)
    assert {q.name for q in TOLERANCES.values()} == set(TOLERANCES)
    assert MARGIN == 0.01


def test_ratio():
    assert ratio(1e-12, 1e-10) == pytest.approx(0.01)
    assert ratio(0.0, 0.0) == 0.0 and ratio(None, 1e-9) is None and ratio(1e-9, 0.0) == float("inf")


def test_conjugate_pairs_are_paired_whatever_the_order():
    # issue 19 item 3: the order an eigensolver returns a conjugate pair in depends on the processor
    ours = np.array([0.211173, 0.695111 + 0.387286j, 0.695111 - 0.387286j])
    theirs = np.array([0.695111 - 0.387286j + 1e-13, 0.211173, 0.695111 + 0.387286j])
    a, b = paired(ours, theirs)
    assert normwise(a, b) < 1e-12
    # sorting does not pair them: a difference in the last bit of the real parts flips the order
    one = np.sort_complex(np.array([0.695111 + 0.387286j, 0.695111 * (1 + 2e-16) - 0.387286j]))
    other = np.sort_complex(np.array([0.695111 * (1 + 2e-16) + 0.387286j, 0.695111 - 0.387286j]))
    assert normwise(one, other) > 0.5          # "the difference is twice the imaginary part"
    assert normwise(*paired(one, other)) < 1e-15
    a, b = paired(ours, ours[::-1].conj())
    assert normwise(a, b) < 1e-15


def test_paired_poles_leave_out_the_cluster_at_zero_and_refuse_a_count_mismatch():
    a, b = paired_poles([0.5, 1e-5, -2e-6j], [0.5 + 1e-14, 3e-5])
    assert len(a) == len(b) == 1 and normwise(a, b) < 1e-13
    with pytest.raises(ValueError, match="2 poles of modulus above 0.001 against 1"):
        paired_poles([0.5, 0.6], [0.5])


def test_ordered_does_not_depend_on_the_input_order():
    q = np.array([0.2, 0.5 + 1j, 0.5 - 1j, -0.3])
    assert ordered(q).tolist() == ordered(q[::-1]).tolist() == ordered(q[[2, 0, 3, 1]]).tolist()


def test_evaluation_tolerance_grows_near_a_pole():
    num, den = np.array([1.0]), np.poly([1.0, 0.95])
    far, near = np.exp(1j * np.array([2.0])), np.exp(1j * np.array([0.01]))
    assert float(evaluation_tolerance(num, den, near)) > 100 * float(evaluation_tolerance(num, den, far))
    # and bounds what it models: coefficients perturbed by a tenth of the coefficient tolerance,
    # normwise over the pair (a small numerator carries the denominator's absolute error)
    rng = np.random.default_rng(1)
    num = np.array([2e-5, 1e-5])
    d = TOLERANCES["coefficients"].value / 10
    pts = np.exp(1j * np.linspace(0.01, 3.0, 50))
    bad = den + d * np.max(np.abs(den)) * rng.uniform(-1, 1, den.shape)
    num_bad = num + d * np.max(np.abs(den)) * rng.uniform(-1, 1, num.shape)
    exact = np.polyval(num, pts) / np.polyval(den, pts)
    assert normwise(np.polyval(num_bad, pts) / np.polyval(bad, pts), exact) <= float(evaluation_tolerance(num, den, pts))
