"""derivations.difference.held_plant: the held-input matrix-exponential plant."""
import numpy as np
import pytest
import scipy.signal

from derivations.difference.held_plant import HeldPlant


def test_arbitrary_intervals_compose():
    # advancing over 0.013 + 0.029 s equals one advance over 0.042 s (Phi(a+b) = Phi(a) Phi(b))
    num, den = [1.0, 2.0], [1.0, 0.4, 4.0, 0.0]
    one, two = HeldPlant(num, den), HeldPlant(num, den)
    one.advance(0.042, 0.7)
    two.advance(0.013, 0.7)
    assert two.peek(0.029, 0.7) == pytest.approx(one.output(), rel=1e-13)
    two.advance(0.029, 0.7)
    assert two.time == pytest.approx(0.042) and two.output() == pytest.approx(one.output(), rel=1e-13)


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")  # ss2tf's own leading zero
def test_frames_match_scipy_zoh():
    # sampled at frame starts with a held input: the ZOH discretization (scipy dlsim)
    num, den, T = [3.0, 1.0], [1.0, 0.6, 4.0], 0.05
    u = np.sin(0.3 * np.arange(80))
    plant, y = HeldPlant(num, den), []
    for uk in u:
        y.append(plant.output())
        plant.advance(T, uk)
    _, ref = scipy.signal.dlsim(scipy.signal.cont2discrete((num, den), T, method="zoh"), u)
    np.testing.assert_allclose(y, ref[:, 0], rtol=0, atol=1e-12 * np.max(np.abs(ref)))


def test_step_samples_first_order():
    # f(t) = 1 - e^{-t} for G = 1/(s + 1); zero before the step
    f = HeldPlant([1.0], [1.0, 1.0]).step_samples(-0.25, 0.1, 12)
    t = -0.25 + 0.1 * np.arange(12)
    np.testing.assert_allclose(f, np.where(t >= 0, 1 - np.exp(-np.maximum(t, 0)), 0.0), rtol=1e-13, atol=1e-16)


def test_negative_interval_is_refused():
    with pytest.raises(ValueError, match="interval must be finite and >= 0"):
        HeldPlant([1.0], [1.0, 1.0]).advance(-0.1, 1.0)
