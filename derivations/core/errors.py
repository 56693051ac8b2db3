"""The toolkit's one family of errors, each naming where (file:line, configuration key, step) and what.

* :class:`InputError` -- bad user input (a program, a configuration, a parameter).  The
  command line turns it into one line on stderr and exit status 2, before anything in
  ``report/`` is touched.
* :class:`DerivationError` -- a derivation that cannot be carried out or does not verify
  (a ledger step, a numeric route that disagrees).  The build stops, names it and leaves
  an existing report untouched.  Its subclasses say which kind:
  :class:`NoUniqueSolution` (a singular linear solve, Sec. II.D step 2),
  :class:`UnshowableResult` (a result the report cannot state) and
  :class:`UnstableLoopError` (a closed loop with no steady state to respond with, Eqs. 16-17;
  ``response`` exits with status 3 for it).

Neither is a ``ValueError``: a caller catches exactly the kind it handles, and a
programming contract broken inside a numeric helper (a ``ValueError`` there) is never
mistaken for the user's mistake.

>>> str(InputError("system.toml: computer.CPU.frame_time", "unknown parameter DTT"))
'system.toml: computer.CPU.frame_time: unknown parameter DTT'
>>> e = NoUniqueSolution("solve", "singular")
>>> isinstance(e, DerivationError), isinstance(e, ValueError)
(True, False)
>>> e = UnstableLoopError("system.toml: transfer (D/DC)", [0.5, 1.5])
>>> isinstance(e, DerivationError), e.outside.tolist()
(True, [(1.5+0j)])
"""
__all__ = ["ToolkitError", "InputError", "DerivationError", "NoUniqueSolution", "UnshowableResult",
           "UnstableLoopError"]


class ToolkitError(Exception):
    """An error of the toolkit: ``where: what``."""

    def __init__(self, where: str, what: str):
        self.where, self.what = where, what
        super().__init__(f"{where}: {what}")

    def __reduce__(self):
        # rebuilt from (where, what), so that one raised in a worker process pickles back
        return type(self), (self.where, self.what)


class InputError(ToolkitError):
    """Bad user input: a program, a configuration or a parameter.

    ``where`` is ``file:line`` or ``config.toml: key``; the message reads
    ``where: what is wrong``.
    """


class DerivationError(ToolkitError):
    """A derivation step that cannot be carried out or did not verify: the build stops and names it.

    ``DerivationError(where, what)`` reads ``where: what``; ``DerivationError(message)``
    (a ledger's message, already ``title: step k (...) ...``) is kept as it is.
    """

    def __init__(self, where: str, what: str | None = None):
        if what is None:
            Exception.__init__(self, where)
            self.where, self.what = where, ""
        else:
            super().__init__(where, what)

    def __reduce__(self):
        return type(self), ((self.where,) if not self.what else (self.where, self.what))


class NoUniqueSolution(DerivationError):
    """A linear solve whose equations have no unique solution (a singular system)."""


class UnshowableResult(DerivationError):
    """A derived result the report cannot state in its notation."""


class UnstableLoopError(DerivationError):
    """The closed loop has poles on or outside the unit circle: no steady state exists (Eqs. 16-17).

    ``poles`` are all the closed-loop poles (complex), ``outside`` those with |z| >= 1.
    """

    def __init__(self, where: str, poles):
        import numpy as np   # the error family stays importable without numpy until one is raised

        self.poles = np.asarray(poles, dtype=complex)
        self.outside = self.poles[np.abs(self.poles) >= 1.0]
        listed = ", ".join(f"{p.real:.6g}{p.imag:+.6g}j (|z| = {abs(p):.6g})" for p in self.outside)
        super().__init__(where, f"the closed loop is unstable, poles on or outside the unit circle: "
                                f"{listed}; no steady-state response")

    def __reduce__(self):
        return type(self), (self.where, self.poles)
