"""Classes through a real server with accounts on (BONDSTUDIO_AUTH=on): a teacher signs in,
makes a class and assigns an exercise; a student joins with the code (making their account), and
the teacher's dashboard socket receives the student's graded submission (the delay printed).
Also: a join code lets one into that class only, a renewed code stops the old one, guessing codes
is refused, students cannot assign or see the dashboard, and a verdict sent by the client is
refused."""

from __future__ import annotations

import asyncio
import json
import sys
import time
from pathlib import Path

import httpx
import pytest
import websockets

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers
    sys.path.insert(0, str(API_TESTS))

from api_helpers import ServerProcess  # noqa: E402

import bondstudio as bs  # noqa: E402
from bondstudio.accounts.users import create_user, migrate_accounts  # noqa: E402
from bondstudio.settings import Settings  # noqa: E402
from bondstudio.store import open_store  # noqa: E402

MODELS = Path(__file__).resolve().parents[2] / "models"
PASSWORD = "a long enough password 19"


def tube() -> dict:
    return json.loads((MODELS / "string_tube_unlike.json").read_text())


def scap_strokes() -> dict[str, str]:
    return dict(bs.analyze(bs.load_document(MODELS / "string_tube_unlike.json")).causality)


class Browser:
    """One person's cookies, sending the CSRF token as the editor does."""

    def __init__(self, url: str):
        self.url = url
        self.http = httpx.Client(base_url=url, timeout=30)

    def send(self, method: str, path: str, body: dict | None = None, csrf: bool = True) -> httpx.Response:
        headers = {}
        token = self.http.cookies.get("bondstudio_csrf")
        if csrf and token:
            headers["X-CSRF-Token"] = token
        return self.http.request(method, path, json=body, headers=headers)

    def login(self, email: str) -> None:
        r = self.send("POST", "/api/auth/login", {"email": email, "password": PASSWORD})
        assert r.status_code == 200, r.text

    def cookie_header(self) -> str:
        return "; ".join(f"{k}={v}" for k, v in self.http.cookies.items())


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    data = tmp_path_factory.mktemp("classes") / "data"
    settings = Settings(data_dir=data)
    store = open_store(settings.store_url)
    migrate_accounts(store.tables)
    create_user(store.tables, "teacher@example.org", "Ms Teacher", PASSWORD, "teacher")
    create_user(store.tables, "other@example.org", "Mr Other", PASSWORD, "teacher")
    store.close()
    with ServerProcess(data, env={"BONDSTUDIO_AUTH": "on"}) as s:
        yield s


@pytest.fixture(scope="module")
def teacher(server):
    b = Browser(server.url)
    b.login("teacher@example.org")
    return b


def new_class(teacher: Browser, name: str = "Dynamics 1") -> dict:
    r = teacher.send("POST", "/api/classes", {"name": name})
    assert r.status_code == 201, r.text
    return r.json()


def new_exercise(teacher: Browser, klass: dict) -> dict:
    saved = teacher.send("POST", "/api/models", {"model": tube(), "name": "tube"})
    assert saved.status_code == 201, saved.text
    r = teacher.send(
        "POST",
        f"/api/classes/{klass['id']}/assignments",
        {"model_id": saved.json()["id"], "kind": "exercise", "title": "Strokes on the tube <i>"},
    )
    assert r.status_code == 201, r.text
    return r.json()


def join_new_student(server, code: str, email: str, name: str = "Ann") -> tuple[Browser, httpx.Response]:
    b = Browser(server.url)
    r = b.send("POST", "/api/classes/join", {"code": code, "email": email, "name": name, "password": PASSWORD})
    return b, r


def test_a_students_submission_reaches_the_teachers_dashboard_socket(server, teacher):
    klass = new_class(teacher)
    exercise = new_exercise(teacher, klass)
    student, r = join_new_student(server, klass["join_code"], "ann@example.org")
    assert r.status_code == 200, r.text
    assert r.json()["id"] == klass["id"] and r.json()["role"] == "student" and r.json()["join_code"] is None
    assert student.send("GET", "/api/auth/me").json()["user"]["role"] == "student"
    wrong = scap_strokes()
    wrong["b3"] = "to" if wrong["b3"] == "from" else "from"
    ws_url = server.url.replace("http", "ws") + f"/api/classes/{klass['id']}/dashboard/live"

    async def watch() -> tuple[dict, dict, float]:
        async with websockets.connect(
            ws_url, additional_headers={"Cookie": teacher.cookie_header(), "Origin": server.url}
        ) as ws:
            snapshot = json.loads(await asyncio.wait_for(ws.recv(), 10))
            sent = time.perf_counter()
            answer = await asyncio.to_thread(
                student.send,
                "POST",
                f"/api/assignments/{exercise['id']}/submissions",
                {"strokes": wrong, "seconds": 42},
            )
            assert answer.status_code == 201, answer.text
            change = json.loads(await asyncio.wait_for(ws.recv(), 10))  # generous: the delay is printed
            return snapshot, change, time.perf_counter() - sent

    snapshot, change, delay = asyncio.run(watch())
    print(f"\ndashboard socket: the submission arrived {delay * 1000:.0f} ms after the student's check was sent")
    (ex,) = snapshot["dashboard"]["exercises"]
    assert [s["status"] for s in ex["students"]] == ["not-started"]
    assert change["type"] == "change" and change["change"]["type"] == "submission"
    (ex,) = change["dashboard"]["exercises"]
    (ann,) = ex["students"]
    assert ann["name"] == "Ann" and ann["status"] == "stuck" and ann["bond"] == "b3" and ann["attempts"] == 1
    assert "1-junction wA" in ann["reason"] and ann["seconds"] == 42
    assert ex["common_wrong"]["bond"] == "b3" and ex["common_wrong"]["students"] == 1
    assert ex["title"] == "Strokes on the tube <i>"
    # the right answer: done, graded by the server
    r = student.send(
        "POST", f"/api/assignments/{exercise['id']}/submissions", {"strokes": scap_strokes(), "seconds": 70}
    )
    assert r.status_code == 201 and r.json()["result"]["done"] is True
    board = teacher.send("GET", f"/api/classes/{klass['id']}/dashboard").json()
    assert board["exercises"][0]["students"][0]["status"] == "done"


