"""The output directory: where the toolkit may write, and an atomic swap of the whole report.

For ``--out DIR`` the toolkit owns exactly these paths::

    DIR                a symbolic link to .DIR.d/<version>, replaced by one rename(2)
    .DIR.d/            the toolkit's directory (marker file ``.delay-analysis``, ``.lock``)
    .DIR.d/<version>   one complete report; ``.manifest.json`` lists each file's SHA-256
    .DIR.d/staging-*   a report being written (never visible at DIR)

Why a link to a versioned directory: ``os.replace`` of one symbolic link by another is a
single rename(2), atomic on every POSIX filesystem, so at every instant ``DIR`` is the
complete old report or the complete new one, and ``DIR/report.pdf`` keeps working as a
path.  The version is the hash of the manifest, so an unchanged rebuild changes nothing.
A plain ``DIR`` written by the toolkit before this layout (recognised by its file names,
:data:`LEGACY_NAMES`) is swapped for the link with ``renameat2(RENAME_EXCHANGE)``, also
atomic; where that call is missing (not Linux) it takes two renames, once.

Nothing is deleted that the toolkit did not write: a version is removed only while its
files still match its manifest (or, for the old layout, the old file names); anything
else is kept and named in a warning, and a non-empty ``DIR`` that is not the toolkit's is
refused before the build starts (:func:`check_output`).  Leftovers of an interrupted
build (staging directories, old versions, a stray link) are removed by the next publish.
"""
from __future__ import annotations

import ctypes
import errno
import fcntl
import hashlib
import json
import os
import secrets
import shutil
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, Iterable

from ..core.errors import InputError

__all__ = ["OutputError", "MANIFEST", "MARKER", "LEGACY_NAMES", "normalize", "versions_dir",
           "check_output", "current_version", "publish"]

TOOLKIT = "delay-analysis"
#: Each version's list of files and their SHA-256 (written last: a version with it is complete).
MANIFEST = ".manifest.json"
#: Marks ``.DIR.d`` as the toolkit's own.
MARKER = ".delay-analysis"
_LOCK = ".lock"
#: What the toolkit wrote into a plain ``report/`` before versioned outputs: these
#: top-level files and ``figures/*.{pdf,svg,csv}``.
LEGACY_NAMES = frozenset({"report.tex", "report.html", "report.pdf", "checks.json"})
_LEGACY_FIGURES = frozenset({".pdf", ".svg", ".csv"})


class OutputError(InputError):
    """The output directory cannot or must not be written (exit status 2, one line)."""


def normalize(out: Path) -> Path:
    """An absolute ``out`` with its parent's links resolved but not ``out`` itself (the link)."""
    out = Path(os.path.abspath(out))
    return out if out == Path(out.anchor) else out.parent.resolve() / out.name


def versions_dir(out: Path) -> Path:
    return out.parent / f".{out.name}.d"


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _manifest(directory: Path) -> dict | None:
    try:
        data = json.loads((directory / MANIFEST).read_bytes())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("toolkit") == TOOLKIT else None


def _foreign(directory: Path, limit: int = 4) -> list[str]:
    """Up to ``limit`` paths under ``directory`` the toolkit did not write (relative).

    With a manifest: any file it does not list, or whose bytes changed; listed files may
    be missing (a removal interrupted half-way).  Without one: the old layout's names.
    A foreign directory is named, not entered, so a large tree stops the scan early.
    """
    manifest = _manifest(directory)
    listed = manifest.get("files", {}) if manifest else None
    found: list[str] = []

    def ours_dir(rel: str) -> bool:
        return any(f.startswith(rel + "/") for f in listed) if listed is not None else rel == "figures"

    def ours_file(rel: str, path: str) -> bool:
        if listed is not None:
            return rel == MANIFEST or (rel in listed and _sha256(Path(path)) == listed[rel])
        return rel in LEGACY_NAMES or (rel.startswith("figures/") and Path(rel).suffix in _LEGACY_FIGURES)

    def visit(path: Path, prefix: str) -> None:
        with os.scandir(path) as scan:
            entries = sorted(scan, key=lambda e: e.name)
        for entry in entries:
            if len(found) >= limit:
                return
            rel = prefix + entry.name
            if entry.is_symlink():
                found.append(rel)
            elif entry.is_dir():
                if ours_dir(rel):
                    visit(Path(entry.path), rel + "/")
                else:
                    found.append(rel + "/")
            elif not (entry.is_file() and ours_file(rel, entry.path)):
                found.append(rel)

    visit(directory, "")
    return found


def _names(paths: list[str], limit: int = 3) -> str:
    return ", ".join(paths[:limit]) + (", ..." if len(paths) > limit else "")


def _link_version(out: Path) -> str | None:
    """The version ``out`` links to if it is the toolkit's link, else ``None``."""
    if not out.is_symlink():
        return None
    target = Path(os.readlink(out))
    if target.is_absolute() or len(target.parts) != 2 or target.parts[0] != versions_dir(out).name:
        return None
    return target.parts[1] if (versions_dir(out) / MARKER).is_file() else None


