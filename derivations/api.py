"""The toolkit as a library: load a configuration, analyse it, read its transfer functions and responses.

The same calls the command line makes (``build.py --config`` and ``build.py response``): a
configuration is read and validated (:mod:`derivations.program.config`), translated once
(Sec. II.D, :func:`derivations.loops.translate.translate`) and answered by the route
:func:`derivations.responses.route.response_model` picks (the translator's H(z) with the hold,
Eqs. 16-17, or the transition matrix for several frame times or data skew).

>>> import derivations as da
>>> system = da.load_text(EXAMPLE, programs={"gain.f": EXAMPLE_PROGRAM})
>>> analysis = da.analyse(system)
>>> tf = analysis.transfer_functions["closed"]
>>> tf.den.round(6).tolist(), tf.dt
([1.0, -0.5], 0.1)
>>> r = analysis.response([1.0], aliases=1)
>>> r.alias.tolist(), bool(r.magnitude_db[1] > r.magnitude_db[0])
([-1, 0, 1], True)

Names: :func:`load`, :func:`load_text`, :func:`analyse` (:class:`Analysis`), its
:class:`TransferFunction` and :class:`Response`, and the transforms :func:`zoh` (Eq. 15's
(GM_0)^T) and :func:`advanced_z` (Eq. 9) with the frame time an argument.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import sympy as sp

from .core.errors import InputError
from .core.files import parse_toml
from .core.symbols import z as _z
from .program.config import Configuration, configuration_from_data, load_configuration
from .responses.base import Responding, ResponseModel
from .responses.route import response_model, uses_translator

__all__ = ["load", "load_text", "analyse", "Analysis", "TransferFunction", "Response", "response_table",
           "zoh", "advanced_z", "EXAMPLE", "EXAMPLE_PROGRAM"]

#: A one-computer loop for the examples: a first-order lag Y = Y/2 + YC/2 each frame.
EXAMPLE = """
title = "A first-order lag"
[parameters]
DT = { symbol = "T", value = "0.1" }
[computer.CPU]
frame_time = "DT"
programs = ["gain.f"]
calls = ["LAG"]
reads = { YC = "outside" }
writes = ["Y"]
[transfer.closed]
title = "closed loop"
output = "Y"
input = "YC"
"""
#: The program of :data:`EXAMPLE`.
EXAMPLE_PROGRAM = """      SUBROUTINE LAG
      Y=0.5*Y+0.5*YC
      RETURN
      END
