"""GET /api/elements and /api/library, and the page at /."""

from __future__ import annotations

import json

from api_helpers import assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.elements import modules as mechanics
from bondstudio.elements.types import element_types


def test_elements_are_the_backend_library(client):
    r = client.get("/api/elements")
    assert r.status_code == 200
    assert r.json() == element_types() + mechanics.element_types()  # the primitives, then the module types
    types = [e["type"] for e in r.json()]
    assert types[:2] == ["Se", "Sf"] and {"I", "C", "R", "TF", "GY", "0", "1"} <= set(types)
    i = next(e for e in r.json() if e["type"] == "I")
    assert i["state"] == "p" and i["causality"] == "preferred-integral"
    assert {p["name"]: p["unit"] for p in i["parameters"]}["inertance"]


def test_library_lists_and_opens_models(client, oscillator):
    r = client.get("/api/library")
    assert r.status_code == 200
    listed = r.json()
    assert len(listed[0].pop("sketch")["nodes"]) == 5  # its small picture (test_api_models_rename.py)
    assert listed == [
        {
            "name": "oscillator",
            "title": "Driven mass-spring-damper",
            "description": oscillator["description"],
            "elements": 5,
            "bonds": 4,
            "parameters": 4,
        }
    ]
    doc = client.get("/api/library/oscillator").json()
    assert doc["name"] == oscillator["name"]
    assert {k: doc["bonds"][0][k] for k in ("id", "from", "to")} == {"id": "b1", "from": "F", "to": "J"}
    assert "from_" not in doc["bonds"][0]  # 'from' spelled as in the file
    for got, want in zip(doc["elements"], oscillator["elements"], strict=True):
        assert got == {**got, **want}  # the file's fields, plus the defaults filled in


def test_unknown_library_model_names_the_known_ones(client):
    p = assert_problem(client.get("/api/library/nope"), 404, field="name", code="not-found")
    assert "oscillator" in p["hint"]
    assert_problem(client.get("/api/library/..%2F..%2Fetc%2Fpasswd"), 404)


def test_invalid_library_file_is_left_out(client, models_dir):
    (models_dir / "broken.json").write_text("{not json")
    (models_dir / "wrong.json").write_text(json.dumps({"name": "w", "elements": [{"id": "x"}]}))
    assert [m["name"] for m in client.get("/api/library").json()] == ["oscillator"]
    assert_problem(client.get("/api/library/broken"), 404, field="name")


def test_library_sees_changed_files(client, models_dir, oscillator):
    oscillator["name"] = "Renamed"
    (models_dir / "oscillator.json").write_text(json.dumps(oscillator))
    import os

    os.utime(models_dir / "oscillator.json", (1, 1))  # a different mtime, whatever the clock
    assert client.get("/api/library").json()[0]["title"] == "Renamed"


def test_plain_page_lists_the_library_when_no_editor_is_built(client):
    r = client.get("/")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert 'href="/docs"' in r.text
    assert 'href="/api/library/oscillator"' in r.text and "Driven mass-spring-damper" in r.text


def test_built_editor_is_served_at_root(settings, tmp_path):
    dist = tmp_path / "dist"
    (dist / "assets").mkdir(parents=True)
    (dist / "index.html").write_text("<!doctype html><div id=root data-testid=editor></div>")
    (dist / "assets" / "app.js").write_text("console.log('editor')")
    with TestClient(create_app(settings.with_(frontend_dir=dist))) as c:
        assert "data-testid=editor" in c.get("/").text
        assert c.get("/assets/app.js").text == "console.log('editor')"
        assert c.get("/api/elements").status_code == 200  # the API still wins over the mount
        assert c.get("/docs").status_code == 200


def test_health_and_openapi(client):
    h = client.get("/api/health").json()
    assert h == {"ok": True, "version": h["version"], "store": "ok", "library": 1}
    spec = client.get("/openapi.json").json()
    assert "ModelDocument" in spec["components"]["schemas"]
    assert "/api/models/{model_id}/revisions/{number}" in spec["paths"]
    err = spec["paths"]["/api/models"]["post"]["responses"]["422"]["content"]["application/json"]["schema"]
    assert err == {"$ref": "#/components/schemas/ErrorBody"}


def test_operation_ids_are_the_route_functions_names(client):
    """The client reads operation ids: they are short, unique and do not change with a path."""
    ops = [op["operationId"] for path in client.get("/openapi.json").json()["paths"].values() for op in path.values()]
    assert len(ops) == len(set(ops)) and len(ops) > 20
    assert all(op.isidentifier() and op.islower() and len(op) <= 24 and "_api_" not in op for op in ops), ops
    assert {"simulate_model", "analyze_model", "open_model", "start_study", "check_exercise"} <= set(ops)
