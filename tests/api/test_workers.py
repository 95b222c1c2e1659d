"""``bondstudio serve --workers 2``: a real server of two worker processes (SQLite, then
PostgreSQL), and every stateful flow reached from either worker.

A browser's requests land on any worker (they share one listening socket): each test pins one
HTTP connection to each worker (``X-BondStudio-Worker`` names the answering process; a
keep-alive connection stays with the process that accepted it) and drives one flow across both:
a 3D view's result posted on one and its socket and state read through the other; a study, a
Monte Carlo study and a fit started on one and polled, followed and stopped on the other.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import httpx
import pytest
import websockets.sync.client
from api_helpers import ServerProcess, fixture_model

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "viewer"))  # the viser test client

from viser_client import ViserTestClient  # noqa: E402

WORKER = "x-bondstudio-worker"


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def server(request, tmp_path_factory):
    env = {"BONDSTUDIO_WORKERS": "2", "BONDSTUDIO_STUDY_WORKERS": "1"}
    if request.param == "postgres":
        cluster = request.getfixturevalue("pg_cluster")
        url = cluster.new_database()
        env["BONDSTUDIO_DATABASE_URL"] = url
    folder = tmp_path_factory.mktemp(f"workers-{request.param}")
    srv = ServerProcess(folder / "data", env=env).start(timeout=180)
    yield srv
    srv.stop()
    if request.param == "postgres":
        cluster.drop_database(url)


@pytest.fixture(scope="module")
def workers(server):
    """One HTTP client per worker process, by pid (each a keep-alive connection to it)."""
    clients: dict[str, httpx.Client] = {}
    deadline = time.monotonic() + 120  # the second worker may still be starting
    while len(clients) < 2 and time.monotonic() < deadline:
        client = httpx.Client(base_url=server.url, timeout=60)
        pid = client.get("/api/health").headers[WORKER]
        if pid in clients:
            client.close()
            time.sleep(0.05)
        else:
            clients[pid] = client
    assert len(clients) == 2, "every connection for 2 minutes reached one worker"
    yield list(clients.values())
    for c in clients.values():
        c.close()


def _pid(response: httpx.Response) -> str:
    return response.headers[WORKER]


def test_requests_spread_over_both_workers(server, workers):
    a, b = workers
    assert _pid(a.get("/api/health")) != _pid(b.get("/api/health"))
    # a connection stays with its worker (what the other tests rely on)
    assert {_pid(a.get("/api/elements")) for _ in range(5)} == {_pid(a.get("/api/health"))}
    # fresh connections reach both
    seen = set()
    for _ in range(60):
        with httpx.Client(base_url=server.url) as c:
            seen.add(_pid(c.get("/api/health")))
        if len(seen) == 2:
            break
    assert len(seen) == 2


def test_a_model_saved_on_one_worker_opens_on_the_other(workers):
    a, b = workers
    r = a.post("/api/models", json={"name": "shared", "model": fixture_model()})
    assert r.status_code == 201, r.text
    model_id = r.json()["id"]
    r = b.get(f"/api/models/{model_id}")
    assert r.status_code == 200 and r.json()["name"] == "shared"


# -- the 3D view --------------------------------------------------------------------------------


def _tube() -> dict:
    return json.loads((ROOT / "models" / "string_tube_unlike.json").read_text())


def test_a_3d_result_posted_on_one_worker_reaches_the_socket_and_the_other(server, workers):
    a, b = workers
    session = "tab-" + "a1" * 16
    with ViserTestClient(server.url.replace("http://", "ws://") + "/viser", session) as viser:
        viser.wait_for(lambda c: c.storage_requests, what="the session question")
        r = a.post(f"/api/viewer/{session}/result", json={"model": _tube()})
        assert r.status_code == 200, r.text
        assert r.json()["clients"] == 1 and r.json()["frames"] == 401
        viser.wait_for(lambda c: "/bs/links/index" in c.wxyz, what="the scene on the socket")
        # the other worker sees the same session, with the socket's browser in it
        state = b.get(f"/api/viewer/{session}")
        assert state.status_code == 200 and state.json()["clients"] == 1 and state.json()["frames"] == 401
        # scrubbing on the other worker moves the same session
        r = b.post(f"/api/viewer/{session}/time", json={"time": 1.25})
        assert r.status_code == 200 and abs(r.json()["time"] - 1.25) < 1e-9
        assert abs(a.get(f"/api/viewer/{session}").json()["time"] - 1.25) < 1e-9
        # a new result through the other worker redraws the socket's scene (a new revision)
        before = a.get(f"/api/viewer/{session}").json()["revision"]
        r = b.post(f"/api/viewer/{session}/result", json={"model": _tube(), "parameters": {"Ks1": 2000}})
        assert r.status_code == 200 and r.json()["revision"] == before + 1
        # the event stream through either worker
        with a.stream("GET", f"/api/viewer/{session}/events") as events:
            line = next(line for line in events.iter_lines() if line.startswith("data:"))
        assert json.loads(line[5:])["revision"] == before + 1
    # the page and its files come through either worker, with the 3D view's own policy
    for c in (a, b):
        page = c.get("/viser/?session=x")
        assert page.status_code == 200 and "wasm-unsafe-eval" in page.headers["content-security-policy"]
    # a socket from another site's page is refused as with one worker
    with pytest.raises(websockets.InvalidStatus):
        websockets.sync.client.connect(
            server.url.replace("http://", "ws://") + "/viser", origin="http://evil.example", open_timeout=10
        )
