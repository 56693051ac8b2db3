"""The command line (``python build.py``): build, audit and check, with argparse.

``build`` (the default when no subcommand is given) writes the report, ``audit`` prints a
derivation's ledgers step by step with each step's verification, ``check`` recomputes
every check of the seed report against the pinned statuses, ``response`` prints the hybrid
frequency response (Eqs. 16-17) of a case or a configuration; it exits 3 for an unstable loop.

Every failure is one line on stderr (``where: what``) and an exit status: 2 for input the
user can fix (a program, a configuration, an option, the output directory), 1 for a build
or check that failed (a derivation that did not verify, LaTeX, a changed status, or an
unexpected exception, whose traceback goes to a log file named on the line), 130/143 for
Ctrl-C/SIGTERM.  A failed or interrupted build leaves an existing report untouched.
"""
from __future__ import annotations

import argparse
import errno
import json
import os
import re
import signal
import sys
import tempfile
import threading
import time
import traceback
from contextlib import contextmanager
from pathlib import Path
from typing import Callable

__all__ = ["main", "ROOT", "Terminated"]

ROOT = Path(__file__).resolve().parents[1]
_COMMANDS = ("build", "audit", "check", "response", "compare")
_LINE_LIMIT = 2000
_NO_SPACE = (errno.ENOSPC, errno.EDQUOT)


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is, so that it unwinds (and cleans up) like Ctrl-C."""


def _one_line(text) -> str:
    line = re.sub(r"\s*\n\s*", " ", str(text)).strip()
    return line if len(line) <= _LINE_LIMIT else line[:_LINE_LIMIT] + " [...]"


def _error(text) -> None:
    print(_one_line(text), file=sys.stderr, flush=True)


def _progress(enabled: bool) -> Callable[[str], None]:
    start = time.monotonic()

    def say(message: str) -> None:
        if enabled:
            print(f"[{time.monotonic() - start:6.1f} s] {message}", file=sys.stderr, flush=True)
    return say


def _safe_streams() -> None:
    """Never crash on a character the terminal's encoding lacks (LC_ALL=C, PYTHONIOENCODING=ascii)."""
    for stream in (sys.stdout, sys.stderr):
        if hasattr(stream, "reconfigure"):
            stream.reconfigure(errors="backslashreplace")


@contextmanager
def _sigterm_raises():
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def terminate(signum, frame):
        raise Terminated()
    previous = signal.signal(signal.SIGTERM, terminate)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _log_traceback(name: str) -> str:
    """Save the current traceback to a new log (one per run) and say where, or why not."""
    from .report.scratch import write_log

    try:
        return f"traceback: {write_log(f'{name}-failure', traceback.format_exc())}"
    except OSError as exc:
        return f"traceback not saved: {exc.strerror or exc}"


def _latex_failed(exc: Exception) -> bool:
    """A :class:`~derivations.report.render.ReportBuildError`; the renderer (Jinja2, sympy's
    printing) is not imported to ask: a run that never imported it raised none."""
    render = sys.modules.get(f"{__package__}.report.render")
    return render is not None and isinstance(exc, render.ReportBuildError)


def _guard(action: Callable[[], int], name: str, state: Callable[[], str] = lambda: "") -> int:
    """Run ``action``; turn every failure into one line and an exit status."""
    from .core.errors import DerivationError, InputError

    try:
        with _sigterm_raises():
            return action()
    except InputError as exc:
        _error(exc)
        return 2
    except KeyboardInterrupt as exc:
        terminated = isinstance(exc, Terminated)
        _error(f"interrupted ({'SIGTERM' if terminated else 'SIGINT'}): {name} stopped{state()}")
        return 143 if terminated else 130
    except DerivationError as exc:
        _error(f"{name} failed{state()}: {exc}")
        return 1
    except BrokenPipeError:
        # the reader went away (`build.py audit case1 | head`): stop quietly, as `cat` does
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    except Exception as exc:  # noqa: BLE001 - anything else is a bug: one line and a log, no traceback
        if _latex_failed(exc):
            _error(f"{name} failed{state()}: {exc}")
            return 1
        if isinstance(exc, OSError) and exc.errno in _NO_SPACE:
            # a full disk ($TMPDIR, the output's, the cache's) is the user's to fix, not a bug
            _error(f"{exc.filename or tempfile.gettempdir()}: {os.strerror(exc.errno)}: {name} stopped{state()}")
            return 2
        where = _log_traceback(name)
        _error(f"{name} failed{state()}: {type(exc).__name__}: {exc} ({where})")
        return 1


# --- build -------------------------------------------------------------------------------

