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
import threading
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


class Worker:
    """HTTP requests to one worker process: before each, the connection is checked to reach it
    (uvicorn closes a keep-alive connection idle for 5 s; the next one may reach the other)."""

    def __init__(self, url: str, pid: str, client: httpx.Client):
        self.url, self.pid, self.client = url, pid, client

    def _pin(self) -> httpx.Client:
        for _ in range(400):
            if _pid(self.client.get("/api/health")) == self.pid:
                return self.client
            self.client.close()
            self.client = httpx.Client(base_url=self.url, timeout=60)
        raise AssertionError(f"no connection reached worker {self.pid}")

    def _checked(self, response: httpx.Response) -> httpx.Response:
        assert _pid(response) == self.pid, "answered by another worker"
        return response

    def get(self, url: str, **kw) -> httpx.Response:
        return self._checked(self._pin().get(url, **kw))

    def post(self, url: str, **kw) -> httpx.Response:
        return self._checked(self._pin().post(url, **kw))

    def delete(self, url: str, **kw) -> httpx.Response:
        return self._checked(self._pin().delete(url, **kw))

    def stream(self, method: str, url: str, **kw):
        return self._pin().stream(method, url, **kw)


def pin_workers(server) -> list[Worker]:
    """One :class:`Worker` per worker process of ``server`` (2)."""
    clients: dict[str, httpx.Client] = {}
    deadline = time.monotonic() + 120  # the second worker may still be starting
    while len(clients) < 2 and time.monotonic() < deadline:
        client = httpx.Client(base_url=server.url, timeout=60)
        pid = _pid(client.get("/api/health"))
        if pid in clients:
            client.close()
            time.sleep(0.05)
        else:
            clients[pid] = client
    assert len(clients) == 2, "every connection for 2 minutes reached one worker"
    return [Worker(server.url, pid, c) for pid, c in clients.items()]


@pytest.fixture(scope="module")
def workers(server):
    pinned = pin_workers(server)
    yield pinned
    for w in pinned:
        w.client.close()


def _pid(response: httpx.Response) -> str:
    return response.headers[WORKER]


def test_requests_spread_over_both_workers(server, workers):
    a, b = workers
    assert _pid(a.get("/api/health")) != _pid(b.get("/api/health"))
    # a busy connection stays with its worker (what the other tests rely on)
    assert {_pid(a.client.get("/api/elements")) for _ in range(5)} == {a.pid}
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


# -- studies, Monte Carlo studies and fits -------------------------------------------------------

from test_api_fits import body as fit_body  # noqa: E402
from test_api_fits import slow as slow_fit  # noqa: E402
from test_api_montecarlo import body as montecarlo_body  # noqa: E402
from test_api_power_study import study_body  # noqa: E402

LONG = [{"parameter": "KP", "start": 1.0, "stop": 50.0, "count": 200}]


def long_study() -> dict:
    """A study still running when the next request arrives: 200 runs, each 10 times the model's
    2 s (all 200 runs of 2 s came back before a stop sent at once, once the integrators got
    faster)."""
    body = study_body(LONG, points=201)
    body["settings"]["t_end"] = 20.0
    return body


def _wait(client: httpx.Client, url: str, timeout: float = 240) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        body = client.get(url).json()
        if body["status"] in ("done", "failed", "cancelled"):
            return body
        time.sleep(0.1)
    raise AssertionError(f"{url} did not finish in {timeout} s")


def _follow_elsewhere(server, path: str, owner: str) -> list[dict]:
    """The progress socket of ``path``, opened until a worker other than ``owner`` accepts it,
    read to its end."""
    url = server.url.replace("http://", "ws://") + path
    for _ in range(100):
        ws = websockets.sync.client.connect(url, open_timeout=30)
        if ws.response is not None and ws.response.headers.get(WORKER) != owner:
            break
        ws.close()
    else:
        raise AssertionError("100 sockets all reached the owner")
    messages = []
    with ws:
        for raw in ws:
            messages.append(json.loads(raw))
    return messages


def _other(workers, response: httpx.Response) -> tuple[Worker, Worker]:
    """(the worker that answered ``response``, the other one)."""
    a, b = workers
    return (a, b) if a.pid == _pid(response) else (b, a)


