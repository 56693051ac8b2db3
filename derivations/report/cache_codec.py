"""A cached value as data: a JSON tree with typed nodes, and binary parts beside it.

The cache (:mod:`derivations.report.cache`) stores what the report's units compute: sections
(:class:`~derivations.report.render.Section`, whose data holds text, :class:`Math`,
:class:`Prose` and figures), ledgers, the cases' results (sympy expressions, numbers, check
results), numpy arrays and the PDF's bytes.  :func:`encode` writes such a value as

* plain JSON for ``None``, booleans, integers, finite floats, strings, lists and dicts with
  string keys;
* ``{"$": tag, ...}`` nodes for the rest: ``tuple``, ``dict`` (other keys), ``float`` (inf,
  nan), ``complex``, ``npscalar`` (a numpy number, its dtype kept), ``sympy`` (``srepr`` text,
  read back by :func:`derivations.core.srepr.read_srepr`, never ``eval``), ``bytes`` and
  ``ndarray`` (binary parts: raw bytes, and ``numpy.save(allow_pickle=False)``), ``enum``,
  ``str`` (a registered ``str`` subclass) and ``record`` (a registered class's attributes);

and :func:`decode` builds the value again from that data alone.  Decoding never runs code a
stored entry names: only the classes of :data:`RECORDS` are built (without ``__init__``,
their attributes set as pickle would, and only the attributes they declare), arrays are read
without pickles, expressions by the restricted reader.  A value of any other type cannot be
encoded (:class:`Unencodable`): the cache then does not store it, and the build stays right.

>>> from derivations.core.printing import Math
>>> tree, parts = encode({"f": Math("x^2"), 1: (2.5, float("inf"))})
>>> tree["items"][0][1]["type"], tree["items"][1][1]
('derivations.core.printing.Math', {'$': 'tuple', 'items': [2.5, {'$': 'float', 'v': 'inf'}]})
>>> decode(tree, parts)[1]
(2.5, inf)
"""
from __future__ import annotations

import dataclasses
import enum
import io
import math
import re

import numpy as np
import sympy as sp

from ..checks.registry import CheckResult
from ..checks.status import Status
from ..core.ledger import Ledger, Step
from ..core.notation import SeedForm
from ..core.numeric import FactoredRational
from ..core.printing import Math, Prose, Transcribed
from ..core.srepr import read_srepr
from ..responses.hybrid import HybridModel
from .output import Artifact
from .render import Section, TeX

__all__ = ["encode", "decode", "register", "RECORDS", "Unencodable", "Undecodable"]


class Unencodable(TypeError):
    """A value the cache cannot store as data (an unregistered type, an expression it cannot read back)."""


class Undecodable(ValueError):
    """Stored data that is not a value :func:`encode` writes."""


#: The classes a stored value may hold, by their full names: a ``str`` subclass, an Enum, or a
#: class whose state is its dataclass fields or its ``__slots__``.
RECORDS: dict[str, type] = {}


