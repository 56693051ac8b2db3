"""The cache's entries are data (issue 20, item 1): derivations/report/cache_entry.py and
cache_codec.py, core/srepr.py, and the attacks on report/cache.py: a planted pickle, a crafted
entry, a flipped byte, a directory others can write."""
import hashlib
import json
import os
import pickle
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derivations.core.errors import InputError
from derivations.core.printing import Math, Prose, Transcribed
from derivations.core.srepr import UnreadableExpression, read_srepr
from derivations.report import cache_codec, cache_entry
from derivations.report.cache import Cache, check_directory
from derivations.report.output import Artifact
from derivations.report.render import Section, TeX, latexmk_available

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "pi_euler"
x, T = sp.Symbol("x"), sp.Symbol("T", positive=True)


def _roundtrip(value):
    tree, parts = cache_codec.encode(value)
    text = json.dumps(tree, allow_nan=False)   # the tree is standard JSON
    return cache_codec.decode(json.loads(text), parts)


# --- the codec ------------------------------------------------------------------------------

def test_plain_values_numbers_and_arrays_come_back_with_their_types():
    value = {"a": [1, 2.5, None, True, "s"], 3: (float("inf"), -0.0), "$": complex(1, -2),
             "n": np.float64(0.1), "i": np.int64(-3), "b": b"\x00\xff", "m": np.arange(6.0).reshape(2, 3)}
    back = _roundtrip(value)
    assert back["a"] == value["a"] and back[3] == value[3] and back["$"] == value["$"] and back["b"] == b"\x00\xff"
    assert type(back["n"]) is np.float64 and back["n"] == value["n"] and type(back["i"]) is np.int64
    assert back["m"].dtype == value["m"].dtype and (back["m"] == value["m"]).all()
    assert list(back) == list(value) and type(back[3]) is tuple


def test_sympy_expressions_come_back_exactly_evaluated_or_not():
    G = sp.Function(r"(GM_0)^T")
    expressions = [
        sp.Add(sp.exp(-T) / (x - 1), sp.Rational(-1, 3), evaluate=False),   # a ledger's unevaluated sum
        sp.Eq(G(x), sp.Mul(T, sp.Pow(x, -1), evaluate=False)),
        sp.Derivative(sp.Function("d")(T), T), sp.Float("0.05"), sp.I * sp.pi + sp.oo, sp.Dummy("u"),
        sp.ImmutableMatrix([[1, x], [T, 0]]), sp.Tuple(1, x), sp.Symbol(r"\frac{\delta_{T_c}}{d_c - d}")]
    for e in expressions:
        back = _roundtrip(e)
        assert back == e and sp.srepr(back, order="none") == sp.srepr(e, order="none")


def test_the_report_types_come_back_attribute_for_attribute():
    section = Section("k", "Title", "Eq. 1", {"m": Math("x^2"), "p": Prose("the shift $z^{-1}$"),
                                               "t": TeX(r"\emph{x}"), "o": Transcribed("a \u1270")},
                      artifacts=[Artifact("figures/f.svg", b"<svg/>")])
    back = _roundtrip(section)
    assert type(back) is Section and back.key == "k" and back.artifacts == section.artifacts
    assert back.data["m"].tex == "x^2" and back.data["m"].mathml == section.data["m"].mathml
    assert back.data["p"].tex == section.data["p"].tex and type(back.data["t"]) is TeX
    assert type(back.data["o"]) is Transcribed and back.data["o"] == section.data["o"]


@pytest.mark.parametrize("value", [object(), {1, 2}, np.array(["a"], dtype=object), Path("x"),
                                   sp.CRootOf(x**5 + x + 1, 0)])
def test_a_value_that_is_not_data_is_not_encoded(value):
    with pytest.raises(cache_codec.Unencodable):
        cache_codec.encode(value)


@pytest.mark.parametrize("tree", [
    {"$": "record", "type": "os.system", "state": {}},
    {"$": "record", "type": "derivations.core.printing.Math", "state": {"__class__": 1}},
    {"$": "enum", "type": "subprocess.Popen", "v": "true"},
    {"$": "ndarray", "part": 1},
    {"$": "npscalar", "dtype": "O", "v": 1},
    {"$": "pickle", "v": "x"},
])
def test_a_crafted_tree_builds_nothing_it_does_not_know(tree):
    object_array = (("npy", _npy_object_array()),)
    with pytest.raises((cache_codec.Undecodable, ValueError)):
        cache_codec.decode(tree, list(object_array))


