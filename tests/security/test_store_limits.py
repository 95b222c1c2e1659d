"""The store under a careless or hostile client: a full disk, the storage quota, the save rate
per client address, paged listings, revision numbers past SQLite's integers, a cheap health check."""

from __future__ import annotations

import inspect

import pytest
from api_helpers import assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.services.limits import ClientRate
from bondstudio.services.problems import ApiError
from bondstudio.store.sqlite import SQLiteStore


def create(client, doc, **extra):
    return client.post("/api/models", json={"model": doc, **extra})


# -- a full disk and the quota -------------------------------------------------------------------


@pytest.fixture
def small_disk(monkeypatch):
    """Every connection of the store may grow the file to 40 pages of 4 kB: SQLite itself then
    answers "database or disk is full" (SQLITE_FULL), as on a full disk."""
    opened = SQLiteStore._conn

    def capped(self):
        fresh = getattr(self._local, "conn", None) is None
        conn = opened(self)
        if fresh:
            conn.execute("PRAGMA max_page_count = 40")
        return conn

    monkeypatch.setattr(SQLiteStore, "_conn", capped)


def test_a_full_disk_is_a_507_with_a_message_and_saves_nothing(small_disk, client, oscillator):
    first = create(client, oscillator)
    assert first.status_code == 201, first.text
    oscillator["description"] = "x" * 400_000  # 100 pages: past the 40 the disk holds
    problem = assert_problem(create(client, oscillator), 507, code="store-full")
    assert "disk" in problem["message"] and problem["hint"]
    problem = assert_problem(
        client.put(f"/api/models/{first.json()['id']}", json={"model": oscillator}), 507, code="store-full"
    )
    assert [m["id"] for m in client.get("/api/models").json()] == [first.json()["id"]]
    assert client.get(f"/api/models/{first.json()['id']}").json()["revision"] == 1  # nothing half-saved
    assert client.get("/api/health").json()["store"] == "ok"


def test_the_storage_quota_is_a_507_naming_it(settings, oscillator):
    oscillator["description"] = "x" * 20_000
    with TestClient(create_app(settings.with_(max_store_bytes=50_000))) as c:
        ids = [create(c, oscillator).json()["id"] for _ in range(2)]
        problem = assert_problem(create(c, oscillator), 507, code="store-full")
        assert "BONDSTUDIO_MAX_STORE_BYTES" in problem["message"] and "50000" in problem["message"]
        assert_problem(c.put(f"/api/models/{ids[0]}", json={"model": oscillator}), 507, code="store-full")
        oscillator["description"] = "small"
        assert create(c, oscillator).status_code == 201  # what still fits is saved
        assert c.get("/api/models").headers["x-total-count"] == "3"


def test_the_quota_counts_every_stored_revision(tmp_path):
    store = SQLiteStore(tmp_path / "s.sqlite")
    model, first = store.create("a", {"text": "x" * 1000})
    _, second = store.save(model.id, {"text": "y" * 500})
    store.delete(model.id)  # the trash still takes room until it is purged
    assert store.used_bytes() == first.size + second.size
    assert store.purge_trash(-1) == 1 and store.used_bytes() == 0


# -- saves per client ----------------------------------------------------------------------------


def test_saves_past_the_rate_are_a_429_with_retry_after(settings, oscillator):
    app = create_app(settings.with_(saves_per_minute=3))
    with TestClient(app, client=("10.0.0.7", 5000)) as c, TestClient(app, client=("10.0.0.8", 5000)) as other:
        mid = create(c, oscillator).json()["id"]
        assert c.put(f"/api/models/{mid}", json={"model": oscillator}).status_code == 200
        assert create(c, oscillator).status_code == 201
        r = create(c, oscillator)
        problem = assert_problem(r, 429, code="too-many-requests")
        assert "BONDSTUDIO_SAVES_PER_MINUTE" in problem["hint"]
        assert 1 <= int(r.headers["retry-after"]) <= 20  # one token comes back every 20 s
        assert_problem(c.put(f"/api/models/{mid}", json={"model": oscillator}), 429)
        assert c.get("/api/models").status_code == 200  # reading is not limited
        assert create(other, oscillator).status_code == 201  # another address has its own bucket
        assert c.get("/api/models").headers["x-total-count"] == "3"