def _name(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def _attributes(cls: type) -> tuple[str, ...]:
    if dataclasses.is_dataclass(cls):
        return tuple(f.name for f in dataclasses.fields(cls))
    slots = [s for c in cls.__mro__ for s in c.__dict__.get("__slots__", ()) if s != "__weakref__"]
    if not slots:
        raise TypeError(f"{_name(cls)} has neither dataclass fields nor __slots__")
    return tuple(dict.fromkeys(slots))


def register(*classes: type) -> None:
    """Let values of ``classes`` be cached (each module registers its own: ``report`` never
    imports ``seed``, whose :class:`CaseResult` is registered where it is defined)."""
    for cls in classes:
        if not (issubclass(cls, (str, enum.Enum)) or _attributes(cls)):
            raise TypeError(cls)
        RECORDS[_name(cls)] = cls


register(Math, Prose, Transcribed, TeX, Status, Step, Ledger, SeedForm, CheckResult, Artifact, Section,
         FactoredRational, HybridModel)

_JSON_SCALARS = (str, int, bool, type(None))
#: A numpy number's dtype as ``dtype.str`` writes it (``<f8``, ``|b1``): nothing else is parsed.
_DTYPE = re.compile(r"[<>|=][biufc]\d{1,2}")
_NUMERIC_KINDS = "biufc"


def _float(value: float):
    return value if math.isfinite(value) else {"$": "float", "v": repr(value)}


class _Encoder:
    def __init__(self):
        self.parts: list[tuple[str, bytes]] = []
        self._expressions: dict[int, dict] = {}   # id -> node: sympy objects are immutable

    def part(self, kind: str, data: bytes) -> int:
        self.parts.append((kind, data))
        return len(self.parts)   # part 0 is the tree itself

    def __call__(self, v):
        t = type(v)
        if t in _JSON_SCALARS:
            return v
        if t is float:
            return _float(v)
        if t is list:
            return [self(q) for q in v]
        if t is dict:
            if all(type(k) is str for k in v) and "$" not in v:
                return {k: self(q) for k, q in v.items()}
            return {"$": "dict", "items": [[self(k), self(q)] for k, q in v.items()]}
        if t is tuple:
            return {"$": "tuple", "items": [self(q) for q in v]}
        if t is bytes:
            return {"$": "bytes", "part": self.part("bytes", v)}
        if t is complex:
            return {"$": "complex", "v": [_float(v.real), _float(v.imag)]}
        if isinstance(v, (sp.Basic, sp.MatrixBase)):
            return self.expression(v)
        if t is np.ndarray:
            return self.array(v)
        if isinstance(v, np.generic) and v.dtype.kind in _NUMERIC_KINDS:
            item = v.item()
            return {"$": "npscalar", "dtype": v.dtype.str,
                    "v": [_float(item.real), _float(item.imag)] if isinstance(item, complex) else self(item)}
        name = _name(t)
        if RECORDS.get(name) is not t:
            raise Unencodable(f"cannot store a {name} as data")
        if issubclass(t, enum.Enum):
            return {"$": "enum", "type": name, "v": self(v.value)}
        if issubclass(t, str):
            if _attributes_or_none(t):
                raise Unencodable(f"{name} is a str with state")
            return {"$": "str", "type": name, "v": str(v)}
        return {"$": "record", "type": name,
                "state": {a: self(getattr(v, a)) for a in _attributes(t) if hasattr(v, a)}}

    def expression(self, v) -> dict:
        node = self._expressions.get(id(v))
        if node is None:
            text = sp.srepr(v, order="none")   # the args in their order, as the reader builds them
            try:
                same = read_srepr(text) == v
            except ValueError:
                same = False
            if not same:   # a class the reader does not build, or one srepr does not write whole
                raise Unencodable(f"{type(v).__name__} does not read back from its srepr: {text[:80]}")
            # the value holds every expression while it is encoded, so an id names one object
            node = self._expressions[id(v)] = {"$": "sympy", "srepr": text}
        return node

    def array(self, v: np.ndarray) -> dict:
        if v.dtype.kind not in _NUMERIC_KINDS:
            raise Unencodable(f"an array of {v.dtype} is not numbers")
        buffer = io.BytesIO()
        np.save(buffer, v, allow_pickle=False)
        return {"$": "ndarray", "part": self.part("npy", buffer.getvalue())}


def _attributes_or_none(cls) -> tuple[str, ...]:
    return tuple(s for c in cls.__mro__ if c not in (str, object) for s in c.__dict__.get("__slots__", ()))


def encode(value) -> tuple[object, list[tuple[str, bytes]]]:
    """``(tree, parts)``: the JSON tree of ``value`` and its binary parts, each ``(kind, bytes)``
    with kind ``bytes`` or ``npy``; nodes name a part by its index from 1 (part 0 is the tree)."""
    encoder = _Encoder()
    return encoder(value), encoder.parts


class _Decoder:
    def __init__(self, parts: list[tuple[str, bytes]]):
        self.parts = parts
        self._expressions: dict[str, object] = {}

    def part(self, node: dict, kind: str) -> bytes:
        index = node.get("part")
        if type(index) is not int or not 1 <= index <= len(self.parts) or self.parts[index - 1][0] != kind:
            raise Undecodable(f"no {kind} part {index!r}")
        return self.parts[index - 1][1]

    def __call__(self, v):
        t = type(v)
        if t in _JSON_SCALARS or t is float:
            return v
        if t is list:
            return [self(q) for q in v]
        if t is not dict:
            raise Undecodable(f"a {t.__name__} in the tree")
        tag = v.get("$")
        if tag is None:
            return {k: self(q) for k, q in v.items()}
        handler = _TAGS.get(tag) if type(tag) is str else None
        if handler is None:
            raise Undecodable(f"unknown node {tag!r}")
        return handler(self, v)

    def pairs(self, v) -> list:
        items = v.get("items")
        if type(items) is not list or not all(type(q) is list and len(q) == 2 for q in items):
            raise Undecodable("a dict's items are [key, value] pairs")
        return [(self(k), self(q)) for k, q in items]

    def items(self, v) -> list:
        if type(v.get("items")) is not list:
            raise Undecodable("a tuple's items are a list")
        return [self(q) for q in v["items"]]

    def expression(self, v):
        text = v.get("srepr")
        if text not in self._expressions:
            self._expressions[text] = read_srepr(text)
        return self._expressions[text]

    def array(self, v):
        value = np.load(io.BytesIO(self.part(v, "npy")), allow_pickle=False)
        if value.dtype.kind not in _NUMERIC_KINDS:
            raise Undecodable(f"an array of {value.dtype}")
        return value

    def record(self, v):
        cls = self.registered(v)
        state = v.get("state")
        expected = _attributes(cls)
        if type(state) is not dict or not set(state) <= set(expected):
            raise Undecodable(f"{_name(cls)}'s attributes are {', '.join(expected)}")
        obj = object.__new__(cls)
        for attribute, value in state.items():
            object.__setattr__(obj, attribute, self(value))
        return obj

    def registered(self, v, kind=object) -> type:
        cls = RECORDS.get(v.get("type")) if type(v.get("type")) is str else None
        if cls is None or not issubclass(cls, kind) or (kind is object and issubclass(cls, (str, enum.Enum))):
            raise Undecodable(f"not a registered type: {v.get('type')!r}")
        return cls


def _number(v):
    if type(v) in (int, float):
        return v
    if type(v) is dict and v.get("$") == "float" and v.get("v") in ("inf", "-inf", "nan"):
        return float(v["v"])
    raise Undecodable("not a number")


def _complex(v) -> complex:
    if type(v) is not list or len(v) != 2:
        raise Undecodable("a complex number is [re, im]")
    return complex(_number(v[0]), _number(v[1]))


def _npscalar(d: _Decoder, v):
    text = v.get("dtype")
    dtype = np.dtype(text) if type(text) is str and _DTYPE.fullmatch(text) else None
    if dtype is None or dtype.kind not in _NUMERIC_KINDS:
        raise Undecodable("a numpy number's dtype")
    return dtype.type(_complex(v.get("v")) if dtype.kind == "c" else _number(v.get("v")))


_TAGS = {
    "tuple": lambda d, v: tuple(d.items(v)),
    "dict": lambda d, v: dict(d.pairs(v)),
    "float": lambda d, v: _number(v),
    "complex": lambda d, v: _complex(v.get("v")),
    "npscalar": _npscalar,
    "bytes": lambda d, v: d.part(v, "bytes"),
    "ndarray": _Decoder.array,
    "sympy": _Decoder.expression,
    "enum": lambda d, v: d.registered(v, enum.Enum)(d(v.get("v"))),
    "str": lambda d, v: d.registered(v, str)(_string(v.get("v"))),
    "record": _Decoder.record,
}


def _string(v) -> str:
    if type(v) is not str:
        raise Undecodable("a string's value")
    return v


def decode(tree, parts: list[tuple[str, bytes]]):
    """The value :func:`encode` wrote as ``tree`` and ``parts``; :class:`Undecodable` (or the
    reader's :class:`~derivations.core.srepr.UnreadableExpression`) for anything else."""
    return _Decoder(parts)(tree)
