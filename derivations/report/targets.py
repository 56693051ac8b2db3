"""Where each check's computed value comes from: the link from a check row to it (issue 12, item 5).

A check row (a dict with ``id``, ``status``, ``published`` and ``computed``) gets a ``target``:
the ledger step that produced the value, when a ledger marks one
(:meth:`~derivations.core.ledger.Ledger.mark`), or else a *place* (a figure, a table, a
subsection) that shows the computation, when the value comes from a numeric response or a
scan rather than a step.  The longest matching check-id prefix decides (``t2.rect_eq13.delta2``
before ``t2``).  Templates only render the target:

``anchor``
    the HTML ``id`` and, in the full PDF, the ``\\hypertarget`` of the step or place;
``summary_anchor``
    the PDF summary view's target: the section's one-line ledger account (its steps are
    not printed there), or the place itself;
``label``, ``about``
    the link's text and what the target is (an HTML ``title``; the PDF prints the label).
"""
from __future__ import annotations

from .render import Section, ledgers_anchor, step_anchor

__all__ = ["place", "targets", "link_checks", "check_rows"]


def place(section_key: str, anchor_id: str, what: str, about: str) -> dict:
    """A target that is not a ledger step: ``anchor_id`` names a figure, table or subsection of
    the section ``section_key``; ``what`` is the link's text after the section's number."""
    return {"kind": "place", "section": section_key, "anchor": anchor_id, "what": what, "about": about}


def _plain(text) -> str:
    return getattr(text, "plain", str(text))


def targets(sections: list[Section], places: dict[str, dict] | None = None) -> dict[str, dict]:
    """Check-id prefix -> target: every ledger step a section's ledgers mark, then ``places``
    (prefix -> :func:`place`); a prefix both mark is an error (one value, one origin)."""
    out: dict[str, dict] = {}
    for number, section in enumerate(sections, 1):
        for k, ledger in enumerate(section.ledgers, 1):
            for prefix, index in ledger.get("marks", {}).items():
                if prefix in out:
                    raise ValueError(f"check prefix {prefix!r} is marked by two ledger steps")
                step = ledger["steps"][index - 1]
                out[prefix] = {
                    "kind": "step", "anchor": step_anchor(section.key, k, index),
                    "summary_anchor": ledgers_anchor(section.key),
                    "label": f"Sec. {number} step {k}.{index}",
                    "about": f"{section.title.split(':')[0]}: ledger {k} ({_plain(ledger['title'])}), "
                             f"step {index}: {_plain(step['action'])}"}
    numbers = {section.key: number for number, section in enumerate(sections, 1)}
    for prefix, spec in (places or {}).items():
        if prefix in out:
            raise ValueError(f"check prefix {prefix!r} is both a ledger step and a place")
        if spec["section"] not in numbers:
            continue  # a report without that section (``--only``) has no row to link either
        out[prefix] = {"kind": "place", "anchor": spec["anchor"], "summary_anchor": spec["anchor"],
                       "label": f"Sec. {numbers[spec['section']]}, {spec['what']}", "about": spec["about"]}
    return out


def _target_of(check_id: str, found: dict[str, dict]) -> dict | None:
    parts = check_id.split(".")
    for n in range(len(parts), 0, -1):
        prefix = ".".join(parts[:n])
        if prefix in found:
            return found[prefix]
    return None


def check_rows(obj):
    """Every check row in ``obj`` (section data: dicts and lists), depth first, in order."""
    if isinstance(obj, dict):
        if {"id", "status", "published", "computed"} <= obj.keys():
            yield obj
            return
        for value in obj.values():
            yield from check_rows(value)
    elif isinstance(obj, (list, tuple)):
        for value in obj:
            yield from check_rows(value)


def link_checks(sections: list[Section], places: dict[str, dict] | None = None) -> None:
    """Give every check row of every section its ``target`` (in place).

    A row whose id no ledger step and no place covers is an error naming it: every printed
    value the report checks was computed somewhere a reader can be sent.
    """
    found = targets(sections, places)
    for section in sections:
        for row in check_rows(section.data):
            target = _target_of(str(row["id"]), found)
            if target is None:
                raise ValueError(f"check {row['id']}: no ledger step or place produces its value")
            row["target"] = target