def test_a_study_started_on_one_worker_is_polled_and_followed_on_the_other(server, workers):
    axes = [{"parameter": "KP", "start": 1.0, "stop": 100.0, "count": 8, "spacing": "log"}]
    r = workers[0].post("/api/studies", json=study_body(axes, {"kind": "energy_dissipated"}))
    assert r.status_code == 202, r.text
    study = r.json()
    owner, other = _other(workers, r)
    # the other worker knows it at once
    seen = other.get(f"/api/studies/{study['id']}")
    assert seen.status_code == 200 and seen.json()["total"] == 8 and _pid(seen) != _pid(r)
    messages = _follow_elsewhere(server, study["progress"], _pid(r))
    assert messages[-1]["type"] == "finished" and messages[-1]["status"] == "done"
    assert all(m["type"] == "progress" and m["result"] is None for m in messages[:-1])
    done = [m["done"] for m in messages]
    assert done == sorted(done) and done[-1] == 8
    # the result read on the other worker is the owner's
    theirs, mine = other.get(f"/api/studies/{study['id']}").json(), owner.get(f"/api/studies/{study['id']}").json()
    assert theirs["result"] == mine["result"] == messages[-1]["result"]
    assert len(theirs["result"]["values"]) == 8 and theirs["result"]["failures"] == []
    # a Monte Carlo id is not a grid's on the other worker either
    assert other.get(f"/api/montecarlo/{study['id']}").status_code == 404
    assert other.get("/api/studies/0123456789abcdef").status_code == 404


def test_a_study_started_on_one_worker_is_stopped_on_the_other(workers):
    r = workers[0].post("/api/studies", json=long_study())
    assert r.status_code == 202, r.text
    study = r.json()
    owner, other = _other(workers, r)
    stop = other.delete(f"/api/studies/{study['id']}")
    assert stop.status_code == 200 and _pid(stop) != _pid(r)
    body = _wait(other, f"/api/studies/{study['id']}")
    assert body["status"] == "cancelled", body
    assert body["done"] < 200 and body["result"] is not None
    assert owner.get(f"/api/studies/{study['id']}").json()["status"] == "cancelled"


def test_a_client_limit_holds_across_the_workers(workers):
    """BONDSTUDIO_CLIENT_STUDIES (2) counts the client's studies on every worker."""
    a, b = workers
    first = a.post("/api/studies", json=long_study())
    second = a.post("/api/studies", json=long_study())
    assert first.status_code == second.status_code == 202
    try:
        third = b.post("/api/studies", json=long_study())
        assert third.status_code == 429 and third.json()["detail"][0]["code"] == "client-limit", third.text
    finally:
        for s in (first, second):
            b.delete(f"/api/studies/{s.json()['id']}")
    for s in (first, second):
        assert _wait(a, f"/api/studies/{s.json()['id']}")["status"] == "cancelled"


def test_a_monte_carlo_study_is_read_on_the_other_worker(workers):
    r = workers[0].post("/api/montecarlo", json=montecarlo_body(samples=8))
    assert r.status_code == 202, r.text
    owner, other = _other(workers, r)
    body = _wait(other, f"/api/montecarlo/{r.json()['id']}")
    assert body["status"] == "done" and body["done"] == 8
    assert body["result"] == owner.get(f"/api/montecarlo/{r.json()['id']}").json()["result"]


def test_a_fit_started_on_one_worker_is_followed_and_stopped_on_the_other(server, workers):
    r = workers[1].post("/api/fits", json=fit_body())
    assert r.status_code == 202, r.text
    owner, other = _other(workers, r)
    messages = _follow_elsewhere(server, r.json()["progress"], _pid(r))
    last = messages[-1]
    assert last["type"] == "finished" and last["status"] == "done", last
    assert last["result"]["parameters"].keys() == {"k", "b"}
    costs = [m["cost"] for m in messages[:-1] if m["cost"] is not None]
    assert costs == sorted(costs, reverse=True)
    assert (
        other.get(f"/api/fits/{r.json()['id']}").json()["result"]
        == owner.get(f"/api/fits/{r.json()['id']}").json()["result"]
    )
    # a slow fit stopped from the other worker ends cancelled with the best values it had
    r = workers[1].post("/api/fits", json=slow_fit())
    assert r.status_code == 202, r.text
    owner, other = _other(workers, r)
    time.sleep(0.5)
    assert other.delete(f"/api/fits/{r.json()['id']}").status_code == 200
    body = _wait(other, f"/api/fits/{r.json()['id']}")
    assert body["status"] == "cancelled", body


