"""A configuration's cross-checks: computers, programs, plant and parameters agree (Sec. II.D, step 1).

Each check reads the configuration made by the readers and fails on the first inconsistency,
naming its key; those that find something (who writes what, which parameters the programs read,
a cut resolved to its subroutine) return it.  :func:`validate` runs them in a fixed order, so
the same file always gives the same first error.
"""
from __future__ import annotations

from ..core.errors import InputError
from .config_reader import Reader
from .config_transfer import cut_at_subroutine
from .model import Computer, Configuration, Parameter, PlantPath, Wanted
from .timing import Timing

__all__ = ["validate", "check_rates", "plant_outputs", "check_computer", "check_reads_are_written",
           "check_plant_ends", "same_frame_loops", "check_parameters_used", "check_names", "check_notes",
           "resolve_transfer"]


def validate(r: Reader, cfg: Configuration, used: set[str], multirate: bool = False, max_phases: int = 0) -> None:
    """Every cross-check, in order; ``used`` are the parameters the plant names (the frame times
    and the programs' reads are found here).  A wanted transfer function whose cut names a
    computer gets the subroutine it means (:func:`resolve_transfer`)."""
    check_rates(r, cfg.timing, multirate, max_phases)
    plant_in = {p.input: p for p in cfg.plant}
    plant_out = plant_outputs(r, cfg.plant)
    writers: dict[str, Computer] = {}
    read_by_programs: set[str] = set()
    for c in cfg.computers.values():
        writers, reads = check_computer(r, cfg, c, writers, plant_out)
        read_by_programs |= reads
    check_reads_are_written(r, cfg)
    check_plant_ends(r, cfg, writers)
    same_frame_loops(r, cfg)
    check_parameters_used(r, cfg.parameters, set(used) | {c.frame_time for c in cfg.computers.values()}
                          | read_by_programs)
    check_names(r, cfg, plant_out)
    check_notes(r, cfg)
    cfg.transfer.update(resolve_transfer(r, cfg, plant_in, plant_out))


def check_rates(r: Reader, timing: Timing, multirate: bool, max_phases: int) -> None:
    """Frame times that differ: refused by the single-rate translator; with ``multirate``,
    commensurate and with at most ``max_phases`` frames of one computer in the common period."""
    if timing.synchronous:
        return
    names = ', '.join(sorted(timing.parameters))
    if not multirate:
        r.fail("computer", f"frame times {names} differ: the translator "
                           "handles common, synchronous frames (multirate needs Case 4's vector switch "
                           "decomposition)")
    if timing.period is None:
        r.fail("computer", f"frame times {names} are not commensurate (their ratios are not rational): there "
                           "is no common period T; round them to a rational ratio")
    most = max(timing.phases.items(), key=lambda q: q[1])
    if max_phases and most[1] > max_phases:
        r.fail("computer", f"frame times {names} have a common period of {float(timing.period):g} s, "
                           f"{most[1]} frames of {most[0]}: more than max_phases = {max_phases}; round the "
                           "frame times to a simpler ratio, or raise max_phases to analyse the whole slip cycle")


def plant_outputs(r: Reader, plant: tuple[PlantPath, ...]) -> dict[str, PlantPath]:
    """Each plant output -> its path; two paths with one output are refused."""
    out: dict[str, PlantPath] = {}
    for p in plant:
        if p.output in out:
            r.fail(f"{p.key}.output", f"{p.output} is already the output of {out[p.output].key}")
        out[p.output] = p
    return out


def check_computer(r: Reader, cfg: Configuration, c: Computer, writers: dict[str, Computer],
                   plant_out: dict[str, PlantPath]) -> tuple[dict[str, Computer], set[str]]:
    """One computer against the others seen so far (``writers``: variable -> the computer writing
    it): its skews, bound names, assignments, writes and reads.  Returns ``writers`` with this
    computer's writes added (a new dict) and the parameters its programs read."""
    params = cfg.parameters
    frame = params[c.frame_time].value
    for rd in c.reads.values():
        if not rd.skew < frame:
            r.fail(f"{rd.key}.skew", f"the skew must be shorter than the frame time ({c.frame_time})")
    for name, param in c.bind.items():
        if param not in params:
            r.fail(f"{c.key}.bind.{name}", f"unknown parameter {param} (not in [parameters])")
        if name in params:
            r.fail(f"{c.key}.bind.{name}", f"{name} is itself a parameter ({params[name].key}): "
                                           "binding it would make its meaning depend on the computer")
    computed = c.computed
    for name in computed:
        if name in params:
            q = computed[name]
            raise InputError(q.where, f"assigns {name}, which is a parameter ({params[name].key})")
    writers = dict(writers)
    for w in c.writes:
        if w in writers:
            r.fail(f"{c.key}.writes", f"{w} is written by two computers: {writers[w].name} and {c.name}")
        if w not in computed:
            r.fail(f"{c.key}.writes", f"{c.name} does not compute {w}")
        writers[w] = c
    reads_in_programs = {n for q in c.assignments for n in q.reads}
    for var, rd in c.reads.items():
        _check_read(r, cfg, c, var, rd, computed, reads_in_programs, plant_out)
    return writers, {n for n in reads_in_programs if n in params}


