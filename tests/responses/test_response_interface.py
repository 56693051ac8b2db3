"""The one response interface (responses/base.py) and the one route factory (responses/route.py)."""
import pickle

import numpy as np
import pytest

import derivations.loops.translate as translate_module
from derivations.core.errors import DerivationError, ToolkitError, UnstableLoopError
from derivations.program.config import load_configuration
from derivations.responses import hybrid
from derivations.responses.base import HybridResponse, Responding, ResponseModel, Sampled, Sinusoidal
from derivations.responses.hybrid import HybridModel, driving_transfer
from derivations.responses.intersample import IntersampleModel, intersample_model
from derivations.responses.lifted import LiftedModel
from derivations.responses.route import response_model, uses_translator
from derivations.responses.transition import TransitionModel, transition_model
from derivations.study.measure import SampledView

from tests.hybrid_cache import EXAMPLES, configuration, translation

MULTIRATE = EXAMPLES / "case3_50_70" / "system.toml"

#: What each class answers (responses/base.py's table): Responding, ResponseModel, Sinusoidal, Sampled.
SUPPORTS = {HybridModel: (True, True, False, False), LiftedModel: (True, True, True, False),
            TransitionModel: (True, True, True, True), SampledView: (True, False, False, False),
            IntersampleModel: (False, False, True, False)}
PROTOCOLS = (Responding, ResponseModel, Sinusoidal, Sampled)


def _instances():
    cfg = configuration("pi_euler")
    h = response_model(cfg, translation("pi_euler"))
    t = transition_model(cfg)
    # a lifted model of the smallest kind: one computer at two phases, A^T = I, B^T = [[1], [0]]
    import sympy as sp
    from derivations.core.symbols import p
    from derivations.responses.lifted import lifted_model
    lifted = lifted_model(sp.eye(2), sp.Matrix([[1], [0]]), p, 0.1, [])
    return {HybridModel: h, TransitionModel: t, SampledView: SampledView(t),
            IntersampleModel: intersample_model(cfg, 4, hybrid=h), LiftedModel: lifted}


def test_each_model_answers_what_its_class_declares():
    """The declared protocols are the ones the instances structurally satisfy, and no more."""
    for cls, model in _instances().items():
        assert isinstance(model, cls)
        declared = tuple(q in cls.__mro__ for q in PROTOCOLS)   # issubclass refuses protocols with data
        structural = tuple(isinstance(model, q) for q in PROTOCOLS)
        assert declared == SUPPORTS[cls], cls.__name__
        assert structural == SUPPORTS[cls], cls.__name__


def test_a_model_without_the_methods_is_not_a_response_model():
    class Half:
        T = 0.1

        def response(self, omega, aliases=0):
            return None

    assert isinstance(Half(), Responding) and not isinstance(Half(), ResponseModel)


def test_the_shared_types_are_one_class_wherever_imported():
    assert hybrid.HybridResponse is HybridResponse and hybrid.UnstableLoopError is UnstableLoopError


def test_an_unstable_loop_is_a_derivation_error_not_a_value_error():
    e = UnstableLoopError("system.toml: transfer (Y/YC)", [0.5, 1.25j])
    assert isinstance(e, DerivationError) and isinstance(e, ToolkitError) and not isinstance(e, ValueError)
    assert e.outside.tolist() == [1.25j]
    again = pickle.loads(pickle.dumps(e))
    assert str(again) == str(e) and again.outside.tolist() == [1.25j]
    with pytest.raises(UnstableLoopError, match=r"system.toml: transfer \(Y/YC\): the closed loop is unstable"):
        raise e


def test_the_route_follows_the_timing():
    single, multi = configuration("pi_euler"), load_configuration(MULTIRATE, multirate=True)
    assert uses_translator(single) and not uses_translator(multi)
    assert isinstance(response_model(single, translation("pi_euler")), HybridModel)
    assert isinstance(response_model(multi), TransitionModel)


def test_the_factory_reuses_the_translation(monkeypatch):
    """pi_euler's closed loop is a plant output: its driving sequence (the DAC's U/YC) is not a wanted
    transfer function, and is read off the translation's closed loop instead of translating again."""
    cfg, tr = configuration("pi_euler"), translation("pi_euler")
    work, name, hold = driving_transfer(cfg)
    assert name not in tr.transfer_functions and hold == "plant"
    fresh = translate_module.translate(work).transfer_functions[name]
    calls = []
    monkeypatch.setattr(translate_module, "translate", lambda c: calls.append(c) or pytest.fail("translated again"))
    model = response_model(cfg, tr)
    assert calls == []
    reused = hybrid._transfer_function(work, name, tr)
    import sympy as sp
    assert sp.srepr(reused) == sp.srepr(fresh)
    # and the model's H(z) agrees with the freshly translated one at points on the unit circle
    from derivations.core.numeric import factored
    from derivations.core.symbols import z
    points = np.exp(1j * np.linspace(0.1, 3.0, 7))
    H = factored(fresh.subs(cfg.values), z)
    assert np.max(np.abs(model.H(points) - H(points))) <= 1e-12 * np.max(np.abs(H(points)))


def test_a_variable_the_translation_eliminated_is_translated_for(monkeypatch):
    """pi_euler's integrator state XI is neither written nor wanted: the translation's closed loop
    does not hold it, so XI/YC is translated (once) with that transfer function wanted."""
    cfg, tr = configuration("pi_euler"), translation("pi_euler")
    real, calls = translate_module.translate, []
    monkeypatch.setattr(translate_module, "translate", lambda c: calls.append(c) or real(c))
    model = hybrid.hybrid_model(cfg, "XI", "YC", translation=tr)
    assert len(calls) == 1 and "_hybrid_drive" in calls[0].transfer and model.hold == "zoh"
    # against the transition matrix's held register of XI, an independent route
    omega = np.geomspace(0.01, 20.0, 9)
    ours, theirs = model.response(omega, 2).coefficients, transition_model(cfg, "XI", "YC").response(omega, 2).coefficients
    gap = np.max(np.abs(ours - theirs)) / np.max(np.abs(theirs))
    assert gap <= 1e-9, gap
