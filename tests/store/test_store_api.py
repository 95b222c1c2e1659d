"""The API's model routes on each store (see conftest.py: SQLite, then a real PostgreSQL server),
the store chosen as the service chooses it: from ``BONDSTUDIO_DATABASE_URL``. Two apps on one
database stand for two service processes."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.settings import Settings
from bondstudio.store import StoreError

OSCILLATOR = json.loads((Path(__file__).parents[1] / "api" / "fixtures" / "oscillator.json").read_text())
HOSTS = "127.0.0.1,localhost,::1,testserver"


def model(k: float = 1.0) -> dict:
    doc = copy.deepcopy(OSCILLATOR)
    doc["parameters"]["k"]["value"] = k
    return doc


def settings_for(store_url: str, tmp_path: Path) -> Settings:
    (tmp_path / "models").mkdir(exist_ok=True)
    return Settings.from_env(
        {
            "BONDSTUDIO_DATABASE_URL": store_url,
            "BONDSTUDIO_DATA": str(tmp_path / "data"),
            "BONDSTUDIO_MODELS": str(tmp_path / "models"),
            "BONDSTUDIO_FRONTEND": str(tmp_path / "no-frontend"),
            "BONDSTUDIO_ALLOWED_HOSTS": HOSTS,
        }
    )


@pytest.fixture
def app_settings(store_url, tmp_path) -> Settings:
    return settings_for(store_url, tmp_path)


def problem(r, status: int) -> dict:
    assert r.status_code == status, r.text
    (p,) = r.json()["detail"]
    return p


def test_the_model_routes(app_settings):
    assert app_settings.store_url.startswith(("sqlite:///", "postgresql://"))
    with TestClient(create_app(app_settings)) as c:
        assert c.get("/api/health").json()["store"] == "ok"
        assert c.get("/api/health?deep=1").json()["store"] == "ok"
        r = c.post("/api/models", json={"model": model(1), "message": "first \u0000 <b>"})
        assert r.status_code == 201, r.text
        mid = r.json()["id"]
        for k in (2, 3):
            r = c.put(f"/api/models/{mid}", json={"model": model(k), "message": f"k={k}", "base_revision": k - 1})
            assert r.status_code == 200 and r.json()["revision"] == k, r.text
        p = problem(c.put(f"/api/models/{mid}", json={"model": model(9), "base_revision": 1}), 409)
        assert (p["code"], p["field"]) == ("revision-conflict", "base_revision")
        revs = c.get(f"/api/models/{mid}/revisions").json()
        assert [(x["number"], x["message"]) for x in revs] == [(1, "first \u0000 <b>"), (2, "k=2"), (3, "k=3")]
        assert c.get(f"/api/models/{mid}/revisions/1").json()["document"]["parameters"]["k"]["value"] == 1
        assert c.get(f"/api/models/{mid}").json()["document"]["parameters"]["k"]["value"] == 3
        assert c.patch(f"/api/models/{mid}", json={"name": "Renamed"}).json()["name"] == "Renamed"
        listed = c.get("/api/models?sketches=true")
        assert listed.headers["X-Total-Count"] == "1"
        (row,) = listed.json()
        assert row["name"] == "Renamed" and row["revision"] == 3 and row["sketch"]
        assert c.delete(f"/api/models/{mid}").status_code == 200
        assert problem(c.get(f"/api/models/{mid}"), 404)["code"] == "model-deleted"
        assert [m["id"] for m in c.get("/api/models?deleted=true").json()] == [mid]
        assert c.post(f"/api/models/{mid}/restore").status_code == 200
        assert problem(c.get("/api/models/nope"), 404)["field"] == "model_id"
        assert problem(c.get(f"/api/models/{mid}/revisions/9"), 404)["field"] == "revision"
        assert problem(c.get("/api/models/a%00b"), 404)["field"] == "model_id"  # a NUL in the path
        assert c.get(f"/api/models?offset={2**63 - 1}").json() == []


def test_two_service_processes_share_the_store(app_settings):
    """What one app saves the other opens, and a save on a revision the other moved past is 409."""
    with TestClient(create_app(app_settings)) as one, TestClient(create_app(app_settings)) as two:
        mid = one.post("/api/models", json={"model": model(1)}).json()["id"]
        assert two.get(f"/api/models/{mid}").json()["revision"] == 1
        assert two.put(f"/api/models/{mid}", json={"model": model(2), "base_revision": 1}).status_code == 200
        p = problem(one.put(f"/api/models/{mid}", json={"model": model(3), "base_revision": 1}), 409)
        assert "revision 2" in p["message"]
        assert one.get(f"/api/models/{mid}").json()["document"]["parameters"]["k"]["value"] == 2


def test_saves_survive_a_restart(app_settings):
    with TestClient(create_app(app_settings)) as c:
        mid = c.post("/api/models", json={"model": model(5)}).json()["id"]
    with TestClient(create_app(app_settings)) as c:
        assert c.get(f"/api/models/{mid}").json()["document"]["parameters"]["k"]["value"] == 5


def test_an_unreachable_database_is_refused_at_start_naming_the_setting(tmp_path):
    s = settings_for("postgresql://u:hidden@127.0.0.1:1/db", tmp_path)
    with pytest.raises(StoreError) as err:
        create_app(s)
    assert err.value.field == "database_url" and err.value.status == 503 and "hidden" not in str(err.value)
