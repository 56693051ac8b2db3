"""The transition-matrix route (derivations.responses.transition) against the residue route and the simulator."""
import math
from pathlib import Path

import numpy as np
import pytest

from derivations.core.agreement import normwise, paired_poles
from derivations.core.errors import InputError
from derivations.program.config import load_configuration
from derivations.responses.hybrid import UnstableLoopError, hybrid_model
from derivations.responses.transition import transition_model
from derivations.seed.sources import BUILTIN, builtin_configuration
from derivations.simulation.events import simulate, steady_state_gain, test_frequency

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
B = np.array([0.05, 0.3, 1.0, 5.0, 20.0])


def _pole_difference(ours, theirs, floor):
    """The two routes' poles above ``floor``, paired by assignment (not by sorting), normwise."""
    return normwise(*paired_poles(ours.poles, theirs.poles, floor))


def _agree(ours, theirs, aliases):
    a, b = ours.response(B, aliases).coefficients, theirs.response(B, aliases).coefficients
    fundamental = np.abs(b[:, aliases:aliases + 1])
    return float(np.max(np.abs(a - b) / fundamental))


@pytest.mark.parametrize("name", [*BUILTIN, "pi_euler", "lightly_damped", "double_integrator", "io_front_end"])
def test_single_rate_loops_agree_with_eq17(name):
    # one rate: the period is the frame, and Eq. 17 (translator + residues) is the other route
    cfg = builtin_configuration(name) if name in BUILTIN else load_configuration(EXAMPLES / name / "system.toml")
    ours, theirs = transition_model(cfg), hybrid_model(cfg)
    assert ours.hold == theirs.hold
    assert _agree(ours, theirs, 2) < 1e-9
    assert _pole_difference(ours, theirs, 1e-6) < 1e-9


def test_case4_agrees_with_the_residue_route():
    # issue 14 item 2: poles to 1e-9, responses to 1e-9 relative
    from derivations.seed import case4_response as C

    ours, theirs = transition_model(C.simulation_configuration()), C.model()
    assert ours.T == pytest.approx(0.15, abs=1e-15)
    assert len(paired_poles(ours.poles, theirs.poles)[0]) == 3 and _pole_difference(ours, theirs, 1e-3) < 1e-9
    assert _agree(ours, theirs, 3) < 1e-9


@pytest.fixture(scope="module")
def fifty_seventy():
    return load_configuration(EXAMPLES / "case3_50_70" / "system.toml", multirate=True)


def test_50_70_ms_has_the_switch_dimensions_7_and_5(fifty_seventy):
    assert fifty_seventy.timing.phases == {"FCC": 7, "SIM": 5}
    m = transition_model(fifty_seventy)
    assert m.T == pytest.approx(0.35, abs=1e-15) and m.stable


def test_50_70_ms_agrees_with_the_simulator(fifty_seventy):
    m = transition_model(fifty_seventy)
    b = [test_frequency(1, q, m.T) for q in (60, 17, 5)]
    simulated = steady_state_gain(fifty_seventy, b, "D", "DC", settle=200.0)
    assert np.max(np.abs(m.response(b).fundamental / simulated - 1)) < 1e-6
    # and the held steady state between samples
    w = b[1]
    t = 200.0 + np.arange(0, 17 * m.T, m.T / 14) + m.T / 28
    run = simulate(fifty_seventy, float(t[-1]) + 0.1, {"DC": lambda q: math.sin(w * q)}, record=["D"], instants=t)
    ours = m.sinusoid(w, t)
    assert np.max(np.abs(run.samples["D"] - ours)) < 1e-6 * np.max(np.abs(ours)) and np.max(np.abs(ours)) > 0.1


def test_plant_output_between_samples_agrees_with_the_simulator():
    cfg = builtin_configuration("case1")  # d is the continuous airframe output
    m = transition_model(cfg)
    w = test_frequency(1, 40, m.T)
    t = 120.0 + np.linspace(0, 2 * 40 * m.T, 97)
    run = simulate(cfg, float(t[-1]) + 0.1, {"DC": lambda q: math.sin(w * q)}, record=["D"], instants=t)
    assert np.max(np.abs(run.samples["D"] - m.sinusoid(w, t))) < 1e-7


