"""Simulator configurations: computers, timing, programs, plant and wanted transfer functions.

A configuration is the "essential system description" of Section II.D, step 1 (Table 6):
the program instructions, the digital processor timing and, where there is one, the
continuous plant.  It is a TOML file; the seed's Cases 1-3 are the built-ins
``derivations/seed/configs/case1.toml`` ... ``case3.toml``.  Every error names the file
and the key: ``case3.toml: computer.SIM.calls: subroutine ENGNE is in none of the programs``.
This module reads and validates; the objects it makes are the dataclasses of
:mod:`derivations.program.model`, and the computers' frame schedules a
:class:`~derivations.program.timing.Timing`.

Layout (every key but those marked optional is required)::

    title = "Case 3: ..."                  # the report's heading for this configuration
    cite = "Sec. III, Case 3; Table 12"    # optional: where the seed describes it
    description = "..."                    # optional: a paragraph for the report
    tables = { program = "Table 12", difference = "Table 13", z_domain = "Table 14" }  # optional

    [parameters]          # FORTRAN name = report symbol and exact value
    RK = { symbol = "K", value = "0.3**2*SQRT(2.)" }   # value: a number or a FORTRAN constant expression
    DT = { symbol = "T", value = 0.05 }

    [names]               # optional: FORTRAN variable = its name in the report (LaTeX)
    DELTC = '\\delta_{T_c}'

    [computer.FCC]        # one table per computer, in frame order
    title = "Flight control computer"      # optional
    frame_time = "DT"                      # a parameter; all computers share it (synchronous)
    programs = ["../programs/control.f"]   # relative to this file
    calls = ["CONTROL"]                    # subroutines called each frame, in order
    reads = { DC = "outside", D = "SIM" }  # read at frame start: "outside", "plant" or a computer
    writes = ["DELTC"]                     # written at frame start: last frame's values

    [[plant]]             # optional: continuous paths, DAC (zero-order hold) in, ADC out
    input = "DELTC"                        # written by a computer
    output = "D"                           # read by a computer from "plant"
    numerator = ["-A*ZDT"]                 # G(s): coefficients, highest power of s first,
    denominator = [[1, "A"], [1, 0], [1, "-ZW"]]   # or a list of such factors (multiplied)

    [transfer.G]          # the transfer functions wanted
    title = "open loop"                    # optional
    latex = 'G(z)'                         # optional
    output = "D"
    input = "DC"
    cut = { reader = "CONTROL", variable = "D" }   # optional: open the loop there

    [[note]]              # optional: a comparison with the printed tables, for the report
    where = "Table 14, row 6"
    variable = "DELTC"                     # optional: show this variable's derived equation,
    form = "z_domain"                      # "z_domain" (default) or "difference"
    printed = 'z\\delta_{T} = K(T_{L} z\\dot{e} + ze)'
    text = "subscript c lost (transcription)"

A parameter's ``symbol`` is one of the report's (K, T_L, T, a, Z_w, Z_deltaT, Delta:
:mod:`derivations.core.symbols`) or a new name (created real; ``positive = true`` makes it
positive).  Names in ``[names]`` may use letters, digits, sub- and superscripts, braces
and a short list of LaTeX commands (Greek letters, accents, ``\\mathrm`` ...), nothing
that could reach outside the formula.

The seed's idealized timing (Sec. II.D, Fig. 11) is the default: a computer reads its
inputs at frame start and writes, just after, the values computed in its previous frame,
so a value read from another computer is that computer's index-n value.  A read may
instead be ``{ from = "FCC", frame = "same" }``: the reader waits for the writer's
computation in this frame (index n+1); a cycle of such reads is an algebraic loop and is
refused.

A wanted transfer function without ``cut`` is the closed-loop ratio output/input.  With a
cut, the reads of ``variable`` in ``reader`` (a subroutine, or ``"plant"``) see an
independent signal instead; if ``input`` is that variable the ratio is output/cut signal
(e.g. Case 1's (GM_0)^T), otherwise output/(input - cut signal), the seed's open loop
G(z) = d/(d_c - d), and the translator checks that the output depends on the difference
alone.
"""
from __future__ import annotations

import copy
from pathlib import Path
from typing import Mapping

from ..core.files import read_toml
from .config_computers import frame_timing, read_computers
from .config_parameters import REPORT_SYMBOLS, read_parameters
from .config_plant import read_plant
from .config_reader import Reader, optional_string
from .config_transfer import read_transfer
from .config_validate import validate as _validate
from .latex_names import check_latex, read_names
from .model import Computer, Configuration, Cut, Parameter, PlantPath, Read, Wanted

# the dataclasses live in .model, the readers of each part in .config_*; the names a reader of a
# configuration uses are re-exported here
__all__ = ["Configuration", "Computer", "Read", "Parameter", "PlantPath", "Cut", "Wanted",
           "load_configuration", "configuration_from_data", "check_latex", "REPORT_SYMBOLS"]