def _npy_object_array() -> bytes:
    import io
    buffer = io.BytesIO()
    np.save(buffer, np.array([print], dtype=object), allow_pickle=True)
    return buffer.getvalue()


@pytest.mark.parametrize("text", [
    "__import__('os').system('true')", "Symbol('x').__class__", "Matrix(['__import__(\"os\")'])",
    "ImmutableDenseMatrix([['1+1']])", "Add('x', 'y')", "Float('1e5; import os')", "Function('f')('x')",
    "Symbol('x', positive=print)", "(lambda: 1)()", "[Symbol('x') for _ in ()]", "Integer(1)(2)",
    "Add(" * 500 + "Integer(1)" + ")" * 500,
])
def test_the_srepr_reader_refuses_what_it_does_not_build(text):
    with pytest.raises(UnreadableExpression):
        read_srepr(text)


# --- the entry --------------------------------------------------------------------------------

def test_every_single_byte_changed_in_an_entry_is_detected():
    data = cache_entry.entry_bytes("unit", "k" * 64, [("json", b'{"$":"bytes","part":1}'), ("bytes", b"%PDF-1.5")])
    assert cache_entry.parse_entry(data, "unit", "k" * 64)[1] == ("bytes", b"%PDF-1.5")
    for k in range(len(data)):
        flipped = bytearray(data)
        flipped[k] ^= 0x01
        with pytest.raises(cache_entry.BadEntry):
            cache_entry.parse_entry(bytes(flipped), "unit", "k" * 64)
    with pytest.raises(cache_entry.BadEntry, match="another unit or key"):
        cache_entry.parse_entry(data, "unit", "other")


# --- the attacks on a cache directory ---------------------------------------------------------

class _Payload:
    """A pickle that, loaded, writes a marker file (what issue 20 found ran)."""

    def __init__(self, marker: Path):
        self.marker = str(marker)

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def _computed(calls):
    def compute():
        calls.append(1)
        return {"value": 42}
    return compute


def test_a_planted_pickle_runs_no_code_and_the_value_is_recomputed(tmp_path):
    marker = tmp_path / "marker"
    assert pickle.loads(pickle.dumps(_Payload(tmp_path / "control"))) == 0 and (tmp_path / "control").exists()
    directory = tmp_path / "c"
    cache = Cache(directory)
    key = cache.key("unit")
    directory.mkdir(mode=0o700)
    for name in (f"unit--{key}.pickle", f"unit--{key}.entry"):   # the old name, and the new one
        (directory / name).write_bytes(pickle.dumps(_Payload(marker)))
    calls = []
    assert Cache(directory).memo("unit", _computed(calls)) == {"value": 42} and calls == [1]
    assert not marker.exists(), "a planted pickle ran"
    assert not (directory / f"unit--{key}.pickle").exists(), "the old-format entry is replaced"
    assert Cache(directory).memo("unit", _computed(calls)) == {"value": 42} and calls == [1], "the value is stored"


@pytest.mark.parametrize("tree", [
    {"$": "sympy", "srepr": "__import__('os').system('touch {marker}')"},
    {"$": "record", "type": "posix.system", "state": {"command": "touch {marker}"}},
    {"$": "sympy", "srepr": "Symbol('x', positive=__import__('os').system('touch {marker}'))"},
])
def test_a_crafted_entry_with_a_right_digest_runs_no_code(tmp_path, tree):
    marker = tmp_path / "marker"
    directory = tmp_path / "c"
    key = Cache(directory).key("unit")
    directory.mkdir(mode=0o700)
    text = json.dumps(tree).replace("{marker}", str(marker)).encode()
    (directory / f"unit--{key}.entry").write_bytes(cache_entry.entry_bytes("unit", key, [("json", text)]))
    calls = []
    assert Cache(directory).memo("unit", _computed(calls)) == {"value": 42} and calls == [1]
    assert not marker.exists()


