"""Stage inputs made by hand, without a Configuration: computers from small FORTRAN texts.

(Imported by the stage tests; not a test module itself.)
"""

from derivations.program.fortran import load_program
from derivations.program.model import Computer, Read


def computer(tmp_path, name, text, reads=None, writes=(), frame_time="DT"):
    """A :class:`Computer` running every subroutine of ``text`` (FORTRAN) in order.

    ``reads`` maps a variable to its source, ``"outside"``, ``"plant"``, a computer, or
    ``(computer, "same")`` for a same-frame read.
    """
    path = tmp_path / f"{name.lower()}.f"
    path.write_text(text)
    program = load_program(path)
    declared = {}
    for var, src in (reads or {}).items():
        same = isinstance(src, tuple)
        declared[var] = Read(var, src[0] if same else src, same, f"computer.{name}.reads.{var}")
    return Computer(name, name, frame_time, (program,), tuple(program.subroutines.values()), declared,
                    tuple(writes), f"computer.{name}")