def current_version(out: Path) -> str | None:
    """What ``out`` is now: a version name, ``"plain"`` for a directory, or ``None``."""
    out = normalize(out)
    if out.is_symlink():
        return os.readlink(out)
    return "plain" if out.is_dir() else None


def _is_inside(path: Path, directory: Path) -> bool:
    return path == directory or directory in path.parents


def check_output(out: Path, inputs: Iterable[Path] = ()) -> Path:
    """Refuse an ``out`` the toolkit must not write; return it normalized.

    Refused: ``/``, the home directory, a directory holding one of ``inputs`` (the
    repository, a configuration's directory, its programs), a link, file or non-empty
    directory the toolkit did not write, and a place the user cannot write.
    """
    where, out = str(out), normalize(out)
    try:
        _check_output(out, where, inputs)
    except OSError as exc:
        raise OutputError(where, f"cannot read the output directory: {exc.strerror or exc}") from exc
    return out


def _check_output(out: Path, where: str, inputs: Iterable[Path]) -> None:
    if out == Path(out.anchor):
        raise OutputError(where, "refusing to write the report over the root directory")
    try:
        home = Path.home().resolve()
    except (RuntimeError, KeyError):        # no HOME and no passwd entry: nothing to protect
        home = None
    if out == home:
        raise OutputError(where, "refusing to write the report over the home directory")
    for item in inputs:
        item = Path(item).resolve()
        if _is_inside(item, out):
            raise OutputError(where, f"refusing to write the report here: it holds this build's input {item}")
    versions = versions_dir(out)
    if os.path.lexists(versions) and not (versions.is_dir() and not versions.is_symlink()
                                          and (versions / MARKER).is_file()):
        raise OutputError(str(versions), "exists and was not made by this toolkit; move it away")
    if out.is_symlink():
        version = _link_version(out)
        if version is None:
            raise OutputError(where, "is a symbolic link this toolkit did not make; choose another --out")
        if (versions / version).is_dir():
            foreign = _foreign(versions / version)
            if foreign:
                raise OutputError(where, f"holds files this toolkit did not write ({_names(foreign)}); "
                                         "move them out first")
    elif out.is_dir():
        foreign = _foreign(out)
        if foreign:
            raise OutputError(where, f"is not empty and holds files this toolkit did not write "
                                     f"({_names(foreign)}); choose another --out")
    elif os.path.lexists(out):
        raise OutputError(where, "exists and is not a directory")
    existing = next(p for p in [out.parent, *out.parent.parents] if p.exists())
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputError(where, f"cannot write the report: permission denied ({existing})")


# --- writing -----------------------------------------------------------------------------

def _write(path: Path, data: bytes) -> None:
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(directory: Path) -> None:
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _manifest_bytes(files: dict[str, bytes], not_produced: dict[str, str]) -> bytes:
    data = {"toolkit": TOOLKIT, "format": 1,
            "files": {name: hashlib.sha256(files[name]).hexdigest() for name in sorted(files)},
            "not_produced": dict(sorted(not_produced.items()))}
    return (json.dumps(data, indent=1, sort_keys=True, allow_nan=False) + "\n").encode()


def _write_tree(directory: Path, files: dict[str, bytes], manifest: bytes) -> None:
    for name in sorted(files):
        path = directory / name
        if not path.parent.is_dir():
            os.makedirs(path.parent)
        _write(path, files[name])
    _write(directory / MANIFEST, manifest)
    _fsync_dir(directory)


def _remove_tree(directory: Path) -> None:
    """Remove a version: its files first, the manifest last, then the directories.

    The manifest stays while any file does, so an interrupted removal still reads as the
    toolkit's on the next build.
    """
    for root, dirs, names in os.walk(directory, topdown=False):
        for name in names:
            if not (root == str(directory) and name == MANIFEST):
                os.unlink(os.path.join(root, name))
        if root != str(directory):
            os.rmdir(root)
    if (directory / MANIFEST).exists():
        os.unlink(directory / MANIFEST)
    os.rmdir(directory)


def _remove_if_ours(path: Path, warn: Callable[[str], None]) -> None:
    """Remove a version or old-layout report unless it holds something we did not write."""
    foreign = _foreign(path)
    if foreign:
        warn(f"{path}: kept, it holds files this toolkit did not write ({_names(foreign)})")
    else:
        _remove_tree(path)