def _build(args) -> int:
    from .report.publish import check_output, current_version, normalize

    out = normalize(args.out)
    before = [None]

    def state() -> str:
        from .report.publish import current_version
        try:
            changed = before[0] is not None and (current_version(out) or "absent") != before[0]
        except OSError:
            changed = False
        return f", {args.out} already holds the new report" if changed else f", {args.out} left untouched"

    def run() -> int:
        from .core.errors import InputError
        from .core.files import check_input

        say = _progress(not args.quiet and (args.progress or sys.stderr.isatty()))
        # what can be refused without the derivations is refused first, before their imports
        inputs = [ROOT]
        if args.config:
            check_input(args.config, str(args.config), "configuration")
            inputs += [args.config, args.config.parent]
        else:
            from .seed.outline import SECTION_KEYS
            _known_section(args.only, SECTION_KEYS)
        check_output(args.out, inputs)
        cache = _cache(args)
        from .report.render import TEX_INSTALL_HINT, build_report, latexmk_available

        before[0] = current_version(out) or "absent"
        formats = ("pdf", "html") if args.format == "all" else (args.format,)
        if "html" not in formats and not latexmk_available():
            raise InputError("--format pdf", f"latexmk not found (install: {TEX_INSTALL_HINT})")
        if args.config:
            from .report.user import user_sections
            name, inputs, extra_key = _user_unit(args)
            sections, extra, meta = cache.memo(name, lambda: user_sections(
                args.config, say, allow_outside=args.allow_outside), inputs, extra_key, code=("derivations.report.user",))
        else:
            from .seed.contents import META, seed_sections
            sections, extra = seed_sections(say, cache)
            meta = META
        meta = dict(meta, full=args.full)
        if args.only:
            _known_section(args.only, [s.key for s in sections])
            sections = [s for s in sections if s.key == args.only]
        written = build_report(sections, meta, out, extra, progress=say, formats=formats,
                               warn=_error, cache=cache)
        say(f"wrote {len(written)} files to {args.out}: " + ", ".join(n for n in written if "/" not in n))
        return 0

    return _guard(run, "build", state)


def _cache(args):
    """The build's cache (:mod:`derivations.report.cache`): ``--cache-dir``, else
    ``$DERIVATIONS_CACHE`` (``off`` disables it), else ``.cache/`` in a source tree (beside
    build.py) or ``$XDG_CACHE_HOME/delay-report`` for an installed package; ``--no-cache``
    builds cold and stores nothing.  A configuration's report goes to the same cache: its key
    holds the configuration's path and contents, so one directory serves them all, and the
    toolkit writes nothing beside a user's files or into the swapped output directory."""
    from .report.cache import OFF, Cache
    from .seed.sources import SEED_SOURCES

    installed = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "delay-report"
    if args.cache_dir:
        where, named = args.cache_dir, "--cache-dir"
    elif os.environ.get("DERIVATIONS_CACHE"):
        where, named = os.environ["DERIVATIONS_CACHE"], "$DERIVATIONS_CACHE"
    else:
        where = ROOT / ".cache" if (ROOT / "build.py").is_file() else installed
        named = f"{where} (the default cache directory; --cache-dir names another)"
    if args.no_cache or str(where) == "off":
        return OFF
    return Cache(Path(where), per_unit=SEED_SOURCES, where=named)


def _user_unit(args) -> tuple[str, list[Path], bytes]:
    """A configuration's report as one cache unit: its file, the program files it names (read
    and validated first, so a bad input fails as it would without the cache), its path (the
    report names it) and ``--allow-outside``."""
    from .program.config import load_configuration

    configuration = load_configuration(args.config, allow_outside=args.allow_outside, multirate=True)
    return "configuration", [Path(args.config)], _configuration_key(args.config, configuration, args.allow_outside)


def _configuration_key(path: Path, configuration, *options) -> bytes:
    """What a configuration's unit depends on beyond its file: its path (a report names it), the
    programs it names (as read) and the command's ``options``."""
    programs = "\0".join(f"{p.name}\0{p.text}" for p in configuration.programs)
    return "\0".join([str(Path(path).resolve()), *map(str, options), programs]).encode("utf-8")


def _seed_files() -> list[Path]:
    """The seed's programs, configurations and studies: the inputs of a unit that reads them."""
    from .seed.sources import SEED_SOURCES

    return sorted(p for d in SEED_SOURCES for p in d.iterdir() if p.is_file())


def _known_section(key: str | None, keys) -> None:
    from .core.errors import InputError

    if key is not None and key not in keys:
        raise InputError("--only", f"no section {key!r} (sections: {', '.join(keys)})")


# --- audit -------------------------------------------------------------------------------

