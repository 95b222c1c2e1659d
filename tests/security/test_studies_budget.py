"""Studies within bounds: a total budget, a stop when hopeless, a limit per client.

A study whose runs each burned the time budget dodged fail-fast (16 runaways held both workers
for 89 s; 1,000 would have held them for over an hour), and one client could fill every study
slot. The per-run time budget is tiny here so that the tests stay short.
"""

from __future__ import annotations

import copy
import time

from api_helpers import assert_problem
from fastapi.testclient import TestClient

from bondstudio.api import create_app
from bondstudio.settings import Settings


def _runaway(oscillator: dict) -> dict:
    """A stiff oscillator under an explicit method: every run burns its whole time budget."""
    doc = copy.deepcopy(oscillator)
    doc["parameters"]["k"]["value"] = 1e12
    doc["simulation"].update({"method": "RK45", "t_end": 1000.0, "points": 11})
    return doc


def _study(doc: dict, runs: int) -> dict:
    return {
        "model": doc,
        "axes": [{"parameter": "b", "start": 1.0, "stop": 2.0, "count": runs}],
        "measure": {"kind": "peak", "signal": "K.q"},
    }


def _finished(client: TestClient, study_id: str, timeout: float = 120.0) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        body = client.get(f"/api/studies/{study_id}").json()
        if body["status"] in ("done", "failed", "cancelled"):
            return body
        time.sleep(0.1)
    raise AssertionError(f"study {study_id} did not finish in {timeout} s: {body}")


def test_a_study_of_runaways_is_stopped_after_its_first_runs(settings, oscillator):
    with TestClient(create_app(settings.with_(time_budget=0.3, study_workers=2))) as client:
        r = client.post("/api/studies", json=_study(_runaway(oscillator), 40))
        assert r.status_code == 202, r.text
        body = _finished(client, r.json()["id"])
    assert body["status"] == "failed", body
    assert body["detail"][0]["code"] == "runs-over-budget"
    assert "time budget of 0.3 s" in body["detail"][0]["message"]
    # the runs already handed to the two workers finish; the other 30-odd never start
    assert body["done"] <= 10 < body["total"] == 40


def test_a_study_past_its_total_budget_is_stopped(settings, oscillator):
    with TestClient(create_app(settings.with_(study_budget=0.5, study_workers=2, max_study_runs=400))) as client:
        # healthy runs, but 400 of them and each 100 times the fixture's span: on a quiet machine
        # with a warm pool 400 runs of the fixture itself (2 s) came back within 0.5 s
        long = copy.deepcopy(oscillator)
        long["simulation"]["t_end"] = 200.0
        r = client.post("/api/studies", json=_study(long, 400))
        assert r.status_code == 202, r.text
        body = _finished(client, r.json()["id"])
    assert body["status"] == "failed", body
    p = body["detail"][0]
    assert p["code"] == "study-budget" and "budget of 0.5 s" in p["message"]
    assert body["done"] < body["total"]
    assert body["result"]["failures"] == []  # the runs that were dropped did not fail


def test_a_study_within_its_budget_is_done(settings, oscillator):
    with TestClient(create_app(settings.with_(study_workers=2))) as client:
        body = _finished(client, client.post("/api/studies", json=_study(oscillator, 6)).json()["id"])
    assert body["status"] == "done" and body["done"] == 6, body


def test_one_client_cannot_fill_every_study_slot(settings, oscillator):
    app = create_app(settings.with_(client_studies=1, max_studies=2, study_workers=1, max_study_runs=400))
    with TestClient(app, client=("10.0.0.7", 40000)) as greedy, TestClient(app, client=("10.0.0.8", 40000)) as other:
        first = greedy.post("/api/studies", json=_study(oscillator, 300))
        assert first.status_code == 202, first.text
        p = assert_problem(greedy.post("/api/studies", json=_study(oscillator, 300)), 429, code="client-limit")
        assert "BONDSTUDIO_CLIENT_STUDIES" in p["hint"]
        assert greedy.post("/api/studies", json=_study(oscillator, 300)).headers["retry-after"]
        second = other.post("/api/studies", json=_study(oscillator, 3))  # another client still has room
        assert second.status_code == 202, second.text
        assert greedy.delete(f"/api/studies/{first.json()['id']}").status_code == 200
        _finished(greedy, first.json()["id"])
        again = greedy.post("/api/studies", json=_study(oscillator, 3))  # room again once it ended
        assert again.status_code == 202, again.text
        for study in (second.json(), again.json()):
            _finished(greedy, study["id"])


def test_the_study_budgets_are_read_from_the_environment():
    s = Settings.from_env(
        {
            "BONDSTUDIO_STUDY_BUDGET": "30",
            "BONDSTUDIO_CLIENT_STUDIES": "3",
            "BONDSTUDIO_ANALYSIS_BUDGET": "2.5",
            "BONDSTUDIO_MAX_QUEUE": "4",
        }
    )
    assert (s.study_budget, s.client_studies, s.analysis_budget, s.max_queue) == (30.0, 3, 2.5, 4)