"""


def load(path, *, allow_outside: bool = False) -> Configuration:
    """Read and validate a configuration file (TOML), as ``build.py --config`` does.

    Parameters
    ----------
    path : str or Path
        The configuration (``docs/configuration.md``); program paths are relative to its directory.
    allow_outside : bool
        Let it name program files outside its directory (``--allow-outside``).

    Returns
    -------
    Configuration
        Validated; computers at different frame times are accepted (the transition matrix answers).

    Raises
    ------
    InputError
        ``file.toml: key: what is wrong``, or ``file.f:line: ...`` for a program.

    Examples
    --------
    >>> import derivations as da
    >>> da.load("no/such/system.toml")
    Traceback (most recent call last):
    ...
    derivations.core.errors.InputError: system.toml: cannot read configuration: No such file or directory
    """
    return load_configuration(path, allow_outside=allow_outside, multirate=True)


def load_text(text: str, base_dir=".", *, programs: dict[str, str] | None = None, name: str = "<text>",
              allow_outside: bool = False) -> Configuration:
    """A configuration from its TOML text, as :func:`load` reads a file's.

    Parameters
    ----------
    text : str
        The configuration's TOML.
    base_dir : str or Path
        The directory its program paths are relative to.
    programs : dict, optional
        Program file name (relative to ``base_dir``) -> its text, standing for files on disk.
    name : str
        How errors name the text.

    Examples
    --------
    >>> import derivations as da
    >>> system = da.load_text(da.api.EXAMPLE, programs={"gain.f": da.api.EXAMPLE_PROGRAM})
    >>> system.title, list(system.transfer)
    ('A first-order lag', ['closed'])
    >>> da.load_text("title = ", name="mine.toml")
    Traceback (most recent call last):
    ...
    derivations.core.errors.InputError: mine.toml:1:9: not valid TOML: ...
    """
    base = Path(base_dir)
    sources = {base / k: v for k, v in (programs or {}).items()}
    return configuration_from_data(parse_toml(text, name), name, base, sources, multirate=True,
                                   allow_outside=allow_outside)


@dataclass(frozen=True)
class TransferFunction:
    """A wanted transfer function at the parameter values: num/den in descending powers of z.

    ``expression`` is the translator's exact result in z and the report's symbols (sympy);
    ``num``, ``den`` (monic), ``zeros``, ``poles`` and ``gain`` its numeric form
    (:func:`derivations.core.numeric.factored`), ``dt`` the frame time T in seconds.
    """

    name: str
    title: str
    expression: sp.Expr
    num: np.ndarray
    den: np.ndarray
    zeros: np.ndarray
    poles: np.ndarray
    gain: complex
    dt: float

    def __call__(self, z) -> np.ndarray:
        """H(z) at the points ``z`` (any shape), from the factored form."""
        from .core.numeric import FactoredRational

        return FactoredRational(self.num, self.den, self.zeros, self.poles, self.gain)(z)

    def to_control(self):
        """``control.TransferFunction(num, den, dt)`` (python-control).

        Raises
        ------
        ImportError
            python-control is not installed (``pip install control``).

        Examples
        --------
        >>> import derivations as da
        >>> a = da.analyse(da.load_text(da.api.EXAMPLE, programs={"gain.f": da.api.EXAMPLE_PROGRAM}))
        >>> G = a.transfer_functions["closed"].to_control()    # python-control is in the test extra
        >>> G.dt, G.isdtime()
        (0.1, True)
        """
        try:
            import control
        except ImportError:
            raise ImportError("TransferFunction.to_control() needs python-control: pip install control") from None
        if np.iscomplexobj(self.num) or np.iscomplexobj(self.den):
            raise ValueError(f"{self.name}: complex coefficients, not a real transfer function")
        return control.TransferFunction(self.num, self.den, self.dt)


@dataclass(frozen=True)
class Response:
    """The hybrid frequency response (Eqs. 16-17) as flat arrays, one row per (b, alias i):
    rows ordered by b, then i = -N..N (the command line's ``response`` rows).

    ``omega`` the test frequency b (rad/s), ``alias`` i, ``omega_alias`` b + 2 pi i/T,
    ``value`` A_i + jB_i, ``magnitude_db`` 20 log10 |A_i + jB_i| (-inf for 0) and ``phase_deg``
    its angle in (-180, 180].
    """

    omega: np.ndarray
    alias: np.ndarray
    omega_alias: np.ndarray
    value: np.ndarray
    magnitude_db: np.ndarray
    phase_deg: np.ndarray


def response_table(model: Responding, omega, aliases: int = 0) -> Response:
    """A response model's A_i + jB_i (i = -aliases..aliases) at ``omega`` as a :class:`Response`.

    Raises
    ------
    UnstableLoopError
        the loop has no steady state.
    """
    with np.errstate(all="ignore"):   # a value that over- or underflows is the caller's to refuse
        r = model.response(omega, aliases)
        value = r.coefficients.reshape(-1)
        phase = np.angle(value, deg=True)
        phase = np.where(phase <= -180.0, phase + 360.0, phase)
        # hypot, as abs() of one complex number: numpy's vectorized abs differs from it in the last bit
        magnitude = 20 * np.log10(np.hypot(value.real, value.imag))
    count = len(r.aliases)
    return Response(np.repeat(r.omega, count), np.tile(r.aliases, len(r.omega)), r.frequencies.reshape(-1),
                    value, magnitude, phase)


class Analysis:
    """A configuration's translation and response model, each derived once when first asked for.

    Use :func:`analyse` to make one.
    """

    def __init__(self, system: Configuration):
        self.system = system

    @cached_property
    def translation(self):
        """The :class:`~derivations.loops.translate.Translation` (Sec. II.D) of a single-rate
        configuration without data skew; an :class:`InputError` for one the translator does not take."""
        if not uses_translator(self.system):
            raise InputError(self.system.where("computer"), "several frame times or data skew: no single-rate "
                                                            "translation (the response is the transition matrix's)")
        from .loops.translate import translate

        return translate(self.system)

    @cached_property
    def model(self) -> ResponseModel:
        """The response model of the closed loop, by :func:`~derivations.responses.route.response_model`."""
        return response_model(self.system, self.translation if uses_translator(self.system) else None)

    @cached_property
    def transfer_functions(self) -> dict[str, TransferFunction]:
        """Every ``[transfer.NAME]`` of the configuration at its parameter values."""
        from .core.numeric import factored, number

        tr, cfg = self.translation, self.system
        dt = number(cfg.timing.frame_value)
        out = {}
        for name, expr in tr.transfer_functions.items():
            f = factored(sp.sympify(expr).subs(cfg.values), _z)
            out[name] = TransferFunction(name, cfg.transfer[name].title, expr, f.num, f.den, f.zeros, f.poles,
                                         f.gain, dt)
        return out

    def response(self, omega, aliases: int = 0) -> Response:
        """The closed loop's hybrid frequency response at ``omega`` (rad/s), aliases -N..N (Eqs. 16-17).

        Examples
        --------
        >>> import derivations as da
        >>> a = da.analyse(da.load_text(da.api.EXAMPLE, programs={"gain.f": da.api.EXAMPLE_PROGRAM}))
        >>> r = a.response([0.5, 1.0])
        >>> r.omega.tolist(), r.alias.tolist()
        ([0.5, 1.0], [0, 0])
        """
        return response_table(self.model, omega, aliases)


def analyse(system: Configuration) -> Analysis:
    """The analysis of a loaded configuration: its translation, transfer functions and response.

    Nothing is derived until asked for, and each is derived once (the object keeps it).

    Examples
    --------
    >>> import derivations as da
    >>> a = da.analyse(da.load_text(da.api.EXAMPLE, programs={"gain.f": da.api.EXAMPLE_PROGRAM}))
    >>> sorted(a.transfer_functions), a.model.stable
    (['closed'], True)
    """
    return Analysis(system)


def _positive_symbol(T):
    """T as given and a positive stand-in to derive with: a number > 0 stands for itself; a
    Symbol without the assumption is derived as a positive one and given back."""
    T = sp.sympify(T)
    if T.is_number:
        if not (T.is_real and T.is_positive):
            raise ValueError(f"the frame time T must be positive, got {T}")
        return T, T
    if not isinstance(T, sp.Symbol):
        raise TypeError(f"the frame time T must be a number > 0 or a sympy Symbol, got {T}")
    if T.is_positive is False or T.is_nonpositive:
        raise ValueError(f"the frame time {T} is declared not positive")
    return T, sp.Dummy(T.name, positive=True)


def _laplace(G, s):
    """G(s) and its Laplace variable: ``s`` when given, else G's one free symbol named ``s`` (the
    report's s for a constant).  A state space ``(A, B, C, D)`` is G(s) = C (sI - A)^{-1} B + D
    (one input, one output; D is the direct feedthrough)."""
    if isinstance(G, (tuple, list)):
        return _state_space(G, s)
    G = sp.sympify(G)
    if s is not None:
        return G, s
    named = [q for q in G.free_symbols if q.name == "s"]
    if not named and not G.free_symbols:
        from .core.symbols import s as s_

        return G, s_
    if len(named) != 1:
        raise ValueError(f"name the Laplace variable of {G} (s=...): {len(named)} symbols are named s")
    return G, named[0]


def _state_space(matrices, s):
    """G(s) = C (sI - A)^{-1} B + D of a single-input single-output state space (Eq. A-4's form)."""
    from .core.symbols import s as s_

    if len(matrices) != 4:
        raise ValueError(f"a state space is (A, B, C, D): got {len(matrices)} matrices")
    A, B, C, D = (sp.Matrix(np.atleast_2d(np.asarray(q, dtype=object))) for q in matrices)
    n = A.rows
    if A.cols != n or B.rows != n or C.cols != n or D.shape != (C.rows, B.cols):
        raise ValueError(f"state space shapes do not agree: A {A.shape}, B {B.shape}, C {C.shape}, D {D.shape} "
                         "(A n x n, B n x m, C p x n, D p x m)")
    if B.cols != 1 or C.rows != 1:
        raise ValueError(f"a state space with {B.cols} inputs and {C.rows} outputs: the transforms take one "
                         "input and one output")
    s = s or s_
    sI_A = s * sp.eye(n) - A
    G = (C * sI_A.adjugate() * B)[0, 0] / sI_A.det() + D[0, 0]
    return sp.cancel(sp.together(G)), s


def zoh(G, T, s=None) -> sp.Expr:
    """(GM_0)^T = (1 - z^{-1}) Z{G(s)/s}: a plant behind a zero-order hold, sampled (Eq. 15).

    Parameters
    ----------
    G : sympy expression or (A, B, C, D)
        A proper rational G(s) whose poles :func:`sympy.roots` finds (a direct feedthrough, G
        biproper, is allowed), or a single-input single-output state space, G(s) = C (sI - A)^{-1} B + D.
    T : number or sympy Symbol
        The frame time: a number > 0, or any Symbol (one without ``positive=True`` is derived
        as a positive one and given back in the result).
    s : sympy Symbol, optional
        G's Laplace variable (default: its one symbol named ``s``).

    Returns
    -------
    sympy.Expr
        A rational function of ``z`` = ``sympy.Symbol("z")``.

    Examples
    --------
    >>> import sympy as sp, derivations as da
    >>> s, T = sp.symbols("s T")
    >>> sp.simplify(da.zoh(1/s, T))
    T/(z - 1)
    >>> ss = ([[-1]], [[1]], [[1]], [[1]])                   # (A, B, C, D): G = 1/(s + 1) + 1
    >>> sp.simplify(da.zoh(ss, T) - da.zoh(1/(s + 1) + 1, T))
    0
    >>> da.zoh(1/(s + 1), 0)
    Traceback (most recent call last):
    ...
    ValueError: the frame time T must be positive, got 0
    """
    from .core.symbols import z
    from .transforms.zoh import zoh_residues

    G, s = _laplace(G, s)
    given, T_ = _positive_symbol(T)
    return zoh_residues(G.subs(given, T_), s, z, T_).subs(T_, given)


def advanced_z(G, T, delta, s=None) -> sp.Expr:
    """G(z, Δ) = Z{M_0(s) G(s) e^{ΔTs}}: the advanced z-transform of a held plant (Eq. 9).

    Parameters
    ----------
    G : sympy expression or (A, B, C, D)
        A proper rational G(s), or a single-input single-output state space (as for :func:`zoh`).
    T : number or sympy Symbol
        The frame time (as for :func:`zoh`).
    delta : number or sympy expression
        The advance ratio Δ >= 0 (Δ = 0: :func:`zoh`'s result).
    s : sympy Symbol, optional
        G's Laplace variable (default: its one symbol named ``s``).

    Examples
    --------
    >>> import sympy as sp, derivations as da
    >>> s, T, D = sp.symbols("s T Delta")
    >>> sp.factor(da.advanced_z(1/s, T, D))
    T*(Delta*z - Delta + 1)/(z - 1)
    >>> sp.simplify(da.advanced_z(1/s, T, 0) - da.zoh(1/s, T))
    0
    """
    from .core.symbols import T as T_, s as s_
    from .transforms.advanced_z import advanced_z as transform

    G, s = _laplace(G, s)
    given, _ = _positive_symbol(T)
    delta = sp.sympify(delta)
    if delta.is_number and delta.is_negative:
        raise ValueError(f"the advance ratio must be >= 0, got {delta}")
    # the transform is written in the report's s and T (positive): the user's stand in for them,
    # a numeric T substituted after the derivation
    swap = {s: s_} if given.is_number else {s: s_, given: T_}
    return transform(G.subs(swap, simultaneous=True), delta).subs(T_, given)