def _audit_ledgers(target: str, allow_outside: bool = False, candidate: str | None = None, cache=None):
    """The audit's data (:func:`_audit_data`): the ledgers of the configuration's translation (a
    built-in case adds the comparison with the seed's hand derivation); each target's is a unit of
    ``cache`` (a study's candidate is computed every time)."""
    from .core.errors import InputError
    from .report.cache import OFF
    from .seed.sources import BUILTIN

    cache = cache or OFF
    if target in BUILTIN and candidate is None:
        return cache.memo(f"audit.{target}", lambda: _audit_data(*_builtin_ledgers(target)), _seed_files() + _HERE,
                          code=("derivations.seed.translation", "derivations.loops.translate"))
    if target == "case4" and candidate is None:
        # two rates: vector switch decomposition's ledgers, not the single-rate translator's
        from .seed.case4_section import audit_ledgers

        return cache.memo("audit.case4", lambda: _audit_data(*audit_ledgers()), _seed_files() + _HERE,
                          code=("derivations.seed.case4_section",))
    path = Path(target)
    if not path.is_file():
        raise InputError(target, f"neither a built-in case ({', '.join(BUILTIN)}, case4) nor a configuration file")
    if candidate is not None:
        return _audit_data(*_candidate_ledgers(path, candidate, allow_outside))
    from .loops.translate import translate
    from .program.config import load_configuration

    configuration = load_configuration(path, allow_outside=allow_outside)   # a bad input fails as without the cache
    return cache.memo("audit.configuration", lambda: _audit_data(configuration, translate(configuration).ledgers),
                      [path, *_HERE], _configuration_key(path, configuration, allow_outside),
                      code=("derivations.loops.translate",))


def _builtin_ledgers(target: str):
    from .loops.translate import translate
    from .seed.sources import builtin_configuration
    from .seed.translation import seed_comparison

    configuration = builtin_configuration(target)
    translation = translate(configuration)
    return configuration, translation.ledgers + [seed_comparison(target, translation)]


#: This module's file: the units whose functions it defines (:func:`_audit_data`) are keyed by it too.
_HERE = [Path(__file__)]


def _candidate_ledgers(path: Path, name: str, allow_outside: bool):
    """A study's candidate (Sec. IV.B): its rewrites' ledger, then its translation's ledgers (a
    single-rate variant; a multirate one is the transition matrix's, which has no ledger)."""
    from .core.errors import InputError
    from .loops.translate import translate
    from .responses.route import uses_translator
    from .seed.sources import SEED_DIR
    from .study.file import load_study

    own = path.resolve().is_relative_to(SEED_DIR.resolve())
    study = load_study(path, allow_outside=allow_outside or own)
    found = [c for c in study.candidates if c.name == name]
    if not found:
        names = [c.name for c in study.candidates]
        raise InputError("--candidate", f"{path.name} has no candidate {name!r} (it has {len(names)}: "
                                        + ", ".join(repr(n) for n in names[:6]) + (", ..." if len(names) > 6 else "") + ")")
    variant = found[0].variant()
    configuration = variant.configuration()
    ledgers = [variant.ledger()]
    if uses_translator(configuration):
        ledgers += translate(configuration).ledgers
    return configuration, ledgers


def _shown_text(step) -> list[str]:
    import sympy as sp

    # the same display rule as the report's (numeric results to 6 digits), as sympy text
    from .core.ledger import _shown

    items = step.result if isinstance(step.result, (list, tuple)) else [step.result]
    return [sp.sstr(_shown(item)) for item in items]


def _counts(ledgers) -> dict[str, int]:
    counts: dict[str, int] = {}
    for ledger in ledgers:
        for step in ledger.steps:
            counts[step.check] = counts.get(step.check, 0) + 1
    return dict(sorted(counts.items()))


def _audit_data(configuration, ledgers) -> dict:
    """What the audit prints, as data (the cached unit): the configuration's title and file, and
    each step with its results as sympy text, as TeX and laid out in Unicode text (``pretty``, the
    text view's; the JSON view is the rest)."""
    from .core.ledger import _shown
    from .core.terminal import pretty

    def step(q):
        items = q.result if isinstance(q.result, (list, tuple)) else [q.result]
        return {"index": q.index, "action": q.action, "cite": q.cite, "check": q.check,
                "evidence": q.evidence, "result": _shown_text(q), "tex": [m.tex for m in q.math()],
                "pretty": [pretty(_shown(item)) for item in items]}
    return {"configuration": configuration.title, "file": str(configuration.path or ""),
            "verified": _counts(ledgers),
            "ledgers": [{"title": L.title, "cite": L.cite, "steps": [step(q) for q in L.steps]}
                        for L in ledgers]}


def _audit_json(data: dict) -> dict:
    return dict(data, ledgers=[dict(L, steps=[{k: v for k, v in q.items() if k != "pretty"} for q in L["steps"]])
                               for L in data["ledgers"]])


