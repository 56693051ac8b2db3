"""A cache keyed by content: sections, figures and the compiled PDF (issue 9, item 6).

A value is stored under the SHA-256 of everything that determines it:

- the code the unit runs: the modules it names (``code=``) and every module of the package they
  import, directly or through others (read from the source with :mod:`ast`, function bodies
  included), with the data files of their packages, except the directories named ``per_unit``
  (the seed's programs and configurations, which enter the key only of the units that read
  them); a unit that names no modules is keyed by every file of the package.  Templates are in
  no unit's key: they only render the data, so an edited template costs a render and latexmk.
  What each source imports is parsed once and kept in the directory by the source's digest (the
  ``imports`` entry), so a rebuild hashes the sources but parses only the changed ones;
- the versions of Python and of the libraries that shape the output (sympy's printing,
  latex2mathml's MathML, ...);
- the unit's name and the path and bytes of each of its own input files, and ``extra`` (the
  data it is given, such as the checks a section shows);
- for the PDF: the .tex, every artifact it includes, and the TeX programs' versions (no code).

An entry is data, never code (issue 20, item 1): the value as a JSON tree with typed nodes,
numpy arrays and files as binary parts (:mod:`~derivations.report.cache_codec`: sympy
expressions as ``srepr`` text read back by a restricted reader, never ``eval``), in a file
with a small typed header and the SHA-256 of its contents (:mod:`~derivations.report.cache_entry`).
Every read checks the digest, the format, and the unit and key the entry was written for; an
entry that fails any of them (corrupt, truncated, foreign, an old pickle) is computed again
and replaced.  A value that cannot be stored as data is not stored.  A hit builds the same
objects the cold computation returned, so a warm build writes the same bytes
(``tests/report/test_cache.py`` compares every byte).

An entry is written to a temporary file and renamed into place (``os.replace``), so a
killed build leaves either no entry or a whole one.  One entry per unit name is kept
(writing a new key removes the old), so the cache holds about one build's worth and never
grows.  A cache that cannot be written (read-only, full) only makes the build cold: the
cache is never a reason for a build to fail.  A cache directory that another user owns, or
that others may write to, is refused (:func:`check_directory`), as ssh refuses a key file
others can read: whoever can write the entries decides what the report says.
:data:`OFF` is the cache that stores nothing (``--no-cache``).
"""
from __future__ import annotations

import ast
import hashlib
import json
import os
import platform
import re
import stat
import subprocess
import tempfile
import time
from importlib import metadata
from pathlib import Path
from typing import Callable, Iterable, TypeVar

from ..core.errors import InputError
from . import cache_codec, cache_entry

__all__ = ["Cache", "OFF", "code_digest", "module_closure", "check_directory", "LIBRARIES", "SUFFIX"]

T = TypeVar("T")
PACKAGE = Path(__file__).resolve().parents[1]
#: Libraries whose version can change an output byte.
LIBRARIES = ("sympy", "mpmath", "numpy", "scipy", "matplotlib", "jinja2", "markupsafe", "latex2mathml",
             "fparser", "jsbsim")   # jsbsim: a [jsbsim] report's operating point and proofs are its
_STALE_TEMPORARY = 3600.0
#: An entry's file name: ``<unit>--<key>.entry``.
SUFFIX = ".entry"
#: Entries of the toolkit before issue 20 (pickles): never read, removed when their unit is stored.
_LEGACY = re.compile(r"[\w.]+--[0-9a-f]{64}\.pickle")


def _hash_files(digest, files: Iterable[Path], root: Path | None = None) -> None:
    for path in files:
        name = str(path.relative_to(root)) if root else str(Path(path).resolve())
        data = Path(path).read_bytes()
        digest.update(f"{name}\0{len(data)}\0".encode())
        digest.update(data)


def _versions() -> str:
    versions = [platform.python_implementation(), platform.python_version()]
    for library in LIBRARIES:
        try:
            versions.append(f"{library}={metadata.version(library)}")
        except metadata.PackageNotFoundError:
            versions.append(f"{library}=absent")
    return "\0".join(versions)