def test_the_live_channel_works_on_each_worker(server):
    """A live channel's state is its socket's, and a socket stays with its worker: on each
    worker a model sent once is re-run with new parameters."""
    url = server.url.replace("http://", "ws://") + "/api/live"
    answered: dict[str, list] = {}
    for _ in range(100):
        with websockets.sync.client.connect(url, open_timeout=30) as ws:
            pid = ws.response.headers[WORKER] if ws.response is not None else "?"
            if pid in answered:
                continue
            ws.send(
                json.dumps({"type": "simulate", "id": 1, "model": fixture_model(), "points": 11, "series": ["K.q"]})
            )
            first = json.loads(ws.recv(timeout=60))
            ws.send(
                json.dumps({"type": "simulate", "id": 2, "parameters": {"k": 900}, "points": 11, "series": ["K.q"]})
            )
            second = json.loads(ws.recv(timeout=60))
            assert first["id"] == 1 and second["id"] == 2, (first, second)
            assert second["series"]["K.q"] != first["series"]["K.q"]
            answered[pid] = first["series"]["K.q"]
        if len(answered) == 2:
            break
    assert len(answered) == 2, "100 sockets all reached one worker"
    one, two = answered.values()
    assert one == two  # the same model and parameters on either worker: the same run


def test_a_run_in_flight_on_one_worker_is_stopped_from_the_other(workers):
    """POST /api/runs/{run}/stop on the worker that does not hold the run: asked over the broker."""
    from test_api_stop import long_body, new_run

    a, b = workers
    run = new_run()
    out: dict = {}

    def simulate() -> None:
        try:
            out["response"] = a.post("/api/simulate", json=long_body(run))
        except BaseException as exc:  # (the assertion below says what it was)
            out["error"] = repr(exc)

    thread = threading.Thread(target=simulate)
    thread.start()
    deadline = time.monotonic() + 60
    while True:  # until the run is in flight on a (the stop answers 202 only then)
        stop = b.post(f"/api/runs/{run}/stop")
        if stop.status_code == 202 or time.monotonic() > deadline:
            break
        time.sleep(0.01)  # (not a busy loop beside the run's worker on a loaded machine)
    assert stop.status_code == 202, (stop.text, out)
    thread.join(60)
    assert not thread.is_alive(), "the stopped run never answered"
    assert "response" in out, out
    body = out["response"].json()
    if out["response"].status_code == 422:  # stopped before its first output point: nothing to answer
        assert body["detail"][0]["code"] == "stopped", body
    else:
        assert out["response"].status_code == 200 and body["partial"] is True, body
    # an id no worker has in flight: the same 404 from either
    assert b.post(f"/api/runs/{new_run()}/stop").status_code == 404


def test_a_study_on_a_dask_cluster_is_followed_from_the_other_worker(tmp_path):
    """BONDSTUDIO_DASK_SCHEDULER: both workers send their runs to one cluster (2 Dask workers);
    the progress of a study started on one reaches a socket on the other."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        env = {
            "BONDSTUDIO_WORKERS": "2",
            "BONDSTUDIO_DASK_SCHEDULER": cluster.scheduler_address,
            "BONDSTUDIO_VIEWER": "0",
        }
        srv = ServerProcess(tmp_path / "data", env=env).start(timeout=180)
        try:
            pinned = pin_workers(srv)
            axes = [{"parameter": "KP", "start": 1.0, "stop": 100.0, "count": 8, "spacing": "log"}]
            transitions = cluster.scheduler.transition_counter
            r = pinned[0].post("/api/studies", json=study_body(axes, {"kind": "energy_dissipated"}))
            assert r.status_code == 202, r.text
            owner, other = _other(pinned, r)
            messages = _follow_elsewhere(srv, r.json()["progress"], _pid(r))
            assert messages[-1]["status"] == "done" and len(messages[-1]["result"]["values"]) == 8, messages[-1]
            assert [m["done"] for m in messages] == sorted(m["done"] for m in messages)
            assert other.get(f"/api/studies/{r.json()['id']}").json()["result"] == messages[-1]["result"]
            assert owner.get(f"/api/studies/{r.json()['id']}").json()["result"] == messages[-1]["result"]
            assert cluster.scheduler.transition_counter > transitions  # the runs went to the cluster
        finally:
            srv.stop()
