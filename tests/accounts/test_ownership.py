"""Owned models on a real server with accounts on (BONDSTUDIO_AUTH=on): two students and a
teacher, signed in through POST /api/auth/login. Every route whose path takes a saved model's id
(found by walking the app's routes, so a new one is tried without being listed here) is tried by
a stranger (no read, no write: the 404 of an unknown id) and by a class member who may read the
model (reads answer, writes are 403 not-owner naming the model); the owner's model is unchanged
afterwards (name, revisions, document, share links), and the owner may do each of them."""

from __future__ import annotations

import copy
import re
import sys
from pathlib import Path

import httpx
import pytest
from fastapi.routing import APIRoute, iter_route_contexts

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers
    sys.path.insert(0, str(API_TESTS))

from api_helpers import TEST_HOSTS, ServerProcess, fixture_model  # noqa: E402

from bondstudio.accounts import classes as cl  # noqa: E402
from bondstudio.accounts.shares import migrate_shares  # noqa: E402
from bondstudio.accounts.users import create_user, migrate_accounts  # noqa: E402
from bondstudio.api import create_app  # noqa: E402
from bondstudio.settings import Settings  # noqa: E402
from bondstudio.store import open_store  # noqa: E402

PASSWORD = "correct horse battery staple"
#: The routes that only read a model: a class member may call them. Every other route taking a
#: model id writes (or is the owner's only, as the list of share links is).
READS = {"open_model", "list_revisions", "open_revision"}
#: A valid body for each route that takes one (so that a refusal is the policy's, never a 422).
BODIES = {
    "save_model": lambda: {"model": fixture_model(), "name": "taken over"},
    "rename_model": lambda: {"name": "taken over"},
    "create_share": lambda: {},
}


def _walk(tmp: Path) -> list[tuple[str, str, str]]:
    """(method, path, route name) of every HTTP route whose path holds ``{model_id}``, read from
    an app made for the purpose (on a store of its own)."""
    app = create_app(Settings(data_dir=tmp, frontend_dir=tmp / "no-frontend", allowed_hosts=TEST_HOSTS))
    found = []
    for context in iter_route_contexts(app.routes):  # (included routers' routes, with their prefixes)
        route = context.original_route
        if isinstance(route, APIRoute) and "{model_id}" in context.path:
            for method in sorted(set(context.methods or ()) - {"HEAD", "OPTIONS"}):
                found.append((method, context.path, route.name))
    app.state.services.store.close()
    return found


#: Filled by the ``world`` fixture.
ROUTES: list[tuple[str, str, str]] = []


class Person:
    """A signed-in browser: its cookies, and the CSRF token it echoes on every write."""

    def __init__(self, url: str, email: str):
        self.http = httpx.Client(base_url=url, timeout=30)
        r = self.http.post("/api/auth/login", json={"email": email, "password": PASSWORD})
        assert r.status_code == 200, r.text
        self.csrf = r.json()["csrf"]
        self.id = r.json()["user"]["id"]

    def call(self, method: str, path: str, body=None) -> httpx.Response:
        headers = {} if method == "GET" else {"X-CSRF-Token": self.csrf}
        return self.http.request(method, path, json=body, headers=headers)

    def save(self, name: str) -> dict:
        r = self.call("POST", "/api/models", {"model": fixture_model(), "name": name})
        assert r.status_code == 201, r.text
        return r.json()

    def share(self, model_id: str) -> dict:
        r = self.call("POST", f"/api/models/{model_id}/shares", {})
        assert r.status_code == 201, r.text
        return r.json()


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    """The server, Ann and Bob (students), the teacher, and the class Ann is in."""
    root = tmp_path_factory.mktemp("ownership")
    ROUTES[:] = _walk(root / "routes")
    data = root / "data"
    store = open_store(f"sqlite:///{data}/bondstudio.sqlite")
    t = store.tables
    migrate_accounts(t)
    cl.migrate_classes(t)
    migrate_shares(t)
    ann = create_user(t, "ann@example.org", "Ann", PASSWORD, "student")
    create_user(t, "bob@example.org", "Bob", PASSWORD, "student")
    teacher = create_user(t, "teacher@example.org", "Teacher", PASSWORD, "teacher")
    klass = cl.create_class(t, teacher, "Physics 1")
    cl.join_class(t, klass.join_code, ann)
    store.close()
    with ServerProcess(data, env={"BONDSTUDIO_AUTH": "on"}) as server:
        people = {k: Person(server.url, f"{k}@example.org") for k in ("ann", "bob", "teacher")}
        store = open_store(f"sqlite:///{data}/bondstudio.sqlite")  # (the classes' rows, beside the server)
        yield {"server": server, "store": store, "class": klass, "teacher_user": teacher, **people}
        store.close()
        for p in people.values():
            p.http.close()


def fill(path: str, model_id: str, share_id: str) -> str:
    path = path.replace("{model_id}", model_id).replace("{number}", "1").replace("{share_id}", share_id)
    return re.sub(r"\{[^}]+\}", "x", path)


def snapshot(owner: Person, model_id: str) -> dict:
    """All of a model its owner can see: its latest revision, every revision, its share links."""
    opened = owner.call("GET", f"/api/models/{model_id}")
    assert opened.status_code == 200, opened.text
    revisions = owner.call("GET", f"/api/models/{model_id}/revisions").json()
    links = owner.call("GET", f"/api/models/{model_id}/shares").json()
    return {"model": opened.json(), "revisions": revisions, "shares": links}


