"""Stopping work in flight: ``run`` ids, ``POST /api/runs/{run}/stop`` and the live channel's stop.

The long run is the fixture oscillator over 100 s with a microsecond step: about 10^8 steps,
minutes of work (past the 10 s time budget) unless it is stopped. A stop from another thread
must end it within a fraction of a second with what it computed so far: fewer output points
than asked, each series as long as ``t``, ``stopped_at`` past 0 and at or after the last output
time. The partial series are checked against the same model run to that time without a stop.
"""

from __future__ import annotations

import secrets
import threading
import time

import numpy as np
import pytest
from api_helpers import assert_problem, fixture_model

from bondstudio.services.stopping import RunRegistry, run_registry

POINTS = 20_001
T_END = 100.0


def long_body(run: str | None = None) -> dict:
    body: dict = {"model": fixture_model(), "t_end": T_END, "points": POINTS, "max_step": 1e-6}
    if run is not None:
        body["run"] = run
    return body


def new_run() -> str:
    return secrets.token_hex(16)  # as the editor makes them: 128 random bits


def registry(client) -> RunRegistry:
    return run_registry(client.app.state.services)


def start_in_thread(client, path: str, body: dict) -> tuple[threading.Thread, dict]:
    """POST in a thread of its own; the answer and the moment it came land in the dict."""
    out: dict = {}

    def post() -> None:
        out["response"] = client.post(path, json=body)
        out["at"] = time.perf_counter()

    thread = threading.Thread(target=post, daemon=True)
    thread.start()
    return thread, out


def wait_in_flight(client, run: str, integrating: float = 0.5) -> None:
    """Until the run is registered, then ``integrating`` s more (its analysis and first steps)."""
    deadline = time.perf_counter() + 20
    while run not in registry(client):
        assert time.perf_counter() < deadline, "the run never started"
        time.sleep(0.01)
    time.sleep(integrating)


def stop_and_wait(client, run: str, thread: threading.Thread, out: dict) -> float:
    """Stop the run; the seconds from the stop's answer to the run's own answer."""
    stop = client.post(f"/api/runs/{run}/stop")
    stopped = time.perf_counter()
    assert stop.status_code == 202, stop.text
    assert stop.json()["run"] == run and stop.json()["status"] == "stopping"
    thread.join(15)
    assert not thread.is_alive(), "the stopped run never answered"
    return out["at"] - stopped


def test_a_long_simulation_stopped_from_another_thread_answers_its_partial_result(client):
    run = new_run()
    thread, out = start_in_thread(client, "/api/simulate", long_body(run))
    wait_in_flight(client, run)
    latency = stop_and_wait(client, run, thread, out)

    assert latency < 1.0, f"answered {latency:.2f} s after the stop"
    response = out["response"]
    assert response.status_code == 200, response.text
    data = response.json()
    assert data["partial"] is True
    t = np.array(data["t"])
    assert 1 <= len(t) < POINTS
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    assert data["stopped_at"] > 0 and data["stopped_at"] >= t[-1]
    assert data["stopped_at"] < T_END
    assert all(len(v) == len(t) for v in data["series"].values())
    assert len(registry(client)) == 0  # forgotten as the work ended

    # What it computed is the run itself, not something made up: the same model to that time.
    if len(t) >= 2:
        reference = client.post(
            "/api/simulate",
            json={"model": fixture_model(), "t_end": float(t[-1]), "points": len(t), "series": ["K.q"]},
        )
        assert reference.status_code == 200, reference.text
        assert np.allclose(reference.json()["t"], t, rtol=1e-9, atol=1e-12)
        assert np.allclose(reference.json()["series"]["K.q"], data["series"]["K.q"], rtol=1e-4, atol=1e-9)


def test_a_run_that_is_not_stopped_is_not_partial(client):
    data = client.post("/api/simulate", json={"model": fixture_model(), "points": 11, "run": new_run()}).json()
    assert data["partial"] is False and data["stopped_at"] is None and len(data["t"]) == 11
    assert len(registry(client)) == 0


def test_unknown_and_finished_runs_answer_the_same_404(client):
    never = client.post(f"/api/runs/{new_run()}/stop")
    run = new_run()
    done = client.post("/api/simulate", json={"model": fixture_model(), "points": 11, "run": run})
    assert done.status_code == 200
    ended = client.post(f"/api/runs/{run}/stop")
    assert_problem(never, 404, field="run", code="not-found")
    assert_problem(ended, 404, field="run", code="not-found")
    assert never.json() == ended.json()  # nothing tells an id that ran from one that never did


@pytest.mark.parametrize("bad", ["short", "has space!", "x" * 65, "ünïcødé-id-000", "", "a/b/c/d/e/f"])
def test_a_bad_run_id_is_a_422_naming_run(client, bad):
    response = client.post("/api/simulate", json={"model": fixture_model(), "points": 11, "run": bad})
    assert_problem(response, 422, field="run")
    assert len(registry(client)) == 0


@pytest.mark.parametrize("path", ["/api/simulate", "/api/power", "/api/linearize"])
def test_every_heavy_route_names_a_bad_run(client, path):
    body = {"model": fixture_model(), "run": 12345678}
    if path == "/api/linearize":
        body |= {"inputs": [], "outputs": ["K.q"], "at": "equilibrium"}
    assert_problem(client.post(path, json=body), 422, field="run")


@pytest.mark.parametrize("bad", ["short", "x" * 65, "bad%20id%20here"])
def test_a_bad_id_in_the_stop_path_is_a_422(client, bad):
    assert_problem(client.post(f"/api/runs/{bad}/stop"), 422, field="run")


