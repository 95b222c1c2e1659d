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
