"""Errors a user can cause, each naming where (file:line or configuration key) and what.

The command line turns any :class:`InputError` into one line on stderr and exit status 2,
before anything in ``report/`` is touched.
"""
__all__ = ["InputError", "DerivationError"]


class InputError(ValueError):
    """Bad user input: a program, a configuration or a parameter.

    ``where`` is ``file:line`` or ``config.toml: key``; the message reads
    ``where: what is wrong``.
    """

    def __init__(self, where: str, what: str):
        self.where, self.what = where, what
        super().__init__(f"{where}: {what}")


class DerivationError(RuntimeError):
    """A derivation step that did not verify: the build stops and names the step."""