def test_a_linked_entry_is_not_followed(tmp_path):
    directory = tmp_path / "c"
    cache = Cache(directory)
    calls = []
    cache.memo("unit", _computed(calls))
    (entry,) = directory.glob("unit--*.entry")
    real = tmp_path / "elsewhere.entry"
    entry.rename(real)
    entry.symlink_to(real)
    assert Cache(directory).memo("unit", _computed(calls)) == {"value": 42} and calls == [1, 1]
    assert not entry.is_symlink(), "the link was replaced by an entry of the cache's own"


def test_a_directory_others_can_write_is_refused(tmp_path):
    loose = tmp_path / "loose"
    loose.mkdir()
    loose.chmod(0o777)
    with pytest.raises(InputError, match=r"^--cache-dir: the cache directory .*loose is writable by its group "
                                         r"and others \(mode 0777\).*chmod go-w"):
        Cache(loose)
    loose.chmod(0o720)
    with pytest.raises(InputError, match=r"^\$DERIVATIONS_CACHE: .* writable by its group \(mode 0720\)"):
        check_directory(loose, "$DERIVATIONS_CACHE")
    loose.chmod(0o755)
    check_directory(loose, "--cache-dir")   # read by others is fine: the entries are not secrets
    assert not (tmp_path / "new").exists() and Cache(tmp_path / "new").memo("u", lambda: 1) == 1
    assert stat.S_IMODE((tmp_path / "new").stat().st_mode) == 0o700


@pytest.mark.skipif(os.geteuid() != 0, reason="chown to another user needs root")
def test_a_directory_another_user_owns_is_refused(tmp_path):
    foreign = tmp_path / "foreign"
    foreign.mkdir(mode=0o755)
    os.chown(foreign, 65534, 65534)
    with pytest.raises(InputError, match=r"^--cache-dir: the cache directory .*foreign is owned by uid 65534, not by you"):
        Cache(foreign)


def _build(*args, env=None):
    return subprocess.run([sys.executable, "build.py", *args], cwd=ROOT, capture_output=True, text=True,
                          timeout=120, env={**os.environ, "PYTHONPATH": str(ROOT), **(env or {})})


def test_the_command_line_refuses_a_loose_cache_in_one_line(tmp_path):
    loose = tmp_path / "loose"
    loose.mkdir()
    loose.chmod(0o777)
    out = ["--config", str(EXAMPLE / "system.toml"), "--out", str(tmp_path / "out"), "--quiet"]
    run = _build(*out, "--cache-dir", str(loose))
    assert run.returncode == 2 and run.stderr.count("\n") == 1, run.stderr
    assert run.stderr.startswith("--cache-dir: the cache directory") and not (tmp_path / "out").exists()
    run = _build(*out, env={"DERIVATIONS_CACHE": str(loose)})
    assert run.returncode == 2 and run.stderr.startswith("$DERIVATIONS_CACHE: the cache directory"), run.stderr


@pytest.mark.slow
@pytest.mark.skipif(not latexmk_available(), reason="needs latexmk to build a PDF")
def test_a_flipped_byte_in_the_cached_pdf_is_never_published(tmp_path):
    config = tmp_path / "case" / "system.toml"
    shutil.copytree(EXAMPLE, config.parent)
    common = ["--config", str(config), "--quiet", "--format", "pdf", "--cache-dir", str(tmp_path / "cache")]
    from derivations import cli
    assert cli.main([*common, "--out", str(tmp_path / "first")]) == 0
    good = (tmp_path / "first" / "report.pdf").read_bytes()
    (entry,) = (tmp_path / "cache").glob("report.pdf--*.entry")
    data = bytearray(entry.read_bytes())
    at = data.index(b"%PDF") + len(good) // 2   # inside the PDF's own bytes
    data[at] ^= 0x20
    entry.write_bytes(bytes(data))
    assert cli.main([*common, "--out", str(tmp_path / "second")]) == 0
    published = (tmp_path / "second" / "report.pdf").read_bytes()
    assert hashlib.sha256(published).digest() == hashlib.sha256(good).digest()
    assert entry.read_bytes() != bytes(data), "the corrupt entry was replaced"
    run = subprocess.run(["pdftotext", str(tmp_path / "second" / "report.pdf"), "-"], capture_output=True, text=True)
    assert run.returncode == 0 and "Syntax Error" not in run.stderr
