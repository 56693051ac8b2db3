"""The errata's short causes (derivations/seed/causes.py): every phrasing the checks write."""
import pytest

from derivations.seed.causes import CAUSE_CHARS, likely_cause


@pytest.mark.parametrize("note, cause", [
    ("agrees if read as '(z + 0.0076133)' (sign lost)", "sign lost in print"),
    ("agrees if read as '0.20498e-4' (OCR digit confusion (0 printed as 6))", "OCR: 0 as 6"),
    ("agrees if read as '[0.022316; 0.0073395]' (OCR digit confusion (5 printed as 6); in the last digit, so a "
     "rounding difference would also explain it)", "OCR: 5 as 6, or rounding"),
    ("agrees if read as '1.25' (one digit dropped)", "one digit dropped in print"),
    ("agrees if read as '2.0' (alpha (U+03B1) for 2 and a stroke; the row's ...)", "damaged glyph, read as 2.0"),
    ("identical to the derived formula if read so: the factor a before delta_Tc lost",
     "factor a before delta_Tc lost"),
    ("identical to the derived formula if read so: sign lost: (a - Z_w) printed as (a + Z_w)", "sign lost in print"),
    ("differs by 0.858 units of the last printed digit; moving the root that far takes a relative error of 2.3e-09 "
     "in the polynomial's coefficients (single precision on the PDP-10 is about 1.5e-08)",
     "1980 float rounding (2e-09)"),
    ("differs by 1.25 units of the last printed digit; moving the root that far takes a relative error of 2.0e-05 "
     "in the polynomial's coefficients", "1.2 off; not 1980 rounding"),
    ("differs by 84.8 units of the last printed digit; no OCR reading of '9.0' is stated",
     "85 off in the last digit"),
    ("holds neither as printed nor under the stated readings ('4.4'); differs by 0.791 units",
     "glyphs: no reading holds"),
    ("the printed formula is not identical to the derived one; the lift of the seed's G_2; differs in the "
     "prefactor: printed 1 - e^{-aT}", "differs in the prefactor"),
    ("the printed formula is not identical to the derived one", "not identical to the derived formula"),
])
def test_each_phrasing_of_the_checks_has_its_class(note, cause):
    assert likely_cause(note) == cause


def test_an_unknown_note_is_cut_to_its_first_clause():
    assert likely_cause("another has a larger band; more") == "another has a larger band"
    long = likely_cause("a reason nobody wrote down before " * 4)
    assert long.endswith(" …") and len(long) <= CAUSE_CHARS + 2


#: Words that would have a cause say the value agrees: a cause of a disagreement never uses them.
AGREEING = ("within", "agrees", "identical")


def test_a_disagreements_cause_never_reads_as_agreement():
    # issue 21: two errata rows said "disagrees" with the cause "within rounding"
    note = ("differs by 0.858 units of the last printed digit; moving the root that far takes a relative error of "
            "2.3e-09 in the polynomial's coefficients")
    assert not any(word in likely_cause(note) for word in AGREEING)