def _parse(data: dict, name: str, path: Path | None, base: Path, allow_outside: bool = False,
           multirate: bool = False, sources: Mapping[Path, str] | None = None) -> Configuration:
    if "jsbsim" in data:   # a JSBSim aircraft: its front end makes the computers (derivations.program.jsbsim)
        from .jsbsim import jsbsim_configuration

        return jsbsim_configuration(data, name, path, base, allow_outside)
    r = Reader(name)
    r.keys(data, "", {"title", "cite", "description", "tables", "parameters", "names", "computer", "plant", "max_phases",
                      "transfer", "note"}, {"title", "computer", "transfer"})
    params = read_parameters(r, data)
    names = read_names(r, data)
    tables = _tables(r, data)
    notes = _notes(r, data)
    title, cite = r.string(data, "", "title"), optional_string(r, data, "cite")
    description = optional_string(r, data, "description", lines="paragraph")
    computers = read_computers(r, data, base, allow_outside, sources)
    plant, used = read_plant(r, data, params)
    transfer = read_transfer(r, data)
    cfg = Configuration(
        name=name, path=path, title=title, cite=cite, description=description, tables=tables,
        parameters=params, names=names, computers=computers, plant=plant, transfer=transfer,
        timing=frame_timing(r, computers, params), notes=[dict(q) for q in notes])
    max_phases = data.get("max_phases", MAX_PHASES)
    if not isinstance(max_phases, int) or isinstance(max_phases, bool) or max_phases < 1:
        r.fail("max_phases", "expected a positive integer (frames of one computer in the common period)")
    _validate(r, cfg, used, multirate, max_phases)
    return cfg


def _tables(r: Reader, data: dict) -> dict[str, str]:
    """``tables``: the seed's table each form of the translation regenerates (optional)."""
    tables = r.table(data.get("tables", {}), "tables")
    r.keys(tables, "tables", {"program", "difference", "z_domain"})
    for k in tables:
        r.string(tables, "tables", k)
    return dict(tables)


def _notes(r: Reader, data: dict) -> list[dict]:
    """``[[note]]``: comparisons with the printed tables, each ``variable`` upper-cased in place."""
    notes = data.get("note", [])
    if not isinstance(notes, list):
        r.fail("note", "expected [[note]] tables")
    for i, note in enumerate(notes):
        r.table(note, f"note[{i}]")
        r.keys(note, f"note[{i}]", {"where", "printed", "variable", "computer", "form", "text"}, {"where", "text"})
        for k in ("where", "printed", "text", "computer", "variable"):
            if k in note:
                r.string(note, f"note[{i}]", k, lines="paragraph" if k == "text" else "one")
        if "printed" in note:
            # set as a formula in both formats: held to the names' grammar, as a title's $...$ is
            check_latex(note["printed"], f"{r.name}: note[{i}].printed")
        if note.get("form", "z_domain") not in ("difference", "z_domain"):
            r.fail(f"note[{i}].form", 'expected "difference" or "z_domain"')
        if "variable" in note:
            note["variable"] = str(note["variable"]).upper()
    return notes


#: Frames of one computer in the common period beyond which a multirate configuration is refused
#: (the top-level key ``max_phases`` changes it): 40 ms against 39 ms (Sec. II.A.5) needs 40.
MAX_PHASES = 400


def configuration_from_data(data: dict, name: str, base: Path, sources: Mapping[Path, str] | None = None,
                            multirate: bool = False, allow_outside: bool = False) -> Configuration:
    """A configuration from its TOML tree, as :func:`load_configuration` reads a file's: program
    paths relative to ``base``, and ``sources`` (resolved path -> text) standing for the text of
    the program files it names (a study's variant rewrites a statement, :mod:`derivations.study`).
    ``data`` is not modified."""
    return _parse(copy.deepcopy(data), name, None, Path(base).resolve(), allow_outside, multirate,
                  {Path(k).resolve(): v for k, v in (sources or {}).items()})


def load_configuration(path, allow_outside: bool = False, multirate: bool = False) -> Configuration:
    """Read and validate a configuration file (TOML); program paths are relative to it.

    Program files must lie under the configuration's directory unless ``allow_outside``
    (``--allow-outside``): an error quotes a line of the file it names.  Computers at
    different frame times are refused (the translator is single-rate) unless ``multirate``:
    then commensurate frame times are accepted (the event-driven simulator and Case 4's
    lifted loop; ``timing.period`` is the common period T).

    Raises
    ------
    InputError
        ``file.toml: key: what is wrong`` for the configuration, ``file.f:line: ...``
        for a program it names.
    """
    path = Path(path)
    data, _ = read_toml(path, path.name, "configuration")
    return _parse(data, path.name, path, path.resolve().parent, allow_outside, multirate)