def _audit(args) -> int:
    def run() -> int:
        data = _audit_ledgers(args.target, args.allow_outside, args.candidate, _cache(args))
        if args.json:
            print(json.dumps(_audit_json(data), indent=1, ensure_ascii=False, allow_nan=False))
            return 0
        from .core.terminal import prose_text

        def indented(text: str, by: str) -> str:
            return "\n".join(by + line.rstrip() for line in text.split("\n"))

        ledgers = data["ledgers"]
        print(f"{prose_text(data['configuration'])} ({data['file'] or args.target})")
        for number, ledger in enumerate(ledgers, 1):
            print(f"\nLedger {number}/{len(ledgers)}: {prose_text(ledger['title'])}"
                  + (f"  [{ledger['cite']}]" if ledger["cite"] else ""))
            for q in ledger["steps"]:
                print(f"  {q['index']:>2}. {prose_text(q['action'])}" + (f"  [{q['cite']}]" if q["cite"] else ""))
                for text in q["pretty"]:
                    print(indented(text, "        "))
                print(f"      {q['check']}: {prose_text(q['evidence'])}")
        counts = data["verified"]
        print(f"\n{sum(counts.values())} steps in {len(ledgers)} ledgers, each verified when recorded: "
              + ", ".join(f"{n} {kind}" for kind, n in counts.items()))
        return 0
    return _guard(run, "audit")


# --- check -------------------------------------------------------------------------------

def _check(args) -> int:
    def run() -> int:
        import json
        from types import SimpleNamespace

        from .checks.margins import lost_margins, margin_lines
        from .checks.status import count_statuses
        from .seed.contents import seed_sections
        from .seed.pinned import PINNED_FILE, load_pinned, status_changes

        say = _progress(not args.quiet and (args.progress or sys.stderr.isatty()))
        args.pinned = args.pinned or PINNED_FILE
        pinned = load_pinned(args.pinned)
        # the seed's sections, as the build derives them (and from the same cache): every ledger
        # step verifies when it is recorded (exact, numeric at seeded points, or a numeric route
        # against the symbolic one); a step that does not raises DerivationError
        _, artifacts = seed_sections(say, _cache(args))
        document = json.loads(next(a for a in artifacts if a.name == "checks.json").data)
        checks = [SimpleNamespace(**row) for row in document["published"]]
        verifications = document["verifications"]
        for line in margin_lines(verifications):
            print(line)
        changes = status_changes(checks, pinned)
        for line in changes:
            print(line)
        counts = count_statuses(c.status for c in checks)
        kinds = {}
        for row in verifications:
            kinds[row["kind"]] = kinds.get(row["kind"], 0) + 1
        unchanged = sum(pinned.get(c.id) == c.status for c in checks)
        print(f"{len(checks)} published-value checks ({', '.join(f'{n} {s}' for s, n in counts.items())}), "
              f"{unchanged} as pinned; {len(verifications)} ledger steps verified ("
              + ", ".join(f"{n} {kind}" for kind, n in kinds.items()) + ")")
        lost = lost_margins(verifications)
        if lost:
            _error(f"{len(lost)} cross-check(s) within a hundredfold of their tolerance (the last lines above): "
                   + ", ".join(r["id"] for r in lost[-3:]))
        if changes:
            _error(f"{args.pinned}: {len(changes)} status(es) changed against the pinned statuses "
                   "(listed on stdout); pin them there if the change is intended")
        return 1 if changes or lost else 0
    return _guard(run, "check")


# --- response ----------------------------------------------------------------------------

def _omega(text: str) -> float:
    """A test frequency in rad/s: a finite number > 0 (argparse turns the ValueError into one line)."""
    import math

    value = float(text)
    if not math.isfinite(value) or value <= 0:
        raise ValueError(text)
    return value


_omega.__name__ = "frequency > 0 (rad/s)"  # argparse names the type in its message


def _aliases(text: str) -> int:
    value = int(text)
    if value < 0:
        raise ValueError(text)
    return value


_aliases.__name__ = "alias count >= 0"


#: At most this many rows (frequencies x (2K + 1) aliases): each costs about 500 bytes while it is
#: computed and printed (340 B at the peak of the computation, 150 B of JSON: Case 2, 2 x 20001 rows).
MAX_RESPONSE_ROWS = 1_000_000
_ROW_BYTES = 500
#: Beyond this b T (rad) double precision no longer resolves the phase of e^{j b T} to 1e-6 rad.
MAX_OMEGA_T = 1e9


