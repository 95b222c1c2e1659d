"""/api/classroom: an exercise checked stroke by stroke, and the fixes for a causal problem."""

import json

from bondstudio.settings import REPO_ROOT


def unlike():
    return json.loads((REPO_ROOT / "models" / "string_tube_unlike.json").read_text())


def test_an_exercise_with_one_wrong_stroke_is_marked_wrong_with_the_reason(client):
    model = unlike()
    strokes = client.post("/api/analyze", json={"model": model}).json()["causality"]
    strokes["b19"] = "to" if strokes["b19"] == "from" else "from"
    r = client.post("/api/classroom/check", json={"model": model, "strokes": strokes})
    assert r.status_code == 200
    body = r.json()
    assert body["total"] == len(model["bonds"]) and body["correct"] == body["total"] - 1
    (wrong,) = [c for c in body["checks"] if not c["correct"]]
    assert wrong["bond"] == "b19"
    assert "1-junction wP" in wrong["reason"] and "JP" in wrong["reason"]


def test_fixes_for_derivative_causality_come_as_documents_that_analyse_clean(client):
    model = json.loads((REPO_ROOT / "models" / "string_tube_unlike_rigid.json").read_text())
    r = client.post("/api/classroom/fixes", json={"model": model})
    assert r.status_code == 200
    (fix,) = r.json()["fixes"]
    assert fix["diagnostic"]["code"] == "derivative-causality" and "JP" in fix["diagnostic"]["elements"]
    assert fix["resolves"]
    after = client.post("/api/analyze", json={"model": fix["model"]}).json()
    assert after["ok"] and set(after["storage"].values()) == {"integral"}


def test_bad_strokes_and_bad_models_answer_422_naming_the_field(client):
    r = client.post("/api/classroom/check", json={"model": unlike(), "strokes": {"b1": "middle"}})
    assert r.status_code == 422
    assert any("strokes" in (p.get("field") or "") for p in r.json()["detail"])
    model = unlike()
    model["elements"][0]["type"] = "Sx"
    r = client.post("/api/classroom/check", json={"model": model, "strokes": {}})
    assert r.status_code == 422
    assert any("tauA" in p["elements"] for p in r.json()["detail"])


def rr_loop():
    """An effort source on a 1-junction with R1, and a 0-junction with R2 and R3: an algebraic loop."""
    return json.loads((REPO_ROOT / "tests" / "fixtures" / "rr_loop.json").read_text())


def test_the_other_assignments_come_with_overrides_that_stick_through_analyze(client):
    model = rr_loop()
    r = client.post("/api/classroom/assignments", json={"model": model})
    assert r.status_code == 200
    body = r.json()
    assert body["complete"] and len(body["assignments"]) == 3 and body["assignments"][0]["scap"]
    for a in body["assignments"][1:]:
        applied = json.loads(json.dumps(model))
        for b in applied["bonds"]:
            if b["id"] in a["overrides"]:
                b["causality"] = {"stroke": a["overrides"][b["id"]], "strength": "fixed"}
        after = client.post("/api/analyze", json={"model": applied}).json()
        assert after["ok"] and after["causality"] == a["strokes"]
        assert [s["rule"] for s in after["steps"]].count("fixed") == len(a["overrides"])
        # the document keeps its overrides through a save and a load
        saved = client.post("/api/models", json={"model": applied})
        assert saved.status_code == 201, saved.text
        doc = client.get(f"/api/models/{saved.json()['id']}").json()["document"]
        assert [b.get("causality") for b in doc["bonds"]] == [b.get("causality") for b in applied["bonds"]]
    r = client.post("/api/classroom/assignments", json={"model": model, "limit": 2})
    assert len(r.json()["assignments"]) == 2 and r.json()["stopped"] == "limit"


def test_another_valid_assignment_is_all_correct_in_an_exercise(client):
    model = rr_loop()
    for a in client.post("/api/classroom/assignments", json={"model": model}).json()["assignments"]:
        body = client.post("/api/classroom/check", json={"model": model, "strokes": a["strokes"]}).json()
        assert body["correct"] == body["total"] == 5


def test_bad_causality_choices_answer_422_naming_the_element_or_bond(client):
    model = rr_loop()
    model["bonds"][1]["causality"] = {"stroke": "middle"}
    r = client.post("/api/analyze", json={"model": model})
    assert r.status_code == 422 and any(
        "bonds" in (p.get("field") or "") and "causality" in (p.get("field") or "") for p in r.json()["detail"]
    )
    model = rr_loop()
    model["elements"][2]["causality"] = {"kind": "derivative"}
    r = client.post("/api/analyze", json={"model": model})
    assert r.status_code == 422
    (p,) = r.json()["detail"]
    assert (
        p["code"] == "bad-causality-choice" and p["elements"] == ["R1"] and p["field"] == "model.elements[2].causality"
    )
    r = client.post("/api/classroom/assignments", json={"model": rr_loop(), "limit": 65})
    assert r.status_code == 422 and any("limit" in (p.get("field") or "") for p in r.json()["detail"])
