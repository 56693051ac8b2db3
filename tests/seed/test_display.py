"""derivations.seed.display: the seed's ASCII notation shown as typeset mathematics."""
import pytest

from derivations.core.printing import Math, Prose
from derivations.seed.display import CODE_KEYS, NOTATION, display, displayed


@pytest.mark.parametrize("ascii_", sorted(NOTATION))
def test_every_spelling_becomes_one_formula(ascii_):
    shown = display(f"see {ascii_} here")
    maths = [q for q in shown.parts if isinstance(q, Math)]
    assert [q.tex for q in maths] == [NOTATION[ascii_]]
    assert "</math>" in maths[0].mathml   # latex2mathml read it
    assert shown.plain == f"see {NOTATION[ascii_]} here"


def test_longest_spelling_first_and_never_inside_a_longer_name():
    shown = display("d^T/d_c^T and d_c, not d_cx or xZ_w")
    assert [q.tex for q in shown.parts if isinstance(q, Math)] == [NOTATION["d^T/d_c^T"], NOTATION["d_c"]]
    assert "d_cx or xZ_w" in shown.plain


def test_dollars_in_text_stay_text_and_formulas_of_a_prose_are_kept():
    assert display("costs $5").tex == r"costs \$5"
    kept = display(Prose(r"the shift $z^{-1}$ of delta_Tc"))
    assert [q.tex for q in kept.parts if isinstance(q, Math)] == ["z^{-1}", NOTATION["delta_Tc"]]


def test_displayed_leaves_code_and_other_keys_alone():
    data = {"title": "gain of (GM_0)^T", "fortran": "X_1 = Z_w", "id": "case1.gm0.gain",
            "lines": [{"text": "Z_w = 1"}], "rows": [{"note": "factor a before delta_Tc lost", "published": "Z_w"}]}
    shown = displayed(data)
    assert isinstance(shown["title"], Prose) and isinstance(shown["rows"][0]["note"], Prose)
    assert shown["fortran"] == data["fortran"] and shown["id"] == data["id"] and shown["lines"] == data["lines"]
    assert {"fortran", "lines"} <= CODE_KEYS
    # a text with nothing to typeset stays the plain string it was (escaped as before)
    assert displayed({"title": "Case 1"})["title"] == "Case 1" and type(displayed({"title": "Case 1"})["title"]) is str