def test_the_same_run_id_twice_in_flight_is_a_409(client):
    run = new_run()
    thread, out = start_in_thread(client, "/api/simulate", long_body(run))
    wait_in_flight(client, run, integrating=0.0)
    second = client.post("/api/simulate", json={"model": fixture_model(), "points": 11, "run": run})
    assert_problem(second, 409, field="run", code="run-in-flight")
    stop_and_wait(client, run, thread, out)
    assert len(registry(client)) == 0


def test_the_power_view_of_a_stopped_run_is_partial(client):
    run = new_run()
    thread, out = start_in_thread(client, "/api/power", long_body(run))
    wait_in_flight(client, run)
    latency = stop_and_wait(client, run, thread, out)
    assert latency < 1.0
    response = out["response"]
    assert response.status_code == 200, response.text
    data = response.json()
    assert data["partial"] is True and data["stopped_at"] > 0
    assert 1 <= len(data["t"]) < POINTS
    assert all(len(v) == len(data["t"]) for v in data["series"].values())
    assert len(registry(client)) == 0


def test_a_stopped_linearisation_is_a_422_stopped(client):
    run = new_run()
    body = {
        "model": fixture_model(),
        "inputs": [],
        "outputs": ["K.q"],
        "at": {"t": T_END},
        "run": run,
    }
    model = body["model"]
    model["simulation"].update(points=POINTS, max_step=1e-6)
    thread, out = start_in_thread(client, "/api/linearize", body)
    wait_in_flight(client, run)
    latency = stop_and_wait(client, run, thread, out)
    assert latency < 1.0
    assert_problem(out["response"], 422, code="stopped", field="run")
    assert len(registry(client)) == 0


# -- the registry itself --------------------------------------------------------------------------


def test_the_registry_is_bounded_and_forgets_what_ends():
    runs = RunRegistry(capacity=3)
    stops: list[str] = []
    for i in range(3):
        runs.add(f"run-000{i}", lambda i=i: stops.append(f"run-000{i}"))
    with pytest.raises(Exception) as full:
        runs.add("run-0009", lambda: None)
    assert getattr(full.value, "status", None) == 503
    assert runs.stop("run-0001") and stops == ["run-0001"]
    assert not runs.stop("run-0009")
    for i in range(3):
        runs.remove(f"run-000{i}")
    assert len(runs) == 0


def test_the_registry_under_many_threads_ends_empty():
    runs = RunRegistry(capacity=10_000)
    stopped = []
    lock = threading.Lock()

    def worker(w: int) -> None:
        for i in range(300):
            run = f"w{w:03d}-{i:05d}"

            def stop(run=run) -> None:
                with lock:
                    stopped.append(run)

            with runs.tracking(run, stop):
                if i % 3 == 0:
                    assert runs.stop(run)

    threads = [threading.Thread(target=worker, args=(w,)) for w in range(8)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(runs) == 0
    assert len(stopped) == 8 * 100 and len(set(stopped)) == 8 * 100


def test_an_entry_is_removed_only_by_its_own_work():
    runs = RunRegistry()

    def first() -> None:
        pass

    def second() -> None:
        pass

    runs.add("run-shared", first)
    runs.remove("run-shared", first)
    runs.add("run-shared", second)
    runs.remove("run-shared", first)  # a late clean-up of the first run leaves the second alone
    assert "run-shared" in runs


# -- the live channel -------------------------------------------------------------------------------


def test_the_live_channel_stops_the_run_in_flight_and_takes_the_next(client):
    doc = fixture_model()
    with client.websocket_connect("/api/live") as ws:
        ws.send_json({"type": "simulate", "id": 1, "model": doc, "t_end": T_END, "points": POINTS, "max_step": 1e-6})
        time.sleep(0.8)
        ws.send_json({"type": "simulate", "id": 2, "parameters": {"k": 150}})  # waiting: dropped by the stop
        sent = time.perf_counter()
        ws.send_json({"type": "stop", "id": "s1"})
        stopping = ws.receive_json()
        assert stopping["type"] == "stopping" and stopping["id"] == "s1" and stopping["run"] == 1
        assert stopping["skipped"] == [2]
        answer = ws.receive_json()
        latency = time.perf_counter() - sent
        assert latency < 1.0, f"answered {latency:.2f} s after the stop"
        assert answer["type"] == "result" and answer["id"] == 1, answer.get("detail")
        assert answer["partial"] is True and answer["stopped_at"] > 0
        assert 1 <= len(answer["t"]) < POINTS
        assert all(len(v) == len(answer["t"]) for v in answer["series"].values())

        # The connection goes on: the next run is whole and not partial.
        ws.send_json({"type": "simulate", "id": 3, "t_end": 2.0, "points": 21, "max_step": 0.01})
        after = ws.receive_json()
        assert after["type"] == "result" and after["id"] == 3
        assert after["partial"] is False and after["stopped_at"] is None and len(after["t"]) == 21


def test_a_live_stop_with_nothing_running_says_so(client):
    with client.websocket_connect("/api/live") as ws:
        ws.send_json({"type": "stop", "id": 9})
        assert ws.receive_json() == {"type": "stopping", "id": 9, "run": None, "skipped": []}
        ws.send_json({"type": "simulate", "id": 10, "model": fixture_model(), "points": 11})
        answer = ws.receive_json()
        assert answer["id"] == 10 and answer["partial"] is False
