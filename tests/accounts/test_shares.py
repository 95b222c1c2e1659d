"""Share links as capabilities (``accounts/shares.py``, ``api/routers/shares.py``), on both
stores: a link reads its model (the latest revision, or the one it is pinned to), a revoked link
and an expired one (the clock moved on) are 404 share-link-gone saying which, a link never
writes, only the owner makes, lists and revokes links, the table keeps no token, and hostile
names travel as text."""

from __future__ import annotations

import copy
import sys
from datetime import UTC, datetime, timedelta
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers
    sys.path.insert(0, str(API_TESTS))

from api_helpers import TEST_HOSTS, fixture_model  # noqa: E402

from bondstudio.accounts import shares  # noqa: E402
from bondstudio.accounts.identity import LOCAL, User
from bondstudio.api import create_app
from bondstudio.api.deps import get_user
from bondstudio.services.problems import ApiError
from bondstudio.settings import Settings
from bondstudio.store import open_store

ANN = User("u-ann", "ann@example.org", "Ann", "student")
BOB = User("u-bob", "bob@example.org", "Bob", "student")
DOC = {"format": "bondstudio-model", "version": 1, "name": "m"}
HOSTILE = "<img src=x onerror=alert(1)>'; DROP TABLE shares; --\u202e\u00e9"


# -- the functions, on both stores ---------------------------------------------------------


@pytest.fixture
def store(store_url):
    s = open_store(store_url)
    shares.migrate_shares(s.tables)
    yield s
    s.close()


def gone(call) -> str:
    with pytest.raises(ApiError) as caught:
        call()
    assert caught.value.status == 404
    assert caught.value.problems[0].code == "share-link-gone", caught.value.problems
    return caught.value.problems[0].message


def test_a_link_opens_its_model_until_revoked(store):
    m, _ = store.create("m", DOC, owner=ANN.id)
    share, token = shares.create_share(store.tables, m, ANN)
    assert len(token) == shares.TOKEN_CHARS and shares.open_share(store.tables, token).model_id == m.id
    assert share.revision is None and share.expires_at is None and share.state() == "open"
    other, other_token = shares.create_share(store.tables, m, ANN, revision=1)
    revoked = shares.revoke_share(store.tables, m.id, share.id)
    assert revoked.revoked_at is not None and revoked.state() == "revoked"
    assert "revoked" in gone(lambda: shares.open_share(store.tables, token))
    assert shares.open_share(store.tables, other_token).id == other.id  # the other link still opens
    again = shares.revoke_share(store.tables, m.id, share.id)  # revoking again changes nothing
    assert again.revoked_at == revoked.revoked_at
    listed = shares.list_shares(store.tables, m.id)
    assert {s.id: s.state() for s in listed} == {share.id: "revoked", other.id: "open"}
    with pytest.raises(ApiError) as caught:  # a link of another model is not this model's to revoke
        n, _ = store.create("n", DOC, owner=ANN.id)
        shares.revoke_share(store.tables, n.id, other.id)
    assert caught.value.status == 404 and caught.value.problems[0].field == "share_id"


def test_a_link_expires_when_its_days_are_over(store):
    m, _ = store.create("m", DOC, owner=ANN.id)
    made = datetime(2030, 1, 1, 12, tzinfo=UTC)
    share, token = shares.create_share(store.tables, m, ANN, expires_in_days=7, now=made)
    assert share.expires_at == "2030-01-08T12:00:00.000000Z"
    almost = made + timedelta(days=7) - timedelta(seconds=1)
    assert shares.open_share(store.tables, token, now=almost).id == share.id
    message = gone(lambda: shares.open_share(store.tables, token, now=made + timedelta(days=7)))
    assert "expired" in message and share.expires_at in message and m.id not in message and "m" != message


def test_the_table_keeps_only_the_tokens_digest(store):
    m, _ = store.create("m", DOC, owner=ANN.id)
    _, token = shares.create_share(store.tables, m, ANN)
    with store.tables.transaction() as tx:
        rows = tx.all("SELECT * FROM shares")
    assert len(rows) == 1 and token not in str(rows)
    assert rows[0]["token_sha256"] == shares.digest(token) and len(rows[0]["token_sha256"]) == 64


def test_unknown_or_malformed_tokens_are_the_plain_404(store):
    for token in ("nope", "x" * 43, "x" * 5000, "'; --", "\x00"):
        with pytest.raises(ApiError) as caught:
            shares.open_share(store.tables, token)
        assert (caught.value.status, caught.value.problems[0].code) == (404, "not-found")


