"""Following the teacher live against a real server with accounts on (BONDSTUDIO_AUTH=on): a
teacher's socket and two students' sockets; each student receives the teacher's slider move,
leaving and rejoining gets the latest state, a student's message is refused, a stranger and a
visitor nobody signed in are closed with 1008."""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
from pathlib import Path

import httpx
import pytest
import websockets

API_TESTS = Path(__file__).resolve().parents[1] / "api"
if str(API_TESTS) not in sys.path:  # the API tests' helpers
    sys.path.insert(0, str(API_TESTS))

from api_helpers import ServerProcess, fixture_model  # noqa: E402

PASSWORD = "correct horse battery staple"


def add_teacher(data: Path, email: str, name: str) -> None:
    exe = Path(sys.executable).with_name("bondstudio")
    subprocess.run(
        [str(exe), "users", "--data", str(data), "add", "--role", "teacher", "--name", name, "--password-stdin", email],
        input=PASSWORD + "\n",
        text=True,
        check=True,
        capture_output=True,
    )


class Browser:
    """One person's cookies, with the CSRF header on state-changing requests."""

    def __init__(self, url: str):
        self.http = httpx.Client(base_url=url, timeout=30)
        self.ws_url = url.replace("http://", "ws://")

    def post(self, path: str, body: dict) -> httpx.Response:
        csrf = self.http.cookies.get("bondstudio_csrf")
        return self.http.post(path, json=body, headers={"X-CSRF-Token": csrf} if csrf else {})

    def login(self, email: str) -> None:
        assert self.post("/api/auth/login", {"email": email, "password": PASSWORD}).status_code == 200

    def live(self, class_id: str):
        cookie = "; ".join(f"{k}={v}" for k, v in self.http.cookies.items())
        return websockets.connect(f"{self.ws_url}/api/classes/{class_id}/live", additional_headers={"Cookie": cookie})


async def receive(ws, until: str, timeout: float = 10) -> list[dict]:
    """Messages up to and including the first of type ``until``."""
    got = []
    while True:
        m = json.loads(await asyncio.wait_for(ws.recv(), timeout))
        got.append(m)
        if m["type"] == until:
            return got


def worker(ws) -> str | None:
    return ws.response.headers.get("x-bondstudio-worker")


async def live_elsewhere(browser: Browser, class_id: str, lead, workers: int):
    """A student's socket, on another server process than the teacher's when there are several
    (so the relay goes through the broker across processes)."""
    for _ in range(40):
        ws = await browser.live(class_id)
        if workers == 1 or worker(ws) != worker(lead):
            return ws
        await ws.close()
    raise AssertionError("every connection went to the teacher's process")


@pytest.fixture(scope="module", params=[1, 2], ids=["one-process", "two-workers"])
def school(tmp_path_factory, request):
    data = tmp_path_factory.mktemp("follow") / "data"
    add_teacher(data, "teacher@school.test", "Ms Teacher")
    add_teacher(data, "other@school.test", "Mr Other")
    env = {"BONDSTUDIO_AUTH": "on", "BONDSTUDIO_VIEWER": "0", "BONDSTUDIO_WORKERS": str(request.param)}
    with ServerProcess(data, env=env) as server:
        server.workers = request.param
        teacher = Browser(server.url)
        teacher.login("teacher@school.test")
        made = teacher.post("/api/classes", {"name": "Dynamics <b>B</b>"})
        assert made.status_code == 201, made.text
        klass = made.json()
        students = []
        for name in ("Ann", "Bob", "Eve"):
            s = Browser(server.url)
            body = {
                "code": klass["join_code"],
                "email": f"{name.lower()}@school.test",
                "name": name,
                "password": PASSWORD,
            }
            if name == "Eve":  # Eve is in another class only
                other = Browser(server.url)
                other.login("other@school.test")
                body["code"] = other.post("/api/classes", {"name": "Other"}).json()["join_code"]
            assert s.post("/api/classes/join", body).status_code == 200
            students.append(s)
        yield server, teacher, klass["id"], students


def test_each_student_receives_the_teachers_slider_move_and_rejoining_gets_the_latest(school):
    server, teacher, class_id, (ann, bob, _eve) = school
    model = fixture_model()

    workers = server.workers

    async def main():
        async with teacher.live(class_id) as lead:
            a = await live_elsewhere(ann, class_id, lead, workers)
            b = await live_elsewhere(bob, class_id, lead, workers)
            await lead.send(json.dumps({"type": "open", "model": model, "name": "oscillator"}))
            for s in (a, b):
                got = await receive(s, "open")
                assert got[0]["type"] == "live" and got[0]["teacher"]["name"] == "Ms Teacher"
                assert got[-1]["model"] == model
            await lead.send(json.dumps({"type": "parameters", "values": {"k": 2500.0}}))
            moves = [await receive(s, "parameters") for s in (a, b)]
            # a student cannot publish
            await a.send(json.dumps({"type": "step", "step": 3}))
            refused = await receive(a, "error")
            await lead.send(json.dumps({"type": "step", "step": 2}))
            await receive(b, "step")
            # Ann leaves; the teacher moves on; Ann comes back
            await a.close()
            await lead.send(json.dumps({"type": "parameters", "values": {"k": 3000.0}}))
            await lead.send(json.dumps({"type": "time", "t": 0.75}))
            await receive(b, "time")
            again = await live_elsewhere(ann, class_id, lead, workers)
            rejoined = await receive(again, "time")
            await again.close()
            await lead.send(json.dumps({"type": "end"}))
            ended = await receive(b, "end")
            await b.close()
            return moves, refused, rejoined, ended

    moves, refused, rejoined, ended = asyncio.run(main())
    assert all(m[-1]["values"] == {"k": 2500.0} for m in moves)
    assert refused[-1]["detail"][0]["code"] == "teachers-only"
    assert [m["type"] for m in refused[:-1]] == []  # (her step went nowhere)
    assert [m["type"] for m in rejoined] == ["live", "open", "step", "parameters", "time"]
    assert rejoined[1]["model"] == model and rejoined[2]["step"] == 2
    assert rejoined[3]["values"] == {"k": 3000.0} and rejoined[4]["t"] == 0.75
    assert ended[-1]["type"] == "end"


def test_a_stranger_and_a_visitor_are_refused(school):
    server, _teacher, class_id, (_ann, _bob, eve) = school

    async def refused(browser: Browser) -> tuple[int | None, str]:
        async with browser.live(class_id) as ws:
            with pytest.raises(websockets.ConnectionClosed):
                await asyncio.wait_for(ws.recv(), 10)
            assert ws.close_code is not None
            return ws.close_code, ws.close_reason or ""

    code, reason = asyncio.run(refused(eve))
    assert code == 1008 and "not-in-class" in reason
    visitor = Browser(server.url)  # nobody signed in
    try:
        code, reason = asyncio.run(refused(visitor))
        assert code == 1008
    except websockets.InvalidStatus as exc:  # (the gate may refuse the handshake itself)
        assert exc.response.status_code in (401, 403)