def test_the_walk_finds_the_model_routes(world):
    names = {name for _, _, name in ROUTES}
    assert len(ROUTES) >= 10, ROUTES
    assert READS | {"save_model", "rename_model", "delete_model", "restore_model"} <= names
    assert {"create_share", "list_shares", "revoke_share"} <= names


def test_a_stranger_can_neither_read_nor_write_anothers_model(world):
    ann, bob, teacher = world["ann"], world["bob"], world["teacher"]
    mine = ann.save("Ann's own")
    link = ann.share(mine["id"])
    trashed = ann.save("Ann's trashed")
    assert ann.call("DELETE", f"/api/models/{trashed['id']}").status_code == 200
    before = snapshot(ann, mine["id"])
    unknown = bob.call("GET", "/api/models/0123456789abcdef").json()["detail"][0]
    for stranger in (bob, teacher):  # a teacher is a stranger to a student's own model
        for target in (mine["id"], trashed["id"]):
            for method, path, name in ROUTES:
                body = BODIES[name]() if name in BODIES else None
                r = stranger.call(method, fill(path, target, link["id"]), body)
                assert r.status_code == 404, (name, method, path, r.status_code, r.text)
                problem = r.json()["detail"][0]
                assert problem["code"] == "not-found", (name, problem)
                if "{share_id}" not in path:  # word for word an id that does not exist
                    assert problem["message"] == unknown["message"].replace("0123456789abcdef", target)
                assert "Ann" not in r.text
    assert snapshot(ann, mine["id"]) == before
    listed = bob.call("GET", "/api/models")
    assert [m["id"] for m in listed.json()] == [] and listed.headers["X-Total-Count"] == "0"
    assert bob.call("GET", "/api/models?deleted=true").json() == []
    own = ann.call("GET", "/api/models").json()
    assert mine["id"] in [m["id"] for m in own] and trashed["id"] not in [m["id"] for m in own]
    assert [m["id"] for m in ann.call("GET", "/api/models?deleted=true").json()] == [trashed["id"]]


def test_a_class_member_reads_an_assigned_model_and_never_writes_it(world):
    ann, bob, teacher = world["ann"], world["bob"], world["teacher"]
    lesson = teacher.save("The teacher's lesson")
    link = teacher.share(lesson["id"])
    cl.assign(
        world["store"].tables,
        world["class"].id,
        world["teacher_user"],
        model_id=lesson["id"],
        revision=1,
        kind="model",
        title="look",
    )
    before = snapshot(teacher, lesson["id"])
    for method, path, name in ROUTES:
        body = BODIES[name]() if name in BODIES else None
        r = ann.call(method, fill(path, lesson["id"], link["id"]), body)
        if name in READS:
            assert r.status_code == 200, (name, r.text)
            continue
        assert r.status_code == 403, (name, method, path, r.status_code, r.text)
        problem = r.json()["detail"][0]
        assert problem["code"] == "not-owner" and "The teacher's lesson" in problem["message"], problem
        assert "copy" in problem["hint"]
        r = bob.call(method, fill(path, lesson["id"], link["id"]), body)  # not in the class
        assert r.status_code == 404, (name, r.text)
    assert snapshot(teacher, lesson["id"]) == before
    assert lesson["id"] not in [m["id"] for m in ann.call("GET", "/api/models").json()]  # not hers to list
    copy_of = ann.call("POST", "/api/models", {"model": before["model"]["document"], "name": "my copy"})
    assert copy_of.status_code == 201  # taking a copy: a model of her own, which she may change
    assert ann.call("PATCH", f"/api/models/{copy_of.json()['id']}", {"name": "mine now"}).status_code == 200
    assert snapshot(teacher, lesson["id"]) == before


def test_the_owner_may_do_each_of_them(world):
    """Each route with the bodies above works for the owner: the refusals above are the
    policy's, not a malformed request's."""
    ann = world["ann"]
    for method, path, name in ROUTES:
        m = ann.save(f"for {name}")
        link = ann.share(m["id"])
        if name == "restore_model":
            assert ann.call("DELETE", f"/api/models/{m['id']}").status_code == 200
        body = BODIES[name]() if name in BODIES else None
        r = ann.call(method, fill(path, m["id"], link["id"]), copy.deepcopy(body))
        assert 200 <= r.status_code < 300, (name, r.status_code, r.text)


def test_nobody_signed_in_reaches_no_model_but_a_link_opens_one(world):
    ann = world["ann"]
    m = ann.save("linked")
    link = ann.share(m["id"])
    anonymous = httpx.Client(base_url=world["server"].url, timeout=30)
    try:
        for method, path, name in ROUTES:
            r = anonymous.request(
                method, fill(path, m["id"], link["id"]), json=BODIES[name]() if name in BODIES else None
            )
            assert r.status_code == 401, (name, r.text)
        assert anonymous.get("/api/models").status_code == 401
        opened = anonymous.get(f"/api/shared/{link['token']}")
        assert opened.status_code == 200 and opened.json()["name"] == "linked"
        assert anonymous.put(f"/api/shared/{link['token']}", json={"model": fixture_model()}).status_code in (401, 405)
    finally:
        anonymous.close()