def test_bad_requests_name_their_field(store):
    m, _ = store.create("m", DOC, owner=ANN.id)
    for kwargs, field in (({"revision": 2}, "revision"), ({"expires_in_days": 0}, "expires_in_days")):
        with pytest.raises(ApiError) as caught:
            shares.create_share(store.tables, m, ANN, **kwargs)
        assert caught.value.status == 422 and caught.value.problems[0].field == field


def test_a_model_has_at_most_so_many_open_links(store, monkeypatch):
    monkeypatch.setattr(shares, "MAX_OPEN_SHARES", 3)
    m, _ = store.create("m", DOC, owner=ANN.id)
    made = [shares.create_share(store.tables, m, ANN)[0] for _ in range(3)]
    with pytest.raises(ApiError) as caught:
        shares.create_share(store.tables, m, ANN)
    assert (caught.value.status, caught.value.problems[0].code) == (409, "too-many-shares")
    shares.revoke_share(store.tables, m.id, made[0].id)  # a revoked link counts no more
    shares.create_share(store.tables, m, ANN)


# -- the routes, on both stores ------------------------------------------------------------


class As:
    """Who the app's requests come from (``get_user`` overridden: the sessions are S1's, tested there)."""

    def __init__(self, app):
        self.user: User = ANN
        app.dependency_overrides[get_user] = lambda: self.user


@pytest.fixture
def api(store_url, tmp_path):
    settings = Settings(
        data_dir=tmp_path / "data",
        database_url=store_url,
        models_dir=tmp_path / "no-models",
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=TEST_HOSTS,
        auth="on",
    )
    app = create_app(settings)
    who = As(app)
    with TestClient(app) as client:
        yield client, who


def saved(client, name: str = "mine") -> dict:
    model = copy.deepcopy(fixture_model())
    r = client.post("/api/models", json={"model": model, "name": name})
    assert r.status_code == 201, r.text
    return r.json()


def test_a_link_reads_the_model_read_only_and_never_writes(api):
    client, who = api
    m = saved(client)
    r = client.post(f"/api/models/{m['id']}/shares", json={})
    assert r.status_code == 201, r.text
    link = r.json()
    assert link["url"].endswith("/#shared=" + link["token"]) and link["state"] == "open"
    who.user = BOB  # a stranger: the model itself is a 404, the link opens it
    assert client.get(f"/api/models/{m['id']}").status_code == 404
    opened = client.get(f"/api/shared/{link['token']}")
    assert opened.status_code == 200, opened.text
    assert opened.json()["document"]["elements"] == m["document"]["elements"] and opened.json()["name"] == "mine"
    token = link["token"]
    changed = {"model": fixture_model(), "name": "taken over"}
    for method, path in (
        ("PUT", f"/api/shared/{token}"),
        ("PATCH", f"/api/shared/{token}"),
        ("DELETE", f"/api/shared/{token}"),
        ("POST", f"/api/shared/{token}"),
        ("PUT", f"/api/models/{token}"),
        ("DELETE", f"/api/models/{token}"),
        ("PUT", f"/api/models/{m['id']}"),
        ("PATCH", f"/api/models/{m['id']}"),
        ("DELETE", f"/api/models/{m['id']}"),
        ("POST", f"/api/models/{m['id']}/shares"),
        ("GET", f"/api/models/{m['id']}/shares"),
        ("DELETE", f"/api/models/{m['id']}/shares/{link['id']}"),
    ):
        r = client.request(method, path, json=changed if method in ("PUT", "PATCH", "POST") else None)
        assert r.status_code in (404, 405, 422), (method, path, r.status_code, r.text)
    who.user = ANN
    after = client.get(f"/api/models/{m['id']}").json()
    assert after["name"] == "mine" and after["revision"] == 1
    assert [s["state"] for s in client.get(f"/api/models/{m['id']}/shares").json()] == ["open"]


def test_pinned_links_and_the_latest_revision(api):
    client, _ = api
    m = saved(client)
    pinned = client.post(f"/api/models/{m['id']}/shares", json={"revision": 1}).json()
    latest = client.post(f"/api/models/{m['id']}/shares", json={}).json()
    model = fixture_model()
    model["parameters"]["k"]["value"] = 123.0
    assert client.put(f"/api/models/{m['id']}", json={"model": model}).status_code == 200
    assert client.get(f"/api/shared/{pinned['token']}").json()["opened_revision"] == 1
    second = client.get(f"/api/shared/{latest['token']}").json()
    assert second["opened_revision"] == 2 and second["document"]["parameters"]["k"]["value"] == 123.0
    r = client.post(f"/api/models/{m['id']}/shares", json={"revision": 3})
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "revision"