def _response_size(omega, aliases: int | None) -> None:
    """Refuse, before computing, a response larger than :data:`MAX_RESPONSE_ROWS` rows."""
    from .core.errors import InputError

    rows = len(omega) * (2 * (aliases or 0) + 1)
    if rows > MAX_RESPONSE_ROWS:
        most = (MAX_RESPONSE_ROWS // len(omega) - 1) // 2
        raise InputError("--aliases", f"{aliases} aliases at {len(omega)} frequenc{'y' if len(omega) == 1 else 'ies'} "
                                      f"are {rows} rows, about {rows * _ROW_BYTES / 2**30:.3g} GiB of memory; at most "
                                      f"{MAX_RESPONSE_ROWS} rows (K <= {most} here)")


def _response_rows(model, omega, aliases: int | None) -> list[dict]:
    """Rows of the fundamental (and with ``aliases`` each alias i = -K..K) of Eqs. 16-17; an
    :class:`InputError` for a frequency whose response double precision cannot represent."""
    import numpy as np

    from .api import response_table
    from .core.errors import InputError

    for b in omega:
        if b * model.T > MAX_OMEGA_T:
            raise InputError("--omega", f"{b:g} rad/s: b T = {b * model.T:.3g} rad, beyond {MAX_OMEGA_T:g}, where "
                                        "double precision no longer resolves the phase")
    table = response_table(model, omega, aliases or 0)   # the library's call (derivations.api)
    rows = []
    for b, i, wi, value, db, phase in zip(table.omega, table.alias, table.omega_alias, table.value,
                                           table.magnitude_db, table.phase_deg):
        row = {"omega": float(b), "magnitude_db": float(db), "phase_deg": float(phase)}
        if aliases is not None:
            row = {"alias": int(i), "omega": float(b), "omega_alias": float(wi), "magnitude_db": float(db),
                   "phase_deg": float(phase)}
        if not all(np.isfinite(v) for v in row.values()):
            raise InputError("--omega", f"{b:g} rad/s: the response is not representable in double precision "
                                        f"(|d/d_c| = {abs(value):.3g}, alias {int(i)})")
        rows.append(row)
    return rows


def _response(args) -> int:
    def run() -> int:
        from .core.files import check_input

        _response_size(args.omega, args.aliases)   # before the imports and the loop's derivation
        if args.config:
            check_input(args.config, str(args.config), "configuration")
        from .api import analyse, load
        from .core.errors import UnstableLoopError
        from .responses.route import uses_translator
        from .seed.sources import builtin_configuration

        cache = _cache(args)
        # a single-rate loop's compiled response is data (zeros, poles, gains): cached as the build's
        # units are, so that a second question costs the evaluation alone
        code = ("derivations.api",)
        if args.case == 4:  # two rates: the lifted loop, not a single-rate translation
            from .seed.case4_response import model as case4_model
            model = case4_model()
        elif args.case is not None:
            model = cache.memo(f"response.case{args.case}", lambda: analyse(builtin_configuration(
                f"case{args.case}")).model, _seed_files(), code=code)
        else:
            cfg = load(args.config, allow_outside=args.allow_outside)
            if uses_translator(cfg):
                model = cache.memo("response.configuration", lambda: analyse(cfg).model, [Path(args.config)],
                                   _configuration_key(args.config, cfg), code=code)
            else:  # the transition matrix over the common period: not cached (no FactoredRational data)
                model = analyse(cfg).model
        try:
            rows = _response_rows(model, args.omega, args.aliases)
        except UnstableLoopError as exc:
            _error(exc)
            return 3
        if args.format == "json":
            print(json.dumps(rows, indent=1, allow_nan=False))
        else:
            header = list(rows[0])
            print(",".join(header))
            for row in rows:
                print(",".join(repr(row[h]) for h in header))
        return 0
    return _guard(run, "response")


# --- compare -----------------------------------------------------------------------------

#: More worker processes than this is a typo, not a machine (each is a Python with the toolkit loaded).
MAX_WORKERS = 256


def _workers(text: str) -> int:
    value = int(text)
    if not 1 <= value <= MAX_WORKERS:
        raise ValueError(text)
    return value


_workers.__name__ = f"number of processes (1 to {MAX_WORKERS})"  # argparse names the type in its message


def _compare(args) -> int:
    def state() -> str:
        return f", {args.out} left untouched" if args.out else ""

    def run() -> int:
        from .core.files import check_input

        check_input(args.study, str(args.study), "study")   # a FIFO or /dev/zero: before any import
        from .report.study import StudyResults, study_csv, study_json, study_results, study_section
        from .study.file import load_study

        say = _progress(not args.quiet and (args.progress or sys.stderr.isatty()))
        if args.out:
            from .report.publish import check_output
            check_output(args.out, [ROOT, args.study, args.study.parent])
        from .seed.sources import SEED_DIR
        # the toolkit's own studies name the seed's configurations beside them (seed/configs)
        own = args.study.resolve().is_relative_to(SEED_DIR.resolve())
        study = load_study(args.study, allow_outside=args.allow_outside or own)
        say(f"{study.title}: {len(study.candidates)} candidates, {len(study.corrections)} corrections")
        cache = _cache(args)

        def measured():
            found = study_results(study, workers=args.workers, scheduler=args.scheduler, progress=say,
                                  corrections=not args.no_correction, yes=args.yes)
            return found.rows, found.corrections
        # the ranking and the corrections are data, keyed by every file the study read (where they
        # were measured, on how many workers, does not change a number); a failed candidate or
        # correction is not kept: its failure may be the machine's (a lost worker), not the study's
        rows, corrections = cache.memo("compare", measured, _study_files(args.study, study),
                                       f"{args.study.resolve()}\0{not args.no_correction}".encode(),
                                       code=("derivations.report.study",), keep=lambda found: not any(
                                           r["status"] == "failed" for r in found[0]) and not any(
                                           c.status == "failed" for c in found[1]))
        results = StudyResults(study, rows, corrections)
        if args.format == "json":
            sys.stdout.write(study_json(results))
        elif args.format == "csv":
            sys.stdout.write(study_csv(results))
        else:
            sys.stdout.write(_compare_text(results))
        if not any(r["status"] == "ok" for r in results.rows):   # an empty ranking is no result
            errors = [r["error"] for r in results.rows if r["error"]]
            _error(f"compare failed{state()}: no candidate could be measured ("
                   + (f"{len(errors)} failed, the first: {errors[0]}" if errors else "every one is unstable") + ")")
            return 1
        if args.out:
            from .report.publish import normalize
            from .report.render import build_report
            section = study_section(results)
            meta = {"title": study.title, "subtitle": f"Study {args.study.name}: problem detection and correction "
                    "by the procedure of NASA CR-152340 (Sec. IV.B)", "abstract": section.data["conclusion"],
                    "author": f"delay-analysis, from the study {args.study.name}", "subject": study.title,
                    "keywords": ["simulator", "time delay", "fidelity", args.study.stem], "full": False}
            # without latexmk the HTML is written and one line says the PDF is not (as build does)
            build_report([section], meta, normalize(args.out), [], progress=say, warn=_error, cache=cache)
            say(f"wrote the study's report to {args.out}")
        return 0

    return _guard(run, "compare", state)


def _study_files(path: Path, study) -> list[Path]:
    """The files a study read: itself, and the configurations and programs of its reference,
    candidates and corrections."""
    variants = [study.reference.variant] + [c.base for c in study.candidates] + [c.base for c in study.corrections]
    files = {Path(path).resolve()}
    for variant in filter(None, variants):
        files |= {Path(p) for p in variant.sources}
        if (variant.base / variant.label).is_file():   # a configuration file (not a study's own table)
            files.add((variant.base / variant.label).resolve())
    return sorted(files)


def _compare_text(results) -> str:
    from .core.terminal import prose_text
    from .report.study import columns, conclusion, table_rows

    rows, shown = results.rows, columns(results.study)
    head = ["rank", "candidate"] + [prose_text(h) for _, h, _ in shown]
    # formulas between $ signs (a reference "$1/s^2$") as text, never as LaTeX source
    table = [[r["rank"], prose_text(r["name"])] + [prose_text(c) for c in r["cells"]]
             for r in table_rows(rows, shown)]
    widths = [max(len(str(x[i])) for x in [head] + table) for i in range(len(head))]
    lines = ["  ".join(str(x).ljust(w) if i < 2 else str(x).rjust(w) for i, (x, w) in enumerate(zip(row, widths)))
             for row in [head] + table]
    errors = [f"  {prose_text(r['name'])}: {r['error']}" for r in rows if r["error"]]
    return "\n".join(lines + (["failed:"] + errors if errors else []) + ["", prose_text(conclusion(results)), ""])


# --- parser ------------------------------------------------------------------------------

class _Parser(argparse.ArgumentParser):
    """argparse whose usage errors are one line (``build.py build: --format: ...``), exit 2."""

    def error(self, message):
        _error(f"{self.prog}: {message} (see {self.prog} --help)")
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    from .seed.outline import SECTION_KEYS

    top = _Parser(prog="build.py", formatter_class=argparse.RawDescriptionHelpFormatter,
                  description="Regenerate NASA CR-152340 (1980): derive, check and publish the report.",
                  epilog="Without a subcommand, build.py runs build: `python build.py --config FILE --out DIR`\n"
                         "is `python build.py build --config FILE --out DIR`.\n\n"
                         "exit status: 0 done; 1 a build or check failed (one line says why); 2 bad input,\n"
                         "option or output directory (one line `where: what`); 130/143 interrupted.")
    sub = top.add_subparsers(dest="command", metavar="{build,audit,check,response,compare}", parser_class=_Parser)

    build = sub.add_parser(
        "build", help="write the report (the default)", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Derive every result, check every printed number and write the report: report.pdf,\n"
                    "report.html, report.tex, checks.json and figures/ in OUT (default: report/).\n"
                    "OUT is replaced in one step only when the whole build succeeded; it must be empty,\n"
                    "absent or a report this toolkit wrote.",
        epilog="examples:\n  python build.py\n  python build.py --config examples/pi_euler/system.toml --out /tmp/pi\n"
               "  python build.py --only case1 --format html --quiet")
    build.add_argument("--config", type=Path, metavar="FILE",
                       help="a simulator configuration (TOML) to report on instead of the seed's report")
    build.add_argument("--out", type=Path, default=ROOT / "report", metavar="DIR",
                       help="output directory (default: report/ in the repository)")
    build.add_argument("--only", metavar="SECTION",
                       help=f"only this section, by key (the seed's: {', '.join(SECTION_KEYS)}; "
                            "a configuration's: translation, responses)")
    build.add_argument("--format", choices=("pdf", "html", "all"), default="all",
                       help="pdf: report.tex, report.pdf and PDF figures; html: report.html and SVG figures; "
                            "all (default): both; checks.json and the CSVs come with either")
    build.add_argument("--full", action="store_true",
                       help="the full PDF: every derivation ledger printed, in appendices (default: the summary "
                            "view, results with a one-line account of each section's ledgers; the HTML always "
                            "holds the ledgers, folded)")
    build.add_argument("--quiet", "-q", action="store_true", help="no progress lines (errors and warnings still)")
    build.add_argument("--allow-outside", action="store_true",
                       help="let the configuration name program files outside its own directory")
    build.add_argument("--progress", action="store_true",
                       help="progress lines even when stderr is not a terminal (they are on for a terminal)")
    build.add_argument("--no-cache", action="store_true",
                       help="build cold: recompute every section and the PDF, store nothing")
    build.add_argument("--cache-dir", type=Path, metavar="DIR",
                       help="where results are cached by content (default: $DERIVATIONS_CACHE, else .cache/ "
                            "in a source tree, $XDG_CACHE_HOME/delay-report when installed)")
    build.set_defaults(run=_build)

    audit = sub.add_parser(
        "audit", help="print a derivation's ledgers step by step with each step's verification",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Translate a configuration (Sec. II.D: FORTRAN -> difference equations -> z-domain ->\n"
                    "transfer functions) and print its ledgers: every step, its citation, its result and\n"
                    "how it was verified (exact, numeric at seeded points, cross-check by an independent\n"
                    "route, or given: a premise from the report).",
        epilog="examples:\n  python build.py audit case2\n  python build.py audit examples/pi_euler/system.toml --json\n"
               "  python build.py audit examples/pi_euler/study.toml --candidate 'PI: Adams, 50 ms'")
    audit.add_argument("target", metavar="CASE_OR_CONFIG",
                       help="case1 to case4 (the seed's cases), or a configuration file")
    audit.add_argument("--json", action="store_true", help="the ledgers as JSON on stdout")
    audit.add_argument("--candidate", metavar="NAME",
                       help="with a study file as the target: that candidate's ledgers (its rewrites, verified "
                            "against Table 1's family, then its translation)")
    audit.add_argument("--allow-outside", action="store_true",
                       help="let the configuration name program files outside its own directory")
    audit.add_argument("--no-cache", action="store_true", help="derive the ledgers cold and store nothing")
    audit.add_argument("--cache-dir", type=Path, metavar="DIR",
                       help="cache directory (default .cache/, or $DERIVATIONS_CACHE), shared with build")
    audit.set_defaults(run=_audit)

    check = sub.add_parser(
        "check", help="recompute every check and compare the statuses with the pinned ones",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Recompute every published-value check of the seed report (checks.json) and every\n"
                    "verified step (symbolic results against exact, seeded-numeric and numeric routes,\n"
                    "the translations against frame-by-frame execution). Print every cross-check's\n"
                    "measured difference, tolerance and ratio, the worst last; exit 1 if any status moved\n"
                    "against the pinned statuses (each change listed on stdout) or a cross-check's ratio\n"
                    "exceeds 0.01 (a hundredfold margin).")
    check.add_argument("--pinned", type=Path, metavar="FILE",
                       help="the pinned statuses (default: derivations/seed/data/pinned_statuses.toml)")
    check.add_argument("--quiet", "-q", action="store_true", help="no progress lines")
    check.add_argument("--progress", action="store_true", help="progress lines even when stderr is not a terminal")
    check.add_argument("--no-cache", action="store_true", help="derive everything cold (to test a numeric kernel)")
    check.add_argument("--cache-dir", type=Path, metavar="DIR",
                       help="cache directory (default .cache/, or $DERIVATIONS_CACHE), shared with build")
    check.set_defaults(run=_check)

    response = sub.add_parser(
        "response", help="the hybrid frequency response d/d_c(jb) with aliases (Eqs. 16-17)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Print the continuous response of a closed loop to d_c = sin(bt): the fundamental of\n"
                    "d/d_c (Eq. 17, i = 0) at each --omega, magnitude in dB and phase in degrees wrapped to\n"
                    "(-180, 180]; with --aliases K also the aliases i = -K..K (omega_alias = b + 2 pi i/T).\n"
                    "A configuration whose computers run at different (commensurate) frame times is solved by\n"
                    "the transition matrix over their common period T, Case 4 by its lifted loop.\n"
                    "Exit 3 (one line on stderr naming the poles outside the unit circle) for an unstable loop.",
        epilog="examples:\n  python build.py response --case 2 --omega 0.3 1 3\n"
               "  python build.py response --case 4 --omega 1 --aliases 3\n"
               "  python build.py response --config examples/pi_euler/system.toml --omega 1 --aliases 2 --format csv")
    which = response.add_mutually_exclusive_group(required=True)
    which.add_argument("--case", type=int, choices=(1, 2, 3, 4),
                       help="one of the seed's Cases 1-4 (Case 4: the lifted loop at 75/50 ms, T = 150 ms)")
    which.add_argument("--config", type=Path, metavar="FILE", help="a configuration (TOML) with a closed loop")
    response.add_argument("--omega", type=_omega, nargs="+", required=True, metavar="W",
                          help="test frequencies b in rad/s (> 0)")
    response.add_argument("--aliases", type=_aliases, metavar="K", help="also the aliases i = -K..K (K >= 0)")
    response.add_argument("--format", choices=("json", "csv"), default="json",
                          help="json (default): a list of row objects; csv: a header line and one line per row")
    response.add_argument("--allow-outside", action="store_true",
                          help="let the configuration name program files outside its own directory")
    response.add_argument("--no-cache", action="store_true", help="compute cold and store nothing")
    response.add_argument("--cache-dir", type=Path, metavar="DIR",
                          help="cache directory (default .cache/, or $DERIVATIONS_CACHE), shared with build")
    response.set_defaults(run=_response)

    compare = sub.add_parser(
        "compare", help="rank competing implementations against the system they simulate (Sec. IV.B)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Read a study (TOML: a reference, candidate configurations and sweeps of variations along\n"
                    "axes: integration algorithm, frame time, previous/same-frame data, subroutines per\n"
                    "computer), measure every candidate by the transition matrix and the fidelity metrics of\n"
                    "Sec. IV.A, rank them by the study's criterion, and find the advance ratios its\n"
                    "corrections ask for. The format is documented in derivations/study/file.py and the README.",
        epilog="examples:\n  python build.py compare derivations/seed/studies/double_integration.toml\n"
               "  python build.py compare STUDY.toml --format csv --workers 2\n"
               "  python build.py compare STUDY.toml --scheduler tcp://127.0.0.1:8786 --out /tmp/study")
    compare.add_argument("study", type=Path, metavar="STUDY", help="the study file (TOML)")
    compare.add_argument("--format", choices=("text", "json", "csv"), default="text",
                         help="text (default): a table and the conclusion; json or csv for scripts")
    where = compare.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_workers, metavar="N",
                       help="worker processes for the candidates (default: the number of cores)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run the candidates on a Dask cluster (dask.distributed) at ADDRESS instead")
    compare.add_argument("--out", type=Path, metavar="DIR",
                         help="also write the study's report (report.html, report.pdf with LaTeX, the CSVs) to DIR")
    compare.add_argument("--no-correction", action="store_true", help="skip the study's [[correction]] tables")
    compare.add_argument("--yes", action="store_true",
                         help="run a sweep whatever its estimated time (without it, a sweep estimated beyond an "
                              "hour is refused; the estimate times its first candidates)")
    compare.add_argument("--allow-outside", action="store_true",
                         help="let the study name configurations (and their programs) outside their directories")
    compare.add_argument("--no-cache", action="store_true", help="measure every candidate cold and store nothing")
    compare.add_argument("--cache-dir", type=Path, metavar="DIR",
                         help="cache directory (default .cache/, or $DERIVATIONS_CACHE), shared with build")
    compare.add_argument("--quiet", "-q", action="store_true", help="no progress lines")
    compare.add_argument("--progress", action="store_true", help="progress lines even when stderr is not a terminal")
    compare.set_defaults(run=_compare)
    return top


def main(argv: list[str] | None = None) -> int:
    """``python build.py [build|audit|check] ...``; returns the exit status."""
    _safe_streams()
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or (argv[0] not in _COMMANDS and argv[0] not in ("-h", "--help")):
        argv = ["build", *argv]
    try:
        args = _parser().parse_args(argv)
    except KeyboardInterrupt:
        return 130
    return args.run(args)
