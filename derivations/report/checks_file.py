"""``checks.json``: every check a report ran, in one layout for the seed's report and a user's.

The layout (``checks.schema.json`` beside this module is its JSON Schema)::

    {
      "schema": 1,
      "published": [      # printed values compared at their printed precision (the seed's; [] for a user's)
        {"id", "where", "quantity", "published", "computed", "status", "note"}, ...],
      "verifications": [  # every ledger step that was verified, in the report's order
        {"id", "section", "ledger", "step", "action", "cite", "kind", "evidence",
         "measured", "tolerance", "ratio", "status"}, ...]
    }

A verification's ``kind`` is its step's check: ``exact`` (the difference reduces to 0: measured
and tolerance 0), ``numeric`` (50-digit evaluation at seeded points), ``cross-check`` (an
independent numeric route, compared normwise: :mod:`derivations.core.agreement`) or ``printed
digits`` (a value against a printed literal).  ``ratio`` is measured/tolerance, the margin
``build.py check`` reports; ``status`` is ``verified`` (a step that does not verify stops the build,
so no other status is written).  A premise (``given``) is not a check and is not listed.
"""
from __future__ import annotations

import re

from ..core.agreement import ratio
from ..core.ledger import Ledger
from .output import Artifact
from .render import json_bytes

__all__ = ["SCHEMA_VERSION", "verification_rows", "section_verifications", "checks_document", "checks_artifact"]

SCHEMA_VERSION = 1


def _text(value) -> str:
    return getattr(value, "source", value) if not isinstance(value, str) else value


def _slug(text: str, size: int = 32) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:size].strip("-") or "ledger"


def _steps(ledger):
    """(title, [(index, action, cite, check, evidence, measured, tolerance)]) of a Ledger or its data."""
    if isinstance(ledger, Ledger):
        return ledger.title, [(q.index, q.action, q.cite, q.check, q.evidence, q.measured, q.tolerance)
                              for q in ledger.steps]
    return _text(ledger["title"]), [(q["index"], _text(q["action"]), _text(q["cite"]), q["check"],
                                     _text(q["evidence"]), q.get("measured"), q.get("tolerance"))
                                    for q in ledger["steps"]]


def verification_rows(ledgers, section: str = "") -> list[dict]:
    """Every verified step of ``ledgers`` (:class:`~derivations.core.ledger.Ledger` s or their
    :meth:`~derivations.core.ledger.Ledger.to_data`) as rows; ids ``section.ledger-slug.step``."""
    rows, seen = [], {}
    for ledger in ledgers:
        title, steps = _steps(ledger)
        group = _text(ledger.get("group", "")) if isinstance(ledger, dict) else ""
        # a configuration's ledgers often repeat its title: the group's slug is said once
        stem = ".".join(q for q in dict.fromkeys((section, _slug(group) if group else "", _slug(title))) if q)
        seen[stem] = seen.get(stem, 0) + 1
        if seen[stem] > 1:
            stem = f"{stem}-{seen[stem]}"
        for index, action, cite, check, evidence, measured, tolerance in steps:
            if check == "given":
                continue
            rows.append({"id": f"{stem}.{index}", "section": section, "ledger": title, "step": index,
                         "action": action, "cite": cite, "kind": check, "evidence": evidence,
                         "measured": measured, "tolerance": tolerance, "ratio": ratio(measured, tolerance),
                         "status": "verified"})
    return rows


def section_verifications(sections) -> list[dict]:
    """:func:`verification_rows` of every section's ledgers, in the report's order."""
    return [row for q in sections for row in verification_rows(q.ledgers, q.key)]


def checks_document(published: list[dict], verifications: list[dict]) -> dict:
    """The ``checks.json`` object (module docstring)."""
    return {"schema": SCHEMA_VERSION, "published": list(published), "verifications": list(verifications)}


def checks_artifact(published: list[dict], verifications: list[dict]) -> Artifact:
    """``checks.json`` as deterministic bytes."""
    return Artifact("checks.json", json_bytes(checks_document(published, verifications)))