def test_the_client_cannot_send_its_own_verdict(server, teacher):
    klass = new_class(teacher)
    exercise = new_exercise(teacher, klass)
    student, _ = join_new_student(server, klass["join_code"], "cheat@example.org", "Cheat")
    r = student.send(
        "POST",
        f"/api/assignments/{exercise['id']}/submissions",
        {"strokes": {}, "seconds": 1, "result": {"done": True}},
    )
    assert r.status_code == 422 and r.json()["detail"][0]["field"].startswith("result")
    r = student.send("POST", f"/api/assignments/{exercise['id']}/submissions", {"strokes": {}, "seconds": 1})
    assert r.status_code == 201 and r.json()["result"]["done"] is False
    r = student.send(
        "POST", f"/api/assignments/{exercise['id']}/submissions", {"strokes": {"b999": "to"}, "seconds": 1}
    )
    assert r.status_code == 422 and r.json()["detail"][0]["field"] == "strokes.b999"


def test_a_code_lets_one_into_that_class_only_and_a_renewed_code_stops_the_old(server, teacher):
    first, second = new_class(teacher, "A"), new_class(teacher, "B")
    new_exercise(teacher, second)
    student, r = join_new_student(server, first["join_code"], "bob@example.org", "Bob")
    assert r.status_code == 200
    assert [c["id"] for c in student.send("GET", "/api/classes").json()["classes"]] == [first["id"]]
    assert student.send("GET", f"/api/classes/{second['id']}").status_code == 404
    assert student.send("GET", f"/api/classes/{second['id']}/assignments").status_code == 404
    renewed = teacher.send("POST", f"/api/classes/{first['id']}/join-code").json()
    assert renewed["join_code"] != first["join_code"]
    late, r = join_new_student(server, first["join_code"], "late@example.org", "Late")
    assert r.status_code == 404 and r.json()["detail"][0]["code"] == "bad-join-code"
    assert late.send("GET", "/api/auth/me").json()["user"] is None  # no account was made for a wrong code
    _, r = join_new_student(server, renewed["join_code"], "late@example.org", "Late")
    assert r.status_code == 200 and r.json()["id"] == first["id"]