# Linux's renameat2(2) with RENAME_EXCHANGE swaps two paths in one step; used once, to
# turn a plain directory of the old layout into the link without a moment of absence.
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap the paths ``a`` and ``b``; ``False`` where the call is unavailable."""
    try:
        renameat2 = ctypes.CDLL(None, use_errno=True).renameat2
    except (OSError, AttributeError):
        return False
    if renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(code, os.strerror(code), str(a))


@contextmanager
def _locked(versions: Path):
    """Hold ``.DIR.d/.lock`` so that two builds never publish into one place at once."""
    fd = os.open(versions / _LOCK, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


def _ensure_versions_dir(versions: Path) -> None:
    if not versions.is_dir():
        os.mkdir(versions)
    if not (versions / MARKER).is_file():
        _write(versions / MARKER, b"Written by delay-analysis (build.py): versions of the report.\n")


def _clean(out: Path, keep: set[str], warn: Callable[[str], None]) -> None:
    """Remove what interrupted builds left: staging directories, old versions, stray links."""
    versions = versions_dir(out)
    for entry in sorted(versions.iterdir()):
        if entry.name in keep or entry.name in (MARKER, _LOCK):
            continue
        if entry.name.startswith("staging-") and entry.is_dir() and not entry.is_symlink():
            shutil.rmtree(entry)            # never visible at DIR: only the toolkit wrote it
        elif entry.is_dir() and not entry.is_symlink():
            _remove_if_ours(entry, warn)
        else:
            warn(f"{entry}: kept, not written by this toolkit")
    # the old layout's leftovers (.DIR.old, .DIR.staging-*) and this layout's stray link
    prefixes = (f".{out.name}.old", f".{out.name}.staging-", f".{out.name}.link-")
    for entry in sorted(out.parent.iterdir()):
        if not entry.name.startswith(prefixes):
            continue
        if entry.is_symlink():
            if Path(os.readlink(entry)).parts[:1] == (versions.name,):
                os.unlink(entry)
        elif entry.is_dir():
            _remove_if_ours(entry, warn)


def publish(files: dict[str, bytes], out: Path, not_produced: dict[str, str] | None = None,
            warn: Callable[[str], None] = lambda message: None) -> Path:
    """Make ``out`` the report ``files`` (relative name -> bytes) in one atomic step.

    ``not_produced`` names outputs that were asked for but not made, with the reason; the
    manifest records it.  Returns the version directory.  Any failure before the swap
    leaves ``out`` as it was and raises :class:`OutputError`; a failure to remove the old
    version afterwards is only a warning (the next build retries).
    """
    out = normalize(out)
    versions = versions_dir(out)
    manifest = _manifest_bytes(files, not_produced or {})
    version = hashlib.sha256(manifest).hexdigest()[:16]
    staging = versions / f"staging-{os.getpid()}-{secrets.token_hex(4)}"
    try:
        os.makedirs(out.parent, exist_ok=True)
        _ensure_versions_dir(versions)
        with _locked(versions):
            previous = _link_version(out)
            plain = out.is_dir() and not out.is_symlink()
            if plain and _foreign(out):
                raise OutputError(str(out), "is not empty and holds files this toolkit did not write")
            if out.is_symlink() and previous is None:
                raise OutputError(str(out), "is a symbolic link this toolkit did not make")
            if previous and (versions / previous).is_dir() and _foreign(versions / previous):
                raise OutputError(str(out), "holds files this toolkit did not write "
                                            f"({_names(_foreign(versions / previous))}); move them out first")
            _clean(out, {previous} if previous else set(), warn)
            if previous == version and (versions / version).is_dir():
                return versions / version
            os.mkdir(staging)
            _write_tree(staging, files, manifest)
            os.rename(staging, versions / version)
            _fsync_dir(versions)
            aside = _swap(out, Path(versions.name) / version, plain)
    except OSError as exc:
        if staging.is_dir():
            shutil.rmtree(staging, ignore_errors=True)
        raise OutputError(str(out), f"cannot write the report: {exc.strerror or exc}") from exc
    # the new report is in place: what follows only tidies up, and a failure is a warning
    try:
        _fsync_dir(out.parent)
        for old in ([versions / previous] if previous else []) + ([aside] if aside else []):
            if old.is_dir():
                _remove_if_ours(old, warn)
    except OSError as exc:
        warn(f"{versions}: old version not removed ({exc.strerror or exc}); the next build retries")
    return versions / version


def _swap(out: Path, target: Path, plain: bool) -> Path | None:
    """Point ``out`` at ``target`` in one step; return where a plain old ``out`` went."""
    link = out.parent / f".{out.name}.link-{os.getpid()}"
    if os.path.lexists(link):
        os.unlink(link)
    os.symlink(target, link)
    if not plain:
        os.replace(link, out)
        return None
    aside = versions_dir(out) / f"legacy-{secrets.token_hex(4)}"
    if _exchange(link, out):
        try:
            os.rename(link, aside)      # the old directory, now at the link's name
        except OSError:
            return link                 # published; the next build removes it from there
        return aside
    os.rename(out, aside)               # no renameat2: two renames, a moment without out
    try:
        os.replace(link, out)
    except OSError:
        os.rename(aside, out)           # put the old report back
        raise
    return aside