def _module_file(name: str) -> Path | None:
    """The source file of a module of the package (``derivations.a.b``), if there is one."""
    parts = name.split(".")
    if parts[0] != PACKAGE.name:
        return None
    path = PACKAGE.joinpath(*parts[1:])
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


#: ``module path\0sha256 of its source`` -> the modules it imports: parsed once per process, and kept
#: in the cache directory between processes (:data:`_INDEX`), so that computing a key reads and
#: hashes the sources but parses only the files that changed (issue 22, item 2).
_IMPORTS: dict[str, tuple[str, ...]] = {}
#: The imports index's entry (``imports--<key>.entry``) and how many files it keeps.
_INDEX, _INDEX_SIZE = "imports", 4096


def _imported(path: Path) -> tuple[str, ...]:
    """Every module ``path`` imports (function bodies included), as dotted names; ``from p import
    n`` gives ``p`` and ``p.n``.  Looked up by the source's bytes in :data:`_IMPORTS`."""
    module = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    source = path.read_bytes()
    known = f"{module}\0{hashlib.sha256(source).hexdigest()}"
    if known in _IMPORTS:
        return _IMPORTS[known]
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    package = package.removesuffix(".__init__")
    out = set()
    for node in ast.walk(ast.parse(source, str(path))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[:len(package.split(".")) - node.level + 1]
                name = ".".join(base + ([node.module] if node.module else []))
            else:
                name = node.module
            out.add(name)
            out |= {f"{name}.{a.name}" for a in node.names}
    _IMPORTS[known] = tuple(sorted(out))
    return _IMPORTS[known]


def module_closure(modules: Iterable[str]) -> list[Path]:
    """The source files of ``modules`` and of every module of the package they import, directly or
    through others, with the ``__init__.py`` of each package on the way (sorted)."""
    seen, todo = set(), [m for m in modules]
    files = set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        for k in range(1, len(parts)):      # importing a.b.c runs a/__init__ and a/b/__init__
            todo.append(".".join(parts[:k]))
        path = _module_file(name)
        if path is None:
            continue
        files.add(path)
        todo.extend(_imported(path))
    return sorted(files)


def _package_files(per_unit: Iterable[Path]) -> list[Path]:
    from .render import TEMPLATES

    # an installed wheel ships the templates inside the package (derivations/templates): they are
    # in no unit's key either way
    excluded = [Path(p).resolve() for p in per_unit] + [Path(TEMPLATES).resolve()]
    return sorted(p for p in PACKAGE.rglob("*") if p.is_file() and "__pycache__" not in p.parts
                  and p.suffix != ".pyc" and not any(p.resolve().is_relative_to(e) for e in excluded))


def code_digest(per_unit: Iterable[Path] = (), modules: Iterable[str] | None = None) -> str:
    """The hash of the code that computes a cached value (see the module docstring): ``modules``
    and what they import, with their packages' data files; every file of the package if ``None``;
    only the library versions if empty."""
    modules = None if modules is None else list(modules)
    every = _package_files(per_unit) if modules != [] else []
    if modules is None:
        files = every
    else:
        sources = module_closure(modules)
        directories = {p.parent for p in sources}
        # a package's data: its non-Python files, in it and in its subdirectories that are not packages
        data = [p for p in every if p.suffix != ".py" and any(
            p.parent == d or (p.is_relative_to(d) and not any((q / "__init__.py").is_file()
                                                             for q in p.parents if q.is_relative_to(d) and q != d))
            for d in directories)]
        files = sorted(set(sources) | set(data))
    digest = hashlib.sha256()
    _hash_files(digest, files, PACKAGE)
    digest.update(_versions().encode())
    return digest.hexdigest()


def _tex_versions() -> str:
    lines = []
    for program in ("latexmk", "pdflatex"):
        try:
            run = subprocess.run([program, "--version"], capture_output=True, text=True, errors="replace",
                                 stdin=subprocess.DEVNULL, timeout=60)
            lines.append(run.stdout.strip().splitlines()[0] if run.stdout.strip() else program)
        except (OSError, subprocess.SubprocessError):
            lines.append(f"{program} absent")
    return "\n".join(lines)


class Cache:
    """Values stored in ``directory`` under content keys; ``directory=None`` stores nothing.

    ``computed`` and ``reused`` list the unit names in the order they were asked for (the
    benchmark reports them).
    """

    def __init__(self, directory: Path | None, per_unit: Iterable[Path] = (), where: str = "--cache-dir"):
        self.directory = Path(directory) if directory is not None else None
        if self.directory is not None:
            check_directory(self.directory, where)
        self._per_unit = tuple(per_unit)
        self._code: dict[tuple | None, str] = {}
        self._index_read = False
        self._index_stale = False   # the directory has no readable index: write one
        self.computed: list[str] = []
        self.reused: list[str] = []
        if self.directory is not None:
            self._clean_temporaries()

    @property
    def enabled(self) -> bool:
        return self.directory is not None

    def key(self, name: str, inputs: Iterable[Path] = (), extra: bytes = b"", code: Iterable[str] | None = None) -> str:
        modules = None if code is None else tuple(sorted(code))
        if modules not in self._code:
            self._read_index()
            parsed = len(_IMPORTS)
            self._code[modules] = code_digest(self._per_unit, modules)
            # a new cache directory gets the index even when this process parsed its sources for
            # another one before (a test run, a library user with two caches)
            if len(_IMPORTS) > parsed or (self._index_stale and modules):
                self._write_index()
                self._index_stale = False
        digest = hashlib.sha256(f"{self._code[modules]}\0{name}\0".encode())
        _hash_files(digest, sorted(Path(p) for p in inputs))
        digest.update(extra)
        return digest.hexdigest()

    def memo(self, name: str, compute: Callable[[], T], inputs: Iterable[Path] = (), extra: bytes = b"",
             code: Iterable[str] | None = None, keep: Callable[[T], bool] = lambda value: True) -> T:
        """``compute()``, or its stored value when the code, ``name``, the ``inputs`` files'
        bytes and ``extra`` are the same as when it was stored.

        ``code``: the modules (dotted names) that compute the value; the unit is keyed by them and
        what they import (:func:`module_closure`), every file of the package when ``None``.
        ``keep(value)`` false: the value is returned and not stored (a result that may be the
        machine's rather than the inputs', such as a failed worker's, is computed again next time).
        """
        if not self.enabled:
            return compute()
        key = self.key(name, inputs, extra, code)
        path = self.directory / f"{_safe(name)}--{key}{SUFFIX}"
        try:
            value = _load(path, name, key)
        except FileNotFoundError:
            pass
        except Exception:  # noqa: BLE001 - a corrupt, truncated or foreign entry is computed again
            pass
        else:
            self.reused.append(name)
            return value
        value = compute()
        self.computed.append(name)
        if not keep(value):
            return value
        try:
            data = _dump(value, name, key)
        except (cache_codec.Unencodable, ValueError, RecursionError):
            return value   # not storable as data: this unit stays cold, and right
        self._store(name, path, data)
        return value

    def pdf(self, tex: str, artifacts, compile_pdf: Callable) -> bytes:
        """``compile_pdf(tex, artifacts)``, keyed by the .tex, every artifact and the TeX versions."""
        if not self.enabled:
            return compile_pdf(tex, artifacts)
        digest = hashlib.sha256(tex.encode("utf-8"))
        for art in sorted(artifacts, key=lambda a: a.name):
            digest.update(f"\0{art.name}\0{len(art.data)}\0".encode())
            digest.update(art.data)
        digest.update(_tex_versions().encode())
        return self.memo("report.pdf", lambda: compile_pdf(tex, artifacts), extra=digest.digest(), code=())

    def _index_path(self) -> tuple[Path, str]:
        key = hashlib.sha256(f"{_INDEX}\0{platform.python_version()}".encode()).hexdigest()
        return self.directory / f"{_INDEX}--{key}{SUFFIX}", key

    def _read_index(self) -> None:
        """The imports of the sources earlier processes parsed (:data:`_IMPORTS`), once per cache;
        an unreadable index only means parsing them again."""
        if self.directory is None or self._index_read:
            return
        self._index_read = True
        path, key = self._index_path()
        try:
            index = _load(path, _INDEX, key)
        except Exception:  # noqa: BLE001 - absent, corrupt or foreign: the sources are parsed
            self._index_stale = True
            return
        if type(index) is dict:
            for known, names in index.items():
                if type(names) is list and all(type(n) is str for n in names):
                    _IMPORTS.setdefault(known, tuple(names))

    def _write_index(self) -> None:
        if self.directory is None:
            return
        path, key = self._index_path()
        kept = list(_IMPORTS.items())[-_INDEX_SIZE:]   # the newest: the sources as they are now
        self._store(_INDEX, path, _dump({k: list(v) for k, v in kept}, _INDEX, key))

    def _store(self, name: str, path: Path, data: bytes) -> None:
        temporary = None
        try:
            self.directory.mkdir(mode=0o700, parents=True, exist_ok=True)
            fd, temporary = tempfile.mkstemp(dir=self.directory, prefix=".tmp-")
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.replace(temporary, path)
            temporary = None
            for old in self.directory.glob(f"{_safe(name)}--*"):
                if old != path and (old.name.endswith(SUFFIX) or _LEGACY.fullmatch(old.name)):
                    old.unlink(missing_ok=True)
        except OSError:
            pass  # a cache that cannot be written only costs time
        finally:
            if temporary is not None:
                Path(temporary).unlink(missing_ok=True)

    def _clean_temporaries(self) -> None:
        """Remove temporaries of builds killed while writing an entry (an hour old: surely dead)."""
        try:
            for temporary in self.directory.glob(".tmp-*"):
                if time.time() - temporary.stat().st_mtime > _STALE_TEMPORARY:
                    temporary.unlink(missing_ok=True)
        except OSError:
            pass


def check_directory(directory: Path, where: str) -> None:
    """Refuse a cache directory that another user owns or that group or others may write to
    (:class:`InputError` at ``where``, the option or variable that named it).  A directory that
    does not exist yet is created by the first entry, mode 0700."""
    try:
        info = os.stat(directory)
    except OSError:
        return   # absent, or not reachable: the cache only stays cold
    if not stat.S_ISDIR(info.st_mode):
        return
    if info.st_uid != os.getuid():
        raise InputError(where, f"the cache directory {directory} is owned by uid {info.st_uid}, not by you "
                                f"(uid {os.getuid()}): its entries would decide what the report says; "
                                "use a directory of your own")
    if info.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        who = " and ".join(w for bit, w in ((stat.S_IWGRP, "its group"), (stat.S_IWOTH, "others"))
                           if info.st_mode & bit)
        raise InputError(where, f"the cache directory {directory} is writable by {who} (mode "
                                f"{stat.S_IMODE(info.st_mode):04o}): its entries would decide what the report "
                                f"says; chmod go-w {directory}")


def _refuse_constant(name):
    raise ValueError(f"{name} is not JSON")


def _dump(value, unit: str, key: str) -> bytes:
    tree, parts = cache_codec.encode(value)
    text = json.dumps(tree, ensure_ascii=False, separators=(",", ":"), allow_nan=False)
    return cache_entry.entry_bytes(unit, key, [("json", text.encode("utf-8")), *parts])


def _load(path: Path, unit: str, key: str):
    parts = cache_entry.read_entry(path, unit, key)
    if not parts or parts[0][0] != "json":
        raise cache_entry.BadEntry("the first part is the value's tree")
    tree = json.loads(parts[0][1].decode("utf-8"), parse_constant=_refuse_constant)
    return cache_codec.decode(tree, parts[1:])


def _safe(name: str) -> str:
    return re.sub(r"[^\w.]+", "_", name)


#: The cache that stores nothing (``--no-cache``; also the default of the functions that take one).
OFF = Cache(None)
