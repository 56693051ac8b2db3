"""Configurations and compiled hybrid models shared by the response tests (not a test module).

``configuration(name)`` is a built-in case (case1..case3) or an example (``"pi_euler"``);
``scaled_gain(tmp_path, case, factor)`` writes a copy of a case with its gain RK multiplied.
"""
import functools
import re
import tempfile
from pathlib import Path

from derivations.loops.translate import translate
from derivations.program.config import load_configuration
from derivations.responses.hybrid import hybrid_model
from derivations.seed.sources import CONFIGS_DIR, builtin_configuration

from tests.translation_cache import translated

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
EXAMPLE = EXAMPLES / "pi_euler" / "system.toml"
NAMES = ("case1", "case2", "case3", "pi_euler")


@functools.lru_cache(maxsize=None)
def configuration(name: str):
    """A built-in case, or an example by its directory's name (``pi_euler``, ``double_integrator``)."""
    if (EXAMPLES / name / "system.toml").is_file():
        return load_configuration(EXAMPLES / name / "system.toml")
    return builtin_configuration(name)


@functools.lru_cache(maxsize=None)
def translation(name: str):
    return translate(configuration(name)) if (EXAMPLES / name).is_dir() else translated(name)


@functools.lru_cache(maxsize=None)
def model(name: str, hold=None):
    return hybrid_model(configuration(name), hold=hold, translation=translation(name))


def scaled_gain(tmp_path: Path, case: str, factor: int) -> Path:
    """A copy of built-in ``case`` with RK x ``factor`` (program paths made absolute)."""
    text = (CONFIGS_DIR / f"{case}.toml").read_text()
    text, n = re.subn(r'RK = \{ symbol = "K", value = "([^"]+)" \}',
                      lambda m: f'RK = {{ symbol = "K", value = "{factor}*{m.group(1)}" }}', text)
    assert n == 1
    text = text.replace('"../programs/', f'"{(CONFIGS_DIR.parent / "programs").as_posix()}/')
    path = tmp_path / f"{case}_gain_x{factor}.toml"
    path.write_text(text)
    return path


@functools.lru_cache(maxsize=None)
def scaled(case: str, factor: int):
    """(configuration, translation) of ``case`` with RK x ``factor``, once per session."""
    cfg = load_configuration(scaled_gain(Path(tempfile.mkdtemp(prefix="hybrid-")), case, factor), allow_outside=True)
    return cfg, translate(cfg)
