"""How much of the report's prose is typed twice: once in an HTML template, again in its LaTeX twin (issue 23).

    python benchmarks/prose_duplication.py [TEMPLATES_DIR] [--show]

For every pair ``X.html.j2`` / ``X.tex.j2`` under ``templates/`` (the sections, the report's
frame, the macros) the words of each file are taken outside Jinja's tags (``{{ }}``, ``{% %}``,
``{# #}`` in HTML; ``((( )))``, ``((* *))``, ``((= =))`` in LaTeX) and outside the markup (HTML
tags, entities and the style sheet; LaTeX commands, braces and ``$`` signs).  A word of the HTML template is
*duplicated* when it lies in a run of at least :data:`RUN` consecutive words that also occurs,
word for word (case folded), in the LaTeX twin.  The script prints each pair's share of
duplicated HTML words and the total (duplicated words over all HTML words); ``--show`` also
prints the duplicated runs themselves.

Prose written once (``templates/prose/*.j2``, placed by both twins) is in neither twin and so
counts as not duplicated; it is the point of the exercise.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

__all__ = ["RUN", "words", "duplicated", "measure"]

#: The shortest run of shared consecutive words counted as typed twice.
RUN = 4

_HTML_STRIP = [r"<style>.*?</style>", r"\{#.*?#\}", r"\{\{.*?\}\}", r"\{%.*?%\}", r"<[^>]*>", r"&[A-Za-z#0-9]+;"]
_TEX_STRIP = [r"\(\(=.*?=\)\)", r"\(\(\(.*?\)\)\)", r"\(\(\*.*?\*\)\)", r"(?<!\\)%[^\n]*",
              r"\\[A-Za-z]+\*?", r"\\.", r"[{}$]"]
_WORD = re.compile(r"[A-Za-z0-9]+(?:['’][A-Za-z]+)*")


def words(text: str, kind: str) -> list[str]:
    """The words of a template's text (``kind`` ``"html"`` or ``"tex"``), tags and markup left out."""
    for pattern in _HTML_STRIP if kind == "html" else _TEX_STRIP:
        text = re.sub(pattern, " ", text, flags=re.S)
    return [w.lower().replace("’", "'") for w in _WORD.findall(text)]


def duplicated(html: list[str], tex: list[str], run: int = RUN) -> list[bool]:
    """Which words of ``html`` lie in a run of ``run`` or more consecutive words also in ``tex``.

    A run of length >= ``run`` is covered by its ``run``-word windows, each of which occurs in
    ``tex``; so marking every window of ``html`` found among ``tex``'s windows marks exactly
    the words of such runs.
    """
    grams = {tuple(tex[k:k + run]) for k in range(len(tex) - run + 1)}
    marked = [False] * len(html)
    for k in range(len(html) - run + 1):
        if tuple(html[k:k + run]) in grams:
            marked[k:k + run] = [True] * run
    return marked


def _runs(html: list[str], marked: list[bool]) -> list[str]:
    """The duplicated stretches of ``html``, as text."""
    out, current = [], []
    for word, dup in zip(html + [""], marked + [False]):
        if dup:
            current.append(word)
        elif current:
            out.append(" ".join(current))
            current = []
    return out


def measure(templates: Path) -> dict:
    """Per pair (``sections/jsbsim``, ``report``, ...) and in total: HTML words, duplicated words, share
    (and per pair the duplicated runs)."""
    templates = Path(templates)
    pairs = {}
    for html_path in sorted(templates.rglob("*.html.j2")):
        tex_path = html_path.with_name(html_path.name.replace(".html.j2", ".tex.j2"))
        if not tex_path.exists():
            continue
        html = words(html_path.read_text(encoding="utf-8"), "html")
        tex = words(tex_path.read_text(encoding="utf-8"), "tex")
        name = str(html_path.relative_to(templates)).removesuffix(".html.j2")
        marked = duplicated(html, tex)
        pairs[name] = {"words": len(html), "duplicated": sum(marked), "runs": _runs(html, marked)}
    for row in pairs.values():
        row["share"] = row["duplicated"] / row["words"] if row["words"] else 0.0
    total_words = sum(r["words"] for r in pairs.values())
    total_dup = sum(r["duplicated"] for r in pairs.values())
    return {"pairs": pairs, "total": {"words": total_words, "duplicated": total_dup,
                                      "share": total_dup / total_words if total_words else 0.0}}


def main(argv: list[str]) -> int:
    show = "--show" in argv
    argv = [a for a in argv if a != "--show"]
    templates = Path(argv[0]) if argv else Path(__file__).resolve().parents[1] / "templates"
    result = measure(templates)
    rows = sorted(result["pairs"].items(), key=lambda kv: -kv[1]["words"])
    print(f"{'pair':32s} {'HTML words':>10s} {'duplicated':>10s} {'share':>7s}")
    for name, r in rows:
        print(f"{name:32s} {r['words']:10d} {r['duplicated']:10d} {r['share']:7.1%}")
        for text in r["runs"] if show else []:
            print(f"    | {text}")
    t = result["total"]
    print(f"{'total':32s} {t['words']:10d} {t['duplicated']:10d} {t['share']:7.1%}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
