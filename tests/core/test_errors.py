"""derivations.core.errors: one family; the command line maps each kind to its exit."""
from pathlib import Path

import pytest
import sympy as sp

import build
from derivations.core.errors import (DerivationError, InputError, NoUniqueSolution, ToolkitError,
                                     UnshowableResult, UnstableLoopError)

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "pi_euler" / "system.toml"


def test_the_family():
    e = InputError("system.toml: computer.CPU", "what is wrong")
    assert str(e) == "system.toml: computer.CPU: what is wrong"
    assert (e.where, e.what) == ("system.toml: computer.CPU", "what is wrong")
    assert isinstance(e, ToolkitError) and not isinstance(e, ValueError)
    for kind in (NoUniqueSolution, UnshowableResult):
        d = kind("solve", "singular")
        assert isinstance(d, DerivationError) and not isinstance(d, (InputError, ValueError))
        assert str(d) == "solve: singular"
    # a ledger's message, already where: what, is kept as written
    assert str(DerivationError("Case X: step 2 (expand, algebra) does not verify")) == \
        "Case X: step 2 (expand, algebra) does not verify"


def test_an_error_raised_in_a_worker_process_pickles_back():
    # a sweep's pool and Dask send the toolkit's own errors between its own processes
    import pickle

    assert str(pickle.loads(pickle.dumps(InputError("a.toml: key", "bad")))) == "a.toml: key: bad"
    e = UnstableLoopError("system.toml: transfer (D/DC)", [0.5, 1.5])
    assert str(pickle.loads(pickle.dumps(e))) == str(e)


@pytest.mark.parametrize("error, code, line", [
    (InputError("system.toml: plant[0]", "bad"), 2, r"^system\.toml: plant\[0\]: bad$"),
    (NoUniqueSolution("system.toml: computer", "no unique solution"), 1,
     r"^build failed, .* left untouched: system\.toml: computer: no unique solution$"),
    (UnshowableResult("system.toml: transfer.C", "no factored form"), 1, r"^build failed, .*transfer\.C"),
])
def test_build_maps_each_kind_to_its_exit(tmp_path, capsys, monkeypatch, error, code, line):
    import re

    import derivations.report.user as user

    def fail(path, progress, **options):
        raise error

    monkeypatch.setattr(user, "user_sections", fail)
    out = tmp_path / "report"
    assert build.main(["--config", str(EXAMPLE), "--out", str(out)]) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert re.search(line, err[-1]) and "Traceback" not in "\n".join(err) and not out.exists()


def test_a_singular_loop_names_the_configuration(monkeypatch):
    import derivations.loops.translate as translate_module
    from derivations.program.config import load_configuration

    def singular(*args, **kwargs):
        raise NoUniqueSolution("interconnection", "the equations have no unique solution: DMError()")

    monkeypatch.setattr(translate_module, "connect", singular)
    with pytest.raises(NoUniqueSolution, match=r"^system\.toml: computer: the z-domain equations of the loop "
                                               r"opened at Y as read by PI have no unique solution"):
        translate_module.translate(load_configuration(EXAMPLE))


def test_the_report_shows_a_zero_ratio_and_refuses_what_it_cannot_show():
    from derivations.core.symbols import z
    from derivations.report.translation import _numeric
    from derivations.program.config import load_configuration

    cfg = load_configuration(EXAMPLE)
    assert _numeric(sp.Integer(0), cfg, "transfer.C").tex == "0"
    assert _numeric(1 / (z - sp.Rational(1, 2)), cfg, "transfer.C") is not None
    with pytest.raises(UnshowableResult, match=r"^system\.toml: transfer\.C: .* no factored form in z"):
        _numeric(sp.sin(z), cfg, "transfer.C")


def test_errors_pickle_back_from_a_worker():
    """A sweep's worker process or Dask worker sends exceptions back pickled (study/sweep.py)."""
    import pickle

    from derivations.core.errors import DerivationError, InputError, NoUniqueSolution

    for e in (InputError("s.toml: sweep[0]", "empty"), NoUniqueSolution("solve", "singular"),
              DerivationError("ledger: step 3 (x) does not verify")):
        back = pickle.loads(pickle.dumps(e))
        assert type(back) is type(e) and str(back) == str(e) and (back.where, back.what) == (e.where, e.what)