def test_refusals(tmp_path):
    from tests.hybrid_cache import scaled_gain

    cfg = load_configuration(scaled_gain(tmp_path, "case3", 100), allow_outside=True)
    m = transition_model(cfg)
    assert not m.stable and np.max(np.abs(m.poles)) > 1  # as Eq. 17's route finds (tests/test_cli_response.py)
    with pytest.raises(UnstableLoopError, match="unstable"):
        m.response([1.0])
    with pytest.raises(ValueError, match="aliases must be >= 0"):
        transition_model(builtin_configuration("case1")).response([1.0], -1)
    program = (EXAMPLES / "pi_euler" / "pi.f").read_text().replace("U=GP*ERR+GI*XI", "U=GP*ERR*ERR+GI*XI")
    (tmp_path / "pi.f").write_text(program)
    (tmp_path / "system.toml").write_text((EXAMPLES / "pi_euler" / "system.toml").read_text())
    with pytest.raises(InputError, match=r"^pi\.f:8: U = .* is not linear in ERR"):
        transition_model(load_configuration(tmp_path / "system.toml"))


def test_three_computers_at_three_rates_agree_with_the_simulator():
    cfg = load_configuration(EXAMPLES / "three_computers" / "system.toml", multirate=True)
    assert cfg.timing.phases == {"IO": 6, "FCC": 3, "SIM": 2}
    m = transition_model(cfg)
    assert m.T == pytest.approx(0.15, abs=1e-15) and m.stable
    b = [test_frequency(1, q, m.T) for q in (97, 13)]
    simulated = steady_state_gain(cfg, b, "D", "DCIN", settle=200.0)
    assert np.max(np.abs(m.response(b).fundamental / simulated - 1)) < 1e-6


def _case1_with(tmp_path, reads: str):
    from derivations.seed.sources import CONFIGS_DIR

    text = (CONFIGS_DIR / "case1.toml").read_text()
    text = text.replace('"../programs/', f'"{(CONFIGS_DIR.parent / "programs").as_posix()}/')
    text = text.replace('reads = { DC = "outside", D = "plant" }', reads)
    (tmp_path / "case1.toml").write_text(text)
    return load_configuration(tmp_path / "case1.toml", allow_outside=True)


def test_a_skewed_command_only_turns_the_response_by_e_jb_skew(tmp_path):
    # d_c read 3 ms late: the sampled command is e^{jb(nT + 3 ms)}, every alias turns by e^{jb 3 ms}
    skew = 0.003
    cfg = _case1_with(tmp_path, f'reads = {{ DC = {{ from = "outside", skew = {skew} }}, D = "plant" }}')
    plain = transition_model(builtin_configuration("case1")).response(B, 2).coefficients
    skewed = transition_model(cfg).response(B, 2).coefficients
    expected = plain * np.exp(1j * B * skew)[:, None]
    assert np.max(np.abs(skewed - expected) / np.abs(plain[:, 2:3])) < 1e-12  # relative to the fundamental


def test_a_skewed_plant_read_agrees_with_the_simulator(tmp_path):
    # CONTROL's d sits 40 places down the input multiplexer, 224 us each (Sec. II.C)
    cfg = _case1_with(tmp_path, 'reads = { DC = "outside", D = { from = "plant", skew = 0.00896 } }')
    m = transition_model(cfg)
    b = [test_frequency(1, q, m.T) for q in (400, 40, 7)]
    simulated = steady_state_gain(cfg, b, "D", "DC", settle=150.0)
    assert np.max(np.abs(m.response(b).fundamental / simulated - 1)) < 1e-8
    # and it is not the unskewed loop
    plain = transition_model(builtin_configuration("case1")).response(b).fundamental
    assert np.min(np.abs(m.response(b).fundamental / plain - 1)) > 1e-5


def test_the_translator_refuses_skew(tmp_path):
    from derivations.loops.translate import translate

    cfg = _case1_with(tmp_path, 'reads = { DC = "outside", D = { from = "plant", skew = 0.001 } }')
    with pytest.raises(InputError, match=r"^case1\.toml: computer\.FCC\.reads\.D\.skew: the translation .* has no data skew"):
        translate(cfg)


