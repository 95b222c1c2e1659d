"""/api/models: saved models, revisions, trash, conflicts, on a real SQLite file."""

from __future__ import annotations

import sqlite3

from api_helpers import assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app


def create(client, doc, **extra):
    r = client.post("/api/models", json={"model": doc, **extra})
    assert r.status_code == 201, r.text
    return r.json()


def test_create_open_save_list_revisions(client, oscillator):
    m = create(client, oscillator, message="first")
    assert m["name"] == oscillator["name"] and m["revision"] == 1 and m["opened_revision"] == 1
    assert [e["id"] for e in m["document"]["elements"]] == [e["id"] for e in oscillator["elements"]]
    mid = m["id"]

    for k in (200.0, 300.0):
        oscillator["parameters"]["k"]["value"] = k
        r = client.put(f"/api/models/{mid}", json={"model": oscillator, "message": f"k={k}"})
        assert r.status_code == 200, r.text
    assert r.json()["revision"] == 3

    opened = client.get(f"/api/models/{mid}").json()
    assert opened["opened_revision"] == 3 and opened["document"]["parameters"]["k"]["value"] == 300.0
    first = client.get(f"/api/models/{mid}/revisions/1").json()
    assert first["document"]["parameters"]["k"]["value"] == 100.0 and first["message"] == "first"

    revs = client.get(f"/api/models/{mid}/revisions").json()
    assert [r["number"] for r in revs] == [1, 2, 3]
    assert [r["message"] for r in revs] == ["first", "k=200.0", "k=300.0"]
    assert all(len(r["sha256"]) == 64 and r["size"] > 0 for r in revs)

    listed = client.get("/api/models").json()
    assert [(x["id"], x["revision"]) for x in listed] == [(mid, 3)]


def test_name_defaults_to_document_and_can_be_changed(client, oscillator):
    m = create(client, oscillator, name="My oscillator")
    assert m["name"] == "My oscillator"
    r = client.put(f"/api/models/{m['id']}", json={"model": oscillator, "name": "Renamed"})
    assert r.json()["name"] == "Renamed"


def test_delete_is_reversible(client, oscillator):
    mid = create(client, oscillator)["id"]
    r = client.delete(f"/api/models/{mid}")
    assert r.status_code == 200 and r.json()["deleted_at"]
    assert client.get("/api/models").json() == []
    assert [m["id"] for m in client.get("/api/models?deleted=true").json()] == [mid]
    p = assert_problem(client.get(f"/api/models/{mid}"), 404, code="model-deleted", field="model_id")
    assert "restore" in p["hint"]
    assert_problem(client.put(f"/api/models/{mid}", json={"model": oscillator}), 404, code="model-deleted")
    # its revisions can still be read while it is in the trash
    assert client.get(f"/api/models/{mid}/revisions/1").status_code == 200
    assert client.post(f"/api/models/{mid}/restore").status_code == 200
    assert client.get(f"/api/models/{mid}").json()["revision"] == 1


def test_stale_base_revision_is_a_conflict(client, oscillator):
    mid = create(client, oscillator)["id"]
    assert client.put(f"/api/models/{mid}", json={"model": oscillator, "base_revision": 1}).status_code == 200
    p = assert_problem(
        client.put(f"/api/models/{mid}", json={"model": oscillator, "base_revision": 1}),
        409,
        code="revision-conflict",
        field="base_revision",
    )
    assert p["hint"]
    assert client.get(f"/api/models/{mid}").json()["revision"] == 2


def test_unknown_model_and_revision(client, oscillator):
    assert_problem(client.get("/api/models/nope"), 404, field="model_id", code="not-found")
    mid = create(client, oscillator)["id"]
    assert_problem(client.get(f"/api/models/{mid}/revisions/9"), 404, field="revision")
    assert_problem(client.get(f"/api/models/{mid}/revisions/x"), 422, field="number")


def test_invalid_document_is_not_saved_and_names_the_element(client, oscillator):
    oscillator["elements"][2]["initial"] = {"not": "a number"}
    assert_problem(
        client.post("/api/models", json={"model": oscillator}), 422, element="M", field="model.elements[2].initial"
    )
    oscillator["elements"][2]["initial"] = 0
    oscillator["bonds"][1]["colour"] = "red"
    assert_problem(
        client.post("/api/models", json={"model": oscillator}), 422, bond="b2", field="model.bonds[1].colour"
    )
    assert client.get("/api/models").json() == []


def test_old_document_version_is_migrated_on_save(client):
    v0 = {
        "name": "old",
        "parameters": {"k": 3.0},
        "elements": [{"id": "a", "type": "C"}, {"id": "j", "type": "0"}],
        "bonds": [{"id": "b1", "source": "j", "target": "a"}],
    }
    m = create(client, v0)
    from bondstudio.model import VERSION

    assert m["document"]["version"] == VERSION
    assert m["document"]["parameters"]["k"]["value"] == 3.0
    bond = m["document"]["bonds"][0]
    assert (bond["id"], bond["from"], bond["to"]) == ("b1", "j", "a")


def test_saves_persist_across_restarts_in_the_sqlite_file(settings, oscillator):
    with TestClient(create_app(settings)) as c:
        mid = create(c, oscillator)["id"]
        c.put(f"/api/models/{mid}", json={"model": oscillator, "message": "second"})
    db = settings.data_dir / "bondstudio.sqlite"
    assert db.exists()
    conn = sqlite3.connect(db)
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    assert conn.execute("SELECT count(*) FROM revisions").fetchone()[0] == 2
    conn.close()
    with TestClient(create_app(settings)) as c:
        assert [r["message"] for r in c.get(f"/api/models/{mid}/revisions").json()] == ["", "second"]


def test_a_model_saved_with_a_free_text_integrator_still_opens(client, oscillator):
    """The editor's method field was free text: a model saved with "rk45" or a name that is no
    integrator must still open (the stored revision is not changed)."""
    store = client.app.state.services.store
    lower = {**oscillator, "simulation": {**oscillator.get("simulation", {}), "method": "rk45"}}
    unknown = {**oscillator, "simulation": {**oscillator.get("simulation", {}), "method": "Euler-ish"}}
    a, _ = store.create("lower", lower)
    b, _ = store.create("unknown", unknown)
    assert client.get(f"/api/models/{a.id}").json()["document"]["simulation"]["method"] == "RK45"
    opened = client.get(f"/api/models/{b.id}")
    assert opened.status_code == 200, opened.text
    assert opened.json()["document"]["simulation"]["method"] == "LSODA"
    assert store.revision(b.id, 1).document["simulation"]["method"] == "Euler-ish"
