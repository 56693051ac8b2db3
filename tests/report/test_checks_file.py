"""derivations.report.checks_file: checks.json's one layout, for the seed's report and a user's."""
import json
from pathlib import Path

import numpy as np
import pytest

from derivations.core.ledger import Ledger
from derivations.core.symbols import z
from derivations.report.checks_file import SCHEMA_FILE, SCHEMA_VERSION, checks_artifact, verification_rows

jsonschema = pytest.importorskip("jsonschema")
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def validate(document: dict) -> None:
    """``document`` against the shipped schema (raises jsonschema.ValidationError)."""
    schema = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    jsonschema.Draft202012Validator(schema).validate(document)


def _ledger(title):
    ledger = Ledger(title, "Eq. 1")
    premise = ledger.given("premise", "Eq. 1", (z - 1) * (z + 1))
    ledger.step("expand", "algebra", z**2 - 1, premise)
    ledger.cross_check("route", "Eq. 2", z, np.array([1.0, 2.0]), np.array([1.0, 2.0 + 2e-12]), "series", "numpy")
    return ledger


def test_rows_leave_out_premises_and_carry_the_ratio():
    rows = verification_rows([_ledger("$(GM_0)^T$ by residues")], "case1")
    assert [r["kind"] for r in rows] == ["exact", "cross-check"]
    assert [r["id"] for r in rows] == ["case1.gm-0-t-by-residues.2", "case1.gm-0-t-by-residues.3"]
    cross = rows[-1]
    assert cross["ratio"] == cross["measured"] / cross["tolerance"] and cross["status"] == "verified"


def test_ledger_data_and_ledgers_give_the_same_rows_and_ids_stay_unique():
    ledger = _ledger("same title")
    rows = verification_rows([ledger, ledger.to_data()], "s")
    assert len({r["id"] for r in rows}) == len(rows) == 4
    assert [r["measured"] for r in rows[:2]] == [r["measured"] for r in rows[2:]]


def test_the_document_has_both_lists():
    art = checks_artifact([{"id": "x", "status": "agrees"}], verification_rows([_ledger("t")]))
    data = json.loads(art.data)
    assert data["schema"] == SCHEMA_VERSION == 1 and data["published"][0]["id"] == "x"
    assert len(data["verifications"]) == 2


def test_a_users_checks_json_matches_the_shipped_schema():
    from derivations.loops.translate import translate
    from derivations.program.config import load_configuration

    tr = translate(load_configuration(EXAMPLES / "double_integrator" / "system.toml"))
    document = json.loads(checks_artifact([], verification_rows(tr.ledgers, "translation")).data)
    validate(document)
    assert {r["kind"] for r in document["verifications"]} >= {"exact", "cross-check"}


@pytest.mark.parametrize("change", [
    lambda d: d["verifications"][0].update(status="passed"),        # only "verified" is written
    lambda d: d["verifications"][0].pop("ratio"),
    lambda d: d["published"].append({"id": "x", "where": "", "quantity": "", "published": "1", "computed": "1",
                                     "status": "within rounding", "note": ""}),
    lambda d: d.update(schema=2),
])
def test_the_schema_refuses_another_layout(change):
    document = json.loads(checks_artifact([], verification_rows([_ledger("t")])).data)
    validate(document)
    change(document)
    with pytest.raises(jsonschema.ValidationError):
        validate(document)