def _van_loan(model, omega, aliases):
    """The plant readout's segment integrals by Van Loan's block exponential, one expm per frequency
    (the route the quadrature replaced): the reference for the quadrature below."""
    import scipy.linalg

    _, xs, u, plant = model.readout
    m = len(xs)
    idx = np.arange(-aliases, aliases + 1)
    ws = omega[:, None] + 2 * np.pi * idx[None, :] / model.T
    out = np.zeros(ws.shape, dtype=complex)
    for start, h, S in model._segments(omega):
        for f in range(len(omega)):
            for a, w in enumerate(ws[f]):
                block = np.zeros((m + 2, m + 2), dtype=complex)
                block[:m, :m] = plant.A - 1j * w * np.eye(m)
                block[:m, m] = plant.B[:, 0]
                block[m, m] = -1j * w
                block[m + 1, :m] = plant.C[0]
                row = scipy.linalg.expm(block * h)[m + 1, :m + 1]
                out[f, a] += np.exp(-1j * w * start) * (row[:m] @ S[f, list(xs)] + row[m] * S[f, u])
    return out / model.T


@pytest.mark.parametrize("path", [EXAMPLES / "double_integrator/system.toml", EXAMPLES / "pid_lightly_damped/system.toml",
                                  EXAMPLES.parent / "derivations/seed/configs/case1.toml"])
def test_the_plant_readout_by_quadrature_agrees_with_van_loans_exponential(path):
    # a double integrator (a Jordan block: no eigenvector basis), complex poles, and Case 1's plant;
    # frequencies from 1e-4 of the folding frequency to beyond it, with aliases to +-4
    model = transition_model(load_configuration(path, allow_outside=True))
    omega = np.geomspace(1e-4 * np.pi / model.T, 2 * np.pi / model.T, 40)
    reference = _van_loan(model, omega, 4)
    values = model.response(omega, 4).coefficients
    assert normwise(values, reference) < 1e-13
    # below the folding frequency, each value to itself (at 2 pi/T the hold's zero leaves rounding)
    below = omega <= np.pi / model.T
    fundamental, expected = values[below, 4], reference[below, 4]
    assert np.max(np.abs(fundamental - expected) / np.abs(expected)) < 1e-12


@pytest.mark.parametrize("name", ["case2", "jsbsim_global5000_altitude_hold"])
def test_the_steady_state_is_the_lu_solves_and_independent_of_the_batch(name):
    # the Schur route's normwise backward error is no worse than LU's (within 4x), and a frequency
    # evaluated alone gives the same bits as on a grid: first_limit and effective_delay bracket a
    # root on a grid and refine it one point at a time
    cfg = builtin_configuration(name) if name in BUILTIN else load_configuration(EXAMPLES / name / "system.toml")
    m = transition_model(cfg)
    omega = np.linspace(0.01, np.pi / m.T, 2001)
    p = np.exp(1j * omega * m.T)
    lhs = p[:, None, None] * np.eye(len(m.Phi))[None] - m.Phi[None]
    rhs = np.exp(1j * np.outer(omega, m.taus)) @ m.Gamma.T
    norms = np.linalg.norm(lhs, ord=2, axis=(1, 2))

    def backward(S):
        return np.max(np.linalg.norm(np.einsum("fij,fj->fi", lhs, S) - rhs, axis=1)
                      / (norms * np.linalg.norm(S, axis=1) + np.linalg.norm(rhs, axis=1)))

    ours, lu = m._steady(omega), np.linalg.solve(lhs, rhs[..., None])[..., 0]
    assert backward(ours) <= 4 * backward(lu) + 1e-18
    assert normwise(ours, lu) < 1e-11
    picked = [0, 1, 1000, 2000]
    alone = np.vstack([m._steady(omega[k:k + 1]) for k in picked])
    assert np.array_equal(alone, ours[picked])
    assert np.array_equal(np.array([m.response(omega[k:k + 1]).fundamental[0] for k in picked]),
                          m.response(omega).fundamental[picked])