def _check_read(r: Reader, cfg: Configuration, c: Computer, var: str, rd, computed, reads_in_programs,
                plant_out) -> None:
    params = cfg.parameters
    if var in computed:
        r.fail(rd.key, f"{var} is read from {rd.source} but also computed by {c.name} "
                       f"({computed[var].where})")
    if var in params:
        r.fail(rd.key, f"{var} is a parameter ({params[var].key})")
    if var not in reads_in_programs:
        r.fail(rd.key, f"no subroutine called by {c.name} reads {var}")
    if rd.source == "plant":
        if var not in plant_out:
            r.fail(rd.key, f"no [[plant]] path has output {var}")
    elif rd.source != "outside":
        if rd.source not in cfg.computers:
            r.fail(rd.key, f"unknown source {rd.source!r}: expected outside, plant or one of "
                           f"{', '.join(cfg.computers)}")
        if rd.source == c.name:
            r.fail(rd.key, "a computer does not read from itself (its own values of the previous "
                           "frame are index n without being declared)")
    elif rd.same_frame:
        r.fail(rd.key, 'frame = "same" applies to reads from another computer')
    if rd.same_frame and rd.source in cfg.computers and not cfg.timing.synchronous and \
            cfg.computers[rd.source].frame_time != c.frame_time:
        r.fail(rd.key, f'frame = "same" needs {rd.source} and {c.name} at one frame time '
                       f'({cfg.computers[rd.source].frame_time} and {c.frame_time} differ)')


def check_reads_are_written(r: Reader, cfg: Configuration) -> None:
    """A variable read from a computer is one that computer writes."""
    for c in cfg.computers.values():
        for var, rd in c.reads.items():
            if rd.source in cfg.computers and var not in cfg.computers[rd.source].writes:
                r.fail(rd.key, f"{rd.source} does not write {var} (its writes: "
                               f"{', '.join(cfg.computers[rd.source].writes) or 'none'})")


def check_plant_ends(r: Reader, cfg: Configuration, writers: dict[str, Computer]) -> None:
    """Each plant path's input is written by a computer, its output read from the plant and
    written by none."""
    for p in cfg.plant:
        if p.input not in writers:
            r.fail(f"{p.key}.input", f"no computer writes {p.input}")
        if not any(rd.source == "plant" and rd.variable == p.output for c in cfg.computers.values()
                   for rd in c.reads.values()):
            r.fail(f"{p.key}.output", f"no computer reads {p.output} from the plant")
        if p.output in writers:
            r.fail(f"{p.key}.output", f"{p.output} is also written by {writers[p.output].name}")


def same_frame_loops(r: Reader, cfg: Configuration) -> None:
    """A cycle of same-frame reads between computers is an algebraic loop."""
    edges = {c.name: [(rd.source, rd) for rd in c.reads.values() if rd.same_frame] for c in cfg.computers.values()}

    def visit(node, path):
        for src, rd in edges.get(node, []):
            if src in path:
                cycle = path[path.index(src):] + [src]
                links = [f"{a} reads from {b}" for a, b in zip(cycle, cycle[1:])]
                r.fail(rd.key, "algebraic loop across computers: " + ", ".join(links) +
                       ', each with frame = "same" (no frame delay anywhere around the loop)')
            visit(src, path + [src])

    for name in cfg.computers:
        visit(name, [name])


def check_parameters_used(r: Reader, params: dict[str, Parameter], used: set[str]) -> None:
    """Every parameter is used: by a program, the plant or a frame time."""
    for name, p in params.items():
        if name not in used:
            r.fail(p.key, f"unknown parameter: no program, plant or frame time uses {name}")


def check_names(r: Reader, cfg: Configuration, plant_out: dict[str, PlantPath]) -> None:
    """Every ``[names]`` entry names a variable of a program or the plant."""
    signals = {v for c in cfg.computers.values() for v in list(c.computed) + list(c.reads)} | set(plant_out)
    for var in cfg.names:
        if var not in signals:
            r.fail(f"names.{var}", f"no program or plant has a variable {var}")


def check_notes(r: Reader, cfg: Configuration) -> None:
    """A note's ``variable`` is computed by a computer (its ``computer``, when named)."""
    for i, note in enumerate(cfg.notes):
        if "variable" in note and not any(note["variable"] in c.computed for c in cfg.computers.values()
                                          if note.get("computer", c.name) == c.name):
            r.fail(f"note[{i}].variable", f"no computer computes {note['variable']}")


def resolve_transfer(r: Reader, cfg: Configuration, plant_in: dict[str, PlantPath],
                     plant_out: dict[str, PlantPath]) -> dict[str, Wanted]:
    """Each wanted transfer function's output, input and cut checked; returns those whose cut
    named a computer, with the subroutine it means (:func:`cut_at_subroutine`)."""
    resolved = {}
    outside = set(cfg.outside_inputs)
    computed_any = {v for c in cfg.computers.values() for v in c.computed} | set(plant_out)
    for w in cfg.transfer.values():
        if w.output not in computed_any:
            r.fail(f"{w.key}.output", f"{w.output} is computed by no computer and no plant path")
        if w.cut is not None:
            cut = cut_at_subroutine(r, cfg, w)
            if cut is not w:
                resolved[w.name] = w = cut
            if w.cut.reader == "plant":
                if w.cut.variable not in plant_in:
                    r.fail(f"{w.key}.cut", f"no [[plant]] path has input {w.cut.variable}")
            elif cfg.subroutine_owner(w.cut.reader) is None:
                subs = [q.name for c in cfg.computers.values() for q in c.calls]
                r.fail(f"{w.key}.cut.reader", f"subroutine {w.cut.reader} is called by no computer (expected one "
                                              f"of {', '.join(subs + list(cfg.computers))} or plant)")
            elif sum(any(q.name == w.cut.reader for q in c.calls) for c in cfg.computers.values()) > 1:
                r.fail(f"{w.key}.cut.reader", f"subroutine {w.cut.reader} is called by more than one computer")
        if w.input not in outside and not (w.cut and w.input == w.cut.variable):
            r.fail(f"{w.key}.input", f"{w.input} is not an outside input ({', '.join(sorted(outside)) or 'none'})"
                                     " nor the cut variable")
    return resolved