def test_a_save_bucket_refills_with_time():
    now = [0.0]
    rate = ClientRate(6, "saves", "BONDSTUDIO_SAVES_PER_MINUTE", clock=lambda: now[0])
    for _ in range(6):
        rate.take("a")
    with pytest.raises(Exception) as refused:
        rate.take("a")
    assert refused.value.status == 429 and refused.value.headers == {"Retry-After": "10"}
    now[0] = 10.0  # 6 a minute: one token every 10 s
    rate.take("a")
    with pytest.raises(ApiError):
        rate.take("a")
    now[0] = 1000.0  # a bucket fills up to its size, no more
    for _ in range(6):
        rate.take("a")
    with pytest.raises(ApiError):
        rate.take("a")


# -- paged listings ------------------------------------------------------------------------------


def test_the_model_list_comes_in_pages(client, oscillator):
    ids = []
    for i in range(7):
        ids.append(create(client, oscillator, name=f"m{i}").json()["id"])
    newest_first = list(reversed(ids))
    page = client.get("/api/models", params={"limit": 3})
    assert [m["id"] for m in page.json()] == newest_first[:3] and page.headers["x-total-count"] == "7"
    assert [m["id"] for m in client.get("/api/models", params={"limit": 3, "offset": 3}).json()] == newest_first[3:6]
    assert [m["id"] for m in client.get("/api/models", params={"limit": 3, "offset": 6}).json()] == newest_first[6:]
    assert len(client.get("/api/models").json()) == 7  # the default page holds them all
    assert_problem(client.get("/api/models", params={"limit": 501}), 422, field="limit")
    assert_problem(client.get("/api/models", params={"limit": 0}), 422, field="limit")
    assert_problem(client.get("/api/models", params={"offset": -1}), 422, field="offset")
    assert_problem(client.get("/api/models", params={"offset": 2**70}), 422, field="offset")


def test_the_default_page_is_a_hundred(tmp_path):
    store = SQLiteStore(tmp_path / "s.sqlite")
    for i in range(120):
        store.create(f"m{i}", {"i": i})
    assert len(store.list(limit=100)) == 100 and store.count() == 120
    assert len(store.list()) == 120  # the store itself lists all when asked for no page


# -- revision numbers ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "number, status",
    [
        (2**63, 422),
        (2**64 + 5, 422),
        (10**30, 422),
        (0, 422),
        (-1, 422),
        (2**63 - 1, 404),
        (2, 404),
    ],
)
def test_a_revision_number_out_of_range_is_a_4xx_not_a_500(client, oscillator, number, status):
    mid = create(client, oscillator).json()["id"]
    r = client.get(f"/api/models/{mid}/revisions/{number}")
    assert_problem(r, status, field="number" if status == 422 else "revision")


# -- a cheap health check ------------------------------------------------------------------------


def test_health_is_cheap_and_checks_integrity_only_at_start_or_when_asked(client, monkeypatch):
    store = client.app.state.services.store
    deep_checks = []
    cheap = store.check
    monkeypatch.setattr(store, "check", lambda deep=False: deep_checks.append(deep) or cheap(deep))
    for _ in range(20):
        assert client.get("/api/health").json()["store"] == "ok"
    assert deep_checks == [False] * 20
    assert client.get("/api/health", params={"deep": 1}).json()["store"] == "ok"
    assert deep_checks[-1] is True


def test_health_runs_on_the_event_loop_not_the_thread_pool(client):
    """A sync route or dependency would wait for a thread of the pool the simulations fill."""
    route = next(r for r in client.app.routes if getattr(r, "path", None) == "/api/health")
    assert inspect.iscoroutinefunction(route.endpoint)
    pending = list(route.dependant.dependencies)
    while pending:
        dep = pending.pop()
        assert dep.call is None or inspect.iscoroutinefunction(dep.call), dep.call
        pending += dep.dependencies


def test_health_reports_a_store_that_failed_its_check_at_start(client):
    client.app.state.services.store_integrity = "*** in database main *** Page 7 is never used"
    assert client.get("/api/health").json()["store"].startswith("*** in database main")