def test_revoked_and_expired_links_are_gone_and_say_which(api, monkeypatch):
    client, who = api
    m = saved(client)
    revoked = client.post(f"/api/models/{m['id']}/shares", json={}).json()
    expiring = client.post(f"/api/models/{m['id']}/shares", json={"expires_in_days": 1}).json()
    assert expiring["expires_at"] is not None
    r = client.delete(f"/api/models/{m['id']}/shares/{revoked['id']}")
    assert r.status_code == 200 and r.json()["state"] == "revoked"
    who.user = BOB
    r = client.get(f"/api/shared/{revoked['token']}")
    assert r.status_code == 404 and r.json()["detail"][0]["code"] == "share-link-gone"
    assert "revoked" in r.json()["detail"][0]["message"] and "mine" not in r.text and m["id"] not in r.text
    assert client.get(f"/api/shared/{expiring['token']}").status_code == 200
    later = datetime.now(UTC) + timedelta(days=1, minutes=1)
    monkeypatch.setattr(shares, "clock", lambda: later)
    r = client.get(f"/api/shared/{expiring['token']}")
    assert r.status_code == 404 and r.json()["detail"][0]["code"] == "share-link-gone"
    assert "expired" in r.json()["detail"][0]["message"] and m["id"] not in r.text
    who.user = ANN
    states = {s["id"]: s["state"] for s in client.get(f"/api/models/{m['id']}/shares").json()}
    assert states == {revoked["id"]: "revoked", expiring["id"]: "expired"}
    assert all("token" not in s for s in client.get(f"/api/models/{m['id']}/shares").json())


def test_a_deleted_model_shares_nothing_and_restored_shares_again(api):
    client, who = api
    m = saved(client)
    link = client.post(f"/api/models/{m['id']}/shares", json={}).json()
    assert client.delete(f"/api/models/{m['id']}").status_code == 200
    who.user = BOB
    r = client.get(f"/api/shared/{link['token']}")
    assert r.status_code == 404 and r.json()["detail"][0]["code"] == "share-link-gone"
    who.user = ANN
    assert client.post(f"/api/models/{m['id']}/restore").status_code == 200
    assert client.get(f"/api/shared/{link['token']}").status_code == 200


def test_hostile_names_travel_as_text(api):
    client, who = api
    model = fixture_model()
    model["name"] = HOSTILE
    model["description"] = HOSTILE
    r = client.post("/api/models", json={"model": model, "name": HOSTILE})
    assert r.status_code == 201, r.text
    m = r.json()
    link = client.post(f"/api/models/{m['id']}/shares", json={}).json()
    who.user = BOB
    opened = client.get(f"/api/shared/{link['token']}")
    assert opened.status_code == 200 and opened.headers["content-type"].startswith("application/json")
    body = opened.json()
    assert body["name"] == HOSTILE and body["document"]["name"] == HOSTILE
    assert body["document"]["description"] == HOSTILE
    r = client.put(f"/api/models/{m['id']}", json={"model": model})  # a reader through a link: 404
    assert r.status_code == 404 and HOSTILE not in r.text


def test_reads_by_link_are_limited_per_address(api, monkeypatch):
    client, who = api
    m = saved(client)
    link = client.post(f"/api/models/{m['id']}/shares", json={}).json()
    services = client.app.state.services  # type: ignore[attr-defined]
    from bondstudio.services.limits import ClientRate

    services.shared_reads = ClientRate(3, "shared models opened", "SHARED_READS_PER_MINUTE", clock=lambda: 0.0)
    codes = [client.get(f"/api/shared/{link['token']}").status_code for _ in range(4)]
    assert codes == [200, 200, 200, 429]
    r = client.get("/api/shared/unknown-token")
    assert r.status_code == 429 and int(r.headers["Retry-After"]) >= 1  # guesses spend the same bucket


def test_with_accounts_off_the_local_user_shares_as_before(tmp_path):
    settings = Settings(
        data_dir=tmp_path / "data",
        models_dir=tmp_path / "no-models",
        frontend_dir=tmp_path / "no-frontend",
        allowed_hosts=TEST_HOSTS,
        auth="off",
    )
    with TestClient(create_app(settings)) as client:
        m = saved(client)
        assert client.get("/api/models").json()[0]["id"] == m["id"]
        link = client.post(f"/api/models/{m['id']}/shares", json={"expires_in_days": 30}).json()
        assert client.get(f"/api/shared/{link['token']}").json()["id"] == m["id"]
        store = client.app.state.services.store  # type: ignore[attr-defined]
        assert store.get(m["id"]).owner_id is None  # saved with accounts off: no one's
    assert LOCAL.local