def test_students_cannot_assign_renew_or_see_the_dashboard(server, teacher):
    klass = new_class(teacher)
    exercise = new_exercise(teacher, klass)
    student, _ = join_new_student(server, klass["join_code"], "carl@example.org", "Carl")
    cid = klass["id"]
    for method, path, body in (
        ("POST", f"/api/classes/{cid}/assignments", {"model_id": exercise["model_id"], "kind": "model", "title": "x"}),
        ("POST", f"/api/classes/{cid}/join-code", None),
        ("GET", f"/api/classes/{cid}/dashboard", None),
        ("GET", f"/api/classes/{cid}/members", None),
    ):
        r = student.send(method, path, body)
        assert r.status_code == 403 and r.json()["detail"][0]["code"] == "teachers-only", (path, r.text)
    assert student.send("POST", "/api/classes", {"name": "mine"}).status_code == 403
    # without the CSRF token a change is refused
    r = student.send(
        "POST", f"/api/assignments/{exercise['id']}/submissions", {"strokes": {}, "seconds": 1}, csrf=False
    )
    assert r.status_code == 403 and r.json()["detail"][0]["code"] == "csrf"
    # the student reads the assigned model through the class
    opened = student.send("GET", f"/api/assignments/{exercise['id']}")
    assert opened.status_code == 200 and opened.json()["document"]["bonds"]
    # another teacher does not see the class, and the student's socket is refused
    other = Browser(server.url)
    other.login("other@example.org")
    assert other.send("GET", f"/api/classes/{cid}/dashboard").status_code == 404
    # and may not assign the first teacher's model to a class of their own (a model they cannot
    # even read: 404); a student of the class, who reads it, may not assign it either (403)
    theirs = new_class(other, "Theirs")
    body = {"model_id": exercise["model_id"], "kind": "exercise", "title": "not mine"}
    r = other.send("POST", f"/api/classes/{theirs['id']}/assignments", body)
    assert r.status_code == 404 and r.json()["detail"][0]["code"] == "not-found"
    # a model of the first teacher's in the trash: still the plain not-found to the other teacher
    # (not model-deleted, which would tell them the id exists); its owner is told it is deleted
    binned = teacher.send("POST", "/api/models", {"model": tube(), "name": "binned"}).json()["id"]
    assert teacher.send("DELETE", f"/api/models/{binned}").status_code == 200
    body_binned = {"model_id": binned, "kind": "model", "title": "gone"}
    r = other.send("POST", f"/api/classes/{theirs['id']}/assignments", body_binned)
    assert r.status_code == 404 and r.json()["detail"][0]["code"] == "not-found", r.text
    r = teacher.send("POST", f"/api/classes/{cid}/assignments", body_binned)
    assert r.status_code == 404 and r.json()["detail"][0]["code"] == "model-deleted", r.text
    assert student.send("GET", f"/api/models/{exercise['model_id']}").status_code == 200
    assert student.send("PUT", f"/api/models/{exercise['model_id']}", {"model": tube()}).status_code == 403

    async def refused() -> int:
        url = server.url.replace("http", "ws") + f"/api/classes/{cid}/dashboard/live"
        try:
            async with websockets.connect(
                url, additional_headers={"Cookie": student.cookie_header(), "Origin": server.url}
            ) as ws:
                await asyncio.wait_for(ws.recv(), 10)
        except websockets.ConnectionClosed as exc:
            return exc.rcvd.code if exc.rcvd else -1
        except websockets.InvalidStatus as exc:
            return exc.response.status_code
        return 0

    assert asyncio.run(refused()) in (1008, 403)


def test_guessing_join_codes_is_refused_before_the_code_is_read(tmp_path):
    data = tmp_path / "data"
    settings = Settings(data_dir=data)
    store = open_store(settings.store_url)
    migrate_accounts(store.tables)
    create_user(store.tables, "teacher@example.org", "Ms Teacher", PASSWORD, "teacher")
    store.close()
    with ServerProcess(data, env={"BONDSTUDIO_AUTH": "on"}) as server:  # its own: the allowance is per address
        teacher = Browser(server.url)
        teacher.login("teacher@example.org")
        klass = new_class(teacher)
        guesser = Browser(server.url)
        answers = []
        for _ in range(12):
            r = guesser.send(
                "POST", "/api/classes/join", {"code": "ZZZZZZZZ", "email": "g@example.org", "password": PASSWORD}
            )
            answers.append(r.status_code)
        assert answers[:10] == [404] * 10 and answers[10:] == [429, 429]
        assert int(r.headers["Retry-After"]) >= 1
        # the right code is refused too while the allowance is spent: a guess tells nothing
        body = {"code": klass["join_code"], "email": "g@example.org", "password": PASSWORD}
        assert guesser.send("POST", "/api/classes/join", body).status_code == 429


def test_strokes_on_bonds_the_model_has_not_are_refused_naming_them_and_nothing_is_saved(server, teacher):
    # The editor sends exactly the assigned revision's bonds: strokes on others mean another model
    # is open, so the whole submission is refused, naming them (never saved with them, nor graded on fewer).
    klass = new_class(teacher, "Strokes")
    exercise = new_exercise(teacher, klass)
    student, _ = join_new_student(server, klass["join_code"], "many@example.org", "Many")
    right = scap_strokes()
    junk = {f"x{i:05d}": "to" for i in range(100_000 - len(right))}  # (100,000 in all, as many as may be sent)
    path = f"/api/assignments/{exercise['id']}/submissions"
    r = student.send("POST", path, {"strokes": {**right, **junk}, "seconds": 5})
    assert r.status_code == 422, r.text
    problem = r.json()["detail"][0]
    assert problem["code"] == "unknown-bond" and problem["field"] == "strokes.x00000"
    assert problem["bonds"] == [f"x{i:05d}" for i in range(50)]
    assert f"no bonds x00000, x00001, x00002, x00003, x00004 and {len(junk) - 5} more" in problem["message"]
    r = student.send("POST", path, {"strokes": {**right, "b999": None}, "seconds": 5})
    assert r.status_code == 422 and r.json()["detail"][0]["message"] == "the model has no bond b999"
    board = teacher.send("GET", f"/api/classes/{klass['id']}/dashboard").json()
    row = board["exercises"][0]["students"][0]
    assert row["status"] == "not-started" and row["attempts"] == 0
    # the model's own bonds: graded and saved
    r = student.send("POST", path, {"strokes": right, "seconds": 6})
    assert r.status_code == 201 and r.json()["result"]["done"] is True
    row = teacher.send("GET", f"/api/classes/{klass['id']}/dashboard").json()["exercises"][0]["students"][0]
    assert row["status"] == "done" and row["attempts"] == 1
